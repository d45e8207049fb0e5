// sht_track: runs the SHT core on an OTB-format sequence folder or a video file.
//
//   sht_track --sequence DIR [--groundtruth FILE] --output FILE [--params FILE.yaml]
//             [--set name=value ...] [--video-out FILE.avi] [--quiet]
//   sht_track --video FILE --init x,y,w,h --output FILE [...]
//
// Boxes are written one "x,y,w,h" line per frame in the ground truth's own convention (OTB:
// 1-based top-left; a video's --init box: 0-based). The last stdout line is space-separated
// key=value pairs (frames, miou, auc, prec20, center_error, iou_true_size, size_ratio (see
// metrics.hpp), ms_per_frame, ms_<stage>, then the same times in CPU time of the tracking
// thread: cpu_ms_per_frame, cpu_ms_<stage>).
//
// A sequence with several ground-truth files (OTB's Jogging: groundtruth_rect.1.txt and .2.txt)
// and no --groundtruth or --init is tracked with every target at once (sht::MultiTracker): each
// target's boxes and log go to the --output and --log paths with ".ID" before the extension
// (out.1.txt, out.2.txt), a "target=ID name=NAME ..." line gives each one's scores and stage
// times, and the last line the whole frame's: targets=N frames miou auc (means over targets)
// ms_per_frame cpu_ms_per_frame cpu_ms_frame cpu_ms_saliency_maps (the work done once).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "metrics.hpp"
#include "overlay.hpp"
#include "params_io.hpp"
#include "sequence.hpp"
#include "sht_tracker/multi_tracker.hpp"

namespace {

const char* kUsage =
    "usage: sht_track --sequence DIR [--groundtruth FILE] --output FILE [--params FILE.yaml]\n"
    "                 [--set name=value ...] [--video-out FILE.avi] [--log FILE.csv] [--quiet]\n"
    "       sht_track --video FILE --init x,y,w,h --output FILE [same options]\n"
    "A sequence with several ground-truth files is tracked with all its targets at once.\n"
    "Stage switches: --set use_global_search=false (NSGS), use_superpixel_matching=false (NSM),\n"
    "use_refinement=false (NLRS). --list-params prints every parameter with its range.\n";

struct Options {
  std::string sequence_dir, groundtruth_path, video_path, init_text, output_path, params_path,
      video_out, log_path;
  std::vector<std::string> assignments;
  bool quiet = false;
};

/// One target of the run: its id, name, ground truth and init box (input convention).
struct TargetInput {
  int id = 1;
  std::string name;
  std::vector<cv::Rect2d> truth;
  cv::Rect2d init_box;
};

/// The frames to track: a sequence's files or a video, with the targets.
struct Input {
  std::vector<std::string> frames;  // empty: read `capture`
  cv::VideoCapture capture;
  std::vector<TargetInput> targets;
  double offset = 0.0;  // input convention minus 0-based
  std::string name;
  int total() { return frames.empty() ? int(capture.get(cv::CAP_PROP_FRAME_COUNT)) : int(frames.size()); }
  bool read(int f, cv::Mat* frame) {
    if (frames.empty()) return capture.read(*frame);
    if (f >= int(frames.size())) return false;
    *frame = cv::imread(frames[size_t(f)], cv::IMREAD_UNCHANGED);
    return true;
  }
};

/// What the run adds up over the frames for one target, for its summary line.
struct Totals {
  std::vector<cv::Rect2d> track;  // in the input convention, one per frame
  std::map<std::string, double> stage_sum, cpu_stage_sum;
  double total_ms = 0.0, total_cpu_ms = 0.0;
  int timed = 0;
  int status_counts[4] = {0, 0, 0, 0};
  int rejected = 0;
};

/// The whole frame's time with several targets (the MultiTracker's call, shared work included).
struct FrameTotals {
  double wall_ms = 0.0, cpu_ms = 0.0, frame_cpu_ms = 0.0, maps_cpu_ms = 0.0;
  int timed = 0;
};

// `path` with ".ID" before its extension when the run has several targets.
std::string targetPath(const std::string& path, int id, bool several) {
  if (!several || path.empty()) return path;
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string tag = "." + std::to_string(id);
  return has_ext ? path.substr(0, dot) + tag + path.substr(dot) : path + tag;
}

bool parseBox(const std::string& text, cv::Rect2d* box) {
  const std::vector<cv::Rect2d> boxes = sht::parseGroundTruth(text);
  if (boxes.size() != 1 || !std::isfinite(boxes[0].x)) return false;
  *box = boxes[0];
  return true;
}

void listParams() {
  const sht::Params defaults;
  for (const sht::ParamInfo& info : sht::paramTable()) {
    std::cout << info.name << " = " << defaults.get(info.name) << "  [" << info.min_value << ", "
              << info.max_value << "]  " << info.stage << ": " << info.description
              << (info.needs_reinit ? " (applies at init)" : "") << "\n";
  }
}

// The command line; exits on --help, --list-params and usage errors.
Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](std::string* out) {
      if (i + 1 >= argc) {
        std::cerr << "sht_track: " << a << " needs a value\n" << kUsage;
        std::exit(2);
      }
      *out = argv[++i];
    };
    if (a == "--sequence") next(&o.sequence_dir);
    else if (a == "--groundtruth") next(&o.groundtruth_path);
    else if (a == "--video") next(&o.video_path);
    else if (a == "--init") next(&o.init_text);
    else if (a == "--output") next(&o.output_path);
    else if (a == "--params") next(&o.params_path);
    else if (a == "--video-out") next(&o.video_out);
    else if (a == "--log") next(&o.log_path);
    else if (a == "--set") {
      std::string s;
      next(&s);
      o.assignments.push_back(s);
    } else if (a == "--quiet") o.quiet = true;
    else if (a == "--list-params") {
      listParams();
      std::exit(0);
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      std::cerr << "sht_track: unknown argument '" << a << "'\n" << kUsage;
      std::exit(2);
    }
  }
  if ((o.sequence_dir.empty() == o.video_path.empty()) || o.output_path.empty()) {
    std::cerr << "sht_track: give exactly one of --sequence or --video, and --output\n" << kUsage;
    std::exit(2);
  }
  return o;
}

