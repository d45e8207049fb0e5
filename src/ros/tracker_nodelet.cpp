// sht_tracker/TrackerNodelet: the ROS interface of the SHT core (sht::MultiTracker: any number
// of targets by id, sharing each frame's conversion and saliency feature maps).
//
// Subscribes   image (image_transport) or, with ~compressed:=true, <image>/compressed
//              (sensor_msgs/CompressedImage, decoded here: Debian ships no compressed plugin)
//              ~init      geometry_msgs/PolygonStamped: 2 points = box corners, 4 = quadrilateral;
//                         target 1
//              ~init_roi  sensor_msgs/RegionOfInterest, applied to the next frame; target 1
//              ~init_box  parameter [x, y, w, h]: an init of target 1 on the first frame received
//              ~add_target    sht_tracker/TargetInit: id + polygon + stamp, as ~init for any id
//                         (an id already tracked is re-initialised; the others go on)
//              ~remove_target std_msgs/UInt32: the id of a target to remove
// Publishes    ~track     sht_tracker/TrackedObject of target 1, one per processed frame (and
//                         one more per frame re-tracked after a stamped init of target 1:
//                         `retracked` true); status NO_TARGET while there is no target 1
//              ~tracks    sht_tracker/TrackedObjectArray: every target, one per processed frame
//                         (and one per frame re-tracked after a stamped init, holding that target)
//              ~polygon   geometry_msgs/PolygonStamped, target 1's quadrilateral (every frame
//                         with an estimate, whatever its status)
//              ~track_box opencv_apps/RotatedRectStamped (CamShift's type and topic): centre,
//                         size and angle (degrees) of target 1's box, only on frames tracked here
//                         with status TRACKING (nothing while low confidence, lost or no target)
//              /diagnostics  diagnostic_updater: status task "tracker" (OK / WARN / ERROR, see
//                         README "Diagnostics") and "<~track> topic status" (rate, stamp delay)
//              ~debug/saliency, ~debug/superpixels (target ~debug_target), ~debug/overlay (every
//              target with its id) (bgr8, frame size): computed only while subscribed
// Service      ~stop      std_srvs/Empty: removes every target (target 1's ~track: status
//                         NO_TARGET until the next init) and drops the inits not applied yet
// Parameters   every core parameter (cfg/Tracker.cfg, dynamic_reconfigure; start-up values from
//              the private namespace, e.g. config/default.yaml), plus
//              ~compressed (bool, false), ~debug_images (bool, true: advertise the debug
//              topics; false: never compute them), ~debug_target (int, 1: the target of
//              ~debug/saliency and ~debug/superpixels and of the overlay's candidates; read
//              again while they have subscribers, so `rosparam set` applies live),
//              ~frame_buffer_size (int, 10 frames kept for
//              stamped inits), ~frame_buffer_bytes (number, 268435456 = 256 MiB: the same buffer's
//              bound in message bytes; older frames go first, the newest is always kept),
//              ~init_box ([x, y, w, h], unset), ~opencv_threads (int, 0 = no OpenCV thread pool,
//              -1 = leave OpenCV's setting; process-wide), ~image_transport (image_transport's
//              transport hint), ~diagnostic_period (s, 1.0), ~diagnostics_timeout (s, 5.0: ERROR
//              without a frame for this long), ~diagnostics_max_drop_rate (0.5: WARN above this
//              share of frames dropped since the last report), ~diagnostics_min_rate /
//              ~diagnostics_max_rate (Hz, 1 / 100: ~track frequency bounds, WARN outside),
//              ~diagnostics_max_delay (s, 1.0: ERROR when a ~track stamp is older than now by more)
//
// Threads: the subscription callbacks only store message pointers; one worker thread decodes and
// tracks. It publishes a frame's answers before the models learn from it
// (sht::MultiTracker::answer, then learn): with threads >= 2 the learning runs on a thread of its
// own while the next frame arrives and is decoded, with one thread on the worker after the publish;
// the boxes are those of update() either way. A frame that arrives while another is processed waits
// in a single slot; a newer arrival replaces it and the replaced frame counts as dropped
// (TrackedObject.frames_dropped), so the queue never grows. Counters: every received frame is
// either processed (its first answer) or dropped, so frames_received = frames_processed +
// frames_dropped once no frame waits; answers to frames tracked again after a stamped init count in
// frames_retracked (a frame counts once however many targets it is tracked for). Requests (inits
// per target, removals, ~stop) wait under the lock and the worker applies them between frames:
// ~stop, then removals, then the inits due on the next frame. The worker copies the parameter set
// under the lock at the start of each frame, so changes apply between frames.
#include <algorithm>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PolygonStamped.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <opencv_apps/RotatedRectStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/RegionOfInterest.h>
#include <std_msgs/UInt32.h>
#include <std_srvs/Empty.h>
#include <opencv2/core/utility.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "sht_tracker/TargetInit.h"
#include "sht_tracker/TrackedObject.h"
#include "sht_tracker/TrackedObjectArray.h"
#include "sht_tracker/TrackerConfig.h"
#include "background_task.hpp"
#include "config_conversion.hpp"
#include "conversions.hpp"
#include "diagnostics.hpp"
#include "frame_buffer.hpp"
#include "overlay.hpp"
#include "sht_tracker/multi_tracker.hpp"
#include "sht_tracker/tracker.hpp"
#include "sht_tracker/warp.hpp"

