#include "tracking_session.hpp"

#include <algorithm>
#include <utility>

#include <ros/console.h>

#include "conversions.hpp"
#include "sht_tracker/geometry.hpp"
#include "sht_tracker/tracker.hpp"

namespace sht_tracker {
namespace {

constexpr double kThrottle = 2.0;  // seconds between repeats of a per-frame message

bool decode(const BufferedFrame& frame, cv::Mat* image, std::string* error) {
  if (frame.compressed) return compressedToMat(*frame.compressed, image, error);
  if (frame.image) return imageToMat(*frame.image, image, error);
  *error = "no image";
  return false;
}

}  // namespace

TrackingSession::~TrackingSession() { finishLearning(); }

bool TrackingSession::setParams(const sht::Params& params, std::string* error) {
  finishLearning();
  return tracker_.setParams(params, error);
}

void TrackingSession::clear() {
  finishLearning();
  tracker_.clear();
  last_status_.clear();
}

bool TrackingSession::remove(int id) {
  finishLearning();
  if (!tracker_.remove(id)) return false;
  last_status_.erase(id);
  return true;
}

sht::TrackResult TrackingSession::lastEstimate(int id) const {
  sht::TrackResult r;
  const sht::Tracker* t = tracker_.target(id);
  if (t != nullptr && t->tracking()) {
    const auto it = last_status_.find(id);
    r.status = it == last_status_.end() ? sht::TrackStatus::kNoTarget : it->second;
    r.state = t->state();
    r.corners = sht::stateCorners(r.state, t->params().template_size);
    r.box = sht::stateBox(r.state, t->params().template_size);
  }
  return r;
}

bool TrackingSession::track(const BufferedFrame& frame, const std::vector<InitRequest>& inits,
                            std::vector<int>* retrack, RequestQueue* requests, FrameOutcome* out,
                            int histogram_of, std::vector<float>* histogram) {
  out->start = ros::WallTime::now();
  out->first = retrack == nullptr;
  // Errors of earlier requests go with a first answer, the one a client waits for.
  if (out->first) requests->takeReportErrors(&out->init_errors, &out->remove_error);
  // The targets this answer is about: all of them, or those tracked again.
  const auto answered = [&] { return retrack ? *retrack : tracker_.ids(); };
  std::map<int, TargetAnswer> answers;
  const bool decoded = decode(frame, &out->image, &out->frame_error);  // beside the learning
  finishLearning();
  if (!decoded) {
    // A stamped init on an unreadable old frame: nothing is re-tracked, the init waits for
    // the next frame (its first answer said why this one was rejected).
    if (retrack && !inits.empty()) return false;
    ++frames_rejected_;
    ROS_ERROR_THROTTLE_NAMED(kThrottle, log_name_, "frame rejected: %s", out->frame_error.c_str());
    for (int id : answered()) {
      TargetAnswer& a = answers[id];
      a.id = id;
      a.result = lastEstimate(id);
      a.error = out->frame_error;
    }
  } else {
    out->inits_consumed = true;
    applyInits(frame, out->image, inits, retrack, requests, out, &answers);
    if (retrack && retrack->empty()) return false;  // every init of the catch-up failed
    // Every other target is tracked on this frame (those stopped by a frame of a new size
    // answer NO_TARGET until they are re-initialised).
    std::vector<int> update_ids;
    for (int id : answered()) {
      if (answers.count(id)) continue;  // initialised on this frame
      const sht::Tracker* t = tracker_.target(id);
      if (t != nullptr && t->tracking()) {
        update_ids.push_back(id);
      } else {
        answers[id].id = id;
      }
    }
    // Read now, while no update is pending: the template this answer uses.
    const sht::Tracker* t = histogram_of > 0 ? tracker_.target(histogram_of) : nullptr;
    if (histogram != nullptr) *histogram = t ? t->histogramTemplate() : std::vector<float>();
    updateTargets(out->image, update_ids, &answers);
  }
  collect(&answers, out);
  if (retrack) {
    ++frames_retracked_;
    out->retracked = *retrack;
  } else {
    ++frames_processed_;
  }
  out->frames_processed = frames_processed_;
  out->frames_rejected = frames_rejected_;
  out->frames_retracked = frames_retracked_;
  return true;
}

void TrackingSession::applyInits(const BufferedFrame& frame, const cv::Mat& image,
                                 const std::vector<InitRequest>& inits, std::vector<int>* retrack,
                                 RequestQueue* requests, FrameOutcome* out,
                                 std::map<int, TargetAnswer>* answers) {
  for (const InitRequest& init : inits) {
    InitTarget target;
    std::string error;
    bool ok = init.from_roi ? roiToInit(init.roi, &target, &error)
                            : polygonToInit(init.polygon, tracker_.params().template_size,
                                            &target, &error);
    if (ok) {
      sht::TrackResult r = target.has_state ? tracker_.init(init.id, image, target.state)
                                            : tracker_.init(init.id, image, target.box);
      ok = r.ok;
      if (ok) {
        const uint32_t track_id = ++track_ids_[init.id];
        TargetAnswer& a = (*answers)[init.id];
        a.id = init.id;
        a.result = std::move(r);
        a.init_frame = true;
        const std::string which = init.id == 1 ? "" : "target " + std::to_string(init.id) + ", ";
        ROS_INFO_NAMED(log_name_,
                       "tracking started (%strack %u) on the frame of %.6f: box %.1f %.1f %.1f %.1f",
                       which.c_str(), track_id, frame.header.stamp.toSec(), a.result.box.x,
                       a.result.box.y, a.result.box.width, a.result.box.height);
        continue;
      }
      error = r.error;
    }
    if (init.id == 1) {
      ROS_ERROR_NAMED(log_name_, "init rejected: %s", error.c_str());
    } else {
      ROS_ERROR_THROTTLE_NAMED(kThrottle, log_name_, "init of target %d rejected: %s", init.id,
                               error.c_str());
    }
    if (retrack) {
      // The init was stamped with an old frame: its error goes with the next first answer
      // (not a second answer to that old frame, which clients have seen already), and the
      // newer frames are not tracked again for it (it stays as it was on the newest).
      requests->addInitError(uint32_t(init.id), error);
      retrack->erase(std::remove(retrack->begin(), retrack->end(), init.id), retrack->end());
      continue;
    }
    // tracking goes on with the previous target of this id, if any
    out->init_errors.push_back({uint32_t(init.id), error});
    requests->noteInitError(init.id, error);
  }
}

void TrackingSession::updateTargets(const cv::Mat& image, const std::vector<int>& ids,
                                    std::map<int, TargetAnswer>* answers) {
  if (ids.empty()) return;
  sht::MultiTrackResult m = tracker_.answer(image, ids);
  bool rejected = false;
  for (sht::TargetResult& r : m.targets) {
    TargetAnswer& a = (*answers)[r.id];
    a.id = r.id;
    a.result = std::move(r.result);
    const auto learnt = learn_ms_.find(r.id);
    if (learnt != learn_ms_.end()) a.result.timings_ms["previous_learn"] = learnt->second;
    if (a.result.ok) {
      a.updated = true;
    } else {
      // e.g. a frame of a new size: the core stops the target (status kNoTarget), says why
      rejected = true;
      a.error = a.result.error;
      ROS_ERROR_THROTTLE_NAMED(kThrottle, log_name_, "frame rejected: %s", a.error.c_str());
    }
  }
  if (rejected) ++frames_rejected_;  // once per frame, whatever the number of targets
}

void TrackingSession::collect(std::map<int, TargetAnswer>* answers, FrameOutcome* out) {
  const auto describe = [&](int id, TargetAnswer* a) {
    const sht::Tracker* t = tracker_.target(id);
    const auto it = track_ids_.find(id);
    a->track_id = it == track_ids_.end() ? 0 : it->second;
    a->frame_size = !out->image.empty() ? out->image.size() : t ? t->frameSize() : cv::Size();
    return t != nullptr && t->tracking();
  };
  for (auto& kv : *answers) {
    if (!describe(kv.first, &kv.second)) kv.second.result.status = sht::TrackStatus::kNoTarget;
    last_status_[kv.first] = kv.second.result.status;
    out->answers.push_back(std::move(kv.second));
  }
  out->target1 = TargetAnswer();
  out->target1.id = 1;
  describe(1, &out->target1);
}

void TrackingSession::startLearning(const BufferedFrame& frame, const cv::Mat& image) {
  learn_ms_.clear();
  if (!tracker_.learningPending()) return;
  auto learn = [this, frame, image] {
    sht::MultiTrackResult timings;
    for (int id : tracker_.ids()) timings.targets.push_back({id, sht::TrackResult()});
    tracker_.learn(&timings);
    for (const sht::TargetResult& t : timings.targets) {
      const auto it = t.result.timings_ms.find("learn");
      if (it != t.result.timings_ms.end()) learn_ms_[t.id] = it->second;
    }
  };
  if (tracker_.params().threads >= 2) {
    learner_.start(learn);
  } else {
    learn();
  }
}

void TrackingSession::finishLearning() {
  const std::string error = learner_.wait();
  if (!error.empty()) {
    ROS_ERROR_THROTTLE_NAMED(kThrottle, log_name_, "model update failed: %s", error.c_str());
  }
}

}  // namespace sht_tracker
