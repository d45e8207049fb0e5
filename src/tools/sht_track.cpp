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
#include "sht_tracker/tracker.hpp"

namespace {

const char* kUsage =
    "usage: sht_track --sequence DIR [--groundtruth FILE] --output FILE [--params FILE.yaml]\n"
    "                 [--set name=value ...] [--video-out FILE.avi] [--log FILE.csv] [--quiet]\n"
    "       sht_track --video FILE --init x,y,w,h --output FILE [same options]\n"
    "Stage switches: --set use_global_search=false (NSGS), use_superpixel_matching=false (NSM),\n"
    "use_refinement=false (NLRS). --list-params prints every parameter with its range.\n";

struct Options {
  std::string sequence_dir, groundtruth_path, video_path, init_text, output_path, params_path,
      video_out, log_path;
  std::vector<std::string> assignments;
  bool quiet = false;
};

/// The frames to track: a sequence's files or a video, with the ground truth if any.
struct Input {
  std::vector<std::string> frames;  // empty: read `capture`
  cv::VideoCapture capture;
  std::vector<cv::Rect2d> truth;  // in the input convention
  double offset = 0.0;            // input convention minus 0-based
  cv::Rect2d init_box;            // in the input convention
  std::string name;
  int total() { return frames.empty() ? int(capture.get(cv::CAP_PROP_FRAME_COUNT)) : int(frames.size()); }
  bool read(int f, cv::Mat* frame) {
    if (frames.empty()) return capture.read(*frame);
    if (f >= int(frames.size())) return false;
    *frame = cv::imread(frames[size_t(f)], cv::IMREAD_UNCHANGED);
    return true;
  }
};

/// What the run adds up over the frames, for the summary line.
struct Totals {
  std::vector<cv::Rect2d> track;  // in the input convention, one per frame
  std::map<std::string, double> stage_sum, cpu_stage_sum;
  double total_ms = 0.0, total_cpu_ms = 0.0;
  int timed = 0;
  int status_counts[4] = {0, 0, 0, 0};
  int rejected = 0;
};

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
    in->truth = seq.groundtruth;
    in->offset = 1.0;
    if (!o.init_text.empty()) {
      if (!parseBox(o.init_text, &in->init_box)) {
        std::cerr << "sht_track: --init '" << o.init_text << "' is not x,y,w,h\n";
        return 2;
      }
    } else if (!in->truth.empty()) {
      in->init_box = in->truth.front();
    } else {
      std::cerr << "sht_track: no ground truth in " << o.sequence_dir << "; give --init x,y,w,h\n";
      return 2;
    }
    if (seqs.size() > 1 && !o.quiet) {
      std::cerr << "sht_track: " << seqs.size() << " targets; tracking " << seq.name << "\n";
    }
    return 0;
  }
  if (!in->capture.open(o.video_path)) {
    std::cerr << "sht_track: cannot open video '" << o.video_path << "'\n";
    return 1;
  }
  if (!parseBox(o.init_text, &in->init_box)) {
    std::cerr << "sht_track: --video needs --init x,y,w,h\n";
    return 2;
  }
  if (!o.groundtruth_path.empty() && !sht::readGroundTruth(o.groundtruth_path, &in->truth, &error)) {
    std::cerr << "sht_track: " << error << "\n";
    return 1;
  }
  in->name = o.video_path;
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
    "translation_response\n";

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
  log << "," << r.translation_psr << "," << r.translation_response << "\n";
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

// The frame as 8-bit BGR with the overlay (sht_track's video).
cv::Mat annotated(const cv::Mat& frame, const sht::TrackResult& r, const cv::Rect2d* truth) {
  cv::Mat canvas;
  if (frame.channels() == 4) cv::cvtColor(frame, canvas, cv::COLOR_BGRA2BGR);
  else canvas = frame;
  if (canvas.depth() != CV_8U) canvas.convertTo(canvas, CV_8U, 1.0 / 257.0);
  return sht_tracker::drawOverlay(canvas, r, true, truth);
}

