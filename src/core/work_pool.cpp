#include "work_pool.hpp"

#include <algorithm>

namespace sht {
namespace detail {

WorkPool::WorkPool(int threads) { start(threads); }

WorkPool::~WorkPool() { stop(); }

void WorkPool::resize(int threads) {
  threads = std::max(1, threads);
  if (threads == size_) return;
  stop();
  start(threads);
}

void WorkPool::start(int threads) {
  size_ = std::max(1, threads);
  std::uint64_t generation;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = false;
    generation = generation_;
  }
  // A new worker waits for the next run after the current generation (it may start late).
  workers_.reserve(static_cast<size_t>(size_ - 1));
  for (int i = 1; i < size_; ++i) workers_.emplace_back(&WorkPool::workerLoop, this, generation);
}

void WorkPool::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
  size_ = 1;
}

int WorkPool::parts(int n) const { return n <= 0 ? 0 : std::min(size_, n); }

void WorkPool::workerLoop(std::uint64_t seen) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    runClaimed(lock);
  }
}

void WorkPool::runClaimed(std::unique_lock<std::mutex>& lock) {
  while (next_ < parts_) {
    const int part = next_++;
    const std::function<void(int)>* task = task_;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*task)(part);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    errors_[static_cast<size_t>(part)] = error;
    if (--remaining_ == 0) done_cv_.notify_one();
  }
}

void WorkPool::dispatch(int parts, const std::function<void(int)>& task) {
  if (parts <= 0) return;
  bool inline_run = parts == 1;
  if (!inline_run) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_) {
      inline_run = true;  // nested or concurrent call: same parts, on this thread
    } else {
      busy_ = true;
      task_ = &task;
      parts_ = parts;
      next_ = 1;  // part 0 is the caller's
      remaining_ = parts;
      errors_.assign(static_cast<size_t>(parts), nullptr);
      ++generation_;
    }
  }
  if (inline_run) {
    for (int i = 0; i < parts; ++i) task(i);
    return;
  }
  work_cv_.notify_all();
  std::exception_ptr own;
  try {
    task(0);
  } catch (...) {
    own = std::current_exception();
  }
  std::exception_ptr first;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    errors_[0] = own;
    --remaining_;
    // Parts no worker has started yet (all busy elsewhere on a loaded machine) run here, so a
    // split is never much slower than the serial call.
    runClaimed(lock);
    done_cv_.wait(lock, [&] { return remaining_ == 0; });
    for (size_t i = 0; !first && i < errors_.size(); ++i) first = errors_[i];
    task_ = nullptr;
    busy_ = false;
  }
  if (first) std::rethrow_exception(first);
}

void WorkPool::runParts(int n, const std::function<void(int part, int begin, int end)>& fn) {
  const int p = parts(n);
  const std::function<void(int)> task = [&](int i) {
    const int begin = static_cast<int>(static_cast<long long>(n) * i / p);
    const int end = static_cast<int>(static_cast<long long>(n) * (i + 1) / p);
    fn(i, begin, end);
  };
  dispatch(p, task);
}

void WorkPool::run(int n, const std::function<void(int begin, int end)>& fn) {
  runParts(n, [&](int, int begin, int end) { fn(begin, end); });
}

void WorkPool::runBoth(const std::function<void()>& f, const std::function<void()>& g) {
  if (size_ == 1) {
    f();
    g();
    return;
  }
  const std::function<void(int)> task = [&](int i) { i == 0 ? f() : g(); };
  dispatch(2, task);
}

std::vector<std::vector<int>> balanceByCost(const std::vector<double>& cost, int parts) {
  parts = std::max(1, parts);
  std::vector<int> order(cost.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return cost[static_cast<size_t>(a)] > cost[static_cast<size_t>(b)];
  });
  std::vector<std::vector<int>> lists(static_cast<size_t>(parts));
  std::vector<double> load(static_cast<size_t>(parts), 0.0);
  for (int item : order) {
    const size_t p = static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    lists[p].push_back(item);
    load[p] += cost[static_cast<size_t>(item)];
  }
  return lists;
}

}  // namespace detail
}  // namespace sht