namespace sht_tracker {

namespace {

constexpr double kThrottle = 2.0;   // seconds between repeats of a per-frame message
// The image subscription's queue. Its callbacks only store a pointer; the queue absorbs the spells
// when the callback thread is not scheduled (a loaded machine). roscpp drops silently when it
// overflows, while the nodelet counts every frame it drops (frames_dropped): 30 frames is a
// second at 30 Hz.
constexpr uint32_t kQueueSize = 30;

// The problems of a validate() call in one line, "; " between them.
std::string joined(const std::vector<std::string>& problems) {
  std::ostringstream os;
  for (size_t i = 0; i < problems.size(); ++i) os << (i ? "; " : "") << problems[i];
  return os.str();
}

// An init request as received; decoded against the template size in force at init time.
struct InitRequest {
  int id = 1;       // the target (~init, ~init_roi and ~init_box: 1)
  ros::Time stamp;  // zero: the next frame
  bool from_roi = false;
  geometry_msgs::Polygon polygon;
  sensor_msgs::RegionOfInterest roi;
};

// A rejected init, reported with the next first answer. `id` as received (0 or beyond int for
// an invalid one).
struct TargetError {
  uint32_t id = 0;
  std::string text;
};

// One target's answer for a frame.
struct TargetAnswer {
  int id = 0;
  sht::TrackResult result;
  bool updated = false;     // update() ran for it on this frame (its debug maps belong to it)
  bool init_frame = false;  // initialised on this frame
  std::string error;        // why the frame was rejected for it (empty: tracked)
};

std::string joinIds(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s.empty() ? "none" : s;
}

}  // namespace

class TrackerNodelet : public nodelet::Nodelet {
 public:
  ~TrackerNodelet() override;

 private:
  void onInit() override;

