// The nodelet's debug topics (~debug/overlay, ~debug/saliency, ~debug/superpixels): their
// publishers, ~debug_target, and the drawing of a frame's images after its answer is published
// (debug_images.hpp) on a thread of its own at a lower priority, a few frames queued, so that it
// takes the cores the worker and the learning leave.
#pragma once

#include <string>

#include <image_transport/image_transport.h>
#include <ros/node_handle.h>

#include "background_task.hpp"
#include "debug_images.hpp"

namespace sht_tracker {

class DebugPublisher {
 public:
  DebugPublisher() = default;
  ~DebugPublisher();  // waits for the drawing in progress

  /// Advertises the three topics (not called with ~debug_images false: nothing is drawn).
  /// `debug_target`: ~debug_target's start-up value; `log_name`: the nodelet's.
  void advertise(image_transport::ImageTransport* it, int debug_target,
                 const std::string& log_name);
  /// The topics that have subscribers. When there are any, ~debug_target is read again first
  /// (`rosparam set` applies live; the cached read costs nothing).
  DebugWanted wanted(const ros::NodeHandle& pnh);
  int target() const { return target_; }
  /// Draws and publishes the plan's images on the drawing thread, after the earlier frames'
  /// (waits while kQueued of them are not out yet).
  void publish(DebugPlan plan);
  /// Waits for the drawings queued.
  void wait();

  static constexpr size_t kQueued = 3;  ///< frames whose images may wait to be drawn
  static constexpr int kNice = 10;      ///< the drawing thread's niceness

 private:
  void draw(const DebugPlan& plan);

  int target_ = 1;
  std::string log_name_;
  image_transport::Publisher overlay_, saliency_, superpixels_;
  sensor_msgs::ImagePtr last_overlay_, last_saliency_, last_superpixels_;  // the drawing thread's
  BackgroundTask drawer_{kQueued, kNice};  // last: it stops before the publishers go
};

}  // namespace sht_tracker
