// sht_bench: runs SHT and OpenCV 4.6's trackers side by side on OTB sequences and writes a
// Markdown report, the OTB success and precision plots and the raw per-frame results.
//
//   sht_bench --output DIR [--params NAME=FILE.yaml ...] [--trackers LIST] [--max-frames N]
//             [--jobs N] [--repeat N] [--note TEXT] [--quiet]
//             [--seed-group BASE=NAME,NAME...] [--group NAME] SEQ_DIR[:TARGET]...
//             [--group NAME SEQ_DIR[:TARGET]...]...
//
// OTB one-pass evaluation: every tracker starts from the first ground-truth box and is never
// re-initialised. Every tracker gets the same decoded frames, is timed the same way (init and
// update calls only) and is scored by the same code (metrics.hpp).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/core/version.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_plot.hpp"
#include "bench_trackers.hpp"
#include "metrics.hpp"
#include "params_io.hpp"
#include "sequence.hpp"
#include "sht_tracker/types.hpp"

#ifndef SHT_BUILD_TYPE
#define SHT_BUILD_TYPE "unknown"
#endif
#ifndef SHT_NATIVE_BUILD
#define SHT_NATIVE_BUILD 0
#endif

namespace fs = std::filesystem;
using sht::bench::BenchTracker;
using sht::bench::Frame;
using sht::bench::TrackerKind;
using sht::bench::TrackerSpec;
using Clock = std::chrono::steady_clock;

namespace {

const char* kUsage =
    "usage: sht_bench --output DIR [--params NAME=FILE.yaml ...] [--trackers LIST]\n"
    "                 [--max-frames N] [--jobs N] [--repeat N] [--note TEXT] [--quiet]\n"
    "                 [--seed-group BASE=NAME,NAME...] [--group NAME] SEQ_DIR[:TARGET]...\n"
    "                 [--group NAME SEQ_DIR[:TARGET]...]...\n"
    "  SEQ_DIR         OTB folder (img/ + groundtruth_rect.txt, or groundtruth_rect.N.txt for\n"
    "                  several targets, as Jogging); every target is run unless :TARGET (1-based)\n"
    "                  picks one, e.g. Jogging:1 for Jogging-1.\n"
    "  --output DIR    writes DIR/BENCHMARK.md, DIR/benchmark/{success,precision}.png,\n"
    "                  DIR/benchmark/results.csv and DIR/raw/<sequence>/<tracker>.csv\n"
    "  --group NAME    the sequences that follow, up to the next --group, form group NAME:\n"
    "                  the report and results.csv score every group apart and all together,\n"
    "                  with plots benchmark/{success,precision}_NAME.png. With --group, every\n"
    "                  sequence must follow one; without, all sequences are one group\n"
    "  --seed-group B=N,N...  SHT entries (the same parameters but the seed) summarised as B:\n"
    "                  success AUC mean, min and max over them per group, and the mean's ratio\n"
    "                  to CSRT's AUC (benchmark/seeds.csv); may be given several times\n"
    "  --params N=F    adds an SHT entry called N with the parameters of YAML file F\n"
    "                  (flat name: value map, e.g. use_global_search: false)\n"
    "  --trackers L    comma-separated built-in entries (default all: SHT,CSRT,KCF,KCF-noloss,\n"
    "                  MIL,MOSSE,MedianFlow; 'none' for only the --params entries)\n"
    "  --max-frames N  use at most the first N frames of each sequence (N >= 2)\n"
    "  --jobs N        trackers run at once on a sequence (default 1: timings least disturbed)\n"
    "  --repeat N      runs every tracker N times on every sequence (default 1), in N rounds\n"
    "                  over the trackers; the times are those of the run with the least CPU\n"
    "                  time, and the boxes of the N runs must be identical (reported)\n"
    "  --note TEXT     a line for the report header (e.g. the generating script and commit)\n"
    "  --quiet         no progress bar\n"
    "All frames of a sequence are decoded before any tracker runs; decoding is not timed.\n";

// The tracker's stages (types.hpp) and its total.
const std::vector<std::string> kStageKeys = [] {
  std::vector<std::string> keys(std::begin(sht::kStageNames), std::end(sht::kStageNames));
  keys.push_back("total");
  return keys;
}();

// ---- inputs ------------------------------------------------------------------------------------

struct Options {
  std::string output;
  std::vector<std::string> inputs;
  std::vector<std::string> param_entries;  // NAME=FILE
  std::string trackers;                    // "" = all built-ins
  int max_frames = 0;
  int jobs = 1;
  int repeat = 1;
  std::string note;
  bool quiet = false;
  std::vector<std::string> input_groups;  // --group in force for inputs[i] ("" before any)
  std::vector<std::string> group_order;   // --group names in command-line order
  std::vector<std::string> seed_groups;   // BASE=NAME,NAME...
};

/// Sequences scored together: a --group, or "all" (every sequence).
struct Group {
  std::string name;
  std::vector<size_t> seqs;  // indices into the loaded sequences, in input order
  bool all = false;          // the group of every sequence
};

/// --seed-group: SHT entries that differ only in the seed, summarised as one.
struct SeedGroup {
  std::string base;
  std::vector<size_t> entries;  // indices into the tracker specs
};

/// A sequence ready to run: frames decoded, ground truth trimmed to the frames used.
struct SequenceData {
  sht::Sequence seq;
  std::vector<Frame> frames;
  cv::Size frame_size;
  double decode_ms = 0.0;
};

/// One tracker on one sequence.
struct RunResult {
  std::vector<cv::Rect2d> boxes;  // OTB convention (1-based), one per frame
  std::vector<double> ms;         // wall clock; frame 0: init; then update
  std::vector<double> cpu_ms;     // CPU time of the calling thread, same calls
  std::vector<char> lost;         // the tracker reported loss on this frame
  std::vector<char> tracking;     // the tracker reported "tracking" (reportedTracking())
  std::string init_error;
  std::string first_exception;
  int exceptions = 0;
  double total_ms = 0.0;  // init + every update
  double total_cpu_ms = 0.0;
  std::map<std::string, double> stage_sum;
  int stage_frames = 0;
  int repeats = 1;              // runs merged into this one (--repeat)
  int differing_repeats = 0;    // of them, runs whose boxes differ from the first run's
  sht::Scores scores;
  sht::StatusScores status;  // tracking against the overlap (from frame 2 on)
  int lostFrames() const { return int(std::count(lost.begin(), lost.end(), char(1))); }
};

bool isDirectory(const std::string& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool validName(const std::string& n) {
  if (n.empty() || n.size() > 40) return false;
  for (char c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.' &&
        c != '+') {
      return false;
    }
  }
  return true;
}

[[noreturn]] void fail(const std::string& message, int code = 2) {
  std::cerr << "sht_bench: " << message << "\n";
  std::exit(code);
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << kUsage;
        fail(a + " needs a value");
      }
      return argv[++i];
    };
    auto number = [&](const std::string& text, int lo, int hi) {
      char* end = nullptr;
      const long v = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || v < lo || v > hi) {
        fail(a + " " + text + ": expected a whole number in [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]");
      }
      return int(v);
    };
    if (a == "--output")
      o.output = next();
    else if (a == "--params")
      o.param_entries.push_back(next());
    else if (a == "--trackers")
      o.trackers = next();
    else if (a == "--max-frames")
      o.max_frames = number(next(), 2, 1000000);
    else if (a == "--jobs")
      o.jobs = number(next(), 1, 16);
    else if (a == "--repeat")
      o.repeat = number(next(), 1, 10);
    else if (a == "--note")
      o.note = next();
    else if (a == "--quiet")
      o.quiet = true;
    else if (a == "--seed-group")
      o.seed_groups.push_back(next());
    else if (a == "--group") {
      const std::string name = next();
      if (!validName(name)) {
        fail("--group name '" + name + "' must be 1-40 letters, digits or - _ . +");
      }
      std::string lower = name;
      for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
      if (lower == "all") fail("--group name '" + name + "' is reserved for every sequence");
      // A group is one run of arguments, so that the tables can list it as one block.
      if (std::find(o.group_order.begin(), o.group_order.end(), name) != o.group_order.end()) {
        fail("--group '" + name + "' given twice");
      }
      if (!o.group_order.empty() &&
          (o.input_groups.empty() || o.input_groups.back() != o.group_order.back())) {
        fail("--group '" + o.group_order.back() + "' has no sequences");
      }
      o.group_order.push_back(name);
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << kUsage;
      fail("unknown option '" + a + "'");
    } else {
      o.inputs.push_back(a);
      o.input_groups.push_back(o.group_order.empty() ? "" : o.group_order.back());
    }
  }
  if (o.output.empty() || o.inputs.empty()) {
    std::cerr << kUsage;
    fail("give --output DIR and at least one SEQ_DIR");
  }
  if (!o.group_order.empty()) {
    if (o.input_groups.front().empty()) {
      fail("'" + o.inputs.front() + "' comes before the first --group: with --group, every "
           "sequence belongs to one");
    }
    if (o.input_groups.back() != o.group_order.back()) {
      fail("--group '" + o.group_order.back() + "' has no sequences");
    }
  }
  return o;
}

