// sht::Tracker: the facade over Tracker::Impl, the frame checks, init, and the steps of update()
// after the searches: shape filters, status, model updates (paper Algorithm 2).
#include "sht_tracker/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "sht_tracker/warp.hpp"
#include "stage_timer.hpp"
#include "tracker_impl.hpp"

namespace sht {
namespace {

using detail::CentreSize;
using detail::StageTimer;
using detail::addTimings;
using detail::centreSize;

bool finiteState(const AffineState& s) {
  return std::isfinite(s.cx) && std::isfinite(s.cy) && std::isfinite(s.rotation) &&
         std::isfinite(s.scale) && std::isfinite(s.aspect) && std::isfinite(s.skew);
}

bool finiteBox(const cv::Rect2d& b) {
  return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.width) &&
         std::isfinite(b.height);
}

// The frame's dimensions, size, depth and channels against what convertFrame accepts.
bool checkFrame(const cv::Mat& image, std::string* error) {
  // dims first: a 3-D Mat has rows = cols = -1 and would otherwise read as "empty".
  if (image.dims > 2) {
    *error = "image has " + std::to_string(image.dims) + " dimensions, expected 2";
    return false;
  }
  if (image.empty() || image.rows <= 0 || image.cols <= 0) {
    *error = "empty image";
    return false;
  }
  if (image.rows < 8 || image.cols < 8 || image.rows > 16384 || image.cols > 16384) {
    std::ostringstream os;
    os << "image size " << image.cols << "x" << image.rows
       << " is outside the supported range 8x8 .. 16384x16384";
    *error = os.str();
    return false;
  }
  const int depth = image.depth();
  const int channels = image.channels();
  if (depth != CV_8U && depth != CV_16U) {
    static const char* const kDepthNames[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
    *error = std::string("image depth ") + (depth >= 0 && depth < 8 ? kDepthNames[depth] : "?") +
             " is not supported (8-bit or 16-bit: 8U or 16U)";
    return false;
  }
  if (channels != 1 && channels != 3 && channels != 4) {
    *error = "image has " + std::to_string(channels) + " channels, expected 1, 3 or 4";
    return false;
  }
  return true;
}

// The init state's invalid fields, named ("" when it is valid).
std::string invalidStateFields(const AffineState& state) {
  if (finiteState(state) && state.scale > 0.0 && state.aspect > 0.0) return "";
  std::ostringstream os;
  os << "init state is not valid:";
  struct Field {
    const char* name;
    double value;
    bool positive;  // must also be > 0
  };
  const Field fields[] = {{"cx", state.cx, false},       {"cy", state.cy, false},
                          {"rotation", state.rotation, false}, {"scale", state.scale, true},
                          {"aspect", state.aspect, true}, {"skew", state.skew, false}};
  for (const Field& f : fields) {
    if (!std::isfinite(f.value)) {
      os << " " << f.name << " = " << f.value << " must be finite;";
    } else if (f.positive && f.value <= 0.0) {
      os << " " << f.name << " = " << f.value << " must be > 0 (non-positive);";
    }
  }
  std::string s = os.str();
  s.pop_back();
  return s;
}

// Why an init box cannot be tracked in a frame of `size` ("" when it can).
std::string badInitBox(const AffineState& state, const cv::Size& size, int template_size) {
  const double t = template_size;
  const cv::Rect2d box = stateBox(state, template_size);
  const cv::Rect2d frame(0, 0, size.width, size.height);
  std::ostringstream os;
  if ((box & frame).area() < 0.5 * box.area()) {
    os << "init box (" << box.x << ", " << box.y << ", " << box.width << ", " << box.height
       << ") lies less than half inside the " << size.width << "x" << size.height << " image";
  } else if (state.scale * t < 2.0 || state.scale * state.aspect * t < 2.0 ||
             box.width > 4.0 * size.width || box.height > 4.0 * size.height) {
    os << "init box size " << box.width << "x" << box.height
       << " is outside 2x2 .. 4x the image size";
  }
  return os.str();
}

}  // namespace

namespace detail {

CentreSize centreSize(const AffineState& s, int template_size) {
  return {cv::Point2d(s.cx, s.cy), stateBox(s, template_size).size()};
}

void addTimings(const TrackResult& from, TrackResult* to) {
  for (const auto& t : from.timings_ms) to->timings_ms[t.first] += t.second;
  for (const auto& t : from.cpu_timings_ms) to->cpu_timings_ms[t.first] += t.second;
}

bool convertFrame(const cv::Mat& image, ConvertedFrame* out, std::string* error) {
  if (!checkFrame(image, error)) return false;
  cv::Mat eight;
  if (image.depth() == CV_16U) {
    image.convertTo(eight, CV_8U, 1.0 / 257.0);  // a buffer of its own, not a view
  } else {
    eight = image;
  }
  const int channels = image.channels();
  out->colour = channels != 1;
  // grey8 or bgr may still be a view of the caller's previous frame (assigned below without a
  // copy): released before anything is written into them, so that a grey frame after a colour
  // one (or the reverse) of the same size does not overwrite the caller's earlier image.
  if (channels == 1) {
    if (out->bgr_is_view) out->bgr.release();
    out->bgr_is_view = false;
    out->grey8 = eight;
    out->grey8_is_view = true;
    cv::cvtColor(eight, out->bgr, cv::COLOR_GRAY2BGR);
    eight.convertTo(out->grey, CV_32F, 1.0 / 255.0);
  } else {
    if (out->grey8_is_view) out->grey8.release();
    out->grey8_is_view = false;
    if (channels == 4) {
      if (out->bgr_is_view) out->bgr.release();
      out->bgr_is_view = false;
      cv::cvtColor(eight, out->bgr, cv::COLOR_BGRA2BGR);
    } else {
      out->bgr = eight;
      out->bgr_is_view = true;
    }
    cv::cvtColor(out->bgr, out->grey8, cv::COLOR_BGR2GRAY);
    out->grey8.convertTo(out->grey, CV_32F, 1.0 / 255.0);
  }
  return true;
}

}  // namespace detail

// ---- the facade ----

Tracker::Tracker(const Params& params) : impl_(std::make_unique<Impl>(params)) {}
Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&& other)
    : impl_(std::exchange(other.impl_, std::make_unique<Impl>(Params()))) {}
