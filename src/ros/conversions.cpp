#include "conversions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <sensor_msgs/image_encodings.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sht_tracker/geometry.hpp"

namespace sht_tracker {
namespace {

namespace enc = sensor_msgs::image_encodings;

// True when both sides are at least 2; else false with the error "WHAT WxH is smaller than the
// minimum 2x2" (the sides as given: integers for a RegionOfInterest).
template <class T>
bool atLeast2x2(T width, T height, const char* what, std::string* error) {
  if (!(width < 2 || height < 2)) return true;
  std::ostringstream os;
  os << what << " " << width << "x" << height << " is smaller than the minimum 2x2";
  *error = os.str();
  return false;
}

// How a supported encoding becomes the core's 8-bit BGR or grey frame.
struct EncodingRule {
  const char* name;
  int cv_type;     // type of the wrapped message data
  int conversion;  // cv::cvtColor code applied after scaling to 8 bits, or -1 for none
};

const EncodingRule kRules[] = {
    {"bgr8", CV_8UC3, -1},
    {"rgb8", CV_8UC3, cv::COLOR_RGB2BGR},
    {"bgra8", CV_8UC4, cv::COLOR_BGRA2BGR},
    {"rgba8", CV_8UC4, cv::COLOR_RGBA2BGR},
    {"mono8", CV_8UC1, -1},
    {"mono16", CV_16UC1, -1},
    {"bgr16", CV_16UC3, -1},
    {"rgb16", CV_16UC3, cv::COLOR_RGB2BGR},
    {"8UC1", CV_8UC1, -1},
    {"8UC3", CV_8UC3, -1},
    {"8UC4", CV_8UC4, cv::COLOR_BGRA2BGR},
    {"16UC1", CV_16UC1, -1},
    {"bayer_rggb8", CV_8UC1, cv::COLOR_BayerBG2BGR},  // OpenCV names Bayer by the 2nd row
    {"bayer_bggr8", CV_8UC1, cv::COLOR_BayerRG2BGR},
    {"bayer_gbrg8", CV_8UC1, cv::COLOR_BayerGR2BGR},
    {"bayer_grbg8", CV_8UC1, cv::COLOR_BayerGB2BGR},
};

const EncodingRule* findRule(const std::string& encoding) {
  for (const EncodingRule& r : kRules) {
    if (encoding == r.name) return &r;
  }
  return nullptr;
}

std::string encodingList() {
  std::string s;
  for (const std::string& e : supportedEncodings()) s += (s.empty() ? "" : ", ") + e;
  return s;
}

bool hostIsBigEndian() {
  const uint16_t one = 1;
  return *reinterpret_cast<const uint8_t*>(&one) == 0;
}

// 16-bit and 4-channel frames become the core's 8-bit BGR or grey; 8-bit BGR/grey pass as is.
void reduceTo8Bit(const cv::Mat& in, int conversion, cv::Mat* out) {
  cv::Mat eight;
  if (in.depth() == CV_16U) {
    in.convertTo(eight, CV_8U, 1.0 / 257.0);  // full 16-bit range onto 0..255
  } else {
    eight = in;
  }
  if (conversion >= 0) {
    cv::cvtColor(eight, *out, conversion);
  } else {
    *out = eight;
  }
}

bool finite(const geometry_msgs::Point32& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace

const std::vector<std::string>& supportedEncodings() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const EncodingRule& r : kRules) v.emplace_back(r.name);
    return v;
  }();
  return names;
}

bool imageToMat(const sensor_msgs::Image& msg, cv::Mat* out, std::string* error) {
  const EncodingRule* rule = findRule(msg.encoding);
  if (rule == nullptr) {
    *error = "image encoding '" + msg.encoding +
             "' is not supported (supported: " + encodingList() + ")";
    return false;
  }
  if (msg.width == 0 || msg.height == 0 || msg.data.empty()) {
    std::ostringstream os;
    os << "empty image (" << msg.width << "x" << msg.height << ", " << msg.data.size() << " bytes)";
    *error = os.str();
    return false;
  }
  // sensor_msgs/Image carries uint32 sizes; cv::Mat takes int.
  constexpr uint32_t kMaxSide = 1u << 15;
  if (msg.width > kMaxSide || msg.height > kMaxSide) {
    std::ostringstream os;
    os << "image size " << msg.width << "x" << msg.height << " exceeds " << kMaxSide << "x"
       << kMaxSide;
    *error = os.str();
    return false;
  }
  const size_t pixel_bytes = CV_ELEM_SIZE(rule->cv_type);
  const size_t row_bytes = size_t(msg.width) * pixel_bytes;
  if (msg.step < row_bytes) {
    std::ostringstream os;
    os << "image step " << msg.step << " is shorter than a row of " << msg.width << " "
       << msg.encoding << " pixels (" << row_bytes << " bytes)";
    *error = os.str();
    return false;
  }
  if (msg.data.size() < size_t(msg.step) * msg.height) {
    std::ostringstream os;
    os << "image data has " << msg.data.size() << " bytes, step x height needs "
       << size_t(msg.step) * msg.height;
    *error = os.str();
    return false;
  }
  // The wrapped view never writes: conversions below write into new buffers.
  const cv::Mat view(int(msg.height), int(msg.width), rule->cv_type,
                     const_cast<uint8_t*>(msg.data.data()), msg.step);
  cv::Mat source = view;
  if (CV_MAT_DEPTH(rule->cv_type) == CV_16U && bool(msg.is_bigendian) != hostIsBigEndian()) {
    source = view.clone();
    for (int y = 0; y < source.rows; ++y) {
      uint16_t* row = source.ptr<uint16_t>(y);
      for (int x = 0; x < source.cols * source.channels(); ++x) {
        row[x] = uint16_t((row[x] >> 8) | (row[x] << 8));
      }
    }
  }
  reduceTo8Bit(source, rule->conversion, out);
  return true;
}

