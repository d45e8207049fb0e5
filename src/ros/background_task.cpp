#include "background_task.hpp"

#include <exception>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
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
  changed_.wait(lock, [this] { return tasks_.size() < capacity_; });
  tasks_.push_back(std::move(task));
  if (!thread_.joinable()) thread_ = std::thread(&BackgroundTask::loop, this);
  lock.unlock();
  changed_.notify_all();
}

std::string BackgroundTask::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return tasks_.empty(); });
  return std::exchange(error_, std::string());
}

void BackgroundTask::loop() {
  // Niceness is per thread on Linux, inherited from the thread that started this one; raised by
  // nice_ (the kernel caps it at 19).
  if (nice_ > 0) {
    const pid_t tid = pid_t(syscall(SYS_gettid));
    setpriority(PRIO_PROCESS, id_t(tid), getpriority(PRIO_PROCESS, id_t(tid)) + nice_);
  }
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return quit_ || !tasks_.empty(); });
    if (tasks_.empty()) return;  // quit_, nothing left to run
    std::function<void()> task = std::move(tasks_.front());  // stays queued until done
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
    tasks_.pop_front();
    changed_.notify_all();
  }
}

}  // namespace sht_tracker