// The defaults, then --params, then every --set; false (said on stderr) if any is invalid.
bool loadParams(const Options& o, sht::Params* params) {
  std::string error;
  if (!o.params_path.empty() && !sht::loadParamsYaml(o.params_path, params, &error)) {
    std::cerr << "sht_track: " << error << "\n";
    return false;
  }
  for (const std::string& s : o.assignments) {
    if (!sht::applyAssignment(s, params, &error)) {
      std::cerr << "sht_track: --set " << error << "\n";
      return false;
    }
  }
  const std::vector<std::string> problems = params->validate();
  for (const std::string& p : problems) std::cerr << "sht_track: parameter " << p << "\n";
  return problems.empty();
}

// Opens the sequence or the video and finds the init box; 0 or the exit code (said on stderr).
int openInput(const Options& o, Input* in) {
  std::string error;
  if (!o.sequence_dir.empty()) {
    std::vector<sht::Sequence> seqs;
    if (!sht::loadSequences(o.sequence_dir, o.groundtruth_path, &seqs, &error)) {
      std::cerr << "sht_track: " << error << "\n";
      return 1;
    }
    const sht::Sequence& seq = seqs.front();
    in->name = seq.name;
    in->frames = seq.frames;
    in->offset = 1.0;
    if (!o.init_text.empty()) {  // one target from the given box
      TargetInput t;
      t.name = seq.name;
      t.truth = seq.groundtruth;
      if (!parseBox(o.init_text, &t.init_box)) {
        std::cerr << "sht_track: --init '" << o.init_text << "' is not x,y,w,h\n";
        return 2;
      }
      in->targets.push_back(t);
      return 0;
    }
    for (size_t k = 0; k < seqs.size(); ++k) {
      if (seqs[k].groundtruth.empty()) {
        std::cerr << "sht_track: no ground truth in " << o.sequence_dir
                  << "; give --init x,y,w,h\n";
        return 2;
      }
      TargetInput t;
      t.id = int(k) + 1;  // groundtruth_rect.K.txt is target K
      t.name = seqs[k].name;
      t.truth = seqs[k].groundtruth;
      t.init_box = t.truth.front();
      in->targets.push_back(t);
    }
    return 0;
  }
  if (!in->capture.open(o.video_path)) {
    std::cerr << "sht_track: cannot open video '" << o.video_path << "'\n";
    return 1;
  }
  TargetInput t;
  if (!parseBox(o.init_text, &t.init_box)) {
    std::cerr << "sht_track: --video needs --init x,y,w,h\n";
    return 2;
  }
  if (!o.groundtruth_path.empty() && !sht::readGroundTruth(o.groundtruth_path, &t.truth, &error)) {
    std::cerr << "sht_track: " << error << "\n";
    return 1;
  }
  in->name = t.name = o.video_path;
  in->targets.push_back(t);
  return 0;
}

