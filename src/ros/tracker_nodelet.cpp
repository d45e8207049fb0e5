// sht_tracker/TrackerNodelet: the ROS interface of the SHT core (sht::MultiTracker: any number
// of targets by id, sharing each frame's conversion and saliency feature maps).
//
// Subscribes   image (image_transport) or, with ~compressed:=true, <image>/compressed
//              (sensor_msgs/CompressedImage, decoded here: Debian ships no compressed plugin);
//              ~init (PolygonStamped), ~init_roi (RegionOfInterest), ~init_box (parameter):
//              target 1's inits; ~add_target (TargetInit), ~remove_target (UInt32): any id
// Publishes    ~track (TrackedObject, target 1), ~tracks (TrackedObjectArray, every target),
//              ~polygon, ~track_box (opencv_apps/RotatedRectStamped, CamShift's), /diagnostics,
//              ~debug/overlay, ~debug/saliency, ~debug/superpixels (computed only while
//              subscribed); README "Using it in ROS" says when each is published and what it holds
// Service      ~stop      std_srvs/Empty: removes every target and drops the inits not applied yet
// Parameters   every core parameter (cfg/Tracker.cfg, dynamic_reconfigure; start-up values from
//              the private namespace, e.g. config/default.yaml), plus the nodelet's own
//              (node_params.hpp, README "Parameters")
//
// The parts (docs/ARCHITECTURE.md, "The ROS layer"): the callbacks store frames and requests in
// the RequestQueue; one worker thread takes its jobs and tracks a frame in the TrackingSession,
// which returns a FrameOutcome; the answers built from it (messages.hpp) are published before
// anything else is done with the frame; then the models learn from it (threads >= 2: on a thread
// of their own, beside the next frame's arrival and decoding) and the debug images that have
// subscribers are drawn (DebugPublisher: on a thread of its own at a lower priority). A
// frame that arrives while another is processed waits in a single slot; a newer arrival replaces
// it and counts as dropped, so the queue never grows. Requests (inits per target, removals,
// ~stop) and parameter changes apply between frames: ~stop, then removals, then the inits due on
// the next frame.
#include <memory>
#include <thread>

#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PolygonStamped.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/UInt32.h>
#include <std_srvs/Empty.h>
#include <opencv2/core/utility.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "sht_tracker/TargetInit.h"
#include "sht_tracker/TrackerConfig.h"
#include "config_conversion.hpp"
#include "conversions.hpp"
#include "answer_publisher.hpp"
#include "debug_images.hpp"
#include "debug_publisher.hpp"
#include "diagnostics.hpp"
#include "diagnostics_reporter.hpp"
#include "node_params.hpp"
#include "request_queue.hpp"
#include "tracking_session.hpp"
#include "sht_tracker/tracker.hpp"

namespace sht_tracker {

namespace {

constexpr double kThrottle = 2.0;   // seconds between repeats of a per-frame message
// The image subscription's queue. Its callbacks only store a pointer; the queue absorbs the spells
// when the callback thread is not scheduled (a loaded machine). roscpp drops silently when it
// overflows, while the nodelet counts every frame it drops (frames_dropped): 30 frames is a
// second at 30 Hz.
constexpr uint32_t kQueueSize = 30;

}  // namespace

class TrackerNodelet : public nodelet::Nodelet {
 public:
  ~TrackerNodelet() override;

 private:
  // The subscriptions and the service: every entry point, closed first at unload.
  struct Inputs {
    image_transport::Subscriber image;
    ros::Subscriber compressed, init, roi, add_target, remove_target;
    ros::ServiceServer stop;
    void shutdown();
  };

  // ---- start-up ----
  void onInit() override;
  void readParams();
  void warnUnknownParameters();
  void queueInitBox();
  void advertise();
  void subscribe();

