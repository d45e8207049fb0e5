// sht_bench's multi-target entry: see bench_multi.hpp.
#include "bench_multi.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "bench_results.hpp"
#include "bench_run.hpp"
#include "sht_tracker/multi_tracker.hpp"
#include "sht_tracker/tracker.hpp"

namespace sht {
namespace bench {
namespace {

// A run's boxes (one per frame, 0-based) and its CPU ms per updated frame.
struct Run {
  std::vector<std::vector<cv::Rect2d>> boxes;  // per target
  double cpu_ms = 0.0;
  double shared_cpu_ms = 0.0;
};

cv::Rect2d initBox(const sht::Sequence& s) {
  const cv::Rect2d& g = s.groundtruth.front();
  return cv::Rect2d(g.x - 1.0, g.y - 1.0, g.width, g.height);  // OTB boxes are 1-based
}

bool runAlone(const sht::Params& params, const std::vector<cv::Mat>& frames,
              const sht::Sequence& seq, Run* run, std::string* error) {
  sht::Tracker tracker(params);
  const sht::TrackResult init = tracker.init(frames[0], initBox(seq));
  if (!init.ok) {
    *error = seq.name + ": init failed: " + init.error;
    return false;
  }
  run->boxes.assign(1, {init.box});
  double cpu = 0.0;
  for (size_t f = 1; f < frames.size(); ++f) {
    const double t0 = threadCpuMs();
    const sht::TrackResult r = tracker.update(frames[f]);
    cpu += threadCpuMs() - t0;
    run->boxes[0].push_back(r.box);
  }
  run->cpu_ms = cpu / double(frames.size() - 1);
  return true;
}

bool runTogether(const sht::Params& params, const std::vector<cv::Mat>& frames,
                 const std::vector<sht::Sequence>& seqs, int count, Run* run, std::string* error) {
  sht::MultiTracker multi(params);
  run->boxes.assign(size_t(count), {});
  for (int i = 0; i < count; ++i) {
    const sht::Sequence& s = seqs[size_t(i) % seqs.size()];
    const sht::TrackResult init = multi.init(i + 1, frames[0], initBox(s));
    if (!init.ok) {
      *error = s.name + ": init failed: " + init.error;
      return false;
    }
    run->boxes[size_t(i)].push_back(init.box);
  }
  double cpu = 0.0, shared = 0.0;
  for (size_t f = 1; f < frames.size(); ++f) {
    const double t0 = threadCpuMs();
    sht::MultiTrackResult r = multi.update(frames[f]);
    cpu += threadCpuMs() - t0;
    shared += r.shared_cpu_timings_ms["frame"] + r.shared_cpu_timings_ms["saliency_maps"];
    for (const sht::TargetResult& t : r.targets) {
      run->boxes[size_t(t.id - 1)].push_back(t.result.box);
    }
  }
  run->cpu_ms = cpu / double(frames.size() - 1);
  run->shared_cpu_ms = shared / double(frames.size() - 1);
  return true;
}

// The least-CPU run of `repeat`; false when a run fails or the runs' boxes differ.
template <class RunOnce>
bool bestOf(int repeat, RunOnce run_once, Run* best, std::string* error) {
  for (int k = 0; k < repeat; ++k) {
    Run run;
    if (!run_once(&run, error)) return false;
    if (k > 0 && run.boxes != best->boxes) {
      *error = "two runs of the same input gave different boxes";
      return false;
    }
    if (k == 0 || run.cpu_ms < best->cpu_ms) *best = std::move(run);
  }
  return true;
}

}  // namespace

bool measureMultiTarget(const sht::Params& params, const std::vector<sht::Sequence>& seqs,
                        const std::vector<int>& counts, int repeat, std::vector<MultiCost>* out,
                        std::string* error) {
  if (seqs.empty()) return true;
  size_t n = seqs[0].frames.size();
  for (const sht::Sequence& s : seqs) n = std::min(n, s.groundtruth.size());
  std::vector<cv::Mat> frames;
  for (size_t f = 0; f < n; ++f) {
    frames.push_back(cv::imread(seqs[0].frames[f], cv::IMREAD_UNCHANGED));
    if (frames.back().empty()) {
      *error = "cannot decode frame '" + seqs[0].frames[f] + "'";
      return false;
    }
  }
  if (frames.size() < 2) {
    *error = seqs[0].name + ": needs at least 2 frames";
    return false;
  }
  std::vector<Run> alone(seqs.size());
  for (size_t j = 0; j < seqs.size(); ++j) {
    auto once = [&](Run* r, std::string* e) { return runAlone(params, frames, seqs[j], r, e); };
    if (!bestOf(repeat, once, &alone[j], error)) return false;
  }
  std::string folder = seqs[0].name;
  if (seqs.size() > 1) folder = folder.substr(0, folder.rfind('-'));  // Jogging-1 → Jogging
  for (int k : counts) {
    Run together;
    auto once = [&](Run* r, std::string* e) { return runTogether(params, frames, seqs, k, r, e); };
    if (!bestOf(repeat, once, &together, error)) return false;
    MultiCost c;
    c.sequence = folder;
    c.count = k;
    c.frames = int(frames.size());
    c.frame_size = frames[0].size();
    c.same_boxes = true;
    for (int i = 0; i < k; ++i) {
      const size_t j = size_t(i) % seqs.size();
      c.alone_cpu_ms += alone[j].cpu_ms / k;
      c.same_boxes = c.same_boxes && together.boxes[size_t(i)] == alone[j].boxes[0];
      if (i < int(seqs.size())) c.targets += (i ? "," : "") + seqs[j].name;
    }
    c.multi_cpu_ms = together.cpu_ms;
    c.shared_cpu_ms = together.shared_cpu_ms;
    out->push_back(c);
  }
  return true;
}

std::string multiTargetSection(const std::vector<MultiCost>& costs) {
  if (costs.empty()) return "";
  std::ostringstream md;
  md << "\n## Several targets in one tracker\n\n"
     << "sht::MultiTracker with k targets against a Tracker following each target alone, on the "
        "same decoded frames in this run (CPU time of the calling thread per frame, init frame "
        "left out; the least of --repeat runs). A folder with several ground-truth files "
        "(Jogging) runs its own targets, cycled to k; a folder with one has its target "
        "duplicated. Shared: the work done once per frame for all targets (the frame's "
        "conversion, the 19 saliency maps). Same boxes: every target's boxes are those it gets "
        "alone.\n\n"
     << "| Sequence | Frame | Targets | k | Frames | Alone (ms) | k together (ms) | Ratio | "
        "Shared (ms) | Same boxes |\n"
     << "|---|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const MultiCost& c : costs) {
    md << "| " << c.sequence << " | " << c.frame_size.width << "x" << c.frame_size.height << " | "
       << c.targets << " | " << c.count << " | " << c.frames << " | " << fixed(c.alone_cpu_ms, 2)
       << " | " << fixed(c.multi_cpu_ms, 2) << " | " << fixed(c.ratio(), 2) << "x | "
       << fixed(c.shared_cpu_ms, 2) << " | " << (c.same_boxes ? "yes" : "**no**") << " |\n";
  }
  // The ratio per k: the mean over the sequences and the worst.
  std::vector<int> ks;
  for (const MultiCost& c : costs) {
    if (std::find(ks.begin(), ks.end(), c.count) == ks.end()) ks.push_back(c.count);
  }
  md << "\n";
  for (int k : ks) {
    double sum = 0.0, worst = 0.0;
    int n = 0;
    for (const MultiCost& c : costs) {
      if (c.count != k) continue;
      sum += c.ratio();
      worst = std::max(worst, c.ratio());
      ++n;
    }
    md << "- " << k << " targets: " << fixed(sum / n, 2) << "x the CPU time of one (mean over "
       << n << " sequences; highest " << fixed(worst, 2) << "x).\n";
  }
  return md.str();
}

bool writeMultiTargetCsv(const std::string& path, const std::vector<MultiCost>& costs) {
  std::ofstream out(path);
  out << "sequence,frame_width,frame_height,targets,k,frames,alone_cpu_ms,multi_cpu_ms,ratio,"
         "shared_cpu_ms,same_boxes\n";
  for (const MultiCost& c : costs) {
    out << c.sequence << "," << c.frame_size.width << "," << c.frame_size.height << ",\""
        << c.targets << "\"," << c.count << "," << c.frames << "," << c.alone_cpu_ms << ","
        << c.multi_cpu_ms << "," << c.ratio() << "," << c.shared_cpu_ms << ","
        << (c.same_boxes ? 1 : 0) << "\n";
  }
  return static_cast<bool>(out);
}

}  // namespace bench
}  // namespace sht