// truth_confidence and iou (empty without a ground-truth box for the frame) are diagnostics of
// the run, never input to the tracker: the model's confidence in the ground-truth box on the
// frame, taken before update() (Tracker::confidenceAt, the model the search used), and the IoU
// of the reported box. A frame where truth_confidence is below the confidence of the box the
// tracker chose is lost to the model, not to the search.
const char* kLogHeader =
    "frame,status,confidence,occlusion_ratio,search_case,best_candidate_confidence,"
    "candidates,ms_total,recovery_search,mirrored,truth_confidence,iou,translation_psr,"
    "translation_response,filter_psr\n";

void writeLogLine(std::ostream& log, int f, sht::TrackResult& r, double truth_confidence,
                  const cv::Rect2d* truth, const cv::Rect2d& reported) {
  log << f + 1 << "," << sht::toString(r.status) << "," << r.confidence << ","
      << r.occlusion_ratio << "," << sht::toString(r.search_case) << ","
      << r.best_candidate_confidence << "," << r.candidates.size() << ","
      << r.timings_ms["total"] << "," << (r.recovery_search ? 1 : 0) << ","
      << (r.mirrored ? 1 : 0) << ",";
  if (std::isfinite(truth_confidence)) log << truth_confidence;
  log << ",";
  if (truth) log << sht::iou(*truth, reported);
  log << "," << r.translation_psr << "," << r.translation_response << "," << r.filter_psr << "\n";
}

// Adds an updated frame's stage times (wall and CPU) to the totals.
void addTimes(sht::TrackResult& r, Totals* t) {
  for (const char* s : sht::kStageNames) {
    auto it = r.timings_ms.find(s);
    if (it != r.timings_ms.end()) t->stage_sum[s] += it->second;
    auto ic = r.cpu_timings_ms.find(s);
    if (ic != r.cpu_timings_ms.end()) t->cpu_stage_sum[s] += ic->second;
  }
  for (const char* s : sht::kSaliencySteps) {
    auto it = r.timings_ms.find(s);
    if (it != r.timings_ms.end()) t->stage_sum[s] += it->second;
  }
  t->total_ms += r.timings_ms["total"];
  t->total_cpu_ms += r.cpu_timings_ms["total"];
  ++t->timed;
}

// The frame as 8-bit BGR or grey, as the overlay drawers take it.
cv::Mat eightBitBgr(const cv::Mat& frame) {
  cv::Mat canvas;
  if (frame.channels() == 4) cv::cvtColor(frame, canvas, cv::COLOR_BGRA2BGR);
  else canvas = frame;
  if (canvas.depth() != CV_8U) canvas.convertTo(canvas, CV_8U, 1.0 / 257.0);
  return canvas;
}

// The frame with one target's overlay (sht_track's video).
cv::Mat annotated(const cv::Mat& frame, const sht::TrackResult& r, const cv::Rect2d* truth) {
  return sht_tracker::drawOverlay(eightBitBgr(frame), r, true, truth);
}

void showProgress(const std::string& name, int f, int total) {
  if (f % 10 != 0 && f + 1 != total) return;
  const int width = 30;
  const int done = total > 0 ? std::min(width, (f + 1) * width / total) : 0;
  std::cerr << "\r" << name << " [" << std::string(size_t(done), '#')
            << std::string(size_t(width - done), ' ') << "] " << f + 1 << "/" << total
            << std::flush;
}

// A target's ground truth on frame f: the given box (input convention) and 0-based, for the log
// and the overlay only. usable: a box (OTB marks frames without the target by NaN or 0 sizes).
struct FrameTruth {
  const cv::Rect2d* given = nullptr;
  cv::Rect2d zero_based;
  bool usable = false;
};
FrameTruth truthAt(const TargetInput& t, int f, double offset) {
  FrameTruth out;
  if (size_t(f) >= t.truth.size()) return out;
  out.given = &t.truth[size_t(f)];
  const cv::Rect2d& g = *out.given;
  out.zero_based = cv::Rect2d(g.x - offset, g.y - offset, g.width, g.height);
  out.usable = std::isfinite(g.x) && g.width > 0.0 && g.height > 0.0;
  return out;
}

// Opens one log per target; false (said on stderr) when one cannot be written.
bool openLogs(const Options& o, const Input& in, std::vector<std::ofstream>* logs) {
  logs->resize(in.targets.size());
  if (o.log_path.empty()) return true;
  for (size_t k = 0; k < in.targets.size(); ++k) {
    const std::string path = targetPath(o.log_path, in.targets[k].id, in.targets.size() > 1);
    (*logs)[k].open(path);
    if (!(*logs)[k]) {
      std::cerr << "sht_track: cannot write '" << path << "'\n";
      return false;
    }
    (*logs)[k] << kLogHeader;
  }
  return true;
}