Tracker& Tracker::operator=(Tracker&& other) {
  if (this != &other) impl_ = std::exchange(other.impl_, std::make_unique<Impl>(Params()));
  return *this;
}

bool Tracker::setParams(const Params& params, std::string* error) {
  return impl_->setParams(params, error);
}
const Params& Tracker::params() const { return impl_->active_; }
const Params& Tracker::pendingParams() const { return impl_->pending_; }

TrackResult Tracker::init(const cv::Mat& image, const cv::Rect2d& box) {
  TrackResult r;
  std::ostringstream os;
  if (!finiteBox(box)) {
    os << "init box (" << box.x << ", " << box.y << ", " << box.width << ", " << box.height
       << ") has a non-finite value";
  } else if (box.width < 2.0 || box.height < 2.0) {
    os << "init box " << box.width << "x" << box.height << " is smaller than the minimum 2x2";
  } else {
    return init(image, boxToState(box, impl_->pending_.template_size));
  }
  r.error = os.str();
  return r;
}
TrackResult Tracker::init(const cv::Mat& image, const AffineState& state) {
  return impl_->init(image, state);
}
TrackResult Tracker::update(const cv::Mat& image) { return impl_->update(image); }
TrackResult Tracker::answer(const cv::Mat& image) { return impl_->answer(image); }
void Tracker::learn(TrackResult* timings) {
  if (!impl_->learningPending()) return;
  StageTimer t;
  impl_->learn(timings);
  if (timings) t.setIn(timings, "learn");
}
bool Tracker::learningPending() const { return impl_->learningPending(); }
void Tracker::stop() { impl_->stop(); }

