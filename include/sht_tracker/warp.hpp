// Affine warping: state <-> 2x3 matrix <-> corners, and batched bilinear patch sampling.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sht_tracker/types.hpp"

namespace sht {
namespace detail {
class WorkPool;  // src/core/work_pool.hpp
}

/// 2x3 matrix mapping template coordinates (u, v), centred at 0, to image coordinates.
cv::Matx23d stateToMatrix(const AffineState& state);

/// Inverse of stateToMatrix. The decomposition is made unique by keeping the skew in
/// (−π/4, π/4] and the rotation in (−π, π]. Returns false for a singular or reflecting matrix.
bool matrixToState(const cv::Matx23d& matrix, AffineState* state);

/// State of an axis-aligned box (x, y, w, h; top-left, 0-based) for a template of side T.
AffineState boxToState(const cv::Rect2d& box, int template_size);

/// Corners of the warped template (TL, TR, BR, BL) of side T.
std::array<cv::Point2d, 4> stateCorners(const AffineState& state, int template_size);

/// Axis-aligned box with the state's centre and its rotation-free size (s·T × s·a·T).
cv::Rect2d stateBox(const AffineState& state, int template_size);

/// Grey value samplePatches gives a sample outside the image (bilinear: blended with the edge
/// within one pixel of it). No image has it (grey lies in [0, 1]), so the L2-RLS square
/// templates always mark such pixels occluded and the δc‖e‖₁ term charges them: a box hanging
/// out of the frame scores like a partly occluded one. With the border replicated instead, the
/// smooth streaks were cheap to explain and saliency candidates at a frame corner won the
/// integration (Girl frame 94: θ* 0.36 > τc on a box three-quarters outside). The model never
/// learns these values (L2RlsModel replaces negative pixels by its mean).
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