  // ---- callbacks (nodelet threads): store and return ----
  void imageCallback(const sensor_msgs::ImageConstPtr& msg);
  void compressedCallback(const sensor_msgs::CompressedImageConstPtr& msg);
  void enqueue(BufferedFrame frame);
  void initCallback(const geometry_msgs::PolygonStampedConstPtr& msg);
  void roiCallback(const sensor_msgs::RegionOfInterestConstPtr& msg);
  void addTargetCallback(const TargetInitConstPtr& msg);
  void removeTargetCallback(const std_msgs::UInt32ConstPtr& msg);
  // `throttled`: log the rejection at most every kThrottle seconds (the topics any client may
  // flood); ~init's rejections are logged each time, as before.
  void requestInit(const InitRequest& request, bool throttled);
  bool stopCallback(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  void reconfigureCallback(TrackerConfig& config, uint32_t level);
  void warnUnknownParameters();

  // ---- worker thread ----
  void workerLoop();
  // A pending init whose stamp is among the buffered frames (or older): its id, else 0. Under
  // mutex_.
  int dueBufferedInit() const;
  // A buffered stamped init is due: true, it and every other pending init stamped with the
  // same buffered frame (*requests), and the frames from that frame to the newest.
  // *slot_index: the index of the frame waiting in the slot if it is among *frames (else 0).
  bool takeBufferedInit(std::vector<InitRequest>* requests, std::vector<BufferedFrame>* frames,
                        uint64_t* slot_index);
  // Tracks one frame and publishes its answers, after applying `inits` on it. `retrack` null: a
  // first answer (every target tracked; ~track and ~tracks published); else the frame was
  // answered or dropped before and only the targets *retrack are tracked again (a stamped
  // init's catch-up). A retrack init that fails takes its target out of *retrack, and when
  // none is left nothing is published and the result is false: the track stays as it was on
  // the newest frame. *inits_consumed: the frame could be read, the inits were tried.
  bool process(const BufferedFrame& frame, const std::vector<InitRequest>& inits,
               bool* inits_consumed, std::vector<int>* retrack);
  void applyRemoves(const std::map<int, bool>& removes);
  // The model updates of the answer just published (sht::MultiTracker::learn): with threads
  // ≥ 2 on learner_, beside the next frame's arrival and decoding; with one thread here, now.
  // `frame` and `image` are kept until they have run (the core reads the image's pixels).
  void startLearning(const BufferedFrame& frame, const cv::Mat& image);
  // Waits for those updates; every use of tracker_ on the worker comes after it.
  void finishLearning();
  // Reported with the next first answer (init_error on ~tracks, and on ~track for target 1)
  // and in /diagnostics.
  void addInitError(uint32_t id, const std::string& error);
  void addRemoveError(const std::string& error);
  void diagnosticsTask(diagnostic_updater::DiagnosticStatusWrapper& status);
  void readDiagnosticParams();
  bool decode(const BufferedFrame& frame, cv::Mat* image, std::string* error) const;
  sht::TrackResult lastEstimate(int id) const;
  void publish(const BufferedFrame& frame, const cv::Mat& image,
               const std::vector<TargetAnswer>& answers, const std::vector<int>& only,
               const std::string& frame_error,
               const std::vector<TargetError>& init_errors, const std::string& remove_error,
               ros::WallTime start);
  // Publishes the debug images that have subscribers and sets their bits in *objects; true
  // when the overlay was published (it concerns every target, also a missing target 1).
  bool publishDebugImages(const BufferedFrame& frame, const cv::Mat& image,
                          const std::vector<TargetAnswer>& answers, bool first,
                          std::vector<TrackedObject>* objects);

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<image_transport::ImageTransport> it_, private_it_;
  image_transport::Subscriber image_sub_;
  ros::Subscriber compressed_sub_, init_sub_, roi_sub_, add_target_sub_, remove_target_sub_;
  ros::Publisher track_pub_, tracks_pub_, polygon_pub_, track_box_pub_;
  image_transport::Publisher saliency_pub_, superpixel_pub_, overlay_pub_;
  ros::ServiceServer stop_srv_;
  bool debug_images_ = true;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<TrackerConfig>> reconfigure_server_;

  // /diagnostics: the updater runs on a wall-clock timer (a stopped camera or a paused bag must
  // still be reported); FrequencyStatus reads the rate bounds through these pointers.
  DiagnosticThresholds thresholds_;
  double min_rate_ = 1.0, max_rate_ = 100.0;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<diagnostic_updater::TopicDiagnostic> track_diagnostic_;
  ros::WallTimer diagnostics_timer_;
  uint64_t report_received_ = 0, report_dropped_ = 0, report_rejected_ = 0;  // timer only

  // Shared between callbacks and the worker, under mutex_.
  std::mutex mutex_;
  std::condition_variable wake_;
  bool running_ = false;
  FrameBuffer buffer_;
  std::optional<BufferedFrame> latest_;  // the single waiting slot
  std::map<int, InitRequest> pending_inits_;  // one per target: a newer request replaces it
  std::map<int, bool> pending_removes_;       // id -> the removal cancelled a pending init
  std::vector<TargetError> pending_init_errors_;  // reported with the next first answer
  std::string pending_remove_error_;              // the same
  bool stop_requested_ = false;
  sht::Params params_;  // last valid set from dynamic_reconfigure
  bool params_changed_ = false;
  uint64_t next_index_ = 1;
  uint64_t last_processed_index_ = 0;
  uint32_t frames_received_ = 0, frames_dropped_ = 0;
  ros::WallTime start_time_, last_arrival_;
  bool any_frame_ = false;
  // Copies of the worker's state for /diagnostics, written at each publish.
  uint32_t shared_processed_ = 0, shared_rejected_ = 0, shared_retracked_ = 0;
  sht::TrackStatus shared_status_ = sht::TrackStatus::kNoTarget;  // target 1's
  double shared_confidence_ = 0.0;
  uint32_t shared_track_id_ = 0;
  std::map<int, TargetDiagnostic> shared_targets_;  // every target's last answer
  std::string last_error_, last_init_error_, last_remove_error_;

  // Worker-only state.
  std::thread worker_;
  sht::MultiTracker tracker_;
  std::map<int, sht::TrackStatus> last_status_;  // per target, its last answer's
  std::map<int, uint32_t> track_ids_;  // per target, its inits so far (kept after a removal)
  // The updates' wall ms per target, written by the learning task, reported with the target's
  // next answer (stage "previous_learn").
  std::map<int, double> learn_ms_;
  int debug_target_ = 1;               // ~debug_target
  uint32_t frames_processed_ = 0, frames_rejected_ = 0, frames_retracked_ = 0;
  BackgroundTask learner_;  // last: it stops before tracker_ and the buffers it reads go
};

TrackerNodelet::~TrackerNodelet() {
  // Close every entry point before the members go. An unload can come while frames arrive: the
  // callbacks run on the manager's threads and touch mutex_, wake_ and the buffer, which are
  // destroyed before the subscribers (declaration order). shutdown() removes a subscription's
  // callbacks from the queue and waits for one in progress, so none runs after it returns
  // (ThreadSanitizer found enqueue() signalling wake_ while this destructor destroyed it).
  diagnostics_timer_.stop();  // its task reads mutex_ and the counters
  image_sub_.shutdown();
  compressed_sub_.shutdown();
  init_sub_.shutdown();
  roi_sub_.shutdown();
  add_target_sub_.shutdown();
  remove_target_sub_.shutdown();
  stop_srv_.shutdown();
  reconfigure_server_.reset();  // its callback locks mutex_ too
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
  finishLearning();
}

void TrackerNodelet::onInit() {
  nh_ = getNodeHandle();
  pnh_ = getPrivateNodeHandle();

  int buffer_size = 10, opencv_threads = 0;
  double buffer_bytes = double(FrameBuffer::kDefaultMaxBytes);
  bool compressed = false;
  pnh_.param("debug_images", debug_images_, debug_images_);
  pnh_.param("frame_buffer_size", buffer_size, buffer_size);
  pnh_.param("frame_buffer_bytes", buffer_bytes, buffer_bytes);
  pnh_.param("opencv_threads", opencv_threads, opencv_threads);
  pnh_.param("compressed", compressed, compressed);
  pnh_.param("debug_target", debug_target_, debug_target_);
  if (debug_target_ < 1) {
    NODELET_ERROR("~debug_target = %d is not a target id (ids start at 1); using 1", debug_target_);
    debug_target_ = 1;
  }
  if (buffer_size < 1 || buffer_size > 1000) {
    NODELET_ERROR("~frame_buffer_size = %d is outside [1, 1000]; using 10", buffer_size);
    buffer_size = 10;
  }
  // A double: rosparam integers are 32-bit, and a buffer of large frames may want more.
  if (!(buffer_bytes >= 1.0 && buffer_bytes <= 1e13)) {
    NODELET_ERROR("~frame_buffer_bytes = %g is outside [1, 1e13]; using %zu", buffer_bytes,
                  FrameBuffer::kDefaultMaxBytes);
    buffer_bytes = double(FrameBuffer::kDefaultMaxBytes);
  }
  buffer_ = FrameBuffer(size_t(buffer_size), size_t(buffer_bytes));
  readDiagnosticParams();
  // The tracker has its own thread; OpenCV's pool costs more than it gains on its small patches
  // (SLIC on a 32x32 patch: 0.26 ms without it, over 1 ms with it) and would compete with the
  // other nodes for the cores.
  if (opencv_threads >= 0) cv::setNumThreads(opencv_threads);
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
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string error;
    if (!tracker_.setParams(params_, &error))
      NODELET_ERROR("parameters rejected: %s", error.c_str());
    params_changed_ = false;
    running_ = true;
    start_time_ = ros::WallTime::now();
  }
  // ~init_box: a start-up init for the first frame, checked like every other init (the core's
  // checks against the image run at that frame; a failure is its answer's init_error).
  if (pnh_.hasParam("init_box")) {
    std::vector<double> box;
    geometry_msgs::Polygon polygon;
    std::string error;
    if (!pnh_.getParam("init_box", box)) {
      error = "~init_box is not a list of numbers; expected [x, y, w, h]";
    } else if (initBoxToPolygon(box, &polygon, &error)) {
      InitRequest r;
      r.polygon = polygon;
      std::lock_guard<std::mutex> lock(mutex_);
      pending_inits_[r.id] = r;
      NODELET_INFO("~init_box [%g, %g, %g, %g] will initialise on the first frame", box[0],
                   box[1], box[2], box[3]);
    }
    if (!error.empty()) {
      NODELET_ERROR("init rejected: %s", error.c_str());
      addInitError(1, error);
    }
  }

