// sht_tracker/TrackerNodelet: the ROS interface of the SHT core (sht::Tracker).
//
// Subscribes   image (image_transport) or, with ~compressed:=true, <image>/compressed
//              (sensor_msgs/CompressedImage, decoded here: Debian ships no compressed plugin)
//              ~init      geometry_msgs/PolygonStamped: 2 points = box corners, 4 = quadrilateral
//              ~init_roi  sensor_msgs/RegionOfInterest, applied to the next frame
//              ~init_box  parameter [x, y, w, h]: an init applied to the first frame received
// Publishes    ~track     sht_tracker/TrackedObject, one per processed frame (and one more per
//                         frame re-tracked after a stamped init: `retracked` true)
//              ~polygon   geometry_msgs/PolygonStamped, the tracked quadrilateral (every frame
//                         with an estimate, whatever its status)
//              ~track_box opencv_apps/RotatedRectStamped (CamShift's type and topic): centre,
//                         size and angle (degrees) of the box, only on frames tracked here with
//                         status TRACKING (nothing while low confidence, lost or no target)
//              /diagnostics  diagnostic_updater: status task "tracker" (OK / WARN / ERROR, see
//                         README "Diagnostics") and "<~track> topic status" (rate, stamp delay)
//              ~debug/saliency, ~debug/superpixels, ~debug/overlay (bgr8, frame size): computed
//              only while subscribed
// Service      ~stop      std_srvs/Empty: stops tracking (status NO_TARGET until the next init)
// Parameters   every core parameter (cfg/Tracker.cfg, dynamic_reconfigure; start-up values from
//              the private namespace, e.g. config/default.yaml), plus
//              ~compressed (bool, false), ~debug_images (bool, true: advertise the debug
//              topics; false: never compute them), ~frame_buffer_size (int, 10 frames kept for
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
// Threads: the subscription callbacks only store message pointers; one worker thread decodes
// and tracks. A frame that arrives while another is processed waits in a single slot; a newer
// arrival replaces it and the replaced frame counts as dropped (TrackedObject.frames_dropped),
// so the queue never grows. Counters: every received frame is either processed (its first
// answer) or dropped, so frames_received = frames_processed + frames_dropped once no frame waits;
// answers to frames tracked again after a stamped init count in frames_retracked. The worker
// copies the parameter set under the lock at the start of
// each frame, so changes apply between frames.
#include <condition_variable>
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
#include <std_srvs/Empty.h>
#include <opencv2/core/utility.hpp>
#include <pluginlib/class_list_macros.hpp>

#include "sht_tracker/TrackedObject.h"
#include "sht_tracker/TrackerConfig.h"
#include "config_conversion.hpp"
#include "conversions.hpp"
#include "diagnostics.hpp"
#include "frame_buffer.hpp"
#include "overlay.hpp"
#include "sht_tracker/tracker.hpp"
#include "sht_tracker/warp.hpp"

