#include "sequence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace sht {
namespace fs = std::filesystem;

std::vector<cv::Rect2d> parseGroundTruth(const std::string& text) {
  std::vector<cv::Rect2d> boxes;
  std::istringstream in(text);
  std::string line;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  size_t pending_blank = 0;  // blank lines seen since the last box: kept only if a box follows
  while (std::getline(in, line)) {
    for (char& c : line) {
      if (c == ',' || c == '\t' || c == '\r' || c == ';') c = ' ';
    }
    if (line.find_first_not_of(' ') == std::string::npos) {
      ++pending_blank;
      continue;
    }
    // A blank line between boxes is a frame without a box; trailing blank lines are not frames.
    boxes.insert(boxes.end(), pending_blank, cv::Rect2d(nan, nan, nan, nan));
    pending_blank = 0;
    std::istringstream fields(line);
    double v[4];
    bool ok = true;
    for (double& x : v) {
      std::string tok;
      if (!(fields >> tok)) {
        ok = false;
        break;
      }
      char* end = nullptr;
      x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0') ok = false;
    }
    boxes.push_back(ok ? cv::Rect2d(v[0], v[1], v[2], v[3]) : cv::Rect2d(nan, nan, nan, nan));
  }
  return boxes;
}

bool readGroundTruth(const std::string& path, std::vector<cv::Rect2d>* boxes, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = "cannot read ground truth '" + path + "'";
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  *boxes = parseGroundTruth(ss.str());
  return true;
}

bool loadSequences(const std::string& dir, const std::string& groundtruth,
                   std::vector<Sequence>* sequences, std::string* error) {
  sequences->clear();
  fs::path root(dir);
  fs::path img = root / "img";
  if (!fs::is_directory(img)) img = root;
  std::vector<std::string> frames;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(img, ec)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp") {
      frames.push_back(entry.path().string());
    }
  }
  if (ec || frames.empty()) {
    if (error) *error = "no frames (jpg/png/bmp) found in '" + img.string() + "'";
    return false;
  }
  std::sort(frames.begin(), frames.end());
  std::string name = root.filename().string();
  if (name.empty()) name = root.parent_path().filename().string();

  std::vector<std::pair<std::string, std::string>> gt_files;  // (suffix, path)
  if (!groundtruth.empty()) {
    gt_files.emplace_back("", groundtruth);
  } else if (fs::exists(root / "groundtruth_rect.txt")) {
    gt_files.emplace_back("", (root / "groundtruth_rect.txt").string());
  } else {
    for (int k = 1; k < 10; ++k) {
      const fs::path p = root / ("groundtruth_rect." + std::to_string(k) + ".txt");
      if (fs::exists(p)) gt_files.emplace_back("-" + std::to_string(k), p.string());  // OTB: Jogging-1
    }
  }
  if (gt_files.empty()) {
    Sequence s;
    s.name = name;
    s.frames = frames;
    sequences->push_back(s);
    return true;
  }
  for (const auto& gf : gt_files) {
    Sequence s;
    s.name = name + gf.first;
    s.frames = frames;
    if (!readGroundTruth(gf.second, &s.groundtruth, error)) return false;
    sequences->push_back(s);
  }
  return true;
}

bool writeBoxes(const std::string& path, const std::vector<cv::Rect2d>& boxes) {
  std::ofstream out(path);
  if (!out) return false;
  out.setf(std::ios::fixed);
  out.precision(2);
  for (const cv::Rect2d& b : boxes) out << b.x << "," << b.y << "," << b.width << "," << b.height << "\n";
  return static_cast<bool>(out);
}

}  // namespace sht