std::vector<TrackerSpec> buildSpecs(const Options& o) {
  std::vector<TrackerSpec> specs;
  std::string error;
  std::vector<std::string> names;
  if (o.trackers.empty()) {
    names = sht::bench::builtinTrackerNames();
  } else if (o.trackers != "none") {
    std::stringstream ss(o.trackers);
    std::string n;
    while (std::getline(ss, n, ',')) {
      if (!n.empty()) names.push_back(n);
    }
  }
  for (const std::string& n : names) {
    TrackerSpec s;
    if (!sht::bench::builtinTracker(n, &s, &error)) fail("--trackers: " + error);
    specs.push_back(s);
  }
  // --params entries go right after the default SHT (or first when there is none).
  size_t insert_at = 0;
  for (size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].kind == TrackerKind::kSht) insert_at = i + 1;
  }
  for (const std::string& entry : o.param_entries) {
    const size_t eq = entry.find('=');
    if (eq == std::string::npos) fail("--params '" + entry + "' is not NAME=FILE.yaml");
    TrackerSpec s;
    s.name = entry.substr(0, eq);
    s.kind = TrackerKind::kSht;
    s.params_file = entry.substr(eq + 1);
    if (!validName(s.name)) {
      fail("--params name '" + s.name + "' must be 1-40 letters, digits or - _ . +");
    }
    if (!sht::loadParamsYaml(s.params_file, &s.params, &error)) fail("--params: " + error);
    const std::vector<std::string> problems = s.params.validate();
    if (!problems.empty()) fail("--params " + s.params_file + ": parameter " + problems.front());
    s.description = "sht::Tracker with " + fs::path(s.params_file).filename().string();
    specs.insert(specs.begin() + long(insert_at++), s);
  }
  std::set<std::string> seen;
  for (const TrackerSpec& s : specs) {
    if (!seen.insert(s.name).second) fail("tracker name '" + s.name + "' given twice");
  }
  if (specs.empty()) fail("no trackers to run (--trackers none and no --params)");
  return specs;
}

// Loads SEQ_DIR[:TARGET] into sequences with ground truth (frames not decoded yet);
// *groups gets the --group of each sequence ("" without --group).
std::vector<sht::Sequence> loadInputs(const Options& o, std::vector<std::string>* groups) {
  std::vector<sht::Sequence> out;
  std::set<std::string> names;
  groups->clear();
  for (size_t ii = 0; ii < o.inputs.size(); ++ii) {
    const std::string& input = o.inputs[ii];
    std::string dir = input;
    int target = 0;
    const size_t colon = input.rfind(':');
    if (!isDirectory(input) && colon != std::string::npos && colon + 1 < input.size() &&
        input.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
      dir = input.substr(0, colon);
      target = std::atoi(input.c_str() + colon + 1);
    }
    std::vector<sht::Sequence> seqs;
    std::string error;
    if (!sht::loadSequences(dir, "", &seqs, &error)) fail(error, 1);
    if (target > 0) {
      if (target > int(seqs.size())) {
        fail("'" + input + "': target " + std::to_string(target) + " asked, folder has " +
                 std::to_string(seqs.size()),
             1);
      }
      seqs = {seqs[size_t(target - 1)]};
    } else if (colon != std::string::npos && dir != input) {
      fail("'" + input + "': targets are numbered from 1", 1);
    }
    for (sht::Sequence& s : seqs) {
      if (s.groundtruth.empty()) fail("'" + dir + "' has no groundtruth_rect*.txt", 1);
      if (!sht::validBox(s.groundtruth.front())) {
        fail(s.name + ": the first ground-truth box is not a box with positive size", 1);
      }
      size_t n = std::min(s.frames.size(), s.groundtruth.size());
      if (s.frames.size() != s.groundtruth.size()) {
        std::cerr << "sht_bench: " << s.name << ": " << s.frames.size() << " frames, "
                  << s.groundtruth.size() << " boxes; using the first " << n << "\n";
      }
      if (o.max_frames > 0) n = std::min(n, size_t(o.max_frames));
      if (n < 2) fail(s.name + ": needs at least 2 frames with ground truth", 1);
      s.frames.resize(n);
      s.groundtruth.resize(n);
      if (!names.insert(s.name).second) fail("sequence '" + s.name + "' given twice", 1);
      out.push_back(std::move(s));
      groups->push_back(o.input_groups[ii]);
    }
  }
  return out;
}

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

// ---- progress ----------------------------------------------------------------------------------

std::string formatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  return buf;
}

/// A progress bar on stderr: redrawn in place on a terminal, one line per finished run otherwise.
class Progress {
 public:
  Progress(long total, bool quiet)
      : total_(std::max(1L, total)),
        quiet_(quiet),
        tty_(::isatty(STDERR_FILENO) != 0),
        start_(Clock::now()) {}
  void advance(long frames, const std::string& label) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ += frames;
    label_ = label;
    if (quiet_ || !tty_) return;
    const auto now = Clock::now();
    if (now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
    last_draw_ = now;
    draw(now);
  }
  void finished(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (quiet_) return;
    if (tty_) {
      std::cerr << "\r\033[K" << line << "\n";
      draw(Clock::now());
    } else {
      std::cerr << "[" << std::setw(3) << (100 * done_ / total_) << "%] " << line << "\n";
    }
  }
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!quiet_ && tty_) std::cerr << "\n";
  }
  double elapsedSeconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

 private:
  void draw(Clock::time_point now) {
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
  const long total_;
  const bool quiet_;
  const bool tty_;
  const Clock::time_point start_;
  Clock::time_point last_draw_{};
  long done_ = 0;
  std::string label_;
  std::mutex mutex_;
};