namespace sht_tracker {

namespace {

constexpr double kThrottle = 2.0;   // seconds between repeats of a per-frame message
constexpr uint32_t kQueueSize = 5;  // callbacks only store pointers, so this never fills

// The problems of a validate() call in one line, "; " between them.
std::string joined(const std::vector<std::string>& problems) {
  std::ostringstream os;
  for (size_t i = 0; i < problems.size(); ++i) os << (i ? "; " : "") << problems[i];
  return os.str();
}

// An init request as received; decoded against the template size in force at init time.
struct InitRequest {
  ros::Time stamp;  // zero: the next frame
  bool from_roi = false;
  geometry_msgs::Polygon polygon;
  sensor_msgs::RegionOfInterest roi;
};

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
  void requestInit(const InitRequest& request);
  bool stopCallback(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  void reconfigureCallback(TrackerConfig& config, uint32_t level);
  void warnUnknownParameters();

  // ---- worker thread ----
  void workerLoop();
  // A buffered stamped init is due: true and the frames from its frame to the newest.
  // *slot_index: the index of the frame waiting in the slot if it is among *frames (else 0).
  bool takeBufferedInit(InitRequest* request, std::vector<BufferedFrame>* frames,
                        uint64_t* slot_index);
  // Tracks (or with `init`, initialises on) one frame and publishes its answer; `retrack`: the
  // frame was answered or dropped before (a stamped init's catch-up). A retrack whose init
  // fails publishes nothing and returns false: the track stays as it was on the newest frame.
  bool process(const BufferedFrame& frame, const InitRequest* init, bool* init_consumed,
               bool retrack);
  // Reported with the next first answer (~track init_error) and in /diagnostics.
  void addInitError(const std::string& error);
  void diagnosticsTask(diagnostic_updater::DiagnosticStatusWrapper& status);
  void readDiagnosticParams();
  bool decode(const BufferedFrame& frame, cv::Mat* image, std::string* error) const;
  sht::TrackResult lastEstimate() const;
  void publish(const BufferedFrame& frame, const cv::Mat& image, const sht::TrackResult& result,
               bool updated, ros::WallTime start, TrackedObject* msg);

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<image_transport::ImageTransport> it_, private_it_;
  image_transport::Subscriber image_sub_;
  ros::Subscriber compressed_sub_, init_sub_, roi_sub_;
  ros::Publisher track_pub_, polygon_pub_, track_box_pub_;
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
  std::optional<InitRequest> pending_init_;
  std::string pending_init_error_;  // reported with the next published frame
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
  sht::TrackStatus shared_status_ = sht::TrackStatus::kNoTarget;
  double shared_confidence_ = 0.0;
  uint32_t shared_track_id_ = 0;
  std::string last_error_, last_init_error_;

  // Worker-only state.
  std::thread worker_;
  sht::Tracker tracker_;
  sht::TrackStatus last_status_ = sht::TrackStatus::kNoTarget;
  uint32_t track_id_ = 0;
  uint32_t frames_processed_ = 0, frames_rejected_ = 0, frames_retracked_ = 0;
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
  stop_srv_.shutdown();
  reconfigure_server_.reset();  // its callback locks mutex_ too
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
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
      pending_init_ = r;
      NODELET_INFO("~init_box [%g, %g, %g, %g] will initialise on the first frame", box[0],
                   box[1], box[2], box[3]);
    }
    if (!error.empty()) {
      NODELET_ERROR("init rejected: %s", error.c_str());
      addInitError(error);
    }
  }

  it_ = std::make_unique<image_transport::ImageTransport>(nh_);
  private_it_ = std::make_unique<image_transport::ImageTransport>(pnh_);
  track_pub_ = pnh_.advertise<TrackedObject>("track", 10);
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

void TrackerNodelet::addInitError(const std::string& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Appended: two bad inits before a frame both say why.
  pending_init_error_ += (pending_init_error_.empty() ? "" : "; ") + error;
  last_init_error_ = error;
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
  requestInit(r);
}

void TrackerNodelet::roiCallback(const sensor_msgs::RegionOfInterestConstPtr& msg) {
  InitRequest r;
  r.from_roi = true;
  r.roi = *msg;
  requestInit(r);
}

void TrackerNodelet::requestInit(const InitRequest& request) {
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
    if (ok) pending_init_ = request;  // a newer request replaces an unapplied one
  }
  if (!ok) {
    NODELET_ERROR("init rejected: %s", error.c_str());
    addInitError(error);
  } else {
    NODELET_INFO("init received (%s, stamp %.6f)",
                 request.from_roi                     ? "region of interest"
                 : request.polygon.points.size() == 2 ? "box"
                                                      : "quadrilateral",
                 request.stamp.toSec());
  }
  wake_.notify_one();
}

