// sht_score: scores a track against ground truth with the same code and the same output keys as
// sht_track (metrics.hpp), for tracks recorded from the nodelet (scripts/demo.sh).
//
//   sht_score --track FILE --groundtruth FILE
//   sht_score --track-csv FILE --groundtruth FILE [--write-track FILE]
//
// --track: one x,y,w,h line a frame, in the ground truth's convention (OTB: 1-based).
// --track-csv: the nodelet's ~track messages as `rostopic echo -p --nostr --noarr` prints them
// (e.g. `rostopic echo -b tracks.bag -p --nostr --noarr /sht_tracker/track`): a frame per header
// stamp, in the order of their first message, with the box of its last message (a stamped init
// can answer a frame twice); 0,0,0,0 without a target. The messages' boxes are 0-based pixels
// and are moved by +1 into OTB's 1-based convention; --write-track writes them as a track file.
// Prints "frames=N miou=.. auc=.. prec20=.. center_error=.. iou_true_size=.. size_ratio=.." on
// one line (metrics.hpp says what the last two mean).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "metrics.hpp"
#include "sequence.hpp"

namespace {

const char* kUsage =
    "usage: sht_score --track FILE --groundtruth FILE\n"
    "       sht_score --track-csv FILE --groundtruth FILE [--write-track FILE]\n";

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
  return fields;
}

// The track of a `rostopic echo -p` CSV of TrackedObject messages (see the file comment).
bool readTrackCsv(const std::string& path, std::vector<cv::Rect2d>* track, std::string* error) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) {
    *error = "cannot read '" + path + "'";
    return false;
  }
  const std::vector<std::string> header = splitCsv(line);
  const char* names[] = {"field.header.stamp", "field.status",    "field.box.x",
                         "field.box.y",        "field.box.width", "field.box.height"};
  size_t column[6];
  for (int k = 0; k < 6; ++k) {
    column[k] = size_t(std::find(header.begin(), header.end(), names[k]) - header.begin());
    if (column[k] == header.size()) {
      *error = "'" + path + "' has no column " + names[k] + " (rostopic echo -p of ~track?)";
      return false;
    }
  }
  std::map<std::string, size_t> frame_of_stamp;
  track->clear();
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() != header.size()) {
      *error = path + ":" + std::to_string(row) + ": " + std::to_string(f.size()) +
               " fields, the header has " + std::to_string(header.size());
      return false;
    }
    cv::Rect2d box(0, 0, 0, 0);
    try {
      if (std::stoi(f[column[1]]) != 0) {  // STATUS_NO_TARGET: no box
        box = cv::Rect2d(std::stod(f[column[2]]) + 1.0, std::stod(f[column[3]]) + 1.0,
                         std::stod(f[column[4]]), std::stod(f[column[5]]));
      }
    } catch (const std::exception&) {
      *error = path + ":" + std::to_string(row) + ": a status or box field is not a number";
      return false;
    }
    auto it = frame_of_stamp.emplace(f[column[0]], track->size()).first;
    if (it->second == track->size()) track->push_back(box);
    else (*track)[it->second] = box;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string track_path, csv_path, truth_path, write_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string* value = a == "--track"         ? &track_path
                         : a == "--track-csv"   ? &csv_path
                         : a == "--groundtruth" ? &truth_path
                         : a == "--write-track" ? &write_path
                                                : nullptr;
    if (!value || i + 1 >= argc) {
      std::cerr << kUsage;
      return 2;
    }
    *value = argv[++i];
  }
  if (track_path.empty() == csv_path.empty() || truth_path.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  std::vector<cv::Rect2d> track, truth;
  std::string error;
  const bool read = csv_path.empty() ? sht::readGroundTruth(track_path, &track, &error)
                                     : readTrackCsv(csv_path, &track, &error);
  if (!read || !sht::readGroundTruth(truth_path, &truth, &error)) {
    std::cerr << "sht_score: " << error << "\n";
    return 1;
  }
  if (!write_path.empty() && !sht::writeBoxes(write_path, track)) {
    std::cerr << "sht_score: cannot write '" << write_path << "'\n";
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
