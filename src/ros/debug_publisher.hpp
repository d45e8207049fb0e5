// The nodelet's debug topics (~debug/overlay, ~debug/saliency, ~debug/superpixels): their
// publishers, ~debug_target, and the drawing of a frame's images after its answer is published
// (debug_images.hpp), with threads >= 2 on a thread of its own.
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
  /// Draws and publishes the plan's images: on the drawing thread when `on_thread` (after the
  /// previous frame's are out), else now.
  void publish(DebugPlan plan, bool on_thread);
  /// Waits for the drawing in progress.
  void wait();

 private:
  void draw(const DebugPlan& plan);

  int target_ = 1;
  std::string log_name_;
  image_transport::Publisher overlay_, saliency_, superpixels_;
  BackgroundTask drawer_;  // last: it stops before the publishers go
};

}  // namespace sht_tracker
