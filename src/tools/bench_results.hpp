// sht_bench's results: the runs of every tracker on every sequence (bench_run fills them), the
// groups they are scored in, and the figures aggregated from them that the writers print
// (bench_csv, bench_report, the plots of bench_plot).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bench_trackers.hpp"
#include "metrics.hpp"
#include "sequence.hpp"

namespace sht {
namespace bench {

/// Sequences scored together: a --group, a --subgroup (sequences of --groups, which stay in
/// them too), or "all" (every sequence).
struct Group {
  std::string name;
  std::vector<size_t> seqs;  // indices into the loaded sequences, in input order
  bool all = false;          // the group of every sequence
  bool subset = false;       // a --subgroup
};

/// --seed-group: SHT entries that differ only in the seed, summarised as one.
struct SeedGroup {
  std::string base;
  std::vector<size_t> entries;  // indices into the tracker specs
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
  int lostFrames() const;
};

/// Everything one sht_bench run produced, and how it was run.
struct BenchResults {
  std::vector<TrackerSpec> specs;
  std::vector<sht::Sequence> seqs;       // ground truth and frames trimmed to those run
  std::vector<std::string> seq_groups;   // the --group of each sequence ("" without --group)
  std::vector<Group> groups;             // --group groups in command-line order, --subgroups,
                                         // then "all"
  std::vector<SeedGroup> seed_groups;
  std::vector<std::vector<RunResult>> runs;  // runs[s][t]: tracker t on sequence s
  std::vector<cv::Size> frame_sizes;         // per sequence
  std::vector<double> decode_ms;             // per sequence, all its frames
  int jobs = 1;
  int repeat = 1;
  std::string note;
  double wall_s = 0.0;  // the whole run
  std::string load_at_start, load_at_end;
  /// --group given: "all" is not the only group.
  bool namedGroups() const { return groups.size() > 1; }
};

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

/// The aggregates the writers print.
struct Summary {
  std::vector<std::vector<Aggregate>> per_run;  // [s][t]: one run as it is
  std::vector<std::vector<Aggregate>> agg;      // [g][t]: tracker t over groups[g]'s sequences
  size_t sht = 0, csrt = 0;  // the entries named SHT and CSRT (specs.size() when not run)
  const std::vector<Aggregate>& overall() const { return agg.back(); }  // groups.back(): all
};

Summary summarise(const BenchResults& r);

/// A seed group's success AUC over its entries on one group of sequences, and CSRT's.
struct SeedRow {
  double auc_mean = 0.0, auc_min = NAN, auc_max = NAN, iou_mean = 0.0, csrt_auc = NAN;
};
SeedRow seedRow(const BenchResults& r, const Summary& s, const SeedGroup& sg, size_t gi);
/// The entries' names and their seeds ("1-5" when consecutive), `sep` between them.
std::string entryNames(const BenchResults& r, const SeedGroup& sg, const char* sep);
std::string seedsOf(const BenchResults& r, const SeedGroup& sg, const std::string& sep);

/// The groups sequence `si` is in but "all": its --group, then its --subgroups ("val, drone").
std::string groupsOf(const BenchResults& r, size_t si);
/// "7 sequences"; with --group "dev: 7 sequences".
std::string seqCount(const Group& g);
std::string groupLabel(const BenchResults& r, const Group& g);
/// File name of a group's plot: success.png for all, success_dev.png for group dev.
std::string plotName(const Group& g, const std::string& kind);

/// The tracker's stages (types.hpp) and its total.
extern const std::vector<std::string> kStageKeys;

/// `v` with `decimals` digits, "n/a" when not finite.
std::string fixed(double v, int decimals);
/// "1h02m" or "3m05s".
std::string formatDuration(double seconds);

}  // namespace bench
}  // namespace sht
