#include "bench_csv.hpp"

#include <cmath>
#include <fstream>

namespace sht {
namespace bench {

bool writeRawCsv(const std::string& path, const RunResult& r) {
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

bool writeResultsCsv(const std::string& path, const BenchResults& r, const Summary& s) {
  std::ofstream out(path);
  out << "group,sequence,tracker,frames,mean_iou,auc,precision20,centre_error,iou_true_size,"
         "size_ratio,fps,ms_per_frame,cpu_ms_per_frame,lost_frames,false_tracking,missed";
  for (const std::string& k : kStageKeys) out << ",ms_" << k;
  for (const std::string& k : kStageKeys) out << ",cpu_ms_" << k;
  out << "\n";
  auto row = [&](const std::string& group, const std::string& seq, size_t ti, const Aggregate& a) {
    const sht::Scores& sc = a.scores;
    out << group << "," << seq << "," << r.specs[ti].name << "," << a.frames << ","
        << fixed(sc.mean_iou, 4) << "," << fixed(sc.auc, 4) << "," << fixed(sc.precision20, 4)
        << "," << fixed(sc.mean_centre_error, 2) << "," << fixed(sc.iou_true_size, 4) << ","
        << fixed(sc.size_ratio, 3) << "," << fixed(a.fps(), 2) << "," << fixed(a.msPerFrame(), 3)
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
  const size_t nt = r.specs.size();
  for (size_t si = 0; si < r.seqs.size(); ++si) {
    const std::string group = r.namedGroups() ? r.seq_groups[si] : "all";
    for (size_t ti = 0; ti < nt; ++ti) row(group, r.seqs[si].name, ti, s.per_run[si][ti]);
  }
  // ALL rows: every group's, then all sequences'.
  for (size_t gi = 0; gi < r.groups.size(); ++gi) {
    for (size_t ti = 0; ti < nt; ++ti) row(r.groups[gi].name, "ALL", ti, s.agg[gi][ti]);
  }
  return bool(out);
}

bool writeSeedsCsv(const std::string& path, const BenchResults& r, const Summary& s) {
  std::ofstream out(path);
  out << "seed_group,group,entries,seeds,sequences,auc_mean,auc_min,auc_max,mean_iou_mean,"
         "csrt_auc,auc_mean_to_csrt\n";
  for (const SeedGroup& sg : r.seed_groups) {
    for (size_t gi = 0; gi < r.groups.size(); ++gi) {
      const SeedRow row = seedRow(r, s, sg, gi);
      out << sg.base << "," << r.groups[gi].name << "," << entryNames(r, sg, ";") << ","
          << seedsOf(r, sg, ";") << "," << r.groups[gi].seqs.size() << ","
          << fixed(row.auc_mean, 4) << "," << fixed(row.auc_min, 4) << ","
          << fixed(row.auc_max, 4) << "," << fixed(row.iou_mean, 4) << ","
          << fixed(row.csrt_auc, 4) << "," << fixed(row.auc_mean / row.csrt_auc, 3) << "\n";
    }
  }
  return bool(out);
}

}  // namespace bench
}  // namespace sht
