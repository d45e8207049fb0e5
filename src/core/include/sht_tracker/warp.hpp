// Batched bilinear patch sampling at affine states (the states' geometry: geometry.hpp).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sht_tracker/geometry.hpp"
#include "sht_tracker/types.hpp"

namespace sht {
namespace detail {
class WorkPool;  // src/core/work_pool.hpp
}

/// Grey value samplePatches gives a sample outside the image (bilinear: blended with the edge
/// within one pixel of it). No image has it (grey lies in [0, 1]), so the L2-RLS square
/// templates always mark such pixels occluded and the δc‖e‖₁ term charges them: a box hanging
/// out of the frame scores like a partly occluded one; a replicated border would be cheap to
/// explain, so that candidates at a frame corner would win (docs/STAGE_NOTES.md, "The grey
/// outside the frame"). The model never learns these values (L2RlsModel replaces negative
/// pixels by its mean).
constexpr float kOutsideGrey = -0.5f;

/// Bilinear samples of a single-channel CV_32F image at the T×T grid of each state, one column
/// per state (column-major T·T vector, row by row of the patch). Out-of-image samples take
/// kOutsideGrey, exactly as cv::remap (INTER_LINEAR) gives them (remapLinear32f), written straight
/// into `patches`; `map_buffer` (optional) keeps the sampling grid's memory from frame to frame.
/// `pool` (optional) samples chunks of states on its threads: the same values for any size.
void samplePatches(const cv::Mat& grey, const std::vector<AffineState>& states, int template_size,
                   Eigen::MatrixXf* patches, cv::Mat* map_buffer = nullptr,
                   detail::WorkPool* pool = nullptr);

/// cv::remap(src, dst, map, noArray(), INTER_LINEAR, BORDER_CONSTANT, border) for a CV_32FC1
/// `src` and a CV_32FC2 `map`, with the same values bit for bit (samplePatches' sampler; a
/// unit test holds it to cv::remap). `dst` becomes CV_32FC1 of the map's size.
void remapLinear32f(const cv::Mat& src, const cv::Mat& map, float border, cv::Mat* dst);

/// Flips one patch of samplePatches (a T·T column, row by row) left-right in place: column x of
/// every row goes to T − 1 − x. The view of the target mirrored about its vertical axis, as when
/// it has turned round (Tracker, use_mirror).
void mirrorPatch(Eigen::Ref<Eigen::VectorXf> patch, int template_size);
/// mirrorPatch on every column of `patches`.
void mirrorPatches(Eigen::Ref<Eigen::MatrixXf> patches, int template_size);

/// Colour patches (CV_8UC3, T×T each, stacked vertically into one image) for the states.
/// `pool` (optional) samples chunks of states on its threads: the same values for any size.
void sampleColourPatches(const cv::Mat& bgr, const std::vector<AffineState>& states,
                         int patch_size, cv::Mat* stacked, detail::WorkPool* pool = nullptr);

}  // namespace sht
