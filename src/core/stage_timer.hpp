// Per-stage timing of Tracker::update: the wall clock (the latency a caller sees) and the calling
// thread's CPU time (the cost "on one core", which other load on the machine does not inflate).
// Private to the core library.
#pragma once

#include <chrono>
#include <ctime>
#include <string>

#include "sht_tracker/types.hpp"

namespace sht {
namespace detail {

class StageTimer {
 public:
  StageTimer() { restart(); }
  void restart() {
    wall_ = std::chrono::steady_clock::now();
    cpu_ = threadCpuMs();
  }
  double wallMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_)
        .count();
  }
  double cpuMs() const { return threadCpuMs() - cpu_; }
  /// result->timings_ms[key] and cpu_timings_ms[key] += the time since restart().
  void addTo(TrackResult* result, const std::string& key) const {
    result->timings_ms[key] += wallMs();
    result->cpu_timings_ms[key] += cpuMs();
  }
  /// The same, replacing the values.
  void setIn(TrackResult* result, const std::string& key) const {
    result->timings_ms[key] = wallMs();
    result->cpu_timings_ms[key] = cpuMs();
  }

  static double threadCpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  }

 private:
  std::chrono::steady_clock::time_point wall_;
  double cpu_ = 0.0;
};

}  // namespace detail
}  // namespace sht