// The const readers below read the models as they are: with an update pending, as the last
// answer used them (they never run learn(), so a reader never delays the caller).
double Tracker::confidenceAt(const cv::Mat& image, const AffineState& state,
                             std::string* error) const {
  return impl_->confidenceAt(image, state, error);
}
double Tracker::confidenceAt(const cv::Mat& image, const cv::Rect2d& box,
                             std::string* error) const {
  if (!finiteBox(box) || !(box.width > 0.0) || !(box.height > 0.0)) {
    if (error) *error = "box has a non-finite value or a side that is not positive";
    return std::numeric_limits<double>::quiet_NaN();
  }
  return confidenceAt(image, boxToState(box, impl_->active_.template_size), error);
}

bool Tracker::tracking() const { return impl_->initialised_; }
const AffineState& Tracker::state() const { return impl_->state_; }
cv::Size Tracker::frameSize() const { return impl_->frame_size_; }
const cv::Mat& Tracker::saliencyMap() const { return impl_->saliency_.saliencyMap(); }
const cv::Mat& Tracker::binarySaliencyMap() const { return impl_->saliency_.binaryMap(); }
const cv::Mat& Tracker::superpixelImage() const { return impl_->matcher_.lastSegmentation(); }
std::vector<float> Tracker::histogramTemplate() const {
  const Eigen::VectorXf& h = impl_->matcher_.histogramTemplate();
  return std::vector<float>(h.data(), h.data() + h.size());
}

// ---- the implementation ----

Tracker::Impl::Impl(const Params& params) : active_(params), pending_(params) {
  rng_.seed(static_cast<uint64_t>(active_.seed));
}

bool Tracker::Impl::setParams(const Params& params, std::string* error) {
  learn(nullptr);  // the pending updates learn with the parameters of their frame
  const std::vector<std::string> errors = params.validate();
  if (!errors.empty()) {
    if (error) {
      std::ostringstream os;
      for (size_t i = 0; i < errors.size(); ++i) os << (i ? "; " : "") << errors[i];
      *error = os.str();
    }
    return false;
  }
  pending_ = params;
  if (!initialised_) {
    active_ = params;
    return true;
  }
  // Live update: everything except the values that shape the model, which wait for init.
  Params next = params;
  for (const ParamInfo& info : paramTable()) {
    if (info.needs_reinit) info.write(next, info.read(active_));
  }
  active_ = next;
  return true;
}

void Tracker::Impl::stop() {
  learning_.due = false;  // the next init starts every model afresh
  unshare();
  initialised_ = false;
  last_status_ = TrackStatus::kNoTarget;
  reported_status_ = TrackStatus::kNoTarget;
}

double Tracker::Impl::confidenceAt(const cv::Mat& image, const AffineState& state,
                                   std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return std::numeric_limits<double>::quiet_NaN();
  };
  if (!initialised_) return fail("not tracking: call init first");
  if (!finiteState(state) || !(state.scale > 0.0) || !(state.aspect > 0.0)) {
    return fail("state is not valid: non-finite value, or scale or aspect not positive");
  }
  detail::ConvertedFrame frame;  // local buffers: the tracker is left as it was
  std::string e;
  if (!detail::convertFrame(image, &frame, &e)) return fail(e);
  if (image.size() != frame_size_) {
    std::ostringstream os;
    os << "image size " << image.cols << "x" << image.rows << " differs from the tracked "
       << frame_size_.width << "x" << frame_size_.height;
    return fail(os.str());
  }
  Eigen::MatrixXf patch;
  samplePatches(frame.grey, {state}, active_.template_size, &patch);
  if (mirrored_) mirrorPatch(patch.col(0), active_.template_size);
  L2RlsScores scores;
  model_.evaluate(patch, active_, &scores);
  return scores.confidence(0);
}

AffineState Tracker::Impl::clampToFrame(const AffineState& s) const {
  AffineState c = s;
  c.cx = std::min(std::max(c.cx, 0.0), frame_size_.width - 1.0);
  c.cy = std::min(std::max(c.cy, 0.0), frame_size_.height - 1.0);
  const double t = active_.template_size;
  const double max_side = 2.0 * std::max(frame_size_.width, frame_size_.height);
  c.scale = std::min(std::max(c.scale, 2.0 / t), max_side / t);
  c.aspect = std::min(std::max(c.aspect, 0.05), 20.0);
  c.skew = std::min(std::max(c.skew, -0.7), 0.7);
  return c;
}