bool compressedToMat(const sensor_msgs::CompressedImage& msg, cv::Mat* out, std::string* error) {
  if (msg.data.empty()) {
    *error = "empty compressed image (0 bytes, format '" + msg.format + "')";
    return false;
  }
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(
        cv::Mat(1, int(msg.data.size()), CV_8UC1, const_cast<uint8_t*>(msg.data.data())),
        cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    decoded.release();
  }
  if (decoded.empty()) {
    std::ostringstream os;
    os << "compressed image (" << msg.data.size() << " bytes, format '" << msg.format
       << "') could not be decoded as JPEG or PNG";
    *error = os.str();
    return false;
  }
  const int channels = decoded.channels();
  if ((decoded.depth() != CV_8U && decoded.depth() != CV_16U) ||
      (channels != 1 && channels != 3 && channels != 4)) {
    std::ostringstream os;
    os << "decoded image has depth " << decoded.depth() << " and " << channels
       << " channels; expected 8 or 16 bits with 1, 3 or 4 channels";
    *error = os.str();
    return false;
  }
  reduceTo8Bit(decoded, channels == 4 ? cv::COLOR_BGRA2BGR : -1, out);
  return true;
}

bool polygonToInit(const geometry_msgs::Polygon& polygon, int template_size, InitTarget* target,
                   std::string* error) {
  const std::vector<geometry_msgs::Point32>& pts = polygon.points;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!finite(pts[i])) {
      *error = "init polygon point " + std::to_string(i) + " has a non-finite coordinate";
      return false;
    }
  }
  if (pts.size() == 2) {
    const double x0 = std::min(pts[0].x, pts[1].x), x1 = std::max(pts[0].x, pts[1].x);
    const double y0 = std::min(pts[0].y, pts[1].y), y1 = std::max(pts[0].y, pts[1].y);
    if (!atLeast2x2(x1 - x0, y1 - y0, "init box", error)) return false;
    target->has_state = false;
    target->box = cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
    return true;
  }
  if (pts.size() != 4) {
    *error = "init polygon has " + std::to_string(pts.size()) +
             " points; expected 2 (opposite box corners) or 4 (corners TL, TR, BR, BL)";
    return false;
  }
  if (template_size < 2) {
    *error = "template_size " + std::to_string(template_size) + " is below 2";
    return false;
  }
  // The template corners are the corners of the unit state (identity warp).
  sht::AffineState unit;
  const std::array<cv::Point2d, 4> uv = sht::stateCorners(unit, template_size);
  // Least squares over the 8 equations x = m00 u + m01 v + m02, y = m10 u + m11 v + m12.
  cv::Matx<double, 8, 6> a = cv::Matx<double, 8, 6>::zeros();
  cv::Matx<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double u = uv[size_t(k)].x, v = uv[size_t(k)].y;
    a(2 * k, 0) = u;
    a(2 * k, 1) = v;
    a(2 * k, 2) = 1.0;
    a(2 * k + 1, 3) = u;
    a(2 * k + 1, 4) = v;
    a(2 * k + 1, 5) = 1.0;
    b(2 * k) = pts[size_t(k)].x;
    b(2 * k + 1) = pts[size_t(k)].y;
  }
  cv::Matx<double, 6, 1> m;
  cv::solve(a, b, m, cv::DECOMP_SVD);
  const cv::Matx23d matrix(m(0), m(1), m(2), m(3), m(4), m(5));
  sht::AffineState state;
  if (!sht::matrixToState(matrix, &state)) {
    *error =
        "init quadrilateral is degenerate or mirrored; give its corners in the order TL, "
        "TR, BR, BL (clockwise on the image)";
    return false;
  }
  const cv::Rect2d box = sht::stateBox(state, template_size);
  if (!atLeast2x2(box.width, box.height, "init quadrilateral", error)) return false;
  target->has_state = true;
  target->state = state;
  target->box = box;
  return true;
}

bool targetIdFromMsg(uint32_t id, int* out, std::string* error) {
  if (id == 0 || id > uint32_t(std::numeric_limits<int>::max())) {
    *error = "target id " + std::to_string(id) + " is not valid (ids are 1 .. " +
             std::to_string(std::numeric_limits<int>::max()) + ")";
    return false;
  }
  *out = int(id);
  return true;
}

