// sht::MultiTracker: one Tracker per target over one shared frame conversion and one set of
// saliency feature maps per frame.
#include "sht_tracker/multi_tracker.hpp"

#include <algorithm>
#include <functional>
#include <sstream>
#include <utility>

#include "stage_timer.hpp"
#include "tracker_impl.hpp"

namespace sht {

using detail::StageTimer;

const TrackResult* MultiTrackResult::find(int id) const {
  for (const TargetResult& t : targets) {
    if (t.id == id) return &t.result;
  }
  return nullptr;
}

class MultiTracker::Impl {
 public:
  explicit Impl(const Params& params) : params_(params) {}

  // `learn_now`: each target's updates right after its answer (update()); else they wait for
  // learn() (answer()).
  MultiTrackResult track(const cv::Mat& image, std::vector<int> ids, bool learn_now);
  // Every target's pending updates (they read shared_), timings into `into`'s entries.
  void learn(MultiTrackResult* into);
  // `where`: a box or an affine state. An existing target is re-initialised in place (a
  // rejected init leaves it as it was); a new one is added only when its init succeeds.
  template <class Where>
  TrackResult init(int id, const cv::Mat& image, const Where& where) {
    learn(nullptr);
    if (id < 1) {
      TrackResult r;
      r.error = "target id " + std::to_string(id) + " is not valid (ids start at 1)";
      return r;
    }
    const auto it = targets_.find(id);
    if (it != targets_.end()) return it->second.init(image, where);
    Tracker fresh(params_);
    TrackResult r = fresh.init(image, where);
    if (r.ok) targets_.emplace(id, std::move(fresh));
    return r;
  }

  Params params_;
  std::map<int, Tracker> targets_;

 private:
  // The saliency maps of this frame at the size of the first target (in `ids`) that searches
  // globally; nullptr when none does.
  const SaliencySearch* sharedMaps(const std::vector<int>& ids, cv::Size size);

  // fn(i) for i in [0, n): side by side on pool_ when it has threads and n > 1, every target's
  // stages then inline (Tracker::Impl::inline_stages_); else one after another.
  void forEachTarget(const std::vector<Tracker*>& targets, const std::function<void(size_t)>& fn);