  it_ = std::make_unique<image_transport::ImageTransport>(nh_);
  private_it_ = std::make_unique<image_transport::ImageTransport>(pnh_);
  track_pub_ = pnh_.advertise<TrackedObject>("track", 10);
  tracks_pub_ = pnh_.advertise<TrackedObjectArray>("tracks", 10);
  polygon_pub_ = pnh_.advertise<geometry_msgs::PolygonStamped>("polygon", 10);
  track_box_pub_ = pnh_.advertise<opencv_apps::RotatedRectStamped>("track_box", 10);
  if (debug_images_) {
    saliency_pub_ = private_it_->advertise("debug/saliency", 1);
    superpixel_pub_ = private_it_->advertise("debug/superpixels", 1);
    overlay_pub_ = private_it_->advertise("debug/overlay", 1);
  }
  stop_srv_ = pnh_.advertiseService("stop", &TrackerNodelet::stopCallback, this);
  init_sub_ = pnh_.subscribe("init", 5, &TrackerNodelet::initCallback, this);
  roi_sub_ = pnh_.subscribe("init_roi", 5, &TrackerNodelet::roiCallback, this);
  add_target_sub_ = pnh_.subscribe("add_target", 10, &TrackerNodelet::addTargetCallback, this);
  remove_target_sub_ =
      pnh_.subscribe("remove_target", 10, &TrackerNodelet::removeTargetCallback, this);

  if (compressed) {
    // Same naming as image_transport: the compressed topic hangs below the resolved base topic,
    // so one remapping of "image" serves both modes.
    const std::string topic = nh_.resolveName("image") + "/compressed";
    compressed_sub_ = nh_.subscribe(topic, kQueueSize, &TrackerNodelet::compressedCallback, this,
                                    ros::TransportHints().tcpNoDelay());
    NODELET_INFO("tracking sensor_msgs/CompressedImage on %s", topic.c_str());
  } else {
    image_sub_ = it_->subscribe(
        "image", kQueueSize, &TrackerNodelet::imageCallback, this,
        image_transport::TransportHints("raw", ros::TransportHints().tcpNoDelay(), pnh_));
    NODELET_INFO("tracking sensor_msgs/Image on %s (transport %s)", image_sub_.getTopic().c_str(),
                 image_sub_.getTransport().c_str());
  }
  // /diagnostics (diagnostic_updater reads ~diagnostic_period itself).
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh_, pnh_, getName());
  updater_->setHardwareID("none");  // a software component, no device
  updater_->add("tracker", this, &TrackerNodelet::diagnosticsTask);
  track_diagnostic_ = std::make_unique<diagnostic_updater::TopicDiagnostic>(
      track_pub_.getTopic(), *updater_,
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 5),
      diagnostic_updater::TimeStampStatusParam(-1.0, thresholds_.max_delay));
  diagnostics_timer_ = nh_.createWallTimer(
      ros::WallDuration(std::max(0.01, updater_->getPeriod())),
      [this](const ros::WallTimerEvent&) { updater_->force_update(); });

  // Last: frames that arrive meanwhile wait in the slot.
  worker_ = std::thread(&TrackerNodelet::workerLoop, this);
}

void TrackerNodelet::readDiagnosticParams() {
  DiagnosticThresholds t;
  pnh_.param("diagnostics_timeout", t.timeout, t.timeout);
  pnh_.param("diagnostics_max_drop_rate", t.max_drop_rate, t.max_drop_rate);
  pnh_.param("diagnostics_min_rate", t.min_rate, t.min_rate);
  pnh_.param("diagnostics_max_rate", t.max_rate, t.max_rate);
  pnh_.param("diagnostics_max_delay", t.max_delay, t.max_delay);
  const std::vector<std::string> problems = t.validate();
  if (!problems.empty()) {
    NODELET_ERROR("diagnostics parameters rejected, the defaults stay in force: %s",
                  joined(problems).c_str());
    t = DiagnosticThresholds();
  }
  thresholds_ = t;
  min_rate_ = t.min_rate;
  max_rate_ = t.max_rate;
}

void TrackerNodelet::addInitError(uint32_t id, const std::string& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Kept in order: two bad inits before a frame both say why.
  pending_init_errors_.push_back({id, error});
  last_init_error_ = id == 1 ? error : "target " + std::to_string(id) + ": " + error;
}

void TrackerNodelet::addRemoveError(const std::string& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_remove_error_ += (pending_remove_error_.empty() ? "" : "; ") + error;
  last_remove_error_ = error;
}

void TrackerNodelet::diagnosticsTask(diagnostic_updater::DiagnosticStatusWrapper& status) {
  DiagnosticSnapshot s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::WallTime now = ros::WallTime::now();
    s.any_frame = any_frame_;
    s.seconds_since_frame = ((any_frame_ ? last_arrival_ : start_time_) - now).toSec() * -1.0;
    s.status = shared_status_;
    s.confidence = shared_confidence_;
    s.track_id = shared_track_id_;
    for (const auto& t : shared_targets_) s.targets.push_back(t.second);
    s.received = frames_received_;
    s.dropped = frames_dropped_;
    s.processed = shared_processed_;
    s.rejected = shared_rejected_;
    s.retracked = shared_retracked_;
    s.buffer_frames = buffer_.frames().size();
    s.buffer_bytes = buffer_.bytes();
    s.buffer_evicted = buffer_.evictedByBytes();
    s.last_error = last_error_;
    s.last_init_error = last_init_error_;
    s.last_remove_error = last_remove_error_;
  }
  s.received_since_report = s.received - report_received_;
  s.dropped_since_report = s.dropped - report_dropped_;
  s.rejected_since_report = s.rejected - report_rejected_;
  report_received_ = s.received;
  report_dropped_ = s.dropped;
  report_rejected_ = s.rejected;
  fillDiagnostics(s, thresholds_, &status);
}

