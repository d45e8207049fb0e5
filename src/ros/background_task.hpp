// Tasks run one at a time, in order, on a thread of their own: the nodelet's model updates, run
// after a frame's answer is published while the next frame arrives and is decoded, and its
// debug images. Written here because the standard library has no reusable one-thread executor
// (std::async starts a thread per call).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace sht_tracker {

class BackgroundTask {
 public:
  /// `capacity`: the tasks that may wait or run at once (start() waits beyond it); `nice`: how
  /// much the thread's niceness is raised over its starter's, to yield the cores to the
  /// process's other threads (Linux; 0: the same).
  explicit BackgroundTask(size_t capacity = 1, int nice = 0)
      : capacity_(capacity < 1 ? 1 : capacity), nice_(nice) {}
  ~BackgroundTask();  // waits for the tasks queued, then ends the thread
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;

  /// Waits until fewer than `capacity` tasks wait or run, then queues `task` to run on the
  /// thread (started on first use) after them.
  void start(std::function<void()> task);
  /// Waits until no task waits or runs. Returns what the last task that threw threw ("" when
  /// none did; a non-std::exception is named so), and clears it.
  std::string wait();

 private:
  void loop();

  const size_t capacity_;
  const int nice_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> tasks_;  // the front one runs
  bool quit_ = false;
  std::string error_;
  std::thread thread_;
};

}  // namespace sht_tracker