bool TrackerNodelet::stopCallback(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
    pending_init_.reset();
  }
  wake_.notify_one();
  NODELET_INFO("stop requested: tracking ends (send a new init to start again)");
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
      size_t pos = 0;
      const bool buffered_init =
          pending_init_ && !pending_init_->stamp.isZero() &&
          buffer_.find(pending_init_->stamp, &pos) != FrameBuffer::Match::kNewer &&
          !buffer_.frames().empty();
      return !running_ || stop_requested_ || params_changed_ || buffered_init || latest_;
    });
    if (!running_) return;
    if (params_changed_) {
      const sht::Params p = params_;
      params_changed_ = false;
      lock.unlock();
      std::string error;
      if (!tracker_.setParams(p, &error)) NODELET_ERROR("parameters rejected: %s", error.c_str());
      lock.lock();
      continue;
    }
    if (stop_requested_) {
      stop_requested_ = false;
      lock.unlock();
      tracker_.stop();
      last_status_ = sht::TrackStatus::kNoTarget;
      lock.lock();
      continue;
    }
    InitRequest request;
    std::vector<BufferedFrame> frames;
    uint64_t slot_index = 0;
    if (takeBufferedInit(&request, &frames, &slot_index)) {
      lock.unlock();
      // Init on the frame the box was drawn on, then catch up to the newest frame. The frame
      // waiting in the slot, if among them, gets its first answer here (frames_processed); the
      // others were answered or dropped before (frames_retracked).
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
        caught_up = process(frames[i], i == 0 ? &request : nullptr, i == 0 ? &consumed : nullptr,
                            !first);
      }
      lock.lock();
      if (!consumed && !pending_init_) {
        pending_init_ = request;  // the frame was unreadable: try the next one
        pending_init_->stamp = ros::Time();
      }
      if (caught_up) last_processed_index_ = std::max(last_processed_index_, frames.back().index);
      continue;
    }
    if (!latest_) continue;
    const BufferedFrame frame = *latest_;
    latest_.reset();
    if (frame.index <= last_processed_index_) continue;  // already done by a catch-up
    std::optional<InitRequest> init;
    if (pending_init_) {
      init = pending_init_;  // stamp zero or newer than every buffered frame: this frame
      pending_init_.reset();
    }
    lock.unlock();
    bool consumed = false;
    process(frame, init ? &*init : nullptr, &consumed, false);
    lock.lock();
    last_processed_index_ = std::max(last_processed_index_, frame.index);
    if (init && !consumed && !pending_init_) pending_init_ = init;
  }
}

bool TrackerNodelet::takeBufferedInit(InitRequest* request, std::vector<BufferedFrame>* frames,
                                      uint64_t* slot_index) {
  if (!pending_init_ || pending_init_->stamp.isZero()) return false;
  size_t pos = 0;
  const FrameBuffer::Match m = buffer_.find(pending_init_->stamp, &pos);
  if (m == FrameBuffer::Match::kNewer || m == FrameBuffer::Match::kEmpty) return false;
  if (m == FrameBuffer::Match::kOlder) {
    NODELET_WARN(
        "init stamp %.6f is older than the %zu buffered frames (oldest %.6f); starting "
        "on the oldest (raise ~frame_buffer_size to keep more)",
        pending_init_->stamp.toSec(), buffer_.frames().size(),
        buffer_.frames().front().header.stamp.toSec());
  }
  *request = *pending_init_;
  pending_init_.reset();
  frames->assign(buffer_.frames().begin() + long(pos), buffer_.frames().end());
  // The slot's frame stays there until the catch-up reaches it: should the init fail, it is
  // tracked as usual.
  *slot_index = latest_ && latest_->index <= frames->back().index ? latest_->index : 0;
  return true;
}

bool TrackerNodelet::decode(const BufferedFrame& frame, cv::Mat* image, std::string* error) const {
  if (frame.compressed) return compressedToMat(*frame.compressed, image, error);
  if (frame.image) return imageToMat(*frame.image, image, error);
  *error = "no image";
  return false;
}