void TrackerNodelet::warnUnknownParameters() {
  std::set<std::string> known = {"compressed",
                                 "debug_images",
                                 "debug_target",
                                 "frame_buffer_size",
                                 "frame_buffer_bytes",
                                 "init_box",
                                 "opencv_threads",
                                 "image_transport",
                                 "diagnostic_period",
                                 "diagnostics_timeout",
                                 "diagnostics_max_drop_rate",
                                 "diagnostics_min_rate",
                                 "diagnostics_max_rate",
                                 "diagnostics_max_delay"};
  for (const sht::ParamInfo& info : sht::paramTable()) known.insert(info.name);
  std::vector<std::string> names;
  if (!ros::param::getParamNames(names)) return;
  const std::string prefix = pnh_.getNamespace() + "/";
  for (const std::string& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = n.substr(prefix.size());
    if (rest.find('/') != std::string::npos) continue;  // sub-namespaces belong to others
    if (!known.count(rest)) {
      NODELET_WARN(
          "unknown parameter %s ignored (the tracker's parameters are listed in "
          "cfg/Tracker.cfg)",
          n.c_str());
    }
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
  size_t evicted = 0, kept = 0, bytes = 0, max_bytes = 0;
  uint64_t evicted_total = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frame.index = next_index_++;
    frame.arrival = ros::WallTime::now();
    last_arrival_ = frame.arrival;
    any_frame_ = true;
    ++frames_received_;
    evicted = buffer_.push(frame);
    kept = buffer_.frames().size();
    bytes = buffer_.bytes();
    max_bytes = buffer_.maxBytes();
    evicted_total = buffer_.evictedByBytes();
    if (latest_) ++frames_dropped_;  // the waiting frame was never processed
    latest_ = std::move(frame);
  }
  wake_.notify_one();
  if (evicted > 0) {
    NODELET_WARN_THROTTLE(kThrottle,
                          "frame buffer: older frames dropped to stay under ~frame_buffer_bytes = "
                          "%zu (%llu so far); it holds %zu frames (%zu bytes), as far back as a "
                          "stamped init can reach",
                          max_bytes, static_cast<unsigned long long>(evicted_total), kept, bytes);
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
    addInitError(msg->id, error);
    wake_.notify_one();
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
    addRemoveError(error);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // An init of this target not applied yet goes too: requests apply in the order received.
    const bool cancelled = pending_inits_.erase(id) > 0;
    pending_removes_[id] = pending_removes_[id] || cancelled;
  }
  wake_.notify_one();
}

void TrackerNodelet::requestInit(const InitRequest& request, bool throttled) {
  // Validate now so that a bad request is reported even if no frame follows; decode again at
  // init time against the template size in force then.
  InitTarget target;
  std::string error;
  int template_size = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    template_size = params_.template_size;
  }
  const bool ok = request.from_roi ? roiToInit(request.roi, &target, &error)
                                   : polygonToInit(request.polygon, template_size, &target, &error);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (ok) pending_inits_[request.id] = request;  // a newer request replaces an unapplied one
  }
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
    addInitError(uint32_t(request.id), error);
  } else if (request.id == 1) {
    NODELET_INFO("init received (%s, stamp %.6f)", kind, request.stamp.toSec());
  } else {
    NODELET_INFO("init of target %d received (%s, stamp %.6f)", request.id, kind,
                 request.stamp.toSec());
  }
  wake_.notify_one();
}

bool TrackerNodelet::stopCallback(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
    pending_inits_.clear();
    pending_removes_.clear();  // every target goes anyway
  }
  wake_.notify_one();
  NODELET_INFO("stop requested: every target removed (send a new init to start again)");
  return true;
}

void TrackerNodelet::reconfigureCallback(TrackerConfig& config, uint32_t level) {
  sht::Params previous;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    previous = params_;
  }
  sht::Params next = previous;
  std::string error;
  if (!configToParams(config, &next, &error)) NODELET_ERROR("%s", error.c_str());
  const std::vector<std::string> problems = next.validate();
  if (!problems.empty()) {
    NODELET_ERROR("parameter change rejected, the previous values stay in force: %s",
                  joined(problems).c_str());
    paramsToConfig(previous, &config, &error);  // clients see the values in force
    return;
  }
  std::ostringstream changed;
  for (const std::string& name : changedParams(previous, next)) {
    for (const sht::ParamInfo& info : sht::paramTable()) {
      if (info.name != name) continue;
      changed << " " << name << "=" << next.get(name)
              << (info.needs_reinit ? " (applies at the next init)" : "");
    }
  }
  if (!changed.str().empty())
    NODELET_INFO("parameters changed (level 0x%x):%s", level, changed.str().c_str());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    params_ = next;
    params_changed_ = true;
  }
  wake_.notify_one();
}

// ---------------------------------------------------------------------------------------------
// Worker

void TrackerNodelet::workerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] {
      return !running_ || stop_requested_ || params_changed_ || !pending_removes_.empty() ||
             dueBufferedInit() != 0 || latest_;
    });
    if (!running_) return;
    if (params_changed_) {
      const sht::Params p = params_;
      params_changed_ = false;
      lock.unlock();
      finishLearning();
      std::string error;
      if (!tracker_.setParams(p, &error)) NODELET_ERROR("parameters rejected: %s", error.c_str());
      lock.lock();
      continue;
    }
    if (stop_requested_) {
      stop_requested_ = false;
      lock.unlock();
      finishLearning();
      tracker_.clear();
      last_status_.clear();
      lock.lock();
      shared_targets_.clear();
      shared_status_ = sht::TrackStatus::kNoTarget;
      shared_confidence_ = 0.0;
      continue;
    }
    if (!pending_removes_.empty()) {
      std::map<int, bool> removes;
      removes.swap(pending_removes_);
      lock.unlock();
      finishLearning();
      applyRemoves(removes);
      lock.lock();
      continue;
    }
    std::vector<InitRequest> requests;
    std::vector<BufferedFrame> frames;
    uint64_t slot_index = 0;
    if (takeBufferedInit(&requests, &frames, &slot_index)) {
      lock.unlock();
      // Init on the frame the box was drawn on, then catch up to the newest frame, tracking
      // those targets only. The frame waiting in the slot, if among them, gets its first answer
      // here (frames_processed, every target); the others were answered or dropped before
      // (frames_retracked).
      std::vector<int> retracked;
      for (const InitRequest& r : requests) retracked.push_back(r.id);
      bool consumed = false, caught_up = true;
      for (size_t i = 0; i < frames.size() && caught_up; ++i) {
        bool first = false;
        if (frames[i].index == slot_index) {
          std::lock_guard<std::mutex> slot_lock(mutex_);
          if (latest_ && latest_->index == slot_index) {
            latest_.reset();
            first = true;
          }
        }
        caught_up = process(frames[i], i == 0 ? requests : std::vector<InitRequest>(),
                            i == 0 ? &consumed : nullptr, first ? nullptr : &retracked);
      }
      lock.lock();
      for (InitRequest& r : requests) {
        if (consumed || pending_inits_.count(r.id)) continue;  // tried, or a newer one came
        r.stamp = ros::Time();  // the frame was unreadable: try the next one
        pending_inits_[r.id] = r;
      }
      if (caught_up) last_processed_index_ = std::max(last_processed_index_, frames.back().index);
      continue;
    }
    if (!latest_) continue;
    const BufferedFrame frame = *latest_;
    latest_.reset();
    if (frame.index <= last_processed_index_) continue;  // already done by a catch-up
    // Stamp zero or newer than every buffered frame: this frame.
    std::vector<InitRequest> inits;
    for (const auto& kv : pending_inits_) inits.push_back(kv.second);
    pending_inits_.clear();
    lock.unlock();
    bool consumed = false;
    process(frame, inits, &consumed, nullptr);
    lock.lock();
    last_processed_index_ = std::max(last_processed_index_, frame.index);
    if (!consumed) {
      for (const InitRequest& init : inits) pending_inits_.emplace(init.id, init);  // newer wins
    }
  }
}

