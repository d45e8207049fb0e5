#include "background_task.hpp"

#include <exception>
#include <utility>

namespace sht_tracker {

BackgroundTask::~BackgroundTask() {
  wait();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void BackgroundTask::start(std::function<void()> task) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !task_; });
  task_ = std::move(task);
  if (!thread_.joinable()) thread_ = std::thread(&BackgroundTask::loop, this);
  lock.unlock();
  changed_.notify_all();
}

std::string BackgroundTask::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !task_; });
  return std::exchange(error_, std::string());
}

void BackgroundTask::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return quit_ || task_; });
    if (!task_) return;  // quit_, nothing left to run
    std::function<void()> task = task_;
    lock.unlock();
    std::string error;
    try {
      task();
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown exception";
    }
    lock.lock();
    if (!error.empty()) error_ = error;
    task_ = nullptr;
    changed_.notify_all();
  }
}

}  // namespace sht_tracker