  detail::SharedFrame shared_;
  SaliencySearch maps_;
  detail::PoolHandle pool_;
};

void MultiTracker::Impl::forEachTarget(const std::vector<Tracker*>& targets,
                                       const std::function<void(size_t)>& fn) {
  pool_.resize(params_.threads);
  detail::WorkPool* pool = pool_.get();
  if (targets.size() < 2 || pool->size() < 2) {
    for (size_t i = 0; i < targets.size(); ++i) fn(i);
    return;
  }
  struct Inline {
    const std::vector<Tracker*>& targets;
    explicit Inline(const std::vector<Tracker*>& t) : targets(t) {
      for (Tracker* target : targets) target->impl_->inline_stages_ = true;
    }
    ~Inline() {
      for (Tracker* target : targets) target->impl_->inline_stages_ = false;
    }
  } inline_stages{targets};
  pool->run(static_cast<int>(targets.size()), [&](int begin, int end) {
    for (int i = begin; i < end; ++i) fn(static_cast<size_t>(i));
  });
}

const SaliencySearch* MultiTracker::Impl::sharedMaps(const std::vector<int>& ids, cv::Size size) {
  for (int id : ids) {
    const auto it = targets_.find(id);
    if (it == targets_.end()) continue;
    const Tracker& t = it->second;
    if (!t.tracking() || !t.params().use_global_search || t.frameSize() != size) continue;
    pool_.resize(t.params().threads);
    const detail::ConvertedFrame& f = shared_.frame;
    maps_.computeFeatures(f.colour ? f.bgr : f.grey8, t.params(), pool_.get());
    return &maps_;
  }
  return nullptr;
}

void MultiTracker::Impl::learn(MultiTrackResult* into) {
  std::vector<Tracker*> pending;
  std::vector<TrackResult*> timings;
  for (auto& kv : targets_) {
    if (!kv.second.learningPending()) continue;
    pending.push_back(&kv.second);
    timings.push_back(nullptr);
    if (into) {
      for (TargetResult& r : into->targets) {
        if (r.id == kv.first) timings.back() = &r.result;
      }
    }
  }
  // Tracker::learn adds "learn", the updates' total, to each target's timings.
  forEachTarget(pending, [&](size_t i) { pending[i]->learn(timings[i]); });
}

MultiTrackResult MultiTracker::Impl::track(const cv::Mat& image, std::vector<int> ids,
                                           bool learn_now) {
  learn(nullptr);  // the last answer's updates read shared_, converted again below
  MultiTrackResult out;
  StageTimer total;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  // One target does the work itself, exactly as a Tracker alone (its stage times included).
  const bool share = ids.size() > 1;
  StageTimer t;
  if (share) {
    shared_.error.clear();
    shared_.ok = detail::convertFrame(image, &shared_.frame, &shared_.error);
  }
  out.shared_timings_ms["frame"] = t.wallMs();
  out.shared_cpu_timings_ms["frame"] = t.cpuMs();
  t.restart();
  shared_.maps = share && shared_.ok ? sharedMaps(ids, image.size()) : nullptr;
  // Side by side, the targets would compute the maps' FᵀF (lazily, at their first regression)
  // at the same time: it is computed here, once, instead.
  if (shared_.maps && params_.threads > 1) maps_.prepareGram();
  out.shared_timings_ms["saliency_maps"] = t.wallMs();
  out.shared_cpu_timings_ms["saliency_maps"] = t.cpuMs();
  std::vector<Tracker*> known;      // the ids with a target, in order ...
  std::vector<TrackResult*> slots;  // ... and where each one's answer goes
  out.targets.reserve(ids.size());  // no reallocation: slots point into it
  for (int id : ids) {
    out.targets.push_back({id, TrackResult()});
    const auto it = targets_.find(id);
    if (it == targets_.end()) {
      out.targets.back().result.error = "no target with id " + std::to_string(id);
    } else {
      known.push_back(&it->second);
      slots.push_back(&out.targets.back().result);
    }
  }
  const detail::SharedFrame* with = share ? &shared_ : nullptr;
  forEachTarget(known, [&](size_t i) {
    Tracker::Impl& target = *known[i]->impl_;
    *slots[i] = learn_now ? target.update(image, with) : target.answer(image, with);
  });
  shared_.maps = nullptr;
  out.shared_timings_ms["total"] = total.wallMs();
  out.shared_cpu_timings_ms["total"] = total.cpuMs();
  return out;
}

MultiTracker::MultiTracker(const Params& params) : impl_(std::make_unique<Impl>(params)) {}
MultiTracker::~MultiTracker() = default;
MultiTracker::MultiTracker(MultiTracker&& other) : MultiTracker() { impl_.swap(other.impl_); }
MultiTracker& MultiTracker::operator=(MultiTracker&& other) {
  MultiTracker taken(std::move(other));  // `other` is left a fresh one; a self-move keeps all
  impl_.swap(taken.impl_);
  return *this;
}

bool MultiTracker::setParams(const Params& params, std::string* error) {
  // Validated once (a Tracker with no target accepts exactly the valid sets), so that either
  // every target takes the set or none does.
  Tracker probe;
  if (!probe.setParams(params, error)) return false;
  for (auto& t : impl_->targets_) t.second.setParams(params);
  impl_->params_ = params;
  return true;
}

const Params& MultiTracker::params() const { return impl_->params_; }

TrackResult MultiTracker::init(int id, const cv::Mat& image, const cv::Rect2d& box) {
  return impl_->init(id, image, box);
}
TrackResult MultiTracker::init(int id, const cv::Mat& image, const AffineState& state) {
  return impl_->init(id, image, state);
}

bool MultiTracker::remove(int id) { return impl_->targets_.erase(id) > 0; }
void MultiTracker::clear() { impl_->targets_.clear(); }

MultiTrackResult MultiTracker::update(const cv::Mat& image) {
  return impl_->track(image, ids(), true);
}
MultiTrackResult MultiTracker::update(const cv::Mat& image, const std::vector<int>& ids) {
  return impl_->track(image, ids, true);
}
MultiTrackResult MultiTracker::answer(const cv::Mat& image) {
  return impl_->track(image, ids(), false);
}
MultiTrackResult MultiTracker::answer(const cv::Mat& image, const std::vector<int>& ids) {
  return impl_->track(image, ids, false);
}
void MultiTracker::learn(MultiTrackResult* timings) { impl_->learn(timings); }
bool MultiTracker::learningPending() const {
  for (const auto& kv : impl_->targets_) {
    if (kv.second.learningPending()) return true;
  }
  return false;
}

bool MultiTracker::has(int id) const { return impl_->targets_.count(id) > 0; }

std::vector<int> MultiTracker::ids() const {
  std::vector<int> out;
  for (const auto& t : impl_->targets_) out.push_back(t.first);
  return out;
}

size_t MultiTracker::size() const { return impl_->targets_.size(); }

const Tracker* MultiTracker::target(int id) const {
  const auto it = impl_->targets_.find(id);
  return it == impl_->targets_.end() ? nullptr : &it->second;
}

}  // namespace sht