// ---- running -----------------------------------------------------------------------------------

double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

/// CPU time consumed by the calling thread, ms. Every tracker runs on one thread
/// (cv::setNumThreads(0)), so this is its compute time without the time other processes took.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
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

// ---- output helpers ----------------------------------------------------------------------------

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(decimals);
  s << v;
  return s.str();
}

std::string readFirstMatch(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, key.size(), key) == 0) {
      std::string v = line.substr(line.find_first_of(":=") + 1);
      v.erase(0, v.find_first_not_of(" \t\""));
      while (!v.empty() &&
             (v.back() == '"' || std::isspace(static_cast<unsigned char>(v.back())))) {
        v.pop_back();
      }
      return v;
    }
  }
  return "unknown";
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(in >> a >> b >> c)) return "unknown";
  return fixed(a, 2) + " " + fixed(b, 2) + " " + fixed(c, 2);
}

bool writeRawCsv(const fs::path& path, const RunResult& r) {
  std::ofstream out(path);
  if (!out) return false;
  out << "frame,x,y,w,h,iou,centre_error,ms,cpu_ms,lost,tracking\n";
  for (size_t i = 0; i < r.boxes.size(); ++i) {
    const cv::Rect2d& b = r.boxes[i];
    const double o = i < r.scores.frame_iou.size() ? r.scores.frame_iou[i] : NAN;
    const double e = i < r.scores.frame_centre_error.size() ? r.scores.frame_centre_error[i] : NAN;
    out << i + 1 << "," << fixed(b.x, 4) << "," << fixed(b.y, 4) << "," << fixed(b.width, 4) << ","
        << fixed(b.height, 4) << "," << (std::isfinite(o) ? fixed(o, 4) : "nan") << ","
        << (std::isfinite(e) ? fixed(e, 3) : "nan") << "," << fixed(r.ms[i], 3) << ","
        << fixed(r.cpu_ms[i], 3) << "," << int(r.lost[i]) << "," << int(r.tracking[i]) << "\n";
  }
  return bool(out);
}

// Parameters of an SHT entry that differ from the defaults, as "name=value" text.
std::string paramDiff(const sht::Params& p) {
  const sht::Params defaults;
  std::string out;
  for (const sht::ParamInfo& info : sht::paramTable()) {
    const std::string v = p.get(info.name);
    if (v != defaults.get(info.name)) out += (out.empty() ? "" : ", ") + info.name + "=" + v;
  }
  return out.empty() ? "defaults" : out;
}

struct MetricColumn {
  const char* title;
  bool higher_is_better;
  int decimals;
  bool best_is_one = false;  ///< the best value is the one closest to 1 (a ratio)
  bool over_frames = false;  ///< the overall row is over all frames, not a mean of sequences
};

// The --group groups in command-line order, then "all" (every sequence). `seq_groups` holds
// the --group of each loaded sequence.
std::vector<Group> buildGroups(const Options& o, const std::vector<std::string>& seq_groups) {
  std::vector<Group> groups;
  for (const std::string& name : o.group_order) {
    Group g;
    g.name = name;
    for (size_t si = 0; si < seq_groups.size(); ++si) {
      if (seq_groups[si] == name) g.seqs.push_back(si);
    }
    groups.push_back(g);
  }
  Group all;
  all.name = "all";
  all.all = true;
  for (size_t si = 0; si < seq_groups.size(); ++si) all.seqs.push_back(si);
  groups.push_back(all);
  return groups;
}

// --seed-group BASE=NAME,NAME...: every NAME an SHT entry, at least two, none twice.
std::vector<SeedGroup> buildSeedGroups(const Options& o, const std::vector<TrackerSpec>& specs) {
  std::vector<SeedGroup> out;
  std::set<std::string> bases;
  for (const std::string& entry : o.seed_groups) {
    const size_t eq = entry.find('=');
    if (eq == std::string::npos) fail("--seed-group '" + entry + "' is not BASE=NAME,NAME...");
    SeedGroup g;
    g.base = entry.substr(0, eq);
    if (!validName(g.base)) {
      fail("--seed-group name '" + g.base + "' must be 1-40 letters, digits or - _ . +");
    }
    if (!bases.insert(g.base).second) fail("--seed-group '" + g.base + "' given twice");
    std::stringstream ss(entry.substr(eq + 1));
    for (std::string n; std::getline(ss, n, ',');) {
      if (n.empty()) continue;
      size_t ti = 0;
      while (ti < specs.size() && specs[ti].name != n) ++ti;
      if (ti == specs.size()) fail("--seed-group " + g.base + ": no tracker entry '" + n + "'");
      if (specs[ti].kind != TrackerKind::kSht) {
        fail("--seed-group " + g.base + ": '" + n + "' is not an SHT entry");
      }
      if (std::find(g.entries.begin(), g.entries.end(), ti) != g.entries.end()) {
        fail("--seed-group " + g.base + ": '" + n + "' given twice");
      }
      g.entries.push_back(ti);
    }
    if (g.entries.size() < 2) fail("--seed-group " + g.base + ": needs at least two entries");
    out.push_back(g);
  }
  return out;
}

// The parameters other than the seed in which b differs from a, as "name=value" text ("" none).
std::string nonSeedDiff(const sht::Params& a, const sht::Params& b) {
  std::string out;
  for (const sht::ParamInfo& info : sht::paramTable()) {
    if (info.name == "seed") continue;
    const std::string v = b.get(info.name);
    if (v != a.get(info.name)) out += (out.empty() ? "" : ", ") + info.name + "=" + v;
  }
  return out;
}

// Seeds as text: "1-5" when they are consecutive and distinct, else "1, 3, 7" (sorted; `sep`
// between them).
std::string seedList(std::vector<int> seeds, const std::string& sep = ", ") {
  std::sort(seeds.begin(), seeds.end());
  bool consecutive = seeds.size() > 2;
  for (size_t i = 1; i < seeds.size(); ++i) {
    consecutive = consecutive && seeds[i] == seeds[i - 1] + 1;
  }
  if (consecutive) return std::to_string(seeds.front()) + "-" + std::to_string(seeds.back());
  std::string out;
  for (size_t i = 0; i < seeds.size(); ++i) out += (i ? sep : "") + std::to_string(seeds[i]);
  return out;
}

/// One tracker over a set of sequences (or one sequence): scores, status and times.
struct Aggregate {
  sht::Scores scores;        // mean over the sequences, as the OTB toolkit (averageScores)
  sht::StatusScores status;  // pooled over their frames (sumStatus)
  double total_ms = 0.0, total_cpu_ms = 0.0;
  long frames = 0, lost = 0, exceptions = 0, init_failures = 0;
  std::map<std::string, double> stage_sum;
  int stage_frames = 0;
  double fps() const { return total_ms > 0 ? 1000.0 * double(frames) / total_ms : NAN; }
  double msPerFrame() const { return total_ms / double(std::max(1L, frames)); }
  double cpuMsPerFrame() const { return total_cpu_ms / double(std::max(1L, frames)); }
};

// A single run's figures as they are (no averaging, so per-sequence rows print its own numbers).
Aggregate fromRun(const RunResult& r) {
  Aggregate a;
  a.scores = r.scores;
  a.status = r.status;
  a.total_ms = r.total_ms;
  a.total_cpu_ms = r.total_cpu_ms;
  a.frames = long(r.boxes.size());
  a.lost = r.lostFrames();
  a.exceptions = r.exceptions;
  a.init_failures = r.init_error.empty() ? 0 : 1;
  a.stage_sum = r.stage_sum;
  a.stage_frames = r.stage_frames;
  return a;
}

