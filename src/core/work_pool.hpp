// A small persistent pool of threads for splitting one frame's work (issue 20, item 2). Private
// to the core library. Hand-made because OpenCV's cv::parallel_for_ pool is process-wide, and
// the nodelet and tools set cv::setNumThreads(0) so that it does not compete with other nodelets.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sht {
namespace detail {

/// size() threads: size() − 1 workers plus the thread that calls run(). A call splits [0, n)
/// into min(size(), n) contiguous parts, part i = [i·n/parts, (i+1)·n/parts) (the same split
/// for the same n and size), runs part 0 on the caller and the others on whichever thread
/// claims them first (the caller takes those no worker has started once its own is done, so a
/// split on a machine with no idle core costs about the serial time), and returns when all are
/// done. Scratch memory must therefore be chosen by part, not by thread. The first exception
/// by part order is rethrown on the caller once every part has finished. A call made while the
/// pool is busy (from inside a task, or from a second thread) runs its parts one after the
/// other on its own thread, with the same split. resize() must not be called during a run.
class WorkPool {
 public:
  explicit WorkPool(int threads = 1);
  ~WorkPool();
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  /// Sets the number of threads (values below 1 mean 1; 1 = no worker, everything inline).
  void resize(int threads);
  int size() const { return size_; }

  /// The parts run(n) makes: min(size(), n) (0 for n ≤ 0).
  int parts(int n) const;
  /// fn(begin, end) for each part of [0, n).
  void run(int n, const std::function<void(int begin, int end)>& fn);
  /// fn(part, begin, end) for each part of [0, n): part (< parts(n)) picks per-thread scratch.
  void runParts(int n, const std::function<void(int part, int begin, int end)>& fn);
  /// f() on the caller and g() on a worker at the same time (size 1 or busy: f() then g()).
  void runBoth(const std::function<void()>& f, const std::function<void()>& g);

 private:
  void start(int threads);
  void stop();
  void workerLoop(std::uint64_t seen);
  // With mutex_ held (released while a part runs): runs unclaimed parts of the current run.
  void runClaimed(std::unique_lock<std::mutex>& lock);
  // Runs task(i) for i in [0, parts): 0 on the caller, the others on the first thread free.
  void dispatch(int parts, const std::function<void(int)>& task);

  int size_ = 1;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_cv_, done_cv_;
  // Guarded by mutex_:
  bool stopping_ = false;
  bool busy_ = false;
  std::uint64_t generation_ = 0;  // incremented for every dispatched run
  int parts_ = 0;
  int next_ = 0;       // the next part of the current run nobody has claimed
  int remaining_ = 0;  // parts of the current run not yet finished
  const std::function<void(int)>* task_ = nullptr;
  std::vector<std::exception_ptr> errors_;  // per part
};

/// Items 0 .. cost.size() − 1 dealt into `parts` lists of about equal total cost (largest
/// first, each to the least loaded list, ties to the lower item and list): the same lists for
/// the same costs and parts. For items of unequal cost, run as runParts(parts, ...) with part
/// p taking list p.
std::vector<std::vector<int>> balanceByCost(const std::vector<double>& cost, int parts);

}  // namespace detail
}  // namespace sht