void Tracker::Impl::fillResult(const AffineState& estimate, TrackResult* result) const {
  result->state = estimate;
  result->corners = stateCorners(estimate, active_.template_size);
  result->box = stateBox(estimate, active_.template_size);
  result->mirrored = mirrored_;
}

void Tracker::Impl::orientedPatches(const std::vector<AffineState>& states, bool mirrored,
                                    Eigen::MatrixXf* patches, cv::Mat* map_buffer) const {
  samplePatches(frame_->grey, states, active_.template_size, patches, map_buffer, pool());
  if (mirrored) mirrorPatches(*patches, active_.template_size);
}

L2RlsScores Tracker::Impl::scoreState(const AffineState& s, bool mirrored) const {
  Eigen::MatrixXf patch;
  orientedPatches({s}, mirrored, &patch);
  L2RlsScores scores;
  model_.evaluate(patch, active_, &scores);
  return scores;
}

TrackResult Tracker::Impl::init(const cv::Mat& image, const AffineState& state) {
  learn(nullptr);  // a rejected init leaves the target tracking, its last frame learnt
  TrackResult result;
  StageTimer t0;
  frame_ = &own_frame_;
  if (!detail::convertFrame(image, &own_frame_, &result.error)) return result;
  result.error = invalidStateFields(state);
  if (result.error.empty()) result.error = badInitBox(state, image.size(), pending_.template_size);
  if (!result.error.empty()) return result;

  active_ = pending_;
  rng_.seed(static_cast<uint64_t>(active_.seed));
  frame_size_ = image.size();
  state_ = state;
  mirrored_ = false;
  last_verdict_ = detail::FilterVerdict();
  motion_.reset(state_);

  Eigen::MatrixXf patch;
  samplePatches(frame_->grey, {state_}, active_.template_size, &patch);
  model_.init(patch.col(0), active_.template_size, active_);
  trainModels(state_);
  saliency_.reset();  // keeps the pyramid masks (costly to rebuild)
  if (active_.use_global_search) {
    StageTimer ts;
    saliency_.computeFeatures(frame_->colour ? frame_->bgr : frame_->grey8, active_);
    saliency_.learnWeights(state_, active_.template_size, frame_size_, active_);
    ts.setIn(&result, "saliency_update");
    result.saliency_weights_updated = true;
  }
  initialised_ = true;
  last_status_ = TrackStatus::kTracking;
  reported_status_ = TrackStatus::kTracking;
  last_confident_ = state_;
  frames_since_confident_ = 0;

  L2RlsScores scores;
  model_.evaluate(patch, active_, &scores);
  result.ok = true;
  result.status = TrackStatus::kTracking;
  result.confidence = scores.confidence(0);
  fillResult(state_, &result);
  t0.setIn(&result, "total");
  return result;
}

// One frame: paper Fig. 1 — global search, integration, local search, refinement (inside the
// local search), then this package's shape filters, the status and the model updates.
TrackResult Tracker::Impl::update(const cv::Mat& image, const detail::SharedFrame* shared) {
  StageTimer t_start;
  TrackResult result = answer(image, shared);
  if (!learning_.due) return result;  // a rejected frame
  learn(&result);
  t_start.setIn(&result, "total");
  return result;
}