// Adds target k's answer on frame f (not the init frame) to its totals.
void recordUpdate(const Options& o, int f, const std::string& name, sht::TrackResult& r,
                  double offset, Totals* t) {
  if (!r.ok) {
    ++t->rejected;
    if (!o.quiet) {
      std::cerr << "\nsht_track: " << name << " frame " << f + 1 << ": " << r.error << "\n";
    }
  }
  const bool has_box = r.ok || r.status != sht::TrackStatus::kNoTarget;
  const cv::Rect2d b = has_box ? r.box : cv::Rect2d(0, 0, 0, 0);
  t->track.emplace_back(b.x + offset, b.y + offset, b.width, b.height);
  if (r.ok) addTimes(r, t);
}

// Writes the frame with the overlay into the video (opened on the first frame): one target's
// with its ground truth, or every target's with its id (no ground truth: it would hide them).
void writeVideoFrame(const cv::Mat& frame, const std::vector<sht::TrackResult>& results,
                     const std::vector<TargetInput>& targets, const FrameTruth& truth_of_first,
                     cv::VideoWriter* writer, std::string* video_out) {
  if (video_out->empty() || frame.empty()) return;
  cv::Mat canvas;
  if (results.size() == 1) {
    const FrameTruth& t = truth_of_first;
    canvas = annotated(frame, results[0], t.given ? &t.zero_based : nullptr);
  } else {
    std::vector<sht_tracker::OverlayTarget> drawn;
    for (size_t k = 0; k < results.size(); ++k) {
      const sht::TrackResult& r = results[k];
      drawn.push_back({targets[k].id, r, r.ok || r.status != sht::TrackStatus::kNoTarget});
    }
    canvas = sht_tracker::drawTargetsOverlay(eightBitBgr(frame), drawn, targets[0].id);
  }
  if (!writer->isOpened()) {
    writer->open(*video_out, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, canvas.size());
    if (!writer->isOpened()) {
      std::cerr << "sht_track: cannot write video '" << *video_out << "'\n";
      video_out->clear();
      return;
    }
  }
  writer->write(canvas);
}

// Tracks every frame of `in` with all its targets, writing the logs and the video as it goes;
// 0 or the exit code.
int trackFrames(const Options& o, const sht::Params& params, Input* in, std::vector<Totals>* totals,
                FrameTotals* frame_totals) {
  std::vector<std::ofstream> logs;
  if (!openLogs(o, *in, &logs)) return 1;
  const size_t n = in->targets.size();
  totals->assign(n, Totals());
  sht::MultiTracker multi(params);
  cv::VideoWriter writer;
  std::string video_out = o.video_out;
  const int total = in->total();
  const double offset = in->offset;
  for (int f = 0;; ++f) {
    cv::Mat frame;
    if (!in->read(f, &frame)) break;
    std::vector<FrameTruth> truths(n);
    std::vector<double> truth_confidence(n, std::numeric_limits<double>::quiet_NaN());
    for (size_t k = 0; k < n; ++k) {
      const TargetInput& target = in->targets[k];
      truths[k] = truthAt(target, f, offset);
      const sht::Tracker* tracker = multi.target(target.id);
      if (logs[k].is_open() && truths[k].usable && f > 0 && tracker && tracker->tracking()) {
        truth_confidence[k] = tracker->confidenceAt(frame, truths[k].zero_based);
      }
    }
    std::vector<sht::TrackResult> results(n);
    if (f == 0) {
      for (size_t k = 0; k < n; ++k) {
        const cv::Rect2d& b = in->targets[k].init_box;
        results[k] = multi.init(in->targets[k].id, frame,
                                cv::Rect2d(b.x - offset, b.y - offset, b.width, b.height));
        if (!results[k].ok) {
          std::cerr << "sht_track: " << in->targets[k].name << " init failed: "
                    << results[k].error << "\n";
          return 1;
        }
        (*totals)[k].track.push_back(b);  // frame 0 reports the init box itself
      }
    } else {
      sht::MultiTrackResult m = multi.update(frame);
      for (size_t k = 0; k < n; ++k) {
        results[k] = *m.find(in->targets[k].id);
        recordUpdate(o, f, in->targets[k].name, results[k], offset, &(*totals)[k]);
      }
      frame_totals->wall_ms += m.shared_timings_ms["total"];
      frame_totals->cpu_ms += m.shared_cpu_timings_ms["total"];
      frame_totals->frame_cpu_ms += m.shared_cpu_timings_ms["frame"];
      frame_totals->maps_cpu_ms += m.shared_cpu_timings_ms["saliency_maps"];
      ++frame_totals->timed;
    }
    for (size_t k = 0; k < n; ++k) {
      Totals& t = (*totals)[k];
      t.status_counts[static_cast<int>(results[k].status)]++;
      if (logs[k].is_open()) {
        writeLogLine(logs[k], f, results[k], truth_confidence[k],
                     truths[k].usable ? truths[k].given : nullptr, t.track.back());
      }
    }
    writeVideoFrame(frame, results, in->targets, truths[0], &writer, &video_out);
    if (!o.quiet) showProgress(in->name, f, total);
  }
  if (!o.quiet) std::cerr << "\n";
  return 0;
}

