// sht_score: scores a track file against ground truth with the same code and the same output
// keys as sht_track (metrics.hpp), for tracks recorded from the nodelet (scripts/demo.sh).
//
//   sht_score --track FILE --groundtruth FILE
//
// Both files hold one x,y,w,h line a frame in the same convention (OTB: 1-based). Prints
// "frames=N miou=.. auc=.. prec20=.. center_error=.. iou_true_size=.. size_ratio=.." on one
// line (metrics.hpp says what the last two mean).
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "metrics.hpp"
#include "sequence.hpp"

int main(int argc, char** argv) {
  std::string track_path, truth_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--track" || a == "--groundtruth") && i + 1 < argc) {
      (a == "--track" ? track_path : truth_path) = argv[++i];
    } else {
      std::cerr << "usage: sht_score --track FILE --groundtruth FILE\n";
      return 2;
    }
  }
  if (track_path.empty() || truth_path.empty()) {
    std::cerr << "usage: sht_score --track FILE --groundtruth FILE\n";
    return 2;
  }
  std::vector<cv::Rect2d> track, truth;
  std::string error;
  if (!sht::readGroundTruth(track_path, &track, &error) ||
      !sht::readGroundTruth(truth_path, &truth, &error)) {
    std::cerr << "sht_score: " << error << "\n";
    return 1;
  }
  if (track.size() != truth.size()) {
    std::cerr << "sht_score: " << track.size() << " track lines but " << truth.size()
              << " ground-truth lines; scoring the first " << std::min(track.size(), truth.size())
              << "\n";
  }
  const sht::Scores s = sht::scoreTrack(track, truth);
  std::printf(
      "frames=%zu miou=%.4f auc=%.4f prec20=%.4f center_error=%.4f iou_true_size=%.4f "
      "size_ratio=%.4f\n",
      track.size(), s.mean_iou, s.auc, s.precision20, s.mean_centre_error, s.iou_true_size,
      s.size_ratio);
  return 0;
}
