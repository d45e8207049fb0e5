#include "bench_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

namespace sht {
namespace bench {

using Clock = std::chrono::steady_clock;

Progress::Progress(long total, bool quiet)
    : total_(std::max(1L, total)),
      quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(Clock::now()) {}

void Progress::advance(long frames, const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += frames;
  label_ = label;
  if (quiet_ || !tty_) return;
  const auto now = Clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
  last_draw_ = now;
  draw(now);
}

void Progress::finished(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (quiet_) return;
  if (tty_) {
    std::cerr << "\r\033[K" << line << "\n";
    draw(Clock::now());
  } else {
    std::cerr << "[" << std::setw(3) << (100 * done_ / total_) << "%] " << line << "\n";
  }
}

void Progress::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!quiet_ && tty_) std::cerr << "\n";
}

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

void Progress::draw(Clock::time_point now) {
  const int width = 30;
  const double frac = double(done_) / double(total_);
  const int filled = int(frac * width);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
  std::cerr << "\r\033[K[" << std::string(size_t(filled), '#')
            << std::string(size_t(width - filled), '-') << "] " << std::setw(3) << int(100 * frac)
            << "% " << done_ << "/" << total_ << " frames  " << label_ << "  "
            << formatDuration(elapsed) << " elapsed, ~" << formatDuration(eta) << " left"
            << std::flush;
}

namespace {

/// A sequence ready to run: frames decoded, ground truth trimmed to the frames used.
struct SequenceData {
  sht::Sequence seq;
  std::vector<Frame> frames;
  cv::Size frame_size;
  double decode_ms = 0.0;
};

bool decodeFrames(SequenceData* data, std::string* error) {
  const auto t0 = Clock::now();
  data->frames.clear();
  data->frames.reserve(data->seq.frames.size());
  for (size_t i = 0; i < data->seq.frames.size(); ++i) {
    const std::string& path = data->seq.frames[i];
    Frame f;
    f.raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (f.raw.empty()) {
      *error = "cannot decode frame '" + path + "'";
      return false;
    }
    f.bgr = f.raw.type() == CV_8UC3 ? f.raw : cv::imread(path, cv::IMREAD_COLOR);
    if (i == 0) {
      data->frame_size = f.raw.size();
      // All frames stay in memory (so that decoding is outside the timing); refuse sizes that
      // would not fit comfortably.
      const double bytes = double(f.raw.total() * f.raw.elemSize() +
                                  (f.bgr.data == f.raw.data ? 0 : f.bgr.total() * 3)) *
                           double(data->seq.frames.size());
      const double limit = 8.0 * 1024 * 1024 * 1024;
      if (bytes > limit) {
        *error = data->seq.name + ": decoded frames need " + std::to_string(bytes / (1 << 30)) +
                 " GiB, limit 8 GiB; use --max-frames";
        return false;
      }
    } else if (f.raw.size() != data->frame_size) {
      *error = "frame '" + path + "' is " + std::to_string(f.raw.cols) + "x" +
               std::to_string(f.raw.rows) + ", the first frame " +
               std::to_string(data->frame_size.width) + "x" +
               std::to_string(data->frame_size.height);
      return false;
    }
    data->frames.push_back(std::move(f));
  }
  data->decode_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return true;
}

double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

RunResult runTracker(const TrackerSpec& spec, const SequenceData& data, Progress* progress) {
  RunResult r;
  const size_t n = data.frames.size();
  r.boxes.reserve(n);
  r.ms.reserve(n);
  r.lost.reserve(n);
  r.tracking.reserve(n);
  const std::string label = data.seq.name + " / " + spec.name;
  // OTB boxes are 1-based; the trackers work in 0-based pixels.
  const double offset = 1.0;
  const cv::Rect2d truth0 = data.seq.groundtruth.front();
  cv::Rect2d box(truth0.x - offset, truth0.y - offset, truth0.width, truth0.height);

  // OpenCV code may draw from the thread's cv::theRNG(): start every run from OpenCV's default
  // state so that results cannot depend on the run order or on --jobs.
  cv::theRNG() = cv::RNG();
  std::unique_ptr<BenchTracker> tracker = sht::bench::createTracker(spec);
  double c0 = threadCpuMs();
  auto t0 = Clock::now();
  const bool ok = tracker->init(data.frames[0], box, &r.init_error);
  auto t1 = Clock::now();
  double c1 = threadCpuMs();
  if (!ok) {
    if (r.init_error.empty()) r.init_error = "init failed";
    // No boxes at all: every frame scores as a missing box.
    r.boxes.assign(n, cv::Rect2d(0, 0, 0, 0));
    r.ms.assign(n, 0.0);
    r.cpu_ms.assign(n, 0.0);
    r.lost.assign(n, 1);
    r.tracking.assign(n, 0);
    progress->advance(long(n), label);
    return r;
  }
  r.boxes.push_back(truth0);  // frame 1 reports the init box itself, for every tracker
  r.ms.push_back(msBetween(t0, t1));
  r.cpu_ms.push_back(c1 - c0);
  r.lost.push_back(0);
  r.tracking.push_back(tracker->reportedTracking() ? 1 : 0);
  r.total_ms = r.ms.back();
  r.total_cpu_ms = r.cpu_ms.back();
  long pending = 1;
  for (size_t f = 1; f < n; ++f) {
    c0 = threadCpuMs();
    t0 = Clock::now();
    const bool tracked = tracker->update(data.frames[f], &box);
    t1 = Clock::now();
    c1 = threadCpuMs();
    const double ms = msBetween(t0, t1);
    if (!tracker->lastError().empty()) {
      if (r.exceptions++ == 0) r.first_exception = tracker->lastError();
    }
    r.boxes.emplace_back(box.x + offset, box.y + offset, box.width, box.height);
    r.ms.push_back(ms);
    r.cpu_ms.push_back(c1 - c0);
    r.lost.push_back(tracked ? 0 : 1);
    r.tracking.push_back(tracker->reportedTracking() ? 1 : 0);
    r.total_ms += ms;
    r.total_cpu_ms += c1 - c0;
    const std::map<std::string, double>& stages = tracker->stageTimes();
    if (!stages.empty()) {
      for (const auto& kv : stages) r.stage_sum[kv.first] += kv.second;
      ++r.stage_frames;
    }
    if (++pending >= 5 || f + 1 == n) {
      progress->advance(pending, label);
      pending = 0;
    }
  }
  if (pending > 0) progress->advance(pending, label);
  return r;
}

/// The runs of tracker `ti` among `repeats` (run k is tracker k % trackers): boxes, loss and
/// status flags and scores of the first run, times of the run with the least CPU time, and how
/// many runs' boxes differ from the first run's (a tracker that is deterministic gives 0).
RunResult mergeRepeats(std::vector<RunResult>& repeats, size_t ti, size_t trackers) {
  const RunResult& first = repeats[ti];
  size_t fastest = ti;
  int differing = 0, count = 0;
  for (size_t k = ti; k < repeats.size(); k += trackers) {
    ++count;
    if (repeats[k].boxes != first.boxes) ++differing;
    if (repeats[k].total_cpu_ms < repeats[fastest].total_cpu_ms) fastest = k;
  }
  RunResult merged = first;
  const RunResult& timed = repeats[fastest];
  std::tie(merged.ms, merged.cpu_ms, merged.total_ms, merged.total_cpu_ms, merged.stage_sum,
           merged.stage_frames) = std::tie(timed.ms, timed.cpu_ms, timed.total_ms,
                                           timed.total_cpu_ms, timed.stage_sum, timed.stage_frames);
  merged.repeats = count;
  merged.differing_repeats = differing;
  return merged;
}

}  // namespace

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

