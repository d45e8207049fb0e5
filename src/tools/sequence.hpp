// OTB-format sequences (img/NNNN.jpg + groundtruth_rect*.txt) for the command-line tools.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sht {

/// Parses ground-truth text: one box a line, "x,y,w,h" separated by commas, tabs or spaces,
/// CRLF or LF, a missing final newline accepted. Fields after the fourth are ignored. Unparsable
/// lines, and blank lines followed by a box, give a NaN box (kept, so line numbers stay frame
/// numbers); trailing blank lines are dropped. Boxes are returned as written (OTB: 1-based
/// top-left).
std::vector<cv::Rect2d> parseGroundTruth(const std::string& text);
/// Reads and parses a ground-truth file; false and *error when it cannot be read.
bool readGroundTruth(const std::string& path, std::vector<cv::Rect2d>* boxes, std::string* error);

/// One OTB sequence folder.
struct Sequence {
  std::string name;                     ///< folder name (plus "-1"/"-2" for multi-target, as OTB)
  std::vector<std::string> frames;      ///< image paths in order
  std::vector<cv::Rect2d> groundtruth;  ///< as written (1-based); may be empty
};

/// Lists the frames of DIR/img (or DIR itself; jpg/png/bmp sorted by name) and the ground-truth
/// files: DIR/groundtruth_rect.txt, or one sequence per DIR/groundtruth_rect.N.txt, N = 1..9
/// (Jogging's two targets, named Jogging-1 and Jogging-2); a folder with no ground truth gives
/// one sequence without boxes. `groundtruth` (if not empty) overrides the files. False and
/// *error when no frames are found or a ground-truth file cannot be read.
bool loadSequences(const std::string& dir, const std::string& groundtruth,
                   std::vector<Sequence>* sequences, std::string* error);

/// Writes "x,y,w,h" lines.
bool writeBoxes(const std::string& path, const std::vector<cv::Rect2d>& boxes);

}  // namespace sht
