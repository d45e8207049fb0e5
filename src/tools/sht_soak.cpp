// sht_soak: runs the SHT core for a long time on a real sequence looped, to show that memory
// stays flat (docs/RELIABILITY.md; scripts/soak.sh drives it and judges the growth).
//
//   sht_soak --sequence DIR --frames N [--sample-every K] [--set name=value ...]
//
// The sequence's frames are decoded once and kept in memory, so the resident set measures the
// tracker and not the JPEG decoder. One Tracker object runs the whole soak; at the start of every
// loop it is re-initialised at the first ground-truth box, as a node is on a new target.
// Every K frames (and after the last) it prints
//   sample frame=<frames done> rss_kb=<VmRSS> hwm_kb=<VmHWM> ms_per_frame=<mean of the last K>
// and at the end one line: done frames=N loops=L rejected=R lost=F seconds=S.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "params_io.hpp"
#include "sequence.hpp"
#include "sht_tracker/tracker.hpp"

namespace {

const char* kUsage =
    "usage: sht_soak --sequence DIR --frames N [--sample-every K] [--set name=value ...]\n";

// VmRSS / VmHWM of this process in kB (Linux /proc); -1 when unreadable.
long statusField(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.compare(0, key.size(), key) == 0 && line.size() > key.size() &&
        line[key.size()] == ':') {
      return std::stol(line.substr(key.size() + 1));
    }
  }
  return -1;
}

bool parsePositive(const std::string& text, long* out) {
  try {
    size_t used = 0;
    const long v = std::stol(text, &used);
    if (used != text.size() || v <= 0) return false;
    *out = v;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string sequence_dir;
  long total_frames = 20000;
  long sample_every = 100;
  sht::Params params;
  std::string error;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc && a != "--help") {
      std::cerr << "sht_soak: " << a << " needs a value\n" << kUsage;
      return 2;
    }
    if (a == "--sequence") {
      sequence_dir = argv[++i];
    } else if (a == "--frames") {
      if (!parsePositive(argv[++i], &total_frames)) {
        std::cerr << "sht_soak: --frames '" << argv[i] << "' is not a positive number\n";
        return 2;
      }
    } else if (a == "--sample-every") {
      if (!parsePositive(argv[++i], &sample_every)) {
        std::cerr << "sht_soak: --sample-every '" << argv[i] << "' is not a positive number\n";
        return 2;
      }
    } else if (a == "--set") {
      if (!sht::applyAssignment(argv[++i], &params, &error)) {
        std::cerr << "sht_soak: --set " << error << "\n";
        return 2;
      }
    } else if (a == "--help") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "sht_soak: unknown argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  if (sequence_dir.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  const std::vector<std::string> problems = params.validate();
  for (const std::string& p : problems) std::cerr << "sht_soak: parameter " << p << "\n";
  if (!problems.empty()) return 2;
  cv::setNumThreads(0);  // as sht_track and the node

  std::vector<sht::Sequence> seqs;
  if (!sht::loadSequences(sequence_dir, "", &seqs, &error)) {
    std::cerr << "sht_soak: " << error << "\n";
    return 1;
  }
  const sht::Sequence& seq = seqs.front();
  if (seq.groundtruth.empty() || !std::isfinite(seq.groundtruth[0].x)) {
    std::cerr << "sht_soak: " << sequence_dir << " has no first ground-truth box\n";
    return 1;
  }
  std::vector<cv::Mat> frames;
  for (const std::string& path : seq.frames) {
    frames.push_back(cv::imread(path, cv::IMREAD_UNCHANGED));
    if (frames.back().empty()) {
      std::cerr << "sht_soak: cannot read " << path << "\n";
      return 1;
    }
  }
  const cv::Rect2d& g = seq.groundtruth[0];
  const cv::Rect2d init_box(g.x - 1.0, g.y - 1.0, g.width, g.height);  // OTB is 1-based
  std::cout << "start sequence=" << seq.name << " frames_per_loop=" << frames.size()
            << " rss_kb=" << statusField("VmRSS") << std::endl;

  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  auto t_window = t_start;
  sht::Tracker tracker(params);
  long rejected = 0, lost = 0, loops = 0;
  for (long done = 0; done < total_frames;) {
    const size_t f = static_cast<size_t>(done % static_cast<long>(frames.size()));
    sht::TrackResult r;
    if (f == 0) {
      r = tracker.init(frames[f], init_box);
      ++loops;
    } else {
      r = tracker.update(frames[f]);
    }
    if (!r.ok) {
      ++rejected;
      std::cerr << "sht_soak: frame " << done << ": " << r.error << "\n";
    } else if (r.status == sht::TrackStatus::kLost) {
      ++lost;
    }
    ++done;
    if (done % sample_every == 0 || done == total_frames) {
      const auto now = Clock::now();
      const long window = done % sample_every == 0 ? sample_every : done % sample_every;
      const double ms = std::chrono::duration<double, std::milli>(now - t_window).count() / window;
      t_window = now;
      std::cout << "sample frame=" << done << " rss_kb=" << statusField("VmRSS")
                << " hwm_kb=" << statusField("VmHWM") << " ms_per_frame=" << ms << std::endl;
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  std::cout << "done frames=" << total_frames << " loops=" << loops << " rejected=" << rejected
            << " lost=" << lost << " seconds=" << seconds << std::endl;
  return rejected == 0 ? 0 : 1;
}
