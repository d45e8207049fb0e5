// The affine state's geometry for users of the API: state <-> 2x3 matrix, axis-aligned boxes and
// the warped template's corners (the conversions TrackResult's box and corners come from).
#pragma once

#include <array>

#include <opencv2/core.hpp>

#include "sht_tracker/types.hpp"

namespace sht {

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

}  // namespace sht
