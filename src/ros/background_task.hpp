// One task at a time on a thread of its own: the nodelet's model updates, run after a frame's
// answer is published while the next frame arrives and is decoded. Written here because the
// standard library has no reusable one-thread executor (std::async starts a thread per call).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace sht_tracker {

class BackgroundTask {
 public:
  BackgroundTask() = default;
  ~BackgroundTask();  // waits for the task in progress, then ends the thread
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;

  /// Waits for the previous task, then runs `task` on the thread (started on first use).
  void start(std::function<void()> task);
  /// Waits until no task runs. Returns what the last task threw ("" when nothing; a
  /// non-std::exception is named so), and clears it.
  std::string wait();

 private:
  void loop();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> task_;  // set: waiting to run or running
  bool quit_ = false;
  std::string error_;
  std::thread thread_;
};

}  // namespace sht_tracker
