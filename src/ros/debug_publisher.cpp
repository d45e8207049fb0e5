#include "debug_publisher.hpp"

#include <exception>
#include <utility>

#include <cv_bridge/cv_bridge.h>
#include <ros/console.h>

namespace sht_tracker {
namespace {

constexpr double kThrottle = 2.0;  // seconds between repeats of a per-frame message

}  // namespace

DebugPublisher::~DebugPublisher() { wait(); }

void DebugPublisher::advertise(image_transport::ImageTransport* it, int debug_target,
                               const std::string& log_name) {
  target_ = debug_target;
  log_name_ = log_name;
  saliency_ = it->advertise("debug/saliency", 1);
  superpixels_ = it->advertise("debug/superpixels", 1);
  overlay_ = it->advertise("debug/overlay", 1);
}

DebugWanted DebugPublisher::wanted(const ros::NodeHandle& pnh) {
  DebugWanted w;
  w.overlay = overlay_.getNumSubscribers() > 0;
  w.saliency = saliency_.getNumSubscribers() > 0;
  w.superpixels = superpixels_.getNumSubscribers() > 0;
  int target = target_;
  if (!w.any() || !pnh.getParamCached("debug_target", target) || target == target_) return w;
  if (target >= 1) {
    ROS_INFO_NAMED(log_name_, "~debug_target: %d (was %d)", target, target_);
    target_ = target;
  } else {
    ROS_ERROR_THROTTLE_NAMED(kThrottle, log_name_,
                             "~debug_target = %d is not a target id (ids start at 1); %d stays",
                             target, target_);
  }
  return w;
}

void DebugPublisher::publish(DebugPlan plan) {
  if (!plan.overlay && !plan.saliency && !plan.superpixels) return;
  drawer_.start([this, plan = std::move(plan)] { draw(plan); });
}

void DebugPublisher::wait() {
  const std::string error = drawer_.wait();
  if (!error.empty()) {
    ROS_ERROR_THROTTLE_NAMED(kThrottle, log_name_, "debug images failed: %s", error.c_str());
  }
}

void DebugPublisher::draw(const DebugPlan& plan) {
  DebugImages images;
  try {
    images = drawDebugImages(plan);
  } catch (const std::exception& e) {  // e.g. cv::Exception: the images announced do not come
    ROS_ERROR_THROTTLE_NAMED(kThrottle, log_name_, "debug images of the frame of %.6f failed: %s",
                             plan.frame.header.stamp.toSec(), e.what());
  }
  const auto send = [&](bool planned, const cv::Mat& image, image_transport::Publisher& pub,
                        sensor_msgs::ImagePtr* last, const char* topic) {
    if (!planned) return;
    if (image.empty()) {  // debug_published announced it: say that it does not come
      ROS_ERROR_THROTTLE_NAMED(kThrottle, log_name_,
                               "~debug/%s of the frame of %.6f could not be drawn", topic,
                               plan.frame.header.stamp.toSec());
      return;
    }
    // The topic's last message again once nobody holds it (sent to every subscriber): its
    // buffer's pages are mapped already, where a fresh frame-sized one pays a page fault per
    // page.
    if (!*last || last->use_count() > 1) *last = boost::make_shared<sensor_msgs::Image>();
    cv_bridge::CvImage(plan.frame.header, "bgr8", image).toImageMsg(**last);
    pub.publish(sensor_msgs::ImageConstPtr(*last));
  };
  send(plan.overlay, images.overlay, overlay_, &last_overlay_, "overlay");
  send(plan.saliency, images.saliency, saliency_, &last_saliency_, "saliency");
  send(plan.superpixels, images.superpixels, superpixels_, &last_superpixels_, "superpixels");
}

}  // namespace sht_tracker