void showProgress(const std::string& name, int f, int total) {
  if (f % 10 != 0 && f + 1 != total) return;
  const int width = 30;
  const int done = total > 0 ? std::min(width, (f + 1) * width / total) : 0;
  std::cerr << "\r" << name << " [" << std::string(size_t(done), '#')
            << std::string(size_t(width - done), ' ') << "] " << f + 1 << "/" << total
            << std::flush;
}

// Tracks every frame of `in`, writing the log and the video as it goes; 0 or the exit code.
int trackFrames(const Options& o, const sht::Params& params, Input* in, Totals* t) {
  std::ofstream log;
  if (!o.log_path.empty()) {
    log.open(o.log_path);
    if (!log) {
      std::cerr << "sht_track: cannot write '" << o.log_path << "'\n";
      return 1;
    }
    log << kLogHeader;
  }
  sht::Tracker tracker(params);
  cv::VideoWriter writer;
  std::string video_out = o.video_out;
  const int total = in->total();
  const double offset = in->offset;
  for (int f = 0;; ++f) {
    cv::Mat frame;
    if (!in->read(f, &frame)) break;
    // The ground truth of this frame, 0-based, when there is one: for the log and the overlay
    // only. has_truth: a usable box (OTB marks frames without the target by NaN or 0 sizes).
    const bool in_truth = size_t(f) < in->truth.size();
    const cv::Rect2d* given = in_truth ? &in->truth[size_t(f)] : nullptr;
    const cv::Rect2d truth0 =
        in_truth ? cv::Rect2d(given->x - offset, given->y - offset, given->width, given->height)
                 : cv::Rect2d();
    const bool has_truth = in_truth && std::isfinite(truth0.x) && truth0.width > 0.0 &&
                           truth0.height > 0.0;
    double truth_confidence = std::numeric_limits<double>::quiet_NaN();
    if (log.is_open() && has_truth && f > 0 && tracker.tracking()) {
      truth_confidence = tracker.confidenceAt(frame, truth0);
    }
    sht::TrackResult r;
    if (f == 0) {
      const cv::Rect2d& b = in->init_box;
      r = tracker.init(frame, cv::Rect2d(b.x - offset, b.y - offset, b.width, b.height));
      if (!r.ok) {
        std::cerr << "sht_track: init failed: " << r.error << "\n";
        return 1;
      }
      t->track.push_back(in->init_box);  // frame 0 reports the init box itself
    } else {
      r = tracker.update(frame);
      if (!r.ok) {
        ++t->rejected;
        if (!o.quiet) std::cerr << "\nsht_track: frame " << f + 1 << ": " << r.error << "\n";
      }
      const cv::Rect2d b = r.ok || r.status != sht::TrackStatus::kNoTarget
                               ? r.box
                               : cv::Rect2d(0, 0, 0, 0);
      t->track.emplace_back(b.x + offset, b.y + offset, b.width, b.height);
      if (r.ok) addTimes(r, t);
    }
    t->status_counts[static_cast<int>(r.status)]++;
    if (log.is_open()) {
      writeLogLine(log, f, r, truth_confidence, has_truth ? given : nullptr, t->track.back());
    }
    if (!video_out.empty() && !frame.empty()) {
      const cv::Mat canvas = annotated(frame, r, in_truth ? &truth0 : nullptr);
      if (!writer.isOpened()) {
        writer.open(video_out, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, canvas.size());
        if (!writer.isOpened()) {
          std::cerr << "sht_track: cannot write video '" << video_out << "'\n";
          video_out.clear();
        }
      }
      if (writer.isOpened()) writer.write(canvas);
    }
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
  Totals totals;
  if (const int code = trackFrames(opt, params, &in, &totals)) return code;
  if (totals.track.empty()) {
    std::cerr << "sht_track: no frames read\n";
    return 1;
  }
  if (!sht::writeBoxes(opt.output_path, totals.track)) {
    std::cerr << "sht_track: cannot write '" << opt.output_path << "'\n";
    return 1;
  }
  if (!opt.quiet) {
    std::cout << "status counts: tracking=" << totals.status_counts[1]
              << " low_confidence=" << totals.status_counts[2]
              << " lost=" << totals.status_counts[3] << " rejected_frames=" << totals.rejected
              << "\n";
  }
  std::cout << summaryLine(totals, in.truth) << std::endl;
  return 0;
}