bool runSequence(const std::vector<TrackerSpec>& specs, const sht::Sequence& seq, int jobs,
                 int repeat, Progress* progress, std::vector<RunResult>* runs,
                 cv::Size* frame_size, double* decode_ms, std::string* error) {
  SequenceData data;
  data.seq = seq;
  if (!decodeFrames(&data, error)) return false;
  *frame_size = data.frame_size;
  *decode_ms = data.decode_ms;
  // --repeat: run k is round k / trackers of tracker k % trackers, so the repeats of one
  // tracker lie apart in time (a slow spell of the machine rarely covers all of them).
  const size_t count = specs.size() * size_t(repeat);
  std::vector<RunResult> repeats(count);
  std::atomic<size_t> next{0};
  auto worker = [&]() {
    for (size_t k = next++; k < count; k = next++) {
      const size_t ti = k % specs.size();
      RunResult r = runTracker(specs[ti], data, progress);
      r.scores = sht::scoreTrack(r.boxes, data.seq.groundtruth, data.frame_size);
      r.status = sht::scoreStatus(r.scores.frame_iou, r.tracking);
      std::ostringstream line;
      line << data.seq.name << " / " << specs[ti].name << ": auc " << fixed(r.scores.auc, 3)
           << ", " << fixed(r.total_ms / double(r.boxes.size()), 2) << " ms/frame";
      if (repeat > 1) line << " (run " << k / specs.size() + 1 << " of " << repeat << ")";
      if (!r.init_error.empty()) line << " (init failed: " << r.init_error << ")";
      progress->finished(line.str());
      repeats[k] = std::move(r);
    }
  };
  const int threads = std::min<int>(jobs, int(count));
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int j = 0; j < threads; ++j) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  runs->resize(specs.size());
  for (size_t ti = 0; ti < specs.size(); ++ti) {
    (*runs)[ti] = mergeRepeats(repeats, ti, specs.size());
  }
  return true;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(in >> a >> b >> c)) return "unknown";
  return fixed(a, 2) + " " + fixed(b, 2) + " " + fixed(c, 2);
}

}  // namespace bench
}  // namespace sht