int TrackerNodelet::dueBufferedInit() const {
  if (buffer_.frames().empty()) return 0;
  for (const auto& kv : pending_inits_) {
    size_t pos = 0;
    if (!kv.second.stamp.isZero() &&
        buffer_.find(kv.second.stamp, &pos) != FrameBuffer::Match::kNewer) {
      return kv.first;
    }
  }
  return 0;
}

bool TrackerNodelet::takeBufferedInit(std::vector<InitRequest>* requests,
                                      std::vector<BufferedFrame>* frames, uint64_t* slot_index) {
  const int id = dueBufferedInit();
  if (id == 0) return false;
  size_t pos = 0;
  buffer_.find(pending_inits_.at(id).stamp, &pos);
  requests->clear();
  for (auto it = pending_inits_.begin(); it != pending_inits_.end();) {
    size_t p = 0;
    const InitRequest& r = it->second;
    const FrameBuffer::Match m = r.stamp.isZero() ? FrameBuffer::Match::kNewer
                                                  : buffer_.find(r.stamp, &p);
    if (m == FrameBuffer::Match::kNewer || p != pos) {
      ++it;
      continue;
    }
    if (m == FrameBuffer::Match::kOlder) {
      NODELET_WARN(
          "init stamp %.6f (target %d) is older than the %zu buffered frames (oldest %.6f); "
          "starting on the oldest (raise ~frame_buffer_size to keep more)",
          r.stamp.toSec(), r.id, buffer_.frames().size(),
          buffer_.frames().front().header.stamp.toSec());
    }
    requests->push_back(r);
    it = pending_inits_.erase(it);
  }
  frames->assign(buffer_.frames().begin() + long(pos), buffer_.frames().end());
  // The slot's frame stays there until the catch-up reaches it: should the init fail, it is
  // tracked as usual.
  *slot_index = latest_ && latest_->index <= frames->back().index ? latest_->index : 0;
  return true;
}

void TrackerNodelet::applyRemoves(const std::map<int, bool>& removes) {
  for (const auto& kv : removes) {
    const int id = kv.first;
    if (tracker_.remove(id)) {
      last_status_.erase(id);
      NODELET_INFO("target %d removed", id);
      std::lock_guard<std::mutex> lock(mutex_);
      shared_targets_.erase(id);
      if (id == 1) {
        shared_status_ = sht::TrackStatus::kNoTarget;
        shared_confidence_ = 0.0;
      }
    } else if (kv.second) {
      NODELET_INFO("target %d removed before its init was applied", id);
    } else {
      const std::string error = "no target " + std::to_string(id) +
                                " to remove (targets: " + joinIds(tracker_.ids()) + ")";
      NODELET_WARN_THROTTLE(kThrottle, "~remove_target ignored: %s", error.c_str());
      addRemoveError(error);
    }
  }
}

bool TrackerNodelet::decode(const BufferedFrame& frame, cv::Mat* image, std::string* error) const {
  if (frame.compressed) return compressedToMat(*frame.compressed, image, error);
  if (frame.image) return imageToMat(*frame.image, image, error);
  *error = "no image";
  return false;
}