sht::TrackResult TrackerNodelet::lastEstimate() const {
  sht::TrackResult r;
  r.status = tracker_.tracking() ? last_status_ : sht::TrackStatus::kNoTarget;
  if (tracker_.tracking()) {
    r.state = tracker_.state();
    r.corners = sht::stateCorners(r.state, tracker_.params().template_size);
    r.box = sht::stateBox(r.state, tracker_.params().template_size);
  }
  return r;
}

bool TrackerNodelet::process(const BufferedFrame& frame, const InitRequest* init,
                             bool* init_consumed, bool retrack) {
  const ros::WallTime start = ros::WallTime::now();
  TrackedObject msg;
  msg.header = frame.header;
  msg.queue_ms = (start - frame.arrival).toSec() * 1e3;
  msg.retracked = retrack;
  if (!retrack) {
    // Errors of earlier requests go with a first answer, the one a client waits for.
    std::lock_guard<std::mutex> lock(mutex_);
    msg.init_error.swap(pending_init_error_);
  }

  cv::Mat image;
  std::string error;
  sht::TrackResult result;
  bool updated = false;  // update() ran on this frame (the debug maps belong to it)
  if (!decode(frame, &image, &error)) {
    // A stamped init on an unreadable old frame: nothing is re-tracked, the init waits for
    // the next frame (its first answer said why this one was rejected).
    if (retrack && init != nullptr) return false;
    ++frames_rejected_;
    msg.error = error;
    NODELET_ERROR_THROTTLE(kThrottle, "frame rejected: %s", error.c_str());
    result = lastEstimate();
  } else {
    if (init != nullptr) {
      if (init_consumed) *init_consumed = true;
      InitTarget target;
      bool ok = init->from_roi
                    ? roiToInit(init->roi, &target, &error)
                    : polygonToInit(init->polygon, tracker_.pendingParams().template_size, &target,
                                    &error);
      if (ok) {
        sht::TrackResult r = target.has_state ? tracker_.init(image, target.state)
                                              : tracker_.init(image, target.box);
        ok = r.ok;
        if (ok) {
          result = std::move(r);
          ++track_id_;
          msg.init_frame = true;
          NODELET_INFO("tracking started (track %u) on the frame of %.6f: box %.1f %.1f %.1f %.1f",
                       track_id_, frame.header.stamp.toSec(), result.box.x, result.box.y,
                       result.box.width, result.box.height);
        } else {
          error = r.error;
        }
      }
      if (!ok) {
        NODELET_ERROR("init rejected: %s", error.c_str());
        if (retrack) {
          // The init was stamped with an old frame: its error goes with the next first answer
          // (not a second answer to that old frame, which clients have seen already), and the
          // newer frames are not tracked again (the track stays as it was on the newest).
          addInitError(error);
          return false;
        }
        // tracking goes on with the previous target, if any
        msg.init_error += (msg.init_error.empty() ? "" : "; ") + error;
        std::lock_guard<std::mutex> lock(mutex_);
        last_init_error_ = error;
      }
    }
    if (!msg.init_frame) {
      if (tracker_.tracking()) {
        result = tracker_.update(image);
        if (result.ok) {
          updated = true;
        } else {
          // e.g. a frame of a new size: the core stops tracking (status kNoTarget) and says why
          ++frames_rejected_;
          msg.error = result.error;
          NODELET_ERROR_THROTTLE(kThrottle, "frame rejected: %s", result.error.c_str());
        }
      } else {
        result = sht::TrackResult();
      }
    }
  }
  if (!tracker_.tracking()) result.status = sht::TrackStatus::kNoTarget;
  last_status_ = result.status;
  if (retrack) {
    ++frames_retracked_;
  } else {
    ++frames_processed_;
  }
  publish(frame, image, result, updated, start, &msg);
  return true;
}