bool targetInitToInit(const TargetInit& msg, int template_size, int* id, InitTarget* target,
                      std::string* error) {
  if (!targetIdFromMsg(msg.id, id, error)) return false;
  return polygonToInit(msg.polygon, template_size, target, error);
}

bool roiToInit(const sensor_msgs::RegionOfInterest& roi, InitTarget* target, std::string* error) {
  if (!atLeast2x2(roi.width, roi.height, "init region of interest", error)) return false;
  target->has_state = false;
  target->box = cv::Rect2d(roi.x_offset, roi.y_offset, roi.width, roi.height);
  return true;
}

bool initBoxToPolygon(const std::vector<double>& box, geometry_msgs::Polygon* polygon,
                      std::string* error) {
  if (box.size() != 4) {
    *error = "~init_box has " + std::to_string(box.size()) + " values; expected [x, y, w, h]";
    return false;
  }
  for (double v : box) {
    if (!std::isfinite(v)) {
      *error = "~init_box has a non-finite value; expected [x, y, w, h]";
      return false;
    }
  }
  if (!atLeast2x2(box[2], box[3], "~init_box size", error)) return false;
  polygon->points.resize(2);
  polygon->points[0].x = float(box[0]);
  polygon->points[0].y = float(box[1]);
  polygon->points[1].x = float(box[0] + box[2]);
  polygon->points[1].y = float(box[1] + box[3]);
  polygon->points[0].z = polygon->points[1].z = 0.0f;
  return true;
}

opencv_apps::RotatedRect toRotatedRect(const sht::TrackResult& result) {
  opencv_apps::RotatedRect r;
  r.center.x = result.state.cx;
  r.center.y = result.state.cy;
  r.size.width = result.box.width;
  r.size.height = result.box.height;
  // AffineState::rotation turns the template's x axis to (cos θ, sin θ) in image coordinates,
  // as cv::RotatedRect's angle turns its width axis (warp.cpp, rot()).
  double degrees = std::remainder(result.state.rotation * 180.0 / CV_PI, 360.0);
  if (degrees <= -180.0) degrees += 360.0;
  r.angle = degrees;
  return r;
}

sensor_msgs::RegionOfInterest clippedRoi(const cv::Rect2d& box, cv::Size size) {
  sensor_msgs::RegionOfInterest roi;
  if (!(std::isfinite(box.x) && std::isfinite(box.y) && std::isfinite(box.width) &&
        std::isfinite(box.height)) ||
      size.width <= 0 || size.height <= 0) {
    return roi;
  }
  const double x0 = std::max(0.0, std::floor(box.x));
  const double y0 = std::max(0.0, std::floor(box.y));
  const double x1 = std::min(double(size.width), std::ceil(box.x + box.width));
  const double y1 = std::min(double(size.height), std::ceil(box.y + box.height));
  if (x1 <= x0 || y1 <= y0) return roi;
  roi.x_offset = uint32_t(x0);
  roi.y_offset = uint32_t(y0);
  roi.width = uint32_t(x1 - x0);
  roi.height = uint32_t(y1 - y0);
  return roi;
}

void fillTrackedObject(const sht::TrackResult& result, cv::Size size, bool has_estimate,
                       TrackedObject* out) {
  out->status = uint8_t(result.status);
  out->search_case = uint8_t(result.search_case);
  out->confidence = result.confidence;
  out->best_candidate_confidence = result.best_candidate_confidence;
  out->occlusion_ratio = result.occlusion_ratio;
  out->recovery_search = result.recovery_search;
  out->mirrored = result.mirrored;
  out->stage_names.clear();
  out->stage_ms.clear();
  for (const auto& kv : result.timings_ms) {
    out->stage_names.push_back(kv.first);
    out->stage_ms.push_back(kv.second);
  }
  out->candidates.clear();
  for (const sht::AffineState& c : result.candidates) {
    AffineState s;
    s.cx = c.cx;
    s.cy = c.cy;
    s.rotation = c.rotation;
    s.scale = c.scale;
    s.aspect = c.aspect;
    s.skew = c.skew;
    out->candidates.push_back(s);
  }
  if (!has_estimate) {
    out->state = AffineState();
    out->corners = {};
    out->box = BoundingBox();
    out->roi = sensor_msgs::RegionOfInterest();
    return;
  }
  out->state.cx = result.state.cx;
  out->state.cy = result.state.cy;
  out->state.rotation = result.state.rotation;
  out->state.scale = result.state.scale;
  out->state.aspect = result.state.aspect;
  out->state.skew = result.state.skew;
  for (size_t k = 0; k < 4; ++k) {
    out->corners[k].x = result.corners[k].x;
    out->corners[k].y = result.corners[k].y;
    out->corners[k].z = 0.0;
  }
  out->box.x = result.box.x;
  out->box.y = result.box.y;
  out->box.width = result.box.width;
  out->box.height = result.box.height;
  out->roi = clippedRoi(result.box, size);
}

}  // namespace sht_tracker