TrackResult Tracker::Impl::answer(const cv::Mat& image, const detail::SharedFrame* shared) {
  learn(nullptr);  // the previous answer's updates read the previous frame
  TrackResult result;
  StageTimer t_start;
  // A MultiTracker's frame and maps are read until learn() ends; unshared here when this
  // frame leaves nothing to learn, or when a step throws.
  struct Unshare {
    Impl* impl;
    ~Unshare() {
      if (!impl->learning_.due) impl->unshare();
    }
  } unshare_guard{this};
  if (!acceptFrame(image, shared, &result)) return result;
  if (active_.motion_velocity_share > 0.0) state_ = clampToFrame(motion_.predict(state_, active_));
  pool_.resize(active_.threads);
  result.timings_ms["l2rls"] = 0.0;
  result.cpu_timings_ms["l2rls"] = 0.0;

  const bool translation_new = syncModels(&result);
  detail::SearchPlan plan = startPlan();
  const detail::FilterAnswer answer = searchGlobally(&plan, translation_new, &result);
  checkTranslation(answer, &plan, &result);
  detail::LocalEstimate local = searchLocally(plan, &result);
  const AffineState estimate = fitShape(clampToFrame(local.state), &result);
  mirrored_ = local.mirrored;  // reported by fillResult
  detail::PendingLearning& l = learning_;
  l.assessment = assess(estimate, answer.have_response, &result);
  l.estimate = estimate;
  l.histogram = std::move(local.histogram);
  l.theta_star = plan.theta_star;
  l.have_translation = answer.have_response;
  l.translation_psr = result.translation_psr;
  // The saliency weights re-learn on this frame (in learn()) when θ* is above τ_weight.
  result.saliency_weights_updated =
      active_.use_global_search && plan.theta_star > active_.tau_weight;
  commit(estimate, l.assessment.model_status, plan, &result);
  l.due = true;
  t_start.setIn(&result, "total");
  return result;
}

void Tracker::Impl::learn(TrackResult* timings) {
  if (!learning_.due) return;
  // Done, even when an update throws: the next frame must not learn from this one again.
  struct Done {
    Impl* impl;
    ~Done() {
      impl->learning_.due = false;
      impl->unshare();
    }
  } done{this};
  TrackResult local;
  updateModels(&learning_, timings ? timings : &local);
}

void Tracker::Impl::unshare() {
  frame_ = &own_frame_;
  shared_maps_ = nullptr;
  saliency_.borrowFeatures(nullptr);
}

bool Tracker::Impl::acceptFrame(const cv::Mat& image, const detail::SharedFrame* shared,
                                TrackResult* result) {
  if (!initialised_) {
    result->error = "not tracking: call init first";
    result->status = TrackStatus::kNoTarget;
    return false;
  }
  bool converted = false;
  if (shared) {
    frame_ = &shared->frame;
    shared_maps_ = shared->maps;
    converted = shared->ok;
    if (!converted) result->error = shared->error;
  } else {
    converted = detail::convertFrame(image, &own_frame_, &result->error);
  }
  if (!converted) {
    result->status = reported_status_;
    fillResult(state_, result);
    return false;
  }
  if (image.size() != frame_size_) {
    std::ostringstream os;
    os << "image size changed from " << frame_size_.width << "x" << frame_size_.height << " to "
       << image.cols << "x" << image.rows << "; tracking stopped, re-initialise";
    result->error = os.str();
    stop();
    result->status = TrackStatus::kNoTarget;
    return false;
  }
  return true;
}

bool Tracker::Impl::detectTranslation(TrackResult* result) {
  const Params& p = active_;
  if (!p.use_translation_filter) return false;
  StageTimer t;
  const CentreSize b = centreSize(state_, p.template_size);
  const bool ok = translation_filter_.detect(frame_->bgr, b.centre, b.size, p);
  t.addTo(result, "translation");
  return ok;
}

double Tracker::Impl::translationCost(const AffineState& s,
                                      const detail::FilterVerdict& v) const {
  if (!v.sure || v.last.empty()) return 0.0;
  const cv::Point2d c(s.cx, s.cy);
  double r = v.last.peak_value > 0.0 ? v.last.at(c) / v.last.peak_value : 0.0;
  // A candidate the filter preferred was searched too: the response over both windows, relative
  // to the higher peak, so that the candidate's particles are read in its own window.
  if (!v.candidate.empty()) {
    const double peak = std::max(v.last.peak_value, v.candidate.peak_value);
    r = peak > 0.0 ? std::max(v.last.at(c), v.candidate.at(c)) / peak : 0.0;
  }
  return active_.translation_filter_weight * (1.0 - std::min(1.0, std::max(-1.0, r)));
}