// The runs of one tracker on several sequences, summed and averaged.
Aggregate aggregate(const std::vector<const RunResult*>& runs) {
  Aggregate a;
  std::vector<sht::Scores> scores;
  std::vector<sht::StatusScores> status;
  for (const RunResult* r : runs) {
    scores.push_back(r->scores);
    status.push_back(r->status);
    a.total_ms += r->total_ms;
    a.total_cpu_ms += r->total_cpu_ms;
    a.frames += long(r->boxes.size());
    a.lost += r->lostFrames();
    a.exceptions += r->exceptions;
    if (!r->init_error.empty()) ++a.init_failures;
    for (const auto& kv : r->stage_sum) a.stage_sum[kv.first] += kv.second;
    a.stage_frames += r->stage_frames;
  }
  a.scores = sht::averageScores(scores);
  a.status = sht::sumStatus(status);
  return a;
}

// File name of a group's plot: benchmark/success.png for all, success_dev.png for group dev.
std::string plotName(const Group& g, const std::string& kind) {
  return kind + (g.all ? std::string() : "_" + g.name) + ".png";
}

}  // namespace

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
  merged.ms = timed.ms;
  merged.cpu_ms = timed.cpu_ms;
  merged.total_ms = timed.total_ms;
  merged.total_cpu_ms = timed.total_cpu_ms;
  merged.stage_sum = timed.stage_sum;
  merged.stage_frames = timed.stage_frames;
  merged.repeats = count;
  merged.differing_repeats = differing;
  return merged;
}