  // ---- callbacks (nodelet threads): store and return ----
  void imageCallback(const sensor_msgs::ImageConstPtr& msg);
  void compressedCallback(const sensor_msgs::CompressedImageConstPtr& msg);
  void enqueue(BufferedFrame frame);
  void initCallback(const geometry_msgs::PolygonStampedConstPtr& msg);
  void roiCallback(const sensor_msgs::RegionOfInterestConstPtr& msg);
  void addTargetCallback(const TargetInitConstPtr& msg);
  void removeTargetCallback(const std_msgs::UInt32ConstPtr& msg);
  // `throttled`: log the rejection at most every kThrottle seconds (the topics any client may
  // flood); ~init's rejections are logged each time.
  void requestInit(const InitRequest& request, bool throttled);
  bool stopCallback(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  void reconfigureCallback(TrackerConfig& config, uint32_t level);

  // ---- worker thread ----
  void workerLoop();
  // Init on the frame the box was drawn on, then catch up to the newest frame, tracking those
  // targets only.
  void catchUp(const Work& work);
  void applyRemoves(const std::map<int, bool>& removes);
  // Tracks one frame and publishes its answers, after applying `inits` on it (see
  // TrackingSession::track for `retrack`), then starts the learning and the debug images.
  // *inits_consumed: the frame could be read, the inits were tried. False: nothing published.
  bool processFrame(const BufferedFrame& frame, const std::vector<InitRequest>& inits,
                    std::vector<int>* retrack, bool* inits_consumed);

  ros::NodeHandle nh_, pnh_;
  NodeParams node_;  // the nodelet's own parameters (~debug_target then lives in debug_)
  std::unique_ptr<image_transport::ImageTransport> it_, private_it_;
  Inputs inputs_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<TrackerConfig>> reconfigure_server_;
  RequestQueue queue_;               // callbacks -> worker
  DiagnosticState answer_state_;     // the answers' side of /diagnostics (worker -> timer)
  DiagnosticsReporter diagnostics_;  // /diagnostics
  TrackingSession session_;          // worker only
  AnswerPublisher answers_;          // ~track, ~tracks, ~polygon, ~track_box
  DebugPublisher debug_;             // ~debug/*
  std::thread worker_;
};

void TrackerNodelet::Inputs::shutdown() {
  image.shutdown();
  compressed.shutdown();
  init.shutdown();
  roi.shutdown();
  add_target.shutdown();
  remove_target.shutdown();
  stop.shutdown();
}

TrackerNodelet::~TrackerNodelet() {
  // Close every entry point before the members go. An unload can come while frames arrive: the
  // callbacks run on the manager's threads and touch the queue, which is destroyed before the
  // subscribers would be. shutdown() removes a subscription's callbacks from the queue and waits
  // for one in progress, so none runs after it returns.
  diagnostics_.stop();  // its task reads the queue and the answers' state
  inputs_.shutdown();
  reconfigure_server_.reset();  // its callback uses the queue too
  queue_.shutdown();
  if (worker_.joinable()) worker_.join();
  debug_.wait();
  session_.finishLearning();
}

// ---------------------------------------------------------------------------------------------
// Start-up

void TrackerNodelet::onInit() {
  nh_ = getNodeHandle();
  pnh_ = getPrivateNodeHandle();
  session_.setLogName(getName());
  readParams();
  // The tracker has its own thread; OpenCV's pool costs more than it gains on its small patches
  // (SLIC on a 32x32 patch: 0.26 ms without it, over 1 ms with it) and would compete with the
  // other nodes for the cores.
  if (node_.opencv_threads >= 0) cv::setNumThreads(node_.opencv_threads);
  // OpenCV's one-time set-up (its Lab tables alone take ~150 ms) now, not on the init frame,
  // where the frames arriving meanwhile would be dropped.
  const ros::WallTime warm_start = ros::WallTime::now();
  if (sht::warmUp()) {
    NODELET_DEBUG("core warmed up in %.0f ms", (ros::WallTime::now() - warm_start).toSec() * 1e3);
  }
  warnUnknownParameters();
  // Start-up parameters: dynamic_reconfigure reads every cfg value from the private namespace
  // and calls reconfigureCallback once, which validates and stores them.
  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<TrackerConfig>>(reconfigure_mutex_, pnh_);
  reconfigure_server_->setCallback(
      [this](TrackerConfig& config, uint32_t level) { reconfigureCallback(config, level); });
  std::string error;
  if (!session_.setParams(queue_.takeParams(), &error)) {
    NODELET_ERROR("parameters rejected: %s", error.c_str());
  }
  queue_.start(ros::WallTime::now());
  queueInitBox();
  advertise();
  subscribe();
  diagnostics_.start(nh_, pnh_, getName(), answers_.trackTopic(), node_.thresholds,
                     &answer_state_, [this](DiagnosticSnapshot* s) {
                       queue_.fillSnapshot(ros::WallTime::now(), s);
                     });
  // Last: frames that arrive meanwhile wait in the slot.
  worker_ = std::thread(&TrackerNodelet::workerLoop, this);
}

void TrackerNodelet::readParams() {
  NodeParams& p = node_;
  pnh_.param("debug_images", p.debug_images, p.debug_images);
  pnh_.param("frame_buffer_size", p.frame_buffer_size, p.frame_buffer_size);
  pnh_.param("frame_buffer_bytes", p.frame_buffer_bytes, p.frame_buffer_bytes);
  pnh_.param("opencv_threads", p.opencv_threads, p.opencv_threads);
  pnh_.param("compressed", p.compressed, p.compressed);
  pnh_.param("debug_target", p.debug_target, p.debug_target);
  pnh_.param("diagnostics_timeout", p.thresholds.timeout, p.thresholds.timeout);
  pnh_.param("diagnostics_max_drop_rate", p.thresholds.max_drop_rate, p.thresholds.max_drop_rate);
  pnh_.param("diagnostics_min_rate", p.thresholds.min_rate, p.thresholds.min_rate);
  pnh_.param("diagnostics_max_rate", p.thresholds.max_rate, p.thresholds.max_rate);
  pnh_.param("diagnostics_max_delay", p.thresholds.max_delay, p.thresholds.max_delay);
  for (const std::string& error : validateNodeParams(&p)) NODELET_ERROR("%s", error.c_str());
  queue_.configureBuffer(size_t(p.frame_buffer_size), size_t(p.frame_buffer_bytes));
}

void TrackerNodelet::warnUnknownParameters() {
  std::vector<std::string> names;
  if (!ros::param::getParamNames(names)) return;
  for (const std::string& n : unknownParams(names, pnh_.getNamespace())) {
    NODELET_WARN(
        "unknown parameter %s ignored (the tracker's parameters are listed in "
        "cfg/Tracker.cfg)",
        n.c_str());
  }
}

void TrackerNodelet::queueInitBox() {
  // ~init_box: a start-up init for the first frame, checked like every other init (the core's
  // checks against the image run at that frame; a failure is its answer's init_error).
  if (!pnh_.hasParam("init_box")) return;
  std::vector<double> box;
  geometry_msgs::Polygon polygon;
  std::string error;
  if (!pnh_.getParam("init_box", box)) {
    error = "~init_box is not a list of numbers; expected [x, y, w, h]";
  } else if (initBoxToPolygon(box, &polygon, &error)) {
    InitRequest r;
    r.polygon = polygon;
    queue_.requestInit(r);
    NODELET_INFO("~init_box [%g, %g, %g, %g] will initialise on the first frame", box[0], box[1],
                 box[2], box[3]);
  }
  if (!error.empty()) {
    NODELET_ERROR("init rejected: %s", error.c_str());
    queue_.addInitError(1, error);
  }
}

void TrackerNodelet::advertise() {
  it_ = std::make_unique<image_transport::ImageTransport>(nh_);
  private_it_ = std::make_unique<image_transport::ImageTransport>(pnh_);
  answers_.advertise(pnh_);
  if (node_.debug_images) debug_.advertise(private_it_.get(), node_.debug_target, getName());
}

void TrackerNodelet::subscribe() {
  inputs_.stop = pnh_.advertiseService("stop", &TrackerNodelet::stopCallback, this);
  inputs_.init = pnh_.subscribe("init", 5, &TrackerNodelet::initCallback, this);
  inputs_.roi = pnh_.subscribe("init_roi", 5, &TrackerNodelet::roiCallback, this);
  inputs_.add_target = pnh_.subscribe("add_target", 10, &TrackerNodelet::addTargetCallback, this);
  inputs_.remove_target =
      pnh_.subscribe("remove_target", 10, &TrackerNodelet::removeTargetCallback, this);
  if (node_.compressed) {
    // Same naming as image_transport: the compressed topic hangs below the resolved base topic,
    // so one remapping of "image" serves both modes.
    const std::string topic = nh_.resolveName("image") + "/compressed";
    inputs_.compressed = nh_.subscribe(topic, kQueueSize, &TrackerNodelet::compressedCallback,
                                       this, ros::TransportHints().tcpNoDelay());
    NODELET_INFO("tracking sensor_msgs/CompressedImage on %s", topic.c_str());
  } else {
    inputs_.image = it_->subscribe(
        "image", kQueueSize, &TrackerNodelet::imageCallback, this,
        image_transport::TransportHints("raw", ros::TransportHints().tcpNoDelay(), pnh_));
    NODELET_INFO("tracking sensor_msgs/Image on %s (transport %s)",
                 inputs_.image.getTopic().c_str(), inputs_.image.getTransport().c_str());
  }
}

// ---------------------------------------------------------------------------------------------
// Callbacks

void TrackerNodelet::imageCallback(const sensor_msgs::ImageConstPtr& msg) {
  BufferedFrame f;
  f.header = msg->header;
  f.image = msg;
  enqueue(std::move(f));
}

void TrackerNodelet::compressedCallback(const sensor_msgs::CompressedImageConstPtr& msg) {
  BufferedFrame f;
  f.header = msg->header;
  f.compressed = msg;
  enqueue(std::move(f));
}

void TrackerNodelet::enqueue(BufferedFrame frame) {
  const PushResult r = queue_.push(std::move(frame), ros::WallTime::now());
  if (r.evicted > 0) {
    NODELET_WARN_THROTTLE(kThrottle,
                          "frame buffer: older frames dropped to stay under ~frame_buffer_bytes = "
                          "%zu (%llu so far); it holds %zu frames (%zu bytes), as far back as a "
                          "stamped init can reach",
                          r.max_bytes, static_cast<unsigned long long>(r.evicted_total), r.kept,
                          r.bytes);
  }
}

void TrackerNodelet::initCallback(const geometry_msgs::PolygonStampedConstPtr& msg) {
  InitRequest r;
  r.stamp = msg->header.stamp;
  r.polygon = msg->polygon;
  requestInit(r, false);
}

void TrackerNodelet::roiCallback(const sensor_msgs::RegionOfInterestConstPtr& msg) {
  InitRequest r;
  r.from_roi = true;
  r.roi = *msg;
  requestInit(r, false);
}

void TrackerNodelet::addTargetCallback(const TargetInitConstPtr& msg) {
  std::string error;
  InitRequest r;
  if (!targetIdFromMsg(msg->id, &r.id, &error)) {
    NODELET_ERROR_THROTTLE(kThrottle, "~add_target rejected: %s", error.c_str());
    queue_.addInitError(msg->id, error);
    return;
  }
  r.stamp = msg->header.stamp;
  r.polygon = msg->polygon;
  requestInit(r, true);
}

void TrackerNodelet::removeTargetCallback(const std_msgs::UInt32ConstPtr& msg) {
  int id = 0;
  std::string error;
  if (!targetIdFromMsg(msg->data, &id, &error)) {
    NODELET_WARN_THROTTLE(kThrottle, "~remove_target ignored: %s", error.c_str());
    queue_.addRemoveError(error);
    return;
  }
  queue_.requestRemove(id);
}

void TrackerNodelet::requestInit(const InitRequest& request, bool throttled) {
  // Validate now so that a bad request is reported even if no frame follows; decode again at
  // init time against the template size in force then.
  InitTarget target;
  std::string error;
  const bool ok = request.from_roi
                      ? roiToInit(request.roi, &target, &error)
                      : polygonToInit(request.polygon, queue_.params().template_size, &target,
                                      &error);
  const char* kind = request.from_roi                     ? "region of interest"
                     : request.polygon.points.size() == 2 ? "box"
                                                          : "quadrilateral";
  if (!ok) {
    if (throttled) {
      NODELET_ERROR_THROTTLE(kThrottle, "~add_target rejected (target %d): %s", request.id,
                             error.c_str());
    } else {
      NODELET_ERROR("init rejected: %s", error.c_str());
    }
    queue_.addInitError(uint32_t(request.id), error);
    return;
  }
  queue_.requestInit(request);  // a newer request replaces an unapplied one
  if (request.id == 1) {
    NODELET_INFO("init received (%s, stamp %.6f)", kind, request.stamp.toSec());
  } else {
    NODELET_INFO("init of target %d received (%s, stamp %.6f)", request.id, kind,
                 request.stamp.toSec());
  }
}

bool TrackerNodelet::stopCallback(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  queue_.requestStop();
  NODELET_INFO("stop requested: every target removed (send a new init to start again)");
  return true;
}

void TrackerNodelet::reconfigureCallback(TrackerConfig& config, uint32_t level) {
  const sht::Params previous = queue_.params();
  sht::Params next = previous;
  std::string error;
  if (!configToParams(config, &next, &error)) NODELET_ERROR("%s", error.c_str());
  const std::vector<std::string> problems = next.validate();
  if (!problems.empty()) {
    NODELET_ERROR("parameter change rejected, the previous values stay in force: %s",
                  joinProblems(problems).c_str());
    paramsToConfig(previous, &config, &error);  // clients see the values in force
    return;
  }
  const std::string changed = describeChanges(previous, next);
  if (!changed.empty()) NODELET_INFO("parameters changed (level 0x%x):%s", level, changed.c_str());
  queue_.setParams(next);
}

// ---------------------------------------------------------------------------------------------
// Worker

void TrackerNodelet::workerLoop() {
  while (true) {
    const Work work = queue_.next();
    std::string error;
    switch (work.kind) {
      case Work::Kind::kQuit:
        return;
      case Work::Kind::kParams:
        if (!session_.setParams(work.params, &error))
          NODELET_ERROR("parameters rejected: %s", error.c_str());
        break;
      case Work::Kind::kStop:
        session_.clear();
        answer_state_.clearTargets();
        break;
      case Work::Kind::kRemoves:
        applyRemoves(work.removes);
        break;
      case Work::Kind::kCatchUp:
        catchUp(work);
        break;
      case Work::Kind::kFrame: {
        bool consumed = false;
        processFrame(work.frames.front(), work.inits, nullptr, &consumed);
        queue_.finishFrame(work, consumed);
        break;
      }
    }
  }
}

void TrackerNodelet::catchUp(const Work& work) {
  for (const std::string& warning : work.warnings) NODELET_WARN("%s", warning.c_str());
  // The frame waiting in the slot, if among them, gets its first answer here (frames_processed,
  // every target); the others were answered or dropped before (frames_retracked).
  std::vector<int> retracked;
  for (const InitRequest& r : work.inits) retracked.push_back(r.id);
  bool consumed = false, caught_up = true;
  for (size_t i = 0; i < work.frames.size() && caught_up; ++i) {
    const BufferedFrame& frame = work.frames[i];
    const bool first = frame.index == work.slot_index && queue_.takeSlot(frame.index);
    caught_up = processFrame(frame, i == 0 ? work.inits : std::vector<InitRequest>(),
                             first ? nullptr : &retracked, i == 0 ? &consumed : nullptr);
  }
  queue_.finishCatchUp(work, consumed, caught_up);
}

void TrackerNodelet::applyRemoves(const std::map<int, bool>& removes) {
  for (const auto& kv : removes) {
    const int id = kv.first;
    if (session_.remove(id)) {
      NODELET_INFO("target %d removed", id);
      answer_state_.removeTarget(id);
    } else if (kv.second) {
      NODELET_INFO("target %d removed before its init was applied", id);
    } else {
      const std::string error = "no target " + std::to_string(id) +
                                " to remove (targets: " + joinIds(session_.ids()) + ")";
      NODELET_WARN_THROTTLE(kThrottle, "~remove_target ignored: %s", error.c_str());
      queue_.addRemoveError(error);
    }
  }
}

bool TrackerNodelet::processFrame(const BufferedFrame& frame,
                                  const std::vector<InitRequest>& inits,
                                  std::vector<int>* retrack, bool* inits_consumed) {
  const DebugWanted wanted = debug_.wanted(pnh_);
  const int debug_target = debug_.target();
  FrameOutcome outcome;
  std::vector<float> histogram;
  const bool tracked = session_.track(frame, inits, retrack, &queue_, &outcome,
                                      wanted.superpixels ? debug_target : 0, &histogram);
  if (inits_consumed) *inits_consumed = outcome.inits_consumed;
  if (!tracked) return false;
  // Copies for the debug images, taken before the models learn from this frame.
  DebugPlan plan = planDebugImages(wanted, frame, outcome, debug_target,
                                   session_.target(debug_target), histogram);
  if (plan.target_missing && outcome.first) {
    // Not on a catch-up of another target: that answer holds its targets only.
    NODELET_WARN_THROTTLE(kThrottle,
                          "~debug_target %d is not tracked (targets: %s): no ~debug/saliency "
                          "or ~debug/superpixels",
                          debug_target, joinIds(session_.ids()).c_str());
  }
  // The answer first; then the learning (threads >= 2: on a thread of its own) and the debug
  // images (on the drawing thread, from the plan's copies), so neither delays it.
  answers_.publish(frame, outcome, plan, queue_.counters(), &answer_state_, &diagnostics_);
  session_.startLearning(frame, outcome.image);
  debug_.publish(std::move(plan));
  return true;
}

}  // namespace sht_tracker

PLUGINLIB_EXPORT_CLASS(sht_tracker::TrackerNodelet, nodelet::Nodelet)
