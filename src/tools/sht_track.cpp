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

bool parseBox(const std::string& text, cv::Rect2d* box) {
  const std::vector<cv::Rect2d> boxes = sht::parseGroundTruth(text);
  if (boxes.size() != 1 || !std::isfinite(boxes[0].x)) return false;
  *box = boxes[0];
  return true;
}

void drawResult(cv::Mat* frame, const sht::TrackResult& r, const cv::Rect2d* truth) {
  if (truth && std::isfinite(truth->x)) {
    cv::rectangle(*frame, cv::Rect(cv::Point(int(truth->x), int(truth->y)),
                                   cv::Size(int(truth->width), int(truth->height))),
                  cv::Scalar(0, 255, 0), 1);
  }
  for (const sht::AffineState& c : r.candidates) {
    cv::circle(*frame, cv::Point(int(c.cx), int(c.cy)), 3, cv::Scalar(255, 0, 255), -1);
  }
  std::vector<cv::Point> poly;
  for (const cv::Point2d& p : r.corners) poly.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
  const cv::Scalar colour = r.status == sht::TrackStatus::kTracking ? cv::Scalar(0, 0, 255)
                            : r.status == sht::TrackStatus::kLowConfidence ? cv::Scalar(0, 200, 255)
                                                                          : cv::Scalar(128, 128, 128);
  cv::polylines(*frame, poly, true, colour, 2);
  char text[160];
  std::snprintf(text, sizeof(text), "%s conf %.2f %s", sht::toString(r.status), r.confidence,
                sht::toString(r.search_case));
  cv::putText(*frame, text, cv::Point(5, 15), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3);
  cv::putText(*frame, text, cv::Point(5, 15), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1);
}

}  // namespace

