// PLACEHOLDER: replaced by the real implementation (issue 4).
#include "sht_tracker/superpixel_matching.hpp"
namespace sht {
Eigen::VectorXf softHsvHistogram(const std::vector<cv::Vec3f>&, double) { return Eigen::VectorXf::Zero(kHistogramLength); }
double cosineSimilarity(const Eigen::VectorXf&, const Eigen::VectorXf&) { return 0.0; }
double histogramError(double s, double k) { return 1.0 / (k + s); }
void SuperpixelMatcher::init(const cv::Mat&, const AffineState&, const Params&) {}
void SuperpixelMatcher::score(const cv::Mat&, const std::vector<AffineState>& states, const Params&, Eigen::MatrixXf* h, Eigen::VectorXf* e) {
  *h = Eigen::MatrixXf::Zero(kHistogramLength, static_cast<int>(states.size())); *e = Eigen::VectorXf::Zero(static_cast<int>(states.size()));
}
void SuperpixelMatcher::updateTemplate(const Eigen::VectorXf&, const Params&) {}
std::vector<cv::Vec3f> SuperpixelMatcher::superpixelColours(const cv::Mat&, const Params&, cv::Mat*) { return {}; }
Eigen::VectorXf jointLikelihood(const Eigen::VectorXf& e1, const Eigen::VectorXf&, double) { return -e1; }
}  // namespace sht