sht::TrackResult TrackerNodelet::lastEstimate(int id) const {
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

bool TrackerNodelet::process(const BufferedFrame& frame, const std::vector<InitRequest>& inits,
                             bool* inits_consumed, std::vector<int>* retrack_ids) {
  const ros::WallTime start = ros::WallTime::now();
  const bool retrack = retrack_ids != nullptr;
  std::vector<TargetError> init_errors;  // reported with this answer
  std::string remove_error;
  if (!retrack) {
    // Errors of earlier requests go with a first answer, the one a client waits for.
    std::lock_guard<std::mutex> lock(mutex_);
    init_errors.swap(pending_init_errors_);
    remove_error.swap(pending_remove_error_);
  }
  // The targets this answer is about: all of them, or the one tracked again.
  const auto answered = [&] {
    return retrack ? *retrack_ids : tracker_.ids();
  };

  cv::Mat image;
  std::string frame_error;  // the frame could not be read (every target's error)
  std::map<int, TargetAnswer> answers;
  const bool decoded = decode(frame, &image, &frame_error);  // beside the last frame's learning
  finishLearning();
  if (!decoded) {
    // A stamped init on an unreadable old frame: nothing is re-tracked, the init waits for
    // the next frame (its first answer said why this one was rejected).
    if (retrack && !inits.empty()) return false;
    ++frames_rejected_;
    NODELET_ERROR_THROTTLE(kThrottle, "frame rejected: %s", frame_error.c_str());
    for (int id : answered()) {
      TargetAnswer& a = answers[id];
      a.id = id;
      a.result = lastEstimate(id);
      a.error = frame_error;
    }
  } else {
    if (inits_consumed) *inits_consumed = true;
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
          TargetAnswer& a = answers[init.id];
          a.id = init.id;
          a.result = std::move(r);
          a.init_frame = true;
          const std::string which =
              init.id == 1 ? "" : "target " + std::to_string(init.id) + ", ";
          NODELET_INFO("tracking started (%strack %u) on the frame of %.6f: box %.1f %.1f %.1f %.1f",
                       which.c_str(), track_id, frame.header.stamp.toSec(), a.result.box.x,
                       a.result.box.y, a.result.box.width, a.result.box.height);
        } else {
          error = r.error;
        }
      }
      if (!ok) {
        if (init.id == 1) {
          NODELET_ERROR("init rejected: %s", error.c_str());
        } else {
          NODELET_ERROR_THROTTLE(kThrottle, "init of target %d rejected: %s", init.id,
                                 error.c_str());
        }
        if (retrack) {
          // The init was stamped with an old frame: its error goes with the next first answer
          // (not a second answer to that old frame, which clients have seen already), and the
          // newer frames are not tracked again for it (it stays as it was on the newest).
          addInitError(uint32_t(init.id), error);
          retrack_ids->erase(std::remove(retrack_ids->begin(), retrack_ids->end(), init.id),
                             retrack_ids->end());
          continue;
        }
        // tracking goes on with the previous target of this id, if any
        init_errors.push_back({uint32_t(init.id), error});
        std::lock_guard<std::mutex> lock(mutex_);
        last_init_error_ = init.id == 1 ? error : "target " + std::to_string(init.id) + ": " + error;
      }
    }
    if (retrack && retrack_ids->empty()) return false;  // every init of the catch-up failed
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
    if (!update_ids.empty()) {
      sht::MultiTrackResult m = tracker_.answer(image, update_ids);
      bool rejected = false;
      for (sht::TargetResult& r : m.targets) {
        TargetAnswer& a = answers[r.id];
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
          NODELET_ERROR_THROTTLE(kThrottle, "frame rejected: %s", a.error.c_str());
        }
      }
      if (rejected) ++frames_rejected_;  // once per frame, whatever the number of targets
    }
  }
  std::vector<TargetAnswer> list;
  for (auto& kv : answers) {
    const sht::Tracker* t = tracker_.target(kv.first);
    if (t == nullptr || !t->tracking()) kv.second.result.status = sht::TrackStatus::kNoTarget;
    last_status_[kv.first] = kv.second.result.status;
    list.push_back(std::move(kv.second));
  }
  if (retrack) {
    ++frames_retracked_;
  } else {
    ++frames_processed_;
  }
  publish(frame, image, list, retrack ? *retrack_ids : std::vector<int>(), frame_error,
          init_errors, remove_error, start);
  startLearning(frame, image);
  return true;
}