int main(int argc, char** argv) {
  std::string sequence_dir, groundtruth_path, video_path, init_text, output_path, params_path,
      video_out, log_path;
  std::vector<std::string> assignments;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](std::string* out) {
      if (i + 1 >= argc) {
        std::cerr << "sht_track: " << a << " needs a value\n" << kUsage;
        std::exit(2);
      }
      *out = argv[++i];
    };
    if (a == "--sequence") next(&sequence_dir);
    else if (a == "--groundtruth") next(&groundtruth_path);
    else if (a == "--video") next(&video_path);
    else if (a == "--init") next(&init_text);
    else if (a == "--output") next(&output_path);
    else if (a == "--params") next(&params_path);
    else if (a == "--video-out") next(&video_out);
    else if (a == "--log") next(&log_path);
    else if (a == "--set") {
      std::string s;
      next(&s);
      assignments.push_back(s);
    } else if (a == "--quiet") quiet = true;
    else if (a == "--list-params") {
      const sht::Params defaults;
      for (const sht::ParamInfo& info : sht::paramTable()) {
        std::cout << info.name << " = " << defaults.get(info.name) << "  [" << info.min_value
                  << ", " << info.max_value << "]  " << info.stage << ": " << info.description
                  << (info.needs_reinit ? " (applies at init)" : "") << "\n";
      }
      return 0;
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else {
      std::cerr << "sht_track: unknown argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  if ((sequence_dir.empty() == video_path.empty()) || output_path.empty()) {
    std::cerr << "sht_track: give exactly one of --sequence or --video, and --output\n" << kUsage;
    return 2;
  }

  sht::Params params;
  std::string error;
  if (!params_path.empty() && !sht::loadParamsYaml(params_path, &params, &error)) {
    std::cerr << "sht_track: " << error << "\n";
    return 2;
  }
  for (const std::string& s : assignments) {
    if (!sht::applyAssignment(s, &params, &error)) {
      std::cerr << "sht_track: --set " << error << "\n";
      return 2;
    }
  }
  const std::vector<std::string> problems = params.validate();
  if (!problems.empty()) {
    for (const std::string& p : problems) std::cerr << "sht_track: parameter " << p << "\n";
    return 2;
  }
  // One thread for OpenCV: small images lose more to the pool's start-up than they gain
  // (PLATFORM.md, pitfall 7), and a robot's other nodes need the cores.
  cv::setNumThreads(0);

  // ---- input ----
  std::vector<std::string> frames;
  std::vector<cv::Rect2d> truth;  // in the input convention
  double offset = 0.0;            // input convention minus 0-based
  cv::VideoCapture capture;
  cv::Rect2d init_box;
  std::string name;
  if (!sequence_dir.empty()) {
    std::vector<sht::Sequence> seqs;
    if (!sht::loadSequences(sequence_dir, groundtruth_path, &seqs, &error)) {
      std::cerr << "sht_track: " << error << "\n";
      return 1;
    }
    const sht::Sequence& seq = seqs.front();
    name = seq.name;
    frames = seq.frames;
    truth = seq.groundtruth;
    offset = 1.0;
    if (!init_text.empty()) {
      if (!parseBox(init_text, &init_box)) {
        std::cerr << "sht_track: --init '" << init_text << "' is not x,y,w,h\n";
        return 2;
      }
    } else if (!truth.empty()) {
      init_box = truth.front();
    } else {
      std::cerr << "sht_track: no ground truth in " << sequence_dir << "; give --init x,y,w,h\n";
      return 2;
    }
    if (seqs.size() > 1 && !quiet) {
      std::cerr << "sht_track: " << seqs.size() << " targets; tracking " << seq.name << "\n";
    }
  } else {
    if (!capture.open(video_path)) {
      std::cerr << "sht_track: cannot open video '" << video_path << "'\n";
      return 1;
    }
    if (!parseBox(init_text, &init_box)) {
      std::cerr << "sht_track: --video needs --init x,y,w,h\n";
      return 2;
    }
    if (!groundtruth_path.empty() && !sht::readGroundTruth(groundtruth_path, &truth, &error)) {
      std::cerr << "sht_track: " << error << "\n";
      return 1;
    }
    name = video_path;
  }

  sht::Tracker tracker(params);
  std::vector<cv::Rect2d> track;
  std::map<std::string, double> stage_sum, cpu_stage_sum;
  double total_ms = 0.0, total_cpu_ms = 0.0;
  int timed = 0;
  cv::VideoWriter writer;
  const int total = frames.empty() ? int(capture.get(cv::CAP_PROP_FRAME_COUNT)) : int(frames.size());
  int status_counts[4] = {0, 0, 0, 0};
  int rejected = 0;

  std::ofstream log;
  if (!log_path.empty()) {
    log.open(log_path);
    if (!log) {
      std::cerr << "sht_track: cannot write '" << log_path << "'\n";
      return 1;
    }
    // truth_confidence and iou (empty without a ground-truth box for the frame) are diagnostics
    // of the run, never input to the tracker: the model's confidence in the ground-truth box on
    // the frame, taken before update() (Tracker::confidenceAt, the model the search used), and
    // the IoU of the reported box. A frame where truth_confidence is below the confidence of the
    // box the tracker chose is lost to the model, not to the search.
    log << "frame,status,confidence,occlusion_ratio,search_case,best_candidate_confidence,"
           "candidates,ms_total,recovery_search,mirrored,truth_confidence,iou,translation_psr,"
           "translation_response\n";
  }
  for (int f = 0;; ++f) {
    cv::Mat frame;
    if (!frames.empty()) {
      if (f >= int(frames.size())) break;
      frame = cv::imread(frames[size_t(f)], cv::IMREAD_UNCHANGED);
    } else if (!capture.read(frame)) {
      break;
    }
    // The ground truth of this frame, 0-based, when there is one: for the log and the overlay
    // only. has_truth: a usable box (OTB marks frames without the target by NaN or 0 sizes).
    const bool in_truth = size_t(f) < truth.size();
    const cv::Rect2d truth0 =
        in_truth ? cv::Rect2d(truth[size_t(f)].x - offset, truth[size_t(f)].y - offset,
                              truth[size_t(f)].width, truth[size_t(f)].height)
                 : cv::Rect2d();
    const bool has_truth = in_truth && std::isfinite(truth0.x) && truth0.width > 0.0 &&
                           truth0.height > 0.0;
    double truth_confidence = std::numeric_limits<double>::quiet_NaN();
    if (log.is_open() && has_truth && f > 0 && tracker.tracking()) {
      truth_confidence = tracker.confidenceAt(frame, truth0);
    }
    sht::TrackResult r;
    if (f == 0) {
      const cv::Rect2d b0(init_box.x - offset, init_box.y - offset, init_box.width, init_box.height);
      r = tracker.init(frame, b0);
      if (!r.ok) {
        std::cerr << "sht_track: init failed: " << r.error << "\n";
        return 1;
      }
      track.push_back(init_box);  // frame 0 reports the init box itself
    } else {
      r = tracker.update(frame);
      if (!r.ok) {
        ++rejected;
        if (!quiet) std::cerr << "\nsht_track: frame " << f + 1 << ": " << r.error << "\n";
      }
      const cv::Rect2d b = r.ok || r.status != sht::TrackStatus::kNoTarget
                               ? r.box
                               : cv::Rect2d(0, 0, 0, 0);
      track.emplace_back(b.x + offset, b.y + offset, b.width, b.height);
      if (r.ok) {
        for (const char* s : sht::kStageNames) {
          auto it = r.timings_ms.find(s);
          if (it != r.timings_ms.end()) stage_sum[s] += it->second;
          auto ic = r.cpu_timings_ms.find(s);
          if (ic != r.cpu_timings_ms.end()) cpu_stage_sum[s] += ic->second;
        }
        for (const char* s : sht::kSaliencySteps) {
          auto it = r.timings_ms.find(s);
          if (it != r.timings_ms.end()) stage_sum[s] += it->second;
        }
        total_ms += r.timings_ms["total"];
        total_cpu_ms += r.cpu_timings_ms["total"];
        ++timed;
      }
    }
    status_counts[static_cast<int>(r.status)]++;
    if (log.is_open()) {
      log << f + 1 << "," << sht::toString(r.status) << "," << r.confidence << ","
          << r.occlusion_ratio << "," << sht::toString(r.search_case) << ","
          << r.best_candidate_confidence << "," << r.candidates.size() << ","
          << r.timings_ms["total"] << "," << (r.recovery_search ? 1 : 0) << ","
          << (r.mirrored ? 1 : 0) << ",";
      if (std::isfinite(truth_confidence)) log << truth_confidence;
      log << ",";
      if (has_truth) log << sht::iou(truth[size_t(f)], track.back());
      log << "," << r.translation_psr << "," << r.translation_response << "\n";
    }
    if (!video_out.empty() && !frame.empty()) {
      cv::Mat canvas;
      if (frame.channels() == 1) cv::cvtColor(frame, canvas, cv::COLOR_GRAY2BGR);
      else if (frame.channels() == 4) cv::cvtColor(frame, canvas, cv::COLOR_BGRA2BGR);
      else canvas = frame.clone();
      if (canvas.depth() != CV_8U) canvas.convertTo(canvas, CV_8U, 1.0 / 257.0);
      drawResult(&canvas, r, in_truth ? &truth0 : nullptr);
      if (!writer.isOpened()) {
        writer.open(video_out, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, canvas.size());
        if (!writer.isOpened()) {
          std::cerr << "sht_track: cannot write video '" << video_out << "'\n";
          video_out.clear();
        }
      }
      if (writer.isOpened()) writer.write(canvas);
    }
    if (!quiet && (f % 10 == 0 || f + 1 == total)) {
      const int width = 30;
      const int done = total > 0 ? std::min(width, (f + 1) * width / total) : 0;
      std::cerr << "\r" << name << " [" << std::string(size_t(done), '#')
                << std::string(size_t(width - done), ' ') << "] " << f + 1 << "/" << total
                << std::flush;
    }
  }
  if (!quiet) std::cerr << "\n";
  if (track.empty()) {
    std::cerr << "sht_track: no frames read\n";
    return 1;
  }
  if (!sht::writeBoxes(output_path, track)) {
    std::cerr << "sht_track: cannot write '" << output_path << "'\n";
    return 1;
  }

  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(4);
  line << "frames=" << track.size();
  if (!truth.empty()) {
    const sht::Scores s = sht::scoreTrack(track, truth);
    line << " miou=" << s.mean_iou << " auc=" << s.auc << " prec20=" << s.precision20
         << " center_error=" << s.mean_centre_error << " iou_true_size=" << s.iou_true_size
         << " size_ratio=" << s.size_ratio;
  } else {
    line << " miou=nan auc=nan prec20=nan center_error=nan iou_true_size=nan size_ratio=nan";
  }
  const double n = timed > 0 ? timed : 1;
  line << " ms_per_frame=" << total_ms / n;
  for (const char* s : sht::kStageNames) line << " ms_" << s << "=" << stage_sum[s] / n;
  for (const char* s : sht::kSaliencySteps) line << " ms_" << s << "=" << stage_sum[s] / n;
  line << " cpu_ms_per_frame=" << total_cpu_ms / n;
  for (const char* s : sht::kStageNames) line << " cpu_ms_" << s << "=" << cpu_stage_sum[s] / n;
  if (!quiet) {
    std::cout << "status counts: tracking=" << status_counts[1]
              << " low_confidence=" << status_counts[2] << " lost=" << status_counts[3]
              << " rejected_frames=" << rejected << "\n";
  }
  std::cout << line.str() << std::endl;
  return 0;
}