int main(int argc, char** argv) {
  const Options opt = parseArgs(argc, argv);
  const std::vector<TrackerSpec> specs = buildSpecs(opt);
  const std::vector<SeedGroup> seed_groups = buildSeedGroups(opt, specs);
  std::vector<std::string> seq_group_names;
  std::vector<sht::Sequence> seqs = loadInputs(opt, &seq_group_names);
  const std::vector<Group> groups = buildGroups(opt, seq_group_names);
  const bool named_groups = groups.size() > 1;  // --group given: "all" is not the only group

  const fs::path out_dir(opt.output);
  const fs::path plot_dir = out_dir / "benchmark";
  const fs::path raw_dir = out_dir / "raw";
  std::error_code ec;
  fs::create_directories(plot_dir, ec);
  fs::create_directories(raw_dir, ec);
  if (!isDirectory(plot_dir.string()) || !isDirectory(raw_dir.string())) {
    fail("cannot create output folders under '" + opt.output + "'", 1);
  }

  // Every tracker on the calling thread only: OpenCV's pool costs more than it gains on these
  // image sizes (PLATFORM.md, pitfall 7) and one core per tracker keeps the comparison fair.
  cv::setNumThreads(0);

  long total_frames = 0;
  for (const sht::Sequence& s : seqs) total_frames += long(s.frames.size());
  Progress progress(total_frames * long(specs.size()) * opt.repeat, opt.quiet);
  const std::string load_at_start = loadAverage();

  // results[s][t]
  std::vector<std::vector<RunResult>> results(seqs.size());
  std::vector<cv::Size> frame_sizes(seqs.size());
  std::vector<double> decode_ms(seqs.size(), 0.0);
  for (size_t si = 0; si < seqs.size(); ++si) {
    SequenceData data;
    data.seq = seqs[si];
    std::string error;
    if (!decodeFrames(&data, &error)) fail(error, 1);
    frame_sizes[si] = data.frame_size;
    decode_ms[si] = data.decode_ms;
    // --repeat: run k is round k / trackers of tracker k % trackers, so the repeats of one
    // tracker lie apart in time (a slow spell of the machine rarely covers all of them).
    const size_t runs = specs.size() * size_t(opt.repeat);
    std::vector<RunResult> repeats(runs);
    std::atomic<size_t> next{0};
    auto worker = [&]() {
      for (size_t k = next++; k < runs; k = next++) {
        const size_t ti = k % specs.size();
        RunResult r = runTracker(specs[ti], data, &progress);
        r.scores = sht::scoreTrack(r.boxes, data.seq.groundtruth, data.frame_size);
        r.status = sht::scoreStatus(r.scores.frame_iou, r.tracking);
        std::ostringstream line;
        line << data.seq.name << " / " << specs[ti].name << ": auc " << fixed(r.scores.auc, 3)
             << ", " << fixed(r.total_ms / double(r.boxes.size()), 2) << " ms/frame";
        if (opt.repeat > 1) line << " (run " << k / specs.size() + 1 << " of " << opt.repeat << ")";
        if (!r.init_error.empty()) line << " (init failed: " << r.init_error << ")";
        progress.finished(line.str());
        repeats[k] = std::move(r);
      }
    };
    const int jobs = std::min<int>(opt.jobs, int(runs));
    if (jobs <= 1) {
      worker();
    } else {
      std::vector<std::thread> pool;
      for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
      for (std::thread& t : pool) t.join();
    }
    results[si].resize(specs.size());
    for (size_t ti = 0; ti < specs.size(); ++ti) {
      results[si][ti] = mergeRepeats(repeats, ti, specs.size());
    }
    fs::create_directories(raw_dir / data.seq.name, ec);
    for (size_t ti = 0; ti < specs.size(); ++ti) {
      const fs::path p = raw_dir / data.seq.name / (specs[ti].name + ".csv");
      if (!writeRawCsv(p, results[si][ti])) fail("cannot write '" + p.string() + "'", 1);
    }
  }
  progress.close();
  const double wall_s = progress.elapsedSeconds();
  const std::string load_at_end = loadAverage();

  // ---- aggregate ----
  const size_t ns = seqs.size(), nt = specs.size();
  // per_run[s][t]: one run as it is; agg[g][t]: tracker t over the sequences of groups[g].
  std::vector<std::vector<Aggregate>> per_run(ns, std::vector<Aggregate>(nt));
  for (size_t si = 0; si < ns; ++si) {
    for (size_t ti = 0; ti < nt; ++ti) per_run[si][ti] = fromRun(results[si][ti]);
  }
  std::vector<std::vector<Aggregate>> agg(groups.size(), std::vector<Aggregate>(nt));
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    for (size_t ti = 0; ti < nt; ++ti) {
      std::vector<const RunResult*> runs;
      for (size_t si : groups[gi].seqs) runs.push_back(&results[si][ti]);
      agg[gi][ti] = aggregate(runs);
    }
  }
  const size_t all_g = groups.size() - 1;  // groups.back() is "all"
  const std::vector<Aggregate>& overall = agg[all_g];
  auto seqCount = [&](const Group& g) {
    return std::to_string(g.seqs.size()) + (g.seqs.size() == 1 ? " sequence" : " sequences");
  };
  // "dev: 7 sequences" with groups, "7 sequences" without.
  auto groupLabel = [&](const Group& g) {
    return named_groups ? g.name + ": " + seqCount(g) : seqCount(g);
  };
  size_t sht_i = nt, csrt_i = nt;
  for (size_t ti = 0; ti < nt; ++ti) {
    if (specs[ti].name == "SHT") sht_i = ti;
    if (specs[ti].name == "CSRT") csrt_i = ti;
  }

  // ---- results.csv ----
  {
    const fs::path p = plot_dir / "results.csv";
    std::ofstream out(p);
    out << "group,sequence,tracker,frames,mean_iou,auc,precision20,centre_error,iou_true_size,"
           "size_ratio,fps,ms_per_frame,cpu_ms_per_frame,lost_frames,false_tracking,missed";
    for (const std::string& k : kStageKeys) out << ",ms_" << k;
    for (const std::string& k : kStageKeys) out << ",cpu_ms_" << k;
    out << "\n";
    auto row = [&](const std::string& group, const std::string& seq, size_t ti,
                   const Aggregate& a) {
      const sht::Scores& s = a.scores;
      out << group << "," << seq << "," << specs[ti].name << "," << a.frames << ","
          << fixed(s.mean_iou, 4) << "," << fixed(s.auc, 4) << "," << fixed(s.precision20, 4)
          << "," << fixed(s.mean_centre_error, 2) << "," << fixed(s.iou_true_size, 4) << ","
          << fixed(s.size_ratio, 3) << "," << fixed(a.fps(), 2) << "," << fixed(a.msPerFrame(), 3)
          << "," << fixed(a.cpuMsPerFrame(), 3) << "," << a.lost << ","
          << fixed(a.status.falseTrackingShare(), 4) << "," << fixed(a.status.missedShare(), 4);
      for (const char* prefix : {"", "cpu_"}) {
        for (const std::string& k : kStageKeys) {
          auto it = a.stage_sum.find(prefix + k);
          out << ","
              << (it != a.stage_sum.end() && a.stage_frames > 0
                      ? fixed(it->second / a.stage_frames, 3)
                      : "");
        }
      }
      out << "\n";
    };
    for (size_t si = 0; si < ns; ++si) {
      const std::string group = named_groups ? seq_group_names[si] : "all";
      for (size_t ti = 0; ti < nt; ++ti) row(group, seqs[si].name, ti, per_run[si][ti]);
    }
    // ALL rows: every group's, then all sequences'.
    for (size_t gi = 0; gi < groups.size(); ++gi) {
      for (size_t ti = 0; ti < nt; ++ti) row(groups[gi].name, "ALL", ti, agg[gi][ti]);
    }
    if (!out) fail("cannot write '" + p.string() + "'", 1);
  }

  // ---- plots (per group: per-sequence curves averaged, as the OTB toolkit does) ----
  auto curvesFor = [&](size_t gi, bool success) {
    const std::vector<Aggregate>& a = agg[gi];
    std::vector<size_t> order(nt);
    for (size_t i = 0; i < nt; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) {
      return success ? a[x].scores.auc > a[y].scores.auc
                     : a[x].scores.precision20 > a[y].scores.precision20;
    });
    std::vector<sht::bench::Curve> curves;
    for (size_t ti : order) {
      sht::bench::Curve c;
      const sht::Scores& s = a[ti].scores;
      c.label = specs[ti].name + " [" + fixed(success ? s.auc : s.precision20, 3) + "]";
      c.y = success ? s.success : s.precision;
      for (size_t k = 0; k < c.y.size(); ++k) c.x.push_back(success ? 0.05 * double(k) : double(k));
      c.colour_index = int(ti);
      c.dashed = specs[ti].kind != TrackerKind::kSht;
      c.thickness = specs[ti].name == "SHT" ? 3 : 2;
      curves.push_back(c);
    }
    return curves;
  };
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    {
      sht::bench::PlotSpec spec;
      spec.title = "Success plots of OPE (" + groupLabel(groups[gi]) + ")";
      spec.x_label = "Overlap threshold";
      spec.y_label = "Success rate";
      const cv::Mat img = sht::bench::drawPlot(spec, curvesFor(gi, true));
      const std::string name = plotName(groups[gi], "success");
      if (!cv::imwrite((plot_dir / name).string(), img)) fail("cannot write " + name, 1);
    }
    {
      sht::bench::PlotSpec spec;
      spec.title = "Precision plots of OPE (" + groupLabel(groups[gi]) + ")";
      spec.x_label = "Location error threshold (px)";
      spec.y_label = "Precision";
      spec.x_max = 50;
      spec.x_step = 5;
      spec.x_decimals = 0;
      const cv::Mat img = sht::bench::drawPlot(spec, curvesFor(gi, false));
      const std::string name = plotName(groups[gi], "precision");
      if (!cv::imwrite((plot_dir / name).string(), img)) fail("cannot write " + name, 1);
    }
  }

  // ---- seed groups: success AUC over the entries, per group, and against CSRT ----
  struct SeedRow {
    double auc_mean = 0.0, auc_min = NAN, auc_max = NAN, iou_mean = 0.0, csrt_auc = NAN;
  };
  auto seedRow = [&](const SeedGroup& sg, size_t gi) {
    SeedRow r;
    for (size_t ti : sg.entries) {
      const double auc = agg[gi][ti].scores.auc;
      r.auc_mean += auc / double(sg.entries.size());
      r.iou_mean += agg[gi][ti].scores.mean_iou / double(sg.entries.size());
      r.auc_min = std::isnan(r.auc_min) ? auc : std::min(r.auc_min, auc);
      r.auc_max = std::isnan(r.auc_max) ? auc : std::max(r.auc_max, auc);
    }
    if (csrt_i < nt) r.csrt_auc = agg[gi][csrt_i].scores.auc;
    return r;
  };
  auto entryNames = [&](const SeedGroup& sg, const char* sep) {
    std::string out;
    for (size_t i = 0; i < sg.entries.size(); ++i) {
      out += (i ? sep : "") + specs[sg.entries[i]].name;
    }
    return out;
  };
  auto seedsOf = [&](const SeedGroup& sg, const std::string& sep) {
    std::vector<int> seeds;
    for (size_t ti : sg.entries) seeds.push_back(specs[ti].params.seed);
    return seedList(seeds, sep);
  };
  if (!seed_groups.empty()) {
    const fs::path p = plot_dir / "seeds.csv";
    std::ofstream out(p);
    out << "seed_group,group,entries,seeds,sequences,auc_mean,auc_min,auc_max,mean_iou_mean,"
           "csrt_auc,auc_mean_to_csrt\n";
    for (const SeedGroup& sg : seed_groups) {
      for (size_t gi = 0; gi < groups.size(); ++gi) {
        const SeedRow r = seedRow(sg, gi);
        out << sg.base << "," << groups[gi].name << "," << entryNames(sg, ";") << ","
            << seedsOf(sg, ";") << "," << groups[gi].seqs.size() << ","
            << fixed(r.auc_mean, 4) << "," << fixed(r.auc_min, 4) << "," << fixed(r.auc_max, 4)
            << "," << fixed(r.iou_mean, 4) << "," << fixed(r.csrt_auc, 4) << ","
            << fixed(r.auc_mean / r.csrt_auc, 3) << "\n";
      }
    }
    if (!out) fail("cannot write '" + p.string() + "'", 1);
  }

  // ---- report ----
  std::ostringstream md;
  md << "# Benchmark: SHT beside OpenCV " << CV_VERSION << " trackers on OTB sequences\n\n";
  md << "Generated by `sht_bench`";
  if (!opt.note.empty()) md << " (" << opt.note << ")";
  md << ". Do not edit by hand: rerun the benchmark instead. Every figure below comes from one "
        "run, in which every tracker saw the same decoded frames.\n\n";

  // Machine, settings, sequences and trackers (written after the overall results).
  auto writeSetup = [&](std::ostream& md) {
    md << "\n## Set-up\n\n";
    md << "| | |\n|---|---|\n";
    md << "| Date | " << utcNow() << " |\n";
    md << "| CPU | " << readFirstMatch("/proc/cpuinfo", "model name") << ", "
       << std::thread::hardware_concurrency() << " logical cores |\n";
    md << "| Memory | "
       << fixed(std::atof(readFirstMatch("/proc/meminfo", "MemTotal").c_str()) / (1024.0 * 1024.0),
                1)
       << " GiB |\n";
    md << "| OS | " << readFirstMatch("/etc/os-release", "PRETTY_NAME") << " |\n";
    md << "| Compiler | GCC " << __VERSION__ << ", " << SHT_BUILD_TYPE
       << (SHT_NATIVE_BUILD ? ", -march=native" : ", no -march=native") << " |\n";
    md << "| OpenCV | " << CV_VERSION << " |\n";
    md << "| Threading | `cv::setNumThreads(0)` for every tracker: OpenCV runs everything on the "
          "calling thread; "
       << (opt.jobs <= 1 ? "one tracker at a time"
                         : std::to_string(opt.jobs) + " trackers at a time on separate threads")
       << ". Load average (1, 5, 15 min) at start " << load_at_start << ", at end " << load_at_end
       << ": other work on the machine slows the wall clock most; on a shared (virtual) machine "
          "it inflates the CPU time too, by up to 1.5x over spells of seconds |\n";
    md << "| Timing | `std::chrono::steady_clock` around each `init()` and `update()` call only; "
          "all frames of a sequence are decoded before any tracker runs (decoding not timed). "
          "FPS = frames / (init + update time), frame 1 included. CPU time: "
          "`CLOCK_THREAD_CPUTIME_ID` of the tracker's thread around the same calls";
    if (opt.repeat > 1) {
      std::vector<std::string> differing;
      for (size_t ti = 0; ti < nt; ++ti) {
        for (size_t si = 0; si < ns; ++si) {
          const RunResult& r = results[si][ti];
          if (r.differing_repeats > 0) {
            differing.push_back(specs[ti].name + " on " + seqs[si].name + " (" +
                                std::to_string(r.differing_repeats) + " of " +
                                std::to_string(r.repeats - 1) + ")");
          }
        }
      }
      md << ". Every tracker ran " << opt.repeat
         << " times on every sequence, in as many rounds over the trackers; every time in this "
            "report is from its run with the least CPU time (the machine is shared and its speed "
            "varies over seconds), boxes, scores and loss from its first run. Boxes of the later "
            "runs against the first: ";
      if (differing.empty()) {
        md << "identical for every tracker and sequence";
      } else {
        md << "different for ";
        for (size_t i = 0; i < differing.size(); ++i) md << (i ? ", " : "") << differing[i];
      }
    }
    md << " |\n";
    md << "| Protocol | OTB one-pass evaluation: start from the first ground-truth box, no "
          "re-initialisation. OTB boxes are 1-based: trackers get x − 1, y − 1 (OpenCV's "
          "CSRT/KCF/MIL take it rounded to integers, MOSSE/MedianFlow as `Rect2d`), their boxes "
          "get + 1 back before scoring. Frame 1 is scored with the init box for every tracker |\n";
    md << "| Lost frames | When a tracker reports loss (OpenCV `update()` returns false, SHT "
          "status `lost`) the box it leaves is recorded: OpenCV's trackers leave the previous box "
          "untouched, SHT gives its estimate. An OpenCV exception counts as loss with the "
          "previous box kept |\n";
    md << "| Scoring | The same code for every tracker (`metrics.cpp`): IoU; success = fraction "
          "of frames with IoU > t, t = 0, 0.05, …, 1, AUC = mean of those 21 values; precision "
          "= fraction with centre error ≤ t px; centre = (x + (w − 1)/2, y + (h − 1)/2). "
          "Overall scores and curves are the mean of the per-sequence ones (as the OTB toolkit "
          "averages per-sequence curves); overall FPS = all frames / all tracking time |\n";
    md << "| Status | Per frame, whether the tracker reported tracking (raw CSV column "
          "`tracking`): SHT status `tracking`, where `low_confidence` and `lost` both count as "
          "not tracking; OpenCV `update()` returning true. **False tracking** = of the frames "
          "reported tracking, the share with IoU < "
       << sht::kFalseTrackingIou << "; **missed** = of the frames with IoU ≥ " << sht::kMissedIou
       << ", the share reported not tracking. Frame 1 (init) is left out of both. Overall, "
          "both are pooled over the frames of the sequences (not a mean of per-sequence shares, "
          "which a sequence without any frame reported tracking would leave undefined); n/a when "
          "no frame qualifies |\n";
    if (named_groups) {
      md << "| Groups | ";
      for (size_t gi = 0; gi + 1 < groups.size(); ++gi) {
        md << (gi ? "; " : "") << groups[gi].name << ": ";
        for (size_t k = 0; k < groups[gi].seqs.size(); ++k) {
          md << (k ? ", " : "") << seqs[groups[gi].seqs[k]].name;
        }
      }
      md << ". Each group is scored over its own sequences, All over every sequence (the mean "
            "over all sequences, not of the group means) |\n";
    }
    md << "| Wall time | " << formatDuration(wall_s) << " for the whole run |\n\n";

    md << "Sequences:\n\n| Sequence |" << (named_groups ? " Group |" : "")
       << " Frames | Size | Decoding (ms/frame, not timed) |\n|---|"
       << (named_groups ? "---|" : "") << "---|---|---|\n";
    for (size_t si = 0; si < ns; ++si) {
      md << "| " << seqs[si].name << " | " << (named_groups ? seq_group_names[si] + " | " : "")
         << seqs[si].frames.size() << " | "
         << frame_sizes[si].width << "×" << frame_sizes[si].height << " | "
         << fixed(decode_ms[si] / double(seqs[si].frames.size()), 2) << " |\n";
    }
    md << "\nTrackers:\n\n| Name | What | Parameters |\n|---|---|---|\n";
    for (const TrackerSpec& s : specs) {
      md << "| " << s.name << " | " << s.description << " | "
         << (s.kind == TrackerKind::kSht
                 ? (s.params_file.empty() ? std::string("defaults")
                                          : "`" + s.params_file + "`: " + paramDiff(s.params))
                 : std::string("OpenCV defaults"))
         << " |\n";
    }
  };

  // Overall tables: one per group (dev, val, ..., then all sequences), or one without --group.
  auto overallTable = [&](size_t gi) {
    md << "| Tracker | mIoU | AUC | Prec@20 | CE (px) | FPS | ms/frame | CPU ms/frame | Lost "
          "frames | False tracking | Missed |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (size_t ti = 0; ti < nt; ++ti) {
      const Aggregate& a = agg[gi][ti];
      const sht::Scores& s = a.scores;
      md << "| " << specs[ti].name << " | " << fixed(s.mean_iou, 3) << " | " << fixed(s.auc, 3)
         << " | " << fixed(s.precision20, 3) << " | " << fixed(s.mean_centre_error, 1) << " | "
         << fixed(a.fps(), 1) << " | " << fixed(a.msPerFrame(), 2) << " | "
         << fixed(a.cpuMsPerFrame(), 2) << " | " << a.lost << " / " << a.frames;
      if (a.exceptions > 0) md << " (" << a.exceptions << " exceptions)";
      if (a.init_failures > 0) md << " (init failed on " << a.init_failures << ")";
      md << " | " << fixed(a.status.falseTrackingShare(), 3) << " ("
         << a.status.false_tracking << " / " << a.status.tracking << ") | "
         << fixed(a.status.missedShare(), 3) << " (" << a.status.missed << " / "
         << a.status.overlapping << ") |\n";
    }
  };
  auto plotLinks = [&](size_t gi) {
    const std::string what = named_groups ? ", " + groups[gi].name : std::string();
    md << "\n![Success plot" << what << "](benchmark/" << plotName(groups[gi], "success")
       << ")\n\n![Precision plot" << what << "](benchmark/" << plotName(groups[gi], "precision")
       << ")\n";
  };
  const std::string means_note =
      "; FPS and ms/frame (wall clock) and CPU ms/frame (CPU time of the tracker's thread, "
      "less sensitive to other load on the machine) are over all frames. False tracking and "
      "missed: share (frames / frames it is a share of), pooled over the frames (Set-up, "
      "Status).\n";
  md << "## Overall\n\n";
  if (named_groups) {
    for (size_t gi = 0; gi < groups.size(); ++gi) {
      md << "### " << (groups[gi].all ? std::string("All") : groups[gi].name) << " ("
         << seqCount(groups[gi]) << ")\n\n";
      overallTable(gi);
      plotLinks(gi);
      md << "\n";
    }
    md << "mIoU, AUC, Prec@20 and CE are means over the sequences of the group (All: over every "
          "sequence)"
       << means_note;
  } else {
    overallTable(all_g);
    md << "\nmIoU, AUC, Prec@20 and CE are means over the " << seqCount(groups[all_g])
       << means_note;
  }

  // Speed ratio SHT / CSRT, over every sequence.
  if (sht_i < nt && csrt_i < nt) {
    const Aggregate &a = overall[sht_i], &c = overall[csrt_i];
    const double cpu_ratio =
        a.total_cpu_ms > 0 && c.frames > 0 ? c.cpuMsPerFrame() / a.cpuMsPerFrame() : NAN;
    md << "\n**Speed ratio SHT / CSRT (same run, same frames"
       << (named_groups ? ", every sequence" : "") << "): " << fixed(a.fps() / c.fps(), 2)
       << "** in frames per second (SHT " << fixed(a.fps(), 1) << " FPS, CSRT "
       << fixed(c.fps(), 1) << " FPS); " << fixed(cpu_ratio, 2) << " in CPU time per frame (SHT "
       << fixed(a.cpuMsPerFrame(), 2) << " ms, CSRT " << fixed(c.cpuMsPerFrame(), 2)
       << " ms). Above 1: SHT is faster.\n";
  }
  if (!named_groups) plotLinks(all_g);
  md << "\nLegend values: AUC of the success plot, precision at 20 px. Solid lines: SHT "
        "entries; dashed: OpenCV.\n";

  // Seed groups: the spread of the random draws, and the mean against CSRT.
  if (!seed_groups.empty()) {
    md << "\n## Over seeds\n\n"
          "Success AUC of SHT entries that differ only in the seed of the particle generator "
          "(`--seed-group`), per group: the mean over the entries (each entry's AUC being its "
          "mean over the group's sequences), the lowest and highest entry, and the mean's ratio "
          "to CSRT's AUC on the same sequences. Also in `benchmark/seeds.csv`.\n";
    for (const SeedGroup& sg : seed_groups) {
      md << "\n### " << sg.base << " over seeds " << seedsOf(sg, ", ") << "\n\n";
      md << "Entries: " << entryNames(sg, ", ") << ".";
      const sht::Params& first = specs[sg.entries.front()].params;
      for (size_t k = 1; k < sg.entries.size(); ++k) {
        const std::string diff = nonSeedDiff(first, specs[sg.entries[k]].params);
        if (!diff.empty()) {
          md << " **Not seeds alone:** " << specs[sg.entries[k]].name << " differs from "
             << specs[sg.entries.front()].name << " in " << diff << ".";
        }
      }
      md << "\n\n| Group | Sequences | AUC mean | AUC min | AUC max | mIoU mean | CSRT AUC | "
            "AUC mean / CSRT |\n|---|---|---|---|---|---|---|---|\n";
      for (size_t gi = 0; gi < groups.size(); ++gi) {
        const SeedRow r = seedRow(sg, gi);
        md << "| " << (groups[gi].all ? std::string("All") : groups[gi].name) << " | "
           << groups[gi].seqs.size() << " | **" << fixed(r.auc_mean, 3) << "** | "
           << fixed(r.auc_min, 3) << " | " << fixed(r.auc_max, 3) << " | " << fixed(r.iou_mean, 3)
           << " | " << (csrt_i < nt ? fixed(r.csrt_auc, 3) : std::string("(CSRT not run)"))
           << " | " << (csrt_i < nt ? "**" + fixed(r.auc_mean / r.csrt_auc, 3) + "**" : "–")
           << " |\n";
      }
    }
  }
  writeSetup(md);

  // Per-sequence tables: one per metric, rows = sequences (each group's followed by its
  // overall row), columns = trackers; best in bold.
  md << "\n## Per sequence\n";
  const MetricColumn metrics[] = {
      {"Success AUC", true, 3},
      {"Mean IoU", true, 3},
      {"Precision at 20 px", true, 3},
      {"Mean centre error (px)", false, 1},
      {"Mean IoU at the true size (position alone)", true, 3},
      {"Size ratio (tracked side / true side, geometric mean)", false, 2, true},
      {"False tracking (share of the frames reported tracking with IoU < 0.1)", false, 3, false,
       true},
      {"Missed (share of the frames with IoU ≥ 0.5 reported not tracking)", false, 3, false,
       true},
      {"Frames per second (wall clock)", true, 1, false, true},
      {"CPU milliseconds per frame", false, 2, false, true}};
  const int num_metrics = int(sizeof(metrics) / sizeof(metrics[0]));
  // The rows: a sequence (index < ns) or a group's overall row (ns + group index).
  std::vector<size_t> table_rows;
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    if (!groups[gi].all) {
      for (size_t si : groups[gi].seqs) table_rows.push_back(si);
    } else if (!named_groups) {
      for (size_t si = 0; si < ns; ++si) table_rows.push_back(si);
    }
    table_rows.push_back(ns + gi);
  }
  for (int m = 0; m < num_metrics; ++m) {
    md << "\n### " << metrics[m].title << "\n\n| Sequence |";
    for (const TrackerSpec& s : specs) md << " " << s.name << " |";
    md << "\n|---|";
    for (size_t ti = 0; ti < nt; ++ti) md << "---|";
    md << "\n";
    auto value = [&](size_t row, size_t ti) {
      const Aggregate& a = row < ns ? per_run[row][ti] : agg[row - ns][ti];
      const sht::Scores& s = a.scores;
      switch (m) {
        case 0:
          return s.auc;
        case 1:
          return s.mean_iou;
        case 2:
          return s.precision20;
        case 3:
          return s.mean_centre_error;
        case 4:
          return s.iou_true_size;
        case 5:
          return s.size_ratio;
        case 6:
          return a.status.falseTrackingShare();
        case 7:
          return a.status.missedShare();
        case 8:
          return a.fps();
        default:
          return a.frames > 0 ? a.cpuMsPerFrame() : NAN;
      }
    };
    for (size_t row : table_rows) {
      double best = metrics[m].higher_is_better ? -1e300 : 1e300;
      double best_distance = 1e300;  // best_is_one: |log v| of the best so far
      for (size_t ti = 0; ti < nt; ++ti) {
        const double v = value(row, ti);
        if (!std::isfinite(v)) continue;
        if (metrics[m].best_is_one) {
          if (v > 0.0 && std::fabs(std::log(v)) < best_distance) {
            best_distance = std::fabs(std::log(v));
            best = v;
          }
        } else {
          best = metrics[m].higher_is_better ? std::max(best, v) : std::min(best, v);
        }
      }
      std::string label;
      if (row < ns) {
        label = seqs[row].name;
      } else {
        const Group& g = groups[row - ns];
        label = std::string("**") + (metrics[m].over_frames ? "All frames" : "Mean") +
                (named_groups ? " " + (g.all ? std::string("all") : g.name) : std::string()) +
                "**";
      }
      md << "| " << label << " |";
      for (size_t ti = 0; ti < nt; ++ti) {
        const std::string text = fixed(value(row, ti), metrics[m].decimals);
        const bool is_best = text == fixed(best, metrics[m].decimals);
        md << " " << (is_best ? "**" + text + "**" : text) << " |";
      }
      md << "\n";
    }
  }

  // SHT per-stage times.
  std::vector<size_t> sht_entries;
  for (size_t ti = 0; ti < nt; ++ti) {
    if (specs[ti].kind == TrackerKind::kSht) sht_entries.push_back(ti);
  }
  // Two tables with the same layout: wall clock, then CPU time of the tracker's thread.
  for (const char* prefix : {"", "cpu_"}) {
    if (sht_entries.empty()) break;
    const bool cpu = prefix[0] != '\0';
    if (!cpu) {
      md << "\n## SHT per-stage times\n\n"
            "Milliseconds per tracked frame (frames 2 onwards), from `TrackResult::timings_ms` "
            "(wall clock measured inside the tracker) and `TrackResult::cpu_timings_ms` (CPU time "
            "of the tracker's thread: the cost on one core, which other load on the machine "
            "inflates less), the mean over all tracked frames, a stage that did not run on a "
            "frame counting 0 (`saliency_update` runs only when w_S is re-learnt). `total` is the "
            "tracker's own total, `measured` the benchmark's clock around `update()` (wall, or CPU "
            "in the CPU table). Per sequence for `SHT`, over all frames for every SHT entry.\n\n"
            "### Wall clock\n\n";
    } else {
      md << "\n### CPU time of the tracker's thread\n\n";
    }
    md << "| Entry | Sequence |";
    for (const std::string& k : kStageKeys) md << " " << k << " |";
    md << " measured |\n|---|---|";
    for (size_t k = 0; k <= kStageKeys.size(); ++k) md << "---|";
    md << "\n";
    for (size_t ti : sht_entries) {
      std::map<std::string, double> all;
      int all_frames = 0;
      double all_update_ms = 0.0;
      for (size_t si = 0; si <= ns; ++si) {
        std::map<std::string, double> st;
        int st_frames = 0;
        double update_ms = 0.0;
        if (si < ns) {
          const RunResult& r = results[si][ti];
          st = r.stage_sum;
          st_frames = r.stage_frames;
          update_ms = cpu ? r.total_cpu_ms - (r.cpu_ms.empty() ? 0.0 : r.cpu_ms.front())
                          : r.total_ms - (r.ms.empty() ? 0.0 : r.ms.front());
          for (const auto& kv : st) all[kv.first] += kv.second;
          all_frames += st_frames;
          all_update_ms += update_ms;
        } else {
          st = all;
          st_frames = all_frames;
          update_ms = all_update_ms;
        }
        // Per-sequence rows only for the default entry; one overall row for each entry.
        if (si < ns && specs[ti].name != "SHT") continue;
        md << "| " << specs[ti].name << " | " << (si < ns ? seqs[si].name : "**All**") << " |";
        for (const std::string& k : kStageKeys) {
          auto it = st.find(prefix + k);
          md << " " << (it != st.end() && st_frames > 0 ? fixed(it->second / st_frames, 2) : "–")
             << " |";
        }
        md << " " << (st_frames > 0 ? fixed(update_ms / st_frames, 2) : "–") << " |\n";
      }
    }
  }

  // The global search's own steps (wall clock; the sub-steps have no CPU-time twin).
  {
    std::ostringstream rows;
    for (size_t ti : sht_entries) {
      const std::map<std::string, double>& all = overall[ti].stage_sum;
      const int all_frames = overall[ti].stage_frames;
      auto saliency = all.find("saliency");
      if (all_frames == 0 || saliency == all.end() || saliency->second <= 0.0) continue;
      rows << "| " << specs[ti].name << " |";
      for (const char* k : sht::kSaliencySteps) {
        auto it = all.find(k);
        rows << " " << (it != all.end() ? fixed(it->second / all_frames, 2) : "–") << " |";
      }
      rows << " " << fixed(saliency->second / all_frames, 2) << " |";
      auto update = all.find("saliency_update");
      rows << " " << (update != all.end() ? fixed(update->second / all_frames, 2) : "–")
           << " |\n";
    }
    if (!rows.str().empty()) {
      md << "\n## Global search steps\n\n"
            "Wall-clock milliseconds per tracked frame over all sequences, from the same run: "
            "`saliency` above split into the 13 steerable-pyramid subbands (`saliency_pyramid`), "
            "the frame resized to the map grid with the subband, colour and intensity maps and "
            "their normalisation (`saliency_maps`), the weighted map with the distance prior, "
            "binarisation and connected regions (`saliency_regions`), and the L2-RLS scoring of "
            "the candidates (`saliency_scoring`). The weight update (`saliency_update`) is not "
            "part of `saliency`.\n\n| Entry |";
      for (const char* k : sht::kSaliencySteps) md << " " << k << " |";
      md << " saliency | saliency_update |\n|---|";
      for (size_t k = 0; k < std::size(sht::kSaliencySteps) + 2; ++k) md << "---|";
      md << "\n" << rows.str();
    }
  }

  md << "\n## Files\n\n"
        "- `benchmark/success.png`, `benchmark/precision.png`: the plots above"
     << (named_groups ? " (every sequence); `benchmark/success_NAME.png`, "
                        "`benchmark/precision_NAME.png`: group NAME's"
                      : "")
     << ".\n"
        "- `benchmark/results.csv`: every number of the tables, one row per sequence and "
        "tracker, with its group (`ALL` rows: overall, one per group and tracker"
     << (named_groups ? ", group `all` over every sequence" : "") << ").\n";
  if (!seed_groups.empty()) {
    md << "- `benchmark/seeds.csv`: the seed groups' AUC mean, min and max and ratio to CSRT, "
          "per group.\n";
  }
  md << "- `raw/<sequence>/<tracker>.csv` (in the output folder of the run): per frame the box "
        "(OTB 1-based x, y, w, h), IoU, centre error, wall-clock and CPU milliseconds, the "
        "loss flag and the reported status (`tracking`).\n";

  const fs::path report = out_dir / "BENCHMARK.md";
  {
    std::ofstream out(report);
    out << md.str();
    if (!out) fail("cannot write '" + report.string() + "'", 1);
  }
  std::cerr << "sht_bench: wrote " << report.string() << " in " << formatDuration(wall_s) << "\n";
  return 0;
}
