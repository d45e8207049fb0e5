#include "request_queue.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace sht_tracker {

void RequestQueue::configureBuffer(size_t frames, size_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  buffer_ = FrameBuffer(frames, bytes);
}

void RequestQueue::start(ros::WallTime now) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_ = true;
  start_time_ = now;
}

void RequestQueue::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
  }
  wake_.notify_all();
}

PushResult RequestQueue::push(BufferedFrame frame, ros::WallTime now) {
  PushResult r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frame.index = next_index_++;
    frame.arrival = now;
    last_arrival_ = now;
    any_frame_ = true;
    ++received_;
    r.evicted = buffer_.push(frame);
    r.kept = buffer_.frames().size();
    r.bytes = buffer_.bytes();
    r.max_bytes = buffer_.maxBytes();
    r.evicted_total = buffer_.evictedByBytes();
    if (latest_) ++dropped_;  // the waiting frame was never processed
    latest_ = std::move(frame);
  }
  wake_.notify_one();
  return r;
}

void RequestQueue::requestInit(const InitRequest& request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_inits_[request.id] = request;
  }
  wake_.notify_one();
}

void RequestQueue::requestRemove(int id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool cancelled = pending_inits_.erase(id) > 0;
    pending_removes_[id] = pending_removes_[id] || cancelled;
  }
  wake_.notify_one();
}

void RequestQueue::requestStop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
    pending_inits_.clear();
    pending_removes_.clear();  // every target goes anyway
  }
  wake_.notify_one();
}

void RequestQueue::setParams(const sht::Params& params) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    params_ = params;
    params_changed_ = true;
  }
  wake_.notify_one();
}

sht::Params RequestQueue::params() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return params_;
}

sht::Params RequestQueue::takeParams() {
  std::lock_guard<std::mutex> lock(mutex_);
  params_changed_ = false;
  return params_;
}

void RequestQueue::addInitError(uint32_t id, const std::string& text) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Kept in order: two bad inits before a frame both say why.
    pending_init_errors_.push_back({id, text});
    last_init_error_ = id == 1 ? text : "target " + std::to_string(id) + ": " + text;
  }
  wake_.notify_one();
}

void RequestQueue::noteInitError(int id, const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_init_error_ = id == 1 ? text : "target " + std::to_string(id) + ": " + text;
}

void RequestQueue::addRemoveError(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_remove_error_ += (pending_remove_error_.empty() ? "" : "; ") + text;
  last_remove_error_ = text;
}

bool RequestQueue::hasWork() const {
  return !running_ || stop_requested_ || params_changed_ || !pending_removes_.empty() ||
         dueBufferedInit() != 0 || latest_;
}

Work RequestQueue::next() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return hasWork(); });
    Work work;
    if (!running_) return work;  // kQuit
    if (params_changed_) {
      params_changed_ = false;
      work.kind = Work::Kind::kParams;
      work.params = params_;
      return work;
    }
    if (stop_requested_) {
      stop_requested_ = false;
      work.kind = Work::Kind::kStop;
      return work;
    }
    if (!pending_removes_.empty()) {
      work.kind = Work::Kind::kRemoves;
      work.removes.swap(pending_removes_);
      return work;
    }
    if (dueBufferedInit() != 0) {
      takeCatchUp(&work);
      return work;
    }
    BufferedFrame frame = std::move(*latest_);
    latest_.reset();
    if (frame.index <= last_processed_index_) continue;  // already done by a catch-up
    // Stamp zero or newer than every buffered frame: this frame.
    work.kind = Work::Kind::kFrame;
    for (const auto& kv : pending_inits_) work.inits.push_back(kv.second);
    pending_inits_.clear();
    work.frames.push_back(std::move(frame));
    return work;
  }
}

int RequestQueue::dueBufferedInit() const {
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

void RequestQueue::takeCatchUp(Work* work) {
  work->kind = Work::Kind::kCatchUp;
  size_t pos = 0;
  buffer_.find(pending_inits_.at(dueBufferedInit()).stamp, &pos);
  for (auto it = pending_inits_.begin(); it != pending_inits_.end();) {
    size_t p = 0;
    const InitRequest& r = it->second;
    const FrameBuffer::Match m =
        r.stamp.isZero() ? FrameBuffer::Match::kNewer : buffer_.find(r.stamp, &p);
    if (m == FrameBuffer::Match::kNewer || p != pos) {
      ++it;
      continue;
    }
    if (m == FrameBuffer::Match::kOlder) {
      char text[256];
      std::snprintf(text, sizeof(text),
                    "init stamp %.6f (target %d) is older than the %zu buffered frames (oldest "
                    "%.6f); starting on the oldest (raise ~frame_buffer_size to keep more)",
                    r.stamp.toSec(), r.id, buffer_.frames().size(),
                    buffer_.frames().front().header.stamp.toSec());
      work->warnings.push_back(text);
    }
    work->inits.push_back(r);
    it = pending_inits_.erase(it);
  }
  work->frames.assign(buffer_.frames().begin() + long(pos), buffer_.frames().end());
  work->slot_index =
      latest_ && latest_->index <= work->frames.back().index ? latest_->index : 0;
}

bool RequestQueue::takeSlot(uint64_t index) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!latest_ || latest_->index != index) return false;
  latest_.reset();
  return true;
}

void RequestQueue::finishCatchUp(const Work& work, bool consumed, bool caught_up) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (InitRequest r : work.inits) {
    if (consumed || pending_inits_.count(r.id)) continue;  // tried, or a newer one came
    r.stamp = ros::Time();  // the frame was unreadable: try the next one
    pending_inits_[r.id] = r;
  }
  if (caught_up && !work.frames.empty()) {
    last_processed_index_ = std::max(last_processed_index_, work.frames.back().index);
  }
}

void RequestQueue::finishFrame(const Work& work, bool consumed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!work.frames.empty()) {
    last_processed_index_ = std::max(last_processed_index_, work.frames.back().index);
  }
  if (consumed) return;
  for (const InitRequest& init : work.inits) pending_inits_.emplace(init.id, init);  // newer wins
}

void RequestQueue::takeReportErrors(std::vector<TargetError>* init_errors,
                                    std::string* remove_error) {
  std::lock_guard<std::mutex> lock(mutex_);
  init_errors->clear();
  init_errors->swap(pending_init_errors_);
  remove_error->clear();
  remove_error->swap(pending_remove_error_);
}

InputCounters RequestQueue::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return {received_, dropped_, uint32_t(buffer_.evictedByBytes())};
}

void RequestQueue::fillSnapshot(ros::WallTime now, DiagnosticSnapshot* s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  s->any_frame = any_frame_;
  s->seconds_since_frame = (now - (any_frame_ ? last_arrival_ : start_time_)).toSec();
  s->received = received_;
  s->dropped = dropped_;
  s->buffer_frames = buffer_.frames().size();
  s->buffer_bytes = buffer_.bytes();
  s->buffer_evicted = buffer_.evictedByBytes();
  s->last_init_error = last_init_error_;
  s->last_remove_error = last_remove_error_;
}

}  // namespace sht_tracker