detail::SearchPlan Tracker::Impl::startPlan() const {
  detail::SearchPlan plan;
  plan.centre = plan.best_candidate = plan.at_peak = state_;
  plan.candidate_mirrored = mirrored_;
  plan.verdict = last_verdict_;
  return plan;
}

detail::FilterAnswer Tracker::Impl::searchGlobally(detail::SearchPlan* plan, bool translation_new,
                                                   TrackResult* result) {
  detail::FilterAnswer answer;
  answer.was_initialised = translation_filter_.initialised() && !translation_new;
  TrackResult filter_times;  // written on the filter's thread, merged after
  pool()->runBoth([&] { if (active_.use_global_search) globalSearch(plan, result); },
                  [&] { answer.have_response = detectTranslation(&filter_times); });
  addTimings(filter_times, result);
  return answer;
}

// Not in the paper (params.def, use_translation_filter): a saliency candidate that would move
// the search (cases (i) and (ii)) must also answer the filter better than the window around the
// last estimate does; otherwise case (iii).
void Tracker::Impl::checkTranslation(const detail::FilterAnswer& answer, detail::SearchPlan* plan,
                                     TrackResult* result) {
  const Params& p = active_;
  detail::FilterVerdict v;
  // The filter steers the search only while its own peak stands out (translation_filter_min_psr):
  // after the target has left or changed, its peak is wherever the window resembles the model.
  v.sure = answer.have_response && translation_filter_.psr() >= p.translation_filter_min_psr;
  if (answer.have_response) v.last = translation_filter_.lastResponse();
  const bool moved = plan->search_case == SearchCase::kAcceptCandidate ||
                     plan->search_case == SearchCase::kLocalAtCandidate;
  const bool check_candidate =
      moved && p.use_translation_filter && p.translation_filter_check_candidates;
  double candidate_peak = 0.0;  // a filter trained only this frame does not answer for it
  if (check_candidate && answer.was_initialised) {
    StageTimer tc;
    const CentreSize c = centreSize(plan->best_candidate, p.template_size);
    TranslationResponse at_candidate;
    if (translation_filter_.detect(frame_->bgr, c.centre, c.size, p, &at_candidate)) {
      candidate_peak = at_candidate.peak_value;
      v.candidate = at_candidate;
    }
    tc.addTo(result, "translation");
  }
  if (check_candidate && v.sure && candidate_peak < translation_filter_.peakValue()) {
    v.candidate = TranslationResponse();  // vetoed: its window is not searched
    plan->search_case = SearchCase::kLocalAtLast;
    plan->centre = state_;
    plan->skip_local = false;
    plan->candidate_mirrored = mirrored_;
  }
  plan->at_peak = state_;
  if (v.sure && p.translation_filter_centre) {
    plan->at_peak.cx = translation_filter_.peak().x;
    plan->at_peak.cy = translation_filter_.peak().y;
    plan->at_peak = clampToFrame(plan->at_peak);
    if (plan->search_case != SearchCase::kLocalAtCandidate) plan->centre = plan->at_peak;
  }
  plan->verdict = std::move(v);
}

AffineState Tracker::Impl::fitShape(AffineState estimate, TrackResult* result) {
  const Params& p = active_;
  // The scale filter (params.def, use_scale_filter): the estimate's scale from a correlation
  // filter over scales instead of the L2-RLS likelihood.
  if (p.use_scale_filter) {
    StageTimer ts;
    const CentreSize b = centreSize(estimate, p.template_size);
    estimate.scale *= scale_filter_.detect(frame_->grey8, b.centre, b.size, p, pool());
    estimate = clampToFrame(estimate);
    ts.addTo(result, "scale");
  }
  // The aspect filter (use_aspect_filter): the same filter over the height/width ratio at a
  // constant area, after the scale.
  if (p.use_aspect_filter) {
    StageTimer ts;
    const CentreSize b = centreSize(estimate, p.template_size);
    const double factor = aspect_filter_.detect(frame_->grey8, b.centre, b.size, p, pool());
    estimate.aspect *= factor;  // height × √factor, width / √factor: the area is kept
    estimate.scale /= std::sqrt(factor);
    estimate = clampToFrame(estimate);
    ts.addTo(result, "scale");
  }
  return estimate;
}

