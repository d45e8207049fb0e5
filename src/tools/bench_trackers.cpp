#include "bench_trackers.hpp"

#include <cmath>
#include <limits>

#include <opencv2/tracking.hpp>
#include <opencv2/tracking/tracking_legacy.hpp>
#include <opencv2/video/tracking.hpp>

#include "sht_tracker/tracker.hpp"

namespace sht {
namespace bench {
namespace {

const std::map<std::string, double> kNoStages;

/// sht::Tracker: gets the frame as stored, exactly as sht_track feeds it.
class ShtEntry : public BenchTracker {
 public:
  explicit ShtEntry(const Params& params) : tracker_(params) {}
  bool init(const Frame& frame, const cv::Rect2d& box, std::string* error) override {
    const TrackResult r = tracker_.init(frame.raw, box);
    if (!r.ok && error) *error = r.error;
    tracking_ = r.ok && r.status == TrackStatus::kTracking;
    return r.ok;
  }
  bool update(const Frame& frame, cv::Rect2d* box) override {
    TrackResult r = tracker_.update(frame.raw);
    tracking_ = r.ok && r.status == TrackStatus::kTracking;
    if (!r.ok) {  // frame rejected: the state is unchanged, so is the box
      last_error_ = r.error;
      stages_.clear();
      return false;
    }
    *box = r.box;
    stages_ = std::move(r.timings_ms);
    for (const auto& kv : r.cpu_timings_ms) stages_["cpu_" + kv.first] = kv.second;
    return r.status != TrackStatus::kLost && r.status != TrackStatus::kNoTarget;
  }
  const std::map<std::string, double>& stageTimes() const override { return stages_; }

 private:
  Tracker tracker_;
  std::map<std::string, double> stages_;
};

/// OpenCV 4.x API (cv::Tracker): integer boxes in and out.
class OpenCvEntry : public BenchTracker {
 public:
  explicit OpenCvEntry(cv::Ptr<cv::Tracker> tracker) : tracker_(std::move(tracker)) {}
  bool init(const Frame& frame, const cv::Rect2d& box, std::string* error) override {
    tracking_ = false;
    try {
      tracker_->init(frame.bgr, toInt(box));
      tracking_ = true;
      return true;
    } catch (const cv::Exception& e) {
      if (error) *error = e.what();
      return false;
    }
  }
  bool update(const Frame& frame, cv::Rect2d* box) override {
    cv::Rect r = toInt(*box);
    tracking_ = false;
    try {
      const bool ok = tracker_->update(frame.bgr, r);
      *box = cv::Rect2d(r);
      tracking_ = ok;
      return ok;
    } catch (const cv::Exception& e) {
      last_error_ = e.what();
      return false;
    }
  }

 private:
  static cv::Rect toInt(const cv::Rect2d& b) {
    return cv::Rect(cvRound(b.x), cvRound(b.y), cvRound(b.width), cvRound(b.height));
  }
  cv::Ptr<cv::Tracker> tracker_;
};

/// OpenCV legacy API (cv::legacy::Tracker): Rect2d boxes in and out.
class LegacyEntry : public BenchTracker {
 public:
  explicit LegacyEntry(cv::Ptr<cv::legacy::Tracker> tracker) : tracker_(std::move(tracker)) {}
  bool init(const Frame& frame, const cv::Rect2d& box, std::string* error) override {
    tracking_ = false;
    try {
      if (tracker_->init(frame.bgr, box)) return tracking_ = true;
      if (error) *error = "init returned false";
    } catch (const cv::Exception& e) {
      if (error) *error = e.what();
    }
    return false;
  }
  bool update(const Frame& frame, cv::Rect2d* box) override {
    tracking_ = false;
    try {
      return tracking_ = tracker_->update(frame.bgr, *box);
    } catch (const cv::Exception& e) {
      last_error_ = e.what();
      return false;
    }
  }

 private:
  cv::Ptr<cv::legacy::Tracker> tracker_;
};

}  // namespace

const std::map<std::string, double>& BenchTracker::stageTimes() const { return kNoStages; }

const std::vector<std::string>& builtinTrackerNames() {
  static const std::vector<std::string> names = {"SHT", "CSRT",  "KCF",       "KCF-noloss",
                                                 "MIL", "MOSSE", "MedianFlow"};
  return names;
}

bool builtinTracker(const std::string& name, TrackerSpec* spec, std::string* error) {
  TrackerSpec s;
  s.name = name;
  if (name == "SHT") {
    s.kind = TrackerKind::kSht;
    s.description = "sht::Tracker, default parameters";
  } else if (name == "CSRT") {
    s.kind = TrackerKind::kCsrt;
    s.description = "cv::TrackerCSRT, default parameters";
  } else if (name == "KCF") {
    s.kind = TrackerKind::kKcf;
    s.description =
        "cv::TrackerKCF, default parameters (detect_thresh 0.5: when the peak "
        "response is below, update() returns false and the box stays)";
  } else if (name == "KCF-noloss") {
    s.kind = TrackerKind::kKcfNoLoss;
    s.description =
        "cv::TrackerKCF, detect_thresh = lowest float (failure detection off: "
        "update() always succeeds)";
  } else if (name == "MIL") {
    s.kind = TrackerKind::kMil;
    s.description = "cv::TrackerMIL, default parameters";
  } else if (name == "MOSSE") {
    s.kind = TrackerKind::kMosse;
    s.description = "cv::legacy::TrackerMOSSE, default parameters";
  } else if (name == "MedianFlow") {
    s.kind = TrackerKind::kMedianFlow;
    s.description = "cv::legacy::TrackerMedianFlow, default parameters";
  } else {
    if (error) {
      *error = "unknown tracker '" + name + "' (choose from";
      for (const std::string& n : builtinTrackerNames()) *error += " " + n;
      *error += ")";
    }
    return false;
  }
  *spec = s;
  return true;
}

std::unique_ptr<BenchTracker> createTracker(const TrackerSpec& spec) {
  switch (spec.kind) {
    case TrackerKind::kSht:
      return std::make_unique<ShtEntry>(spec.params);
    case TrackerKind::kCsrt:
      return std::make_unique<OpenCvEntry>(cv::TrackerCSRT::create());
    case TrackerKind::kKcf:
      return std::make_unique<OpenCvEntry>(cv::TrackerKCF::create());
    case TrackerKind::kKcfNoLoss: {
      cv::TrackerKCF::Params p;
      // OpenCV 4.6 KCF returns false (and skips the move and the model update) when the peak
      // response is below detect_thresh; no response is below the lowest float.
      p.detect_thresh = std::numeric_limits<float>::lowest();
      return std::make_unique<OpenCvEntry>(cv::TrackerKCF::create(p));
    }
    case TrackerKind::kMil:
      return std::make_unique<OpenCvEntry>(cv::TrackerMIL::create());
    case TrackerKind::kMosse:
      return std::make_unique<LegacyEntry>(cv::legacy::TrackerMOSSE::create());
    case TrackerKind::kMedianFlow:
      return std::make_unique<LegacyEntry>(cv::legacy::TrackerMedianFlow::create());
  }
  return nullptr;
}

}  // namespace bench
}  // namespace sht