void TrackerNodelet::publish(const BufferedFrame& frame, const cv::Mat& image,
                             const sht::TrackResult& result, bool updated, ros::WallTime start,
                             TrackedObject* msg) {
  const bool has_estimate = result.status != sht::TrackStatus::kNoTarget;
  const cv::Size size = image.empty() ? tracker_.frameSize() : image.size();
  fillTrackedObject(result, size, has_estimate, msg);
  if (!updated) msg->search_case = TrackedObject::SEARCH_NONE;
  msg->track_id = track_id_;
  msg->frames_processed = frames_processed_;
  msg->frames_rejected = frames_rejected_;
  msg->frames_retracked = frames_retracked_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    msg->frames_received = frames_received_;
    msg->frames_dropped = frames_dropped_;
    msg->frames_evicted = uint32_t(buffer_.evictedByBytes());
    shared_processed_ = frames_processed_;
    shared_rejected_ = frames_rejected_;
    shared_retracked_ = frames_retracked_;
    shared_status_ = result.status;
    shared_confidence_ = has_estimate ? result.confidence : 0.0;
    shared_track_id_ = track_id_;
    if (!msg->error.empty()) last_error_ = msg->error;
  }

  if (has_estimate && polygon_pub_.getNumSubscribers() > 0) {
    geometry_msgs::PolygonStamped poly;
    poly.header = frame.header;
    for (const auto& c : msg->corners) {
      geometry_msgs::Point32 p;
      p.x = float(c.x);
      p.y = float(c.y);
      poly.polygon.points.push_back(p);
    }
    polygon_pub_.publish(poly);
  }
  // CamShift's consumers have no status: they get a box only when this frame was tracked and
  // the tracker trusts it (a rejected frame's or a doubtful box would be taken as the target).
  if ((updated || msg->init_frame) && result.status == sht::TrackStatus::kTracking &&
      track_box_pub_.getNumSubscribers() > 0) {
    opencv_apps::RotatedRectStamped box;
    box.header = frame.header;
    box.rect = toRotatedRect(result);
    track_box_pub_.publish(box);
  }
  // Debug images only while someone listens: each costs a copy and drawing.
  if (!image.empty() && overlay_pub_.getNumSubscribers() > 0) {
    overlay_pub_.publish(
        cv_bridge::CvImage(frame.header, "bgr8", drawOverlay(image, result, has_estimate))
            .toImageMsg());
    msg->debug_published |= TrackedObject::DEBUG_OVERLAY;
  }
  if (updated && saliency_pub_.getNumSubscribers() > 0) {
    const sht::Params& p = tracker_.params();
    const cv::Mat s =
        drawSaliency(tracker_.saliencyMap(), tracker_.binarySaliencyMap(), size, result,
                     p.template_size, p.tau_low, p.tau_high);
    if (!s.empty()) {
      saliency_pub_.publish(cv_bridge::CvImage(frame.header, "bgr8", s).toImageMsg());
      msg->debug_published |= TrackedObject::DEBUG_SALIENCY;
    }
  }
  if (updated && superpixel_pub_.getNumSubscribers() > 0) {
    const std::vector<float> h = tracker_.histogramTemplate();
    const cv::Mat s = drawSuperpixels(image, result,
                                      Eigen::Map<const Eigen::VectorXf>(h.data(), Eigen::Index(h.size())),
                                      tracker_.params());
    if (!s.empty()) {
      superpixel_pub_.publish(cv_bridge::CvImage(frame.header, "bgr8", s).toImageMsg());
      msg->debug_published |= TrackedObject::DEBUG_SUPERPIXELS;
    }
  }
  msg->processing_ms = (ros::WallTime::now() - start).toSec() * 1e3;
  track_pub_.publish(*msg);
  track_diagnostic_->tick(msg->header.stamp);
}

}  // namespace sht_tracker

PLUGINLIB_EXPORT_CLASS(sht_tracker::TrackerNodelet, nodelet::Nodelet)