// The last stdout line: scores against the ground truth (nan without), then the mean times.
std::string summaryLine(const Totals& t, const std::vector<cv::Rect2d>& truth) {
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(4);
  line << "frames=" << t.track.size();
  if (!truth.empty()) {
    const sht::Scores s = sht::scoreTrack(t.track, truth);
    line << " miou=" << s.mean_iou << " auc=" << s.auc << " prec20=" << s.precision20
         << " center_error=" << s.mean_centre_error << " iou_true_size=" << s.iou_true_size
         << " size_ratio=" << s.size_ratio;
  } else {
    line << " miou=nan auc=nan prec20=nan center_error=nan iou_true_size=nan size_ratio=nan";
  }
  const double n = t.timed > 0 ? t.timed : 1;
  auto mean = [&](const std::map<std::string, double>& sums, const char* s) {
    auto it = sums.find(s);
    return (it != sums.end() ? it->second : 0.0) / n;
  };
  line << " ms_per_frame=" << t.total_ms / n;
  for (const char* s : sht::kStageNames) line << " ms_" << s << "=" << mean(t.stage_sum, s);
  for (const char* s : sht::kSaliencySteps) line << " ms_" << s << "=" << mean(t.stage_sum, s);
  line << " cpu_ms_per_frame=" << t.total_cpu_ms / n;
  for (const char* s : sht::kStageNames) line << " cpu_ms_" << s << "=" << mean(t.cpu_stage_sum, s);
  return line.str();
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parseArgs(argc, argv);
  sht::Params params;
  if (!loadParams(opt, &params)) return 2;
  // One thread for OpenCV: small images lose more to the pool's start-up than they gain, and a
  // robot's other nodes need the cores.
  cv::setNumThreads(0);

  Input in;
  if (const int code = openInput(opt, &in)) return code;
  std::vector<Totals> totals;
  FrameTotals frame_totals;
  if (const int code = trackFrames(opt, params, &in, &totals, &frame_totals)) return code;
  if (totals.empty() || totals[0].track.empty()) {
    std::cerr << "sht_track: no frames read\n";
    return 1;
  }
  const bool several = totals.size() > 1;
  double miou_sum = 0.0, auc_sum = 0.0;
  for (size_t k = 0; k < totals.size(); ++k) {
    const TargetInput& target = in.targets[k];
    const std::string path = targetPath(opt.output_path, target.id, several);
    if (!sht::writeBoxes(path, totals[k].track)) {
      std::cerr << "sht_track: cannot write '" << path << "'\n";
      return 1;
    }
    const Totals& t = totals[k];
    if (!opt.quiet) {
      std::cout << (several ? target.name + " " : std::string()) << "status counts: tracking="
                << t.status_counts[1] << " low_confidence=" << t.status_counts[2]
                << " lost=" << t.status_counts[3] << " rejected_frames=" << t.rejected << "\n";
    }
    if (several) {
      std::cout << "target=" << target.id << " name=" << target.name << " "
                << summaryLine(t, target.truth) << "\n";
      if (!target.truth.empty()) {
        const sht::Scores sc = sht::scoreTrack(t.track, target.truth);
        miou_sum += sc.mean_iou;
        auc_sum += sc.auc;
      }
    }
  }
  if (!several) {
    std::cout << summaryLine(totals[0], in.targets[0].truth) << std::endl;
    return 0;
  }
  const double n = frame_totals.timed > 0 ? frame_totals.timed : 1;
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(4);
  line << "targets=" << totals.size() << " frames=" << totals[0].track.size()
       << " miou=" << miou_sum / totals.size() << " auc=" << auc_sum / totals.size()
       << " ms_per_frame=" << frame_totals.wall_ms / n
       << " cpu_ms_per_frame=" << frame_totals.cpu_ms / n
       << " cpu_ms_frame=" << frame_totals.frame_cpu_ms / n
       << " cpu_ms_saliency_maps=" << frame_totals.maps_cpu_ms / n;
  std::cout << line.str() << std::endl;
  return 0;
}