// The model's status (the L2-RLS confidence alone) steers the next frame's search. With the
// translation filter the reported one is the filter's own peak-to-sidelobe ratio against
// status_low_psr / status_lost_psr (calibrated on dev + val, docs/ACCURACY.md), lost below
// lost_threshold as well; the status thresholds never change the boxes.
detail::Assessment Tracker::Impl::assess(const AffineState& estimate, bool have_translation,
                                         TrackResult* result) const {
  const Params& p = active_;
  StageTimer t0;
  detail::Assessment a;
  orientedPatches({estimate}, mirrored_, &a.patch);
  L2RlsScores scores;
  model_.evaluate(a.patch, p, &scores);
  result->confidence = scores.confidence(0);
  result->occlusion_ratio = scores.occlusion_ratio(0);
  if (have_translation) {
    result->translation_psr = translation_filter_.psr();
    result->filter_psr = translation_filter_.filterPsr();
    result->translation_response =
        translation_filter_.relativeResponseAt(cv::Point2d(estimate.cx, estimate.cy));
  }
  a.model_status = TrackStatus::kTracking;
  if (result->confidence < p.lost_threshold) {
    a.model_status = TrackStatus::kLost;
  } else if (result->confidence < p.low_confidence_threshold) {
    a.model_status = TrackStatus::kLowConfidence;
  }
  result->status = a.model_status;
  if (have_translation) {
    if (result->confidence < p.lost_threshold || result->filter_psr < p.status_lost_psr) {
      result->status = TrackStatus::kLost;
    } else if (result->filter_psr < p.status_low_psr) {
      result->status = TrackStatus::kLowConfidence;
    } else {
      result->status = TrackStatus::kTracking;
    }
  }
  // None of the models learns below update_min_confidence (nor, with the translation filter,
  // below update_min_psr): not the background, not an occluder.
  a.learn = result->confidence >= p.update_min_confidence &&
            !(have_translation && result->translation_psr < p.update_min_psr);
  t0.addTo(result, "l2rls");
  return a;
}

void Tracker::Impl::commit(const AffineState& estimate, TrackStatus model_status,
                           const detail::SearchPlan& plan, TrackResult* result) {
  state_ = estimate;
  last_verdict_ = plan.verdict;
  result->search_case = plan.search_case;
  last_status_ = model_status;
  reported_status_ = result->status;
  motion_.observe(estimate, result->status == TrackStatus::kLost, active_);
  if (model_status == TrackStatus::kTracking) {
    last_confident_ = estimate;
    frames_since_confident_ = 0;
  } else if (frames_since_confident_ < std::numeric_limits<int>::max()) {
    ++frames_since_confident_;
  }
  result->ok = true;
  fillResult(state_, result);
}

bool warmUp() {
  static std::once_flag once;
  bool ran = false;
  std::call_once(once, [&ran] {
    ran = true;
    // Best effort: a failure here only means the first real frame pays the set-up itself.
    try {
      // Seeded blurred noise, the same in every process; the box at its centre is the target,
      // and the frame moves two pixels a frame.
      cv::Mat frame(120, 160, CV_8UC3);
      cv::RNG rng(1);
      rng.fill(frame, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
      cv::GaussianBlur(frame, frame, cv::Size(5, 5), 1.5);
      Tracker tracker{Params()};
      tracker.init(frame, cv::Rect2d(64, 44, 32, 32));
      for (int k = 1; k <= 2; ++k) {
        cv::Mat moved;
        const cv::Matx23d shift(1, 0, 2.0 * k, 0, 1, 0);
        cv::warpAffine(frame, moved, shift, frame.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
        tracker.update(moved);
      }
    } catch (const std::exception&) {
    }
  });
  return ran;
}

}  // namespace sht
