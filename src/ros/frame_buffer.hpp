// The short buffer of recent frames that lets a stamped init start on the frame it was drawn on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include <ros/time.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

namespace sht_tracker {

/// One received frame: exactly one of `image` and `compressed` is set. Holding the message
/// pointer costs no copy; frames are decoded only when processed.
struct BufferedFrame {
  uint64_t index = 0;  ///< arrival order, from 1
  std_msgs::Header header;
  sensor_msgs::ImageConstPtr image;
  sensor_msgs::CompressedImageConstPtr compressed;
  ros::WallTime arrival;  ///< wall clock at receipt
};

/// Bytes of a frame's message data (the pixels or the compressed stream).
size_t frameBytes(const BufferedFrame& frame);

/// Keeps the last `capacity` frames in arrival order, and no more than `max_bytes` of message
/// data: older frames go first. The newest frame is always kept, whatever its size (the
/// nodelet's waiting slot holds it anyway, so keeping it costs nothing more).
class FrameBuffer {
 public:
  /// Where a stamp falls relative to the buffered frames.
  enum class Match {
    kEmpty,  ///< no frames
    kFound,  ///< `position` is the frame with the nearest stamp
    kOlder,  ///< older than every frame (beyond tolerance); `position` = 0, the oldest
    kNewer,  ///< newer than every frame (beyond tolerance): belongs to a frame still to come
  };

  explicit FrameBuffer(size_t capacity = 10, size_t max_bytes = kDefaultMaxBytes)
      : capacity_(capacity < 1 ? 1 : capacity), max_bytes_(max_bytes) {}

  static constexpr size_t kDefaultMaxBytes = size_t(256) << 20;  ///< 256 MiB

  /// Appends a frame, dropping the oldest beyond the capacity or the byte bound. Returns the
  /// number of frames dropped because of the byte bound alone (0 when the frame count did it).
  size_t push(const BufferedFrame& frame);
  /// Locates `stamp`. The tolerance beyond the first and last stamps is half the mean frame
  /// interval of the buffer (0 with a single frame), so a stamp a little off still matches.
  Match find(const ros::Time& stamp, size_t* position) const;

  const std::deque<BufferedFrame>& frames() const { return frames_; }
  size_t capacity() const { return capacity_; }
  size_t maxBytes() const { return max_bytes_; }
  size_t bytes() const { return bytes_; }  ///< message data of the buffered frames
  /// Frames dropped because of the byte bound alone, since construction.
  uint64_t evictedByBytes() const { return evicted_by_bytes_; }
  void clear() {
    frames_.clear();
    bytes_ = 0;
  }

 private:
  size_t capacity_;
  size_t max_bytes_;
  size_t bytes_ = 0;
  uint64_t evicted_by_bytes_ = 0;
  std::deque<BufferedFrame> frames_;
};

}  // namespace sht_tracker
