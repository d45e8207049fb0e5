// sht_bench's multi-target entry (--multi-target): the CPU time of one sht::MultiTracker
// following several targets against a Tracker following each alone, on the same frames in the
// same run, and whether every target kept the boxes it gets alone.
#pragma once

#include <string>
#include <vector>

#include "sequence.hpp"
#include "sht_tracker/params.hpp"

namespace sht {
namespace bench {

/// One sequence folder with k targets tracked together.
struct MultiCost {
  std::string sequence;  // the folder's name
  std::string targets;   // the ground-truth targets used, cycled to k ("Jogging-1,Jogging-2")
  int count = 0;         // k
  int frames = 0;
  cv::Size frame_size;
  double alone_cpu_ms = 0.0;   // mean over the k targets of a Tracker's CPU ms per frame alone
  double multi_cpu_ms = 0.0;   // the MultiTracker's CPU ms per frame, all k targets
  double shared_cpu_ms = 0.0;  // of which the work done once (frame conversion, saliency maps)
  bool same_boxes = false;     // every target's boxes equal its boxes alone
  double ratio() const { return alone_cpu_ms > 0.0 ? multi_cpu_ms / alone_cpu_ms : 0.0; }
};

/// The cost of `counts` targets (each ≥ 2) on a folder's targets `seqs` (loadSequences: one per
/// ground-truth file, same frames; target i of k is seqs[i mod seqs.size()]). Frames are
/// decoded first (not timed); CPU time is the calling thread's around init-free update calls,
/// the least of `repeat` runs. False with *error when a frame cannot be read or an init fails.
bool measureMultiTarget(const sht::Params& params, const std::vector<sht::Sequence>& seqs,
                        const std::vector<int>& counts, int repeat, std::vector<MultiCost>* out,
                        std::string* error);

/// The report's section on them (Markdown), and benchmark/multi_target.csv.
std::string multiTargetSection(const std::vector<MultiCost>& costs);
bool writeMultiTargetCsv(const std::string& path, const std::vector<MultiCost>& costs);

}  // namespace bench
}  // namespace sht
