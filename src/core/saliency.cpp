// PLACEHOLDER: replaced by the real implementation (issue 3).
#include "sht_tracker/saliency.hpp"
namespace sht {
void SaliencySearch::computeFeatures(const cv::Mat&, const Params& params) { side_ = params.saliency_size; }
void SaliencySearch::learnWeights(const AffineState&, int, cv::Size, const Params&) {}
std::vector<cv::Point2d> SaliencySearch::findCandidates(const AffineState&, cv::Size, const Params&) { return {}; }
cv::Mat SaliencySearch::distancePrior(cv::Size map_size, cv::Point2d, double) { return cv::Mat::ones(map_size, CV_32F); }
void SaliencySearch::setFeatures(const Eigen::MatrixXf& features, int side) { features_ = features; side_ = side; }
}  // namespace sht
