#include "bench_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <sstream>

#include "sht_tracker/types.hpp"

namespace sht {
namespace bench {

namespace {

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

}  // namespace

const std::vector<std::string> kStageKeys = [] {
  std::vector<std::string> keys(std::begin(sht::kStageNames), std::end(sht::kStageNames));
  keys.push_back("total");
  return keys;
}();

int RunResult::lostFrames() const { return int(std::count(lost.begin(), lost.end(), char(1))); }

namespace {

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

}  // namespace

Summary summarise(const BenchResults& r) {
  const size_t ns = r.seqs.size(), nt = r.specs.size();
  Summary s;
  s.per_run.assign(ns, std::vector<Aggregate>(nt));
  for (size_t si = 0; si < ns; ++si) {
    for (size_t ti = 0; ti < nt; ++ti) s.per_run[si][ti] = fromRun(r.runs[si][ti]);
  }
  s.agg.assign(r.groups.size(), std::vector<Aggregate>(nt));
  for (size_t gi = 0; gi < r.groups.size(); ++gi) {
    for (size_t ti = 0; ti < nt; ++ti) {
      std::vector<const RunResult*> runs;
      for (size_t si : r.groups[gi].seqs) runs.push_back(&r.runs[si][ti]);
      s.agg[gi][ti] = aggregate(runs);
    }
  }
  s.sht = s.csrt = nt;
  for (size_t ti = 0; ti < nt; ++ti) {
    if (r.specs[ti].name == "SHT") s.sht = ti;
    if (r.specs[ti].name == "CSRT") s.csrt = ti;
  }
  return s;
}

SeedRow seedRow(const BenchResults& r, const Summary& s, const SeedGroup& sg, size_t gi) {
  SeedRow row;
  for (size_t ti : sg.entries) {
    const double auc = s.agg[gi][ti].scores.auc;
    row.auc_mean += auc / double(sg.entries.size());
    row.iou_mean += s.agg[gi][ti].scores.mean_iou / double(sg.entries.size());
    row.auc_min = std::isnan(row.auc_min) ? auc : std::min(row.auc_min, auc);
    row.auc_max = std::isnan(row.auc_max) ? auc : std::max(row.auc_max, auc);
  }
  if (s.csrt < r.specs.size()) row.csrt_auc = s.agg[gi][s.csrt].scores.auc;
  return row;
}

std::string entryNames(const BenchResults& r, const SeedGroup& sg, const char* sep) {
  std::string out;
  for (size_t i = 0; i < sg.entries.size(); ++i) {
    out += (i ? sep : "") + r.specs[sg.entries[i]].name;
  }
  return out;
}

std::string seedsOf(const BenchResults& r, const SeedGroup& sg, const std::string& sep) {
  std::vector<int> seeds;
  for (size_t ti : sg.entries) seeds.push_back(r.specs[ti].params.seed);
  return seedList(seeds, sep);
}

std::string groupsOf(const BenchResults& r, size_t si) {
  std::string out = r.seq_groups[si];
  for (const Group& g : r.groups) {
    if (g.subset && std::find(g.seqs.begin(), g.seqs.end(), si) != g.seqs.end()) {
      out += (out.empty() ? "" : ", ") + g.name;
    }
  }
  return out;
}

std::string seqCount(const Group& g) {
  return std::to_string(g.seqs.size()) + (g.seqs.size() == 1 ? " sequence" : " sequences");
}

std::string groupLabel(const BenchResults& r, const Group& g) {
  return r.namedGroups() ? g.name + ": " + seqCount(g) : seqCount(g);
}

std::string plotName(const Group& g, const std::string& kind) {
  return kind + (g.all ? std::string() : "_" + g.name) + ".png";
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(decimals);
  s << v;
  return s.str();
}

std::string formatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  return buf;
}

}  // namespace bench
}  // namespace sht
