// PLACEHOLDER: replaced by the real implementation (issue 3).
#include "sht_tracker/steerable_pyramid.hpp"
namespace sht {
void SteerablePyramid::build(cv::Size size, int scales, int orientations) {
  size_ = size; scales_ = scales; orientations_ = orientations;
}
void SteerablePyramid::decompose(const cv::Mat& image, std::vector<cv::Mat>* bands) const {
  bands->assign(1, image.clone());
}
cv::Mat SteerablePyramid::reconstruct(const std::vector<cv::Mat>& bands) const {
  return bands.empty() ? cv::Mat() : bands[0].clone();
}
}  // namespace sht
