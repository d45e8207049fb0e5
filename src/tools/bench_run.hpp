// sht_bench's running part: decodes a sequence's frames, runs every tracker on them (--jobs at
// once, --repeat times) timing each init and update call, and scores every run.
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include "bench_results.hpp"

namespace sht {
namespace bench {

/// A progress bar on stderr: redrawn in place on a terminal, one line per finished run otherwise.
class Progress {
 public:
  using Clock = std::chrono::steady_clock;
  Progress(long total, bool quiet);
  void advance(long frames, const std::string& label);
  void finished(const std::string& line);
  void close();
  double elapsedSeconds() const;

 private:
  void draw(Clock::time_point now);
  const long total_;
  const bool quiet_;
  const bool tty_;
  const Clock::time_point start_;
  Clock::time_point last_draw_{};
  long done_ = 0;
  std::string label_;
  std::mutex mutex_;
};

/// Every tracker of `specs` on `seq` (frames decoded first, not timed), `repeat` times, `jobs`
/// runs at once: runs[t] is tracker t's run, scored, with the times of its repeat with the
/// least CPU time. False with *error when a frame cannot be decoded or the frames would not fit.
bool runSequence(const std::vector<TrackerSpec>& specs, const sht::Sequence& seq, int jobs,
                 int repeat, Progress* progress, std::vector<RunResult>* runs,
                 cv::Size* frame_size, double* decode_ms, std::string* error);

/// CPU time consumed by the calling thread, ms. Every tracker runs on one thread
/// (cv::setNumThreads(0)), so this is its compute time without the time other processes took.
double threadCpuMs();

/// The 1, 5 and 15 minute load averages, "unknown" when unreadable.
std::string loadAverage();

}  // namespace bench
}  // namespace sht
