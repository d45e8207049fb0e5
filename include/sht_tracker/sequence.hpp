// OTB-format sequences (img/NNNN.jpg + groundtruth_rect*.txt) for the command-line tools.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sht {

/// Parses ground-truth text: one box a line, "x,y,w,h" separated by commas, tabs or spaces,
/// CRLF or LF, a missing final newline accepted. Unparsable lines give a NaN box (kept, so line
/// numbers stay frame numbers). Boxes are returned as written (OTB: 1-based top-left).
std::vector<cv::Rect2d> parseGroundTruth(const std::string& text);
/// Reads and parses a ground-truth file; false and *error when it cannot be read.
bool readGroundTruth(const std::string& path, std::vector<cv::Rect2d>* boxes, std::string* error);

/// One OTB sequence folder.
struct Sequence {
  std::string name;                     ///< folder name (plus ".1"/".2" for multi-target)
  std::vector<std::string> frames;      ///< image paths in order
  std::vector<cv::Rect2d> groundtruth;  ///< as written (1-based); may be empty
};

/// Lists the frames of DIR/img (sorted by name) and the ground-truth files: DIR/groundtruth_rect.txt,
/// or one sequence per DIR/groundtruth_rect.N.txt (Jogging's two targets). `groundtruth` (if not
/// empty) overrides the file. False and *error when no frames are found.
bool loadSequences(const std::string& dir, const std::string& groundtruth,
                   std::vector<Sequence>* sequences, std::string* error);

/// Writes "x,y,w,h" lines.
bool writeBoxes(const std::string& path, const std::vector<cv::Rect2d>& boxes);

}  // namespace sht
