#include "frame_buffer.hpp"

#include <cmath>

namespace sht_tracker {

size_t frameBytes(const BufferedFrame& frame) {
  if (frame.image) return frame.image->data.size();
  if (frame.compressed) return frame.compressed->data.size();
  return 0;
}

size_t FrameBuffer::push(const BufferedFrame& frame) {
  frames_.push_back(frame);
  bytes_ += frameBytes(frame);
  size_t by_bytes = 0;
  while (frames_.size() > 1 && (frames_.size() > capacity_ || bytes_ > max_bytes_)) {
    if (frames_.size() <= capacity_) ++by_bytes;  // the count alone would have kept it
    bytes_ -= frameBytes(frames_.front());
    frames_.pop_front();
  }
  evicted_by_bytes_ += by_bytes;
  return by_bytes;
}

FrameBuffer::Match FrameBuffer::find(const ros::Time& stamp, size_t* position) const {
  if (frames_.empty()) return Match::kEmpty;
  const double t = stamp.toSec();
  const double first = frames_.front().header.stamp.toSec();
  const double last = frames_.back().header.stamp.toSec();
  const double tolerance =
      frames_.size() > 1 ? 0.5 * std::fabs(last - first) / double(frames_.size() - 1) : 0.0;
  // Stamps need not be monotonic (a replayed bag can jump back): compare with the extremes.
  double lo = first, hi = first;
  for (const BufferedFrame& f : frames_) {
    lo = std::min(lo, f.header.stamp.toSec());
    hi = std::max(hi, f.header.stamp.toSec());
  }
  if (t > hi + tolerance) return Match::kNewer;
  if (t < lo - tolerance) {
    *position = 0;
    return Match::kOlder;
  }
  size_t best = 0;
  double best_gap = std::fabs(frames_[0].header.stamp.toSec() - t);
  for (size_t i = 1; i < frames_.size(); ++i) {
    const double gap = std::fabs(frames_[i].header.stamp.toSec() - t);
    if (gap <= best_gap) {  // ties go to the newer frame
      best = i;
      best_gap = gap;
    }
  }
  *position = best;
  return Match::kFound;
}

}  // namespace sht_tracker