void TrackerNodelet::startLearning(const BufferedFrame& frame, const cv::Mat& image) {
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

void TrackerNodelet::finishLearning() {
  const std::string error = learner_.wait();
  if (!error.empty()) {
    NODELET_ERROR_THROTTLE(kThrottle, "model update failed: %s", error.c_str());
  }
}

void TrackerNodelet::publish(const BufferedFrame& frame, const cv::Mat& image,
                             const std::vector<TargetAnswer>& answers,
                             const std::vector<int>& only, const std::string& frame_error,
                             const std::vector<TargetError>& init_errors,
                             const std::string& remove_error, ros::WallTime start) {
  const bool first = only.empty();
  TrackedObjectArray array;
  array.header = frame.header;
  array.retracked = !first;
  array.remove_error = remove_error;
  for (const TargetError& e : init_errors) {
    array.init_error += (array.init_error.empty() ? "target " : "; target ") +
                        std::to_string(e.id) + ": " + e.text;
  }
  // The errors of one target's requests, for its own message.
  const auto errorsOf = [&](uint32_t id) {
    std::string s;
    for (const TargetError& e : init_errors) {
      if (e.id == id) s += (s.empty() ? "" : "; ") + e.text;
    }
    return s;
  };
  // One message per target, with the counters every message carries.
  const auto make = [&](int id, const sht::TrackResult& result, bool updated, bool init_frame,
                        const std::string& error) {
    TrackedObject msg;
    msg.header = frame.header;
    msg.target_id = uint32_t(id);
    msg.queue_ms = (start - frame.arrival).toSec() * 1e3;
    msg.retracked = !first;
    msg.init_frame = init_frame;
    msg.error = error;
    msg.init_error = errorsOf(uint32_t(id));
    const bool has_estimate = result.status != sht::TrackStatus::kNoTarget;
    const sht::Tracker* t = tracker_.target(id);
    const cv::Size size = !image.empty() ? image.size() : t ? t->frameSize() : cv::Size();
    fillTrackedObject(result, size, has_estimate, &msg);
    if (!updated) msg.search_case = TrackedObject::SEARCH_NONE;
    const auto it = track_ids_.find(id);
    msg.track_id = it == track_ids_.end() ? 0 : it->second;
    msg.frames_processed = frames_processed_;
    msg.frames_rejected = frames_rejected_;
    msg.frames_retracked = frames_retracked_;
    return msg;
  };
  for (const TargetAnswer& a : answers) {
    array.objects.push_back(make(a.id, a.result, a.updated, a.init_frame, a.error));
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (TrackedObject& msg : array.objects) {
      msg.frames_received = frames_received_;
      msg.frames_dropped = frames_dropped_;
      msg.frames_evicted = uint32_t(buffer_.evictedByBytes());
    }
  }
  const bool overlay = publishDebugImages(frame, image, answers, first, &array.objects);

  // ~track: target 1 on every first answer (NO_TARGET without it), and its second answers.
  const bool publish_track =
      first || std::find(only.begin(), only.end(), 1) != only.end();
  TrackedObject track;
  const TrackedObject* one = nullptr;
  for (const TrackedObject& msg : array.objects) {
    if (msg.target_id == 1) one = &msg;
  }
  if (one != nullptr) {
    track = *one;
  } else {
    track = make(1, sht::TrackResult(), false, false, frame_error);
    if (overlay) track.debug_published |= TrackedObject::DEBUG_OVERLAY;
    std::lock_guard<std::mutex> lock(mutex_);
    track.frames_received = frames_received_;
    track.frames_dropped = frames_dropped_;
    track.frames_evicted = uint32_t(buffer_.evictedByBytes());
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shared_processed_ = frames_processed_;
    shared_rejected_ = frames_rejected_;
    shared_retracked_ = frames_retracked_;
    if (publish_track) {
      shared_status_ = sht::TrackStatus(track.status);
      shared_confidence_ = track.status != TrackedObject::STATUS_NO_TARGET ? track.confidence : 0.0;
      shared_track_id_ = track.track_id;
    }
    if (first) shared_targets_.clear();
    for (const TrackedObject& msg : array.objects) {
      TargetDiagnostic d;
      d.id = int(msg.target_id);
      d.status = sht::TrackStatus(msg.status);
      d.confidence = msg.status != TrackedObject::STATUS_NO_TARGET ? msg.confidence : 0.0;
      d.track_id = msg.track_id;
      shared_targets_[d.id] = d;
    }
    if (!frame_error.empty()) last_error_ = frame_error;
    for (const TrackedObject& msg : array.objects) {
      if (!msg.error.empty()) last_error_ = msg.error;
    }
  }

  const bool has_estimate = track.status != TrackedObject::STATUS_NO_TARGET;
  if (publish_track && has_estimate && polygon_pub_.getNumSubscribers() > 0) {
    geometry_msgs::PolygonStamped poly;
    poly.header = frame.header;
    for (const auto& c : track.corners) {
      geometry_msgs::Point32 p;
      p.x = float(c.x);
      p.y = float(c.y);
      poly.polygon.points.push_back(p);
    }
    polygon_pub_.publish(poly);
  }
  // CamShift's consumers have no status: they get a box only when this frame was tracked and
  // the tracker trusts it (a rejected frame's or a doubtful box would be taken as the target).
  if (publish_track && track_box_pub_.getNumSubscribers() > 0) {
    for (const TargetAnswer& a : answers) {
      if (a.id != 1 || !(a.updated || a.init_frame) ||
          a.result.status != sht::TrackStatus::kTracking) {
        continue;
      }
      opencv_apps::RotatedRectStamped box;
      box.header = frame.header;
      box.rect = toRotatedRect(a.result);
      track_box_pub_.publish(box);
    }
  }
  // The same processing time in both, so that target 1's message is the same on either topic.
  const double processing_ms = (ros::WallTime::now() - start).toSec() * 1e3;
  for (TrackedObject& msg : array.objects) msg.processing_ms = processing_ms;
  track.processing_ms = processing_ms;
  tracks_pub_.publish(array);
  if (publish_track) {
    track_pub_.publish(track);
    track_diagnostic_->tick(track.header.stamp);
  }
}

bool TrackerNodelet::publishDebugImages(const BufferedFrame& frame, const cv::Mat& image,
                                        const std::vector<TargetAnswer>& answers, bool first,
                                        std::vector<TrackedObject>* objects) {
  const bool want_overlay = !image.empty() && overlay_pub_.getNumSubscribers() > 0;
  const bool want_saliency = saliency_pub_.getNumSubscribers() > 0;
  const bool want_superpixels = superpixel_pub_.getNumSubscribers() > 0;
  if (!want_overlay && !want_saliency && !want_superpixels) return false;
  // ~debug_target may change at run time (rosparam set): the cached read costs nothing.
  int wanted = debug_target_;
  if (pnh_.getParamCached("debug_target", wanted) && wanted != debug_target_) {
    if (wanted >= 1) {
      NODELET_INFO("~debug_target: %d (was %d)", wanted, debug_target_);
      debug_target_ = wanted;
    } else {
      NODELET_ERROR_THROTTLE(kThrottle, "~debug_target = %d is not a target id (ids start at 1); "
                             "%d stays", wanted, debug_target_);
    }
  }
  // Debug images only while someone listens: each costs a copy and drawing.
  if (want_overlay) {
    std::vector<OverlayTarget> targets;
    for (const TargetAnswer& a : answers) {
      OverlayTarget t;
      t.id = a.id;
      t.result = a.result;
      t.has_estimate = a.result.status != sht::TrackStatus::kNoTarget;
      targets.push_back(std::move(t));
    }
    overlay_pub_.publish(
        cv_bridge::CvImage(frame.header, "bgr8", drawTargetsOverlay(image, targets, debug_target_))
            .toImageMsg());
    for (TrackedObject& msg : *objects) msg.debug_published |= TrackedObject::DEBUG_OVERLAY;
  }
  if (!want_saliency && !want_superpixels) return want_overlay;
  const TargetAnswer* chosen = nullptr;
  size_t index = 0;
  for (size_t i = 0; i < answers.size(); ++i) {
    if (answers[i].id == debug_target_) {
      chosen = &answers[i];
      index = i;
    }
  }
  const sht::Tracker* t = tracker_.target(debug_target_);
  if (chosen == nullptr || t == nullptr) {
    // Not on a retrack of another target: that answer holds one target only.
    if (first) {
      NODELET_WARN_THROTTLE(kThrottle,
                            "~debug_target %d is not tracked (targets: %s): no ~debug/saliency "
                            "or ~debug/superpixels",
                            debug_target_, joinIds(tracker_.ids()).c_str());
    }
    return want_overlay;
  }
  if (!chosen->updated) return want_overlay;  // the maps belong to an earlier frame
  TrackedObject& msg = (*objects)[index];
  const cv::Size size = image.size();
  if (want_saliency) {
    const sht::Params& p = t->params();
    const cv::Mat s = drawSaliency(t->saliencyMap(), t->binarySaliencyMap(), size, chosen->result,
                                   p.template_size, p.tau_low, p.tau_high);
    if (!s.empty()) {
      saliency_pub_.publish(cv_bridge::CvImage(frame.header, "bgr8", s).toImageMsg());
      msg.debug_published |= TrackedObject::DEBUG_SALIENCY;
    }
  }
  if (want_superpixels) {
    const std::vector<float> h = t->histogramTemplate();
    const cv::Mat s = drawSuperpixels(
        image, chosen->result,
        Eigen::Map<const Eigen::VectorXf>(h.data(), Eigen::Index(h.size())), t->params());
    if (!s.empty()) {
      superpixel_pub_.publish(cv_bridge::CvImage(frame.header, "bgr8", s).toImageMsg());
      msg.debug_published |= TrackedObject::DEBUG_SUPERPIXELS;
    }
  }
  return want_overlay;
}

}  // namespace sht_tracker

PLUGINLIB_EXPORT_CLASS(sht_tracker::TrackerNodelet, nodelet::Nodelet)
