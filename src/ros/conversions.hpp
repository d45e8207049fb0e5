// Message <-> OpenCV/core conversions of the tracker nodelet. No node handles here: every
// function is a pure conversion that rejects bad input with a message naming the value and the
// limit, so it can be unit-tested without a ROS master.
#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/Polygon.h>
#include <opencv_apps/RotatedRect.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/RegionOfInterest.h>
#include <opencv2/core.hpp>

#include "sht_tracker/TargetInit.h"
#include "sht_tracker/TrackedObject.h"
#include "sht_tracker/types.hpp"

namespace sht_tracker {

/// The sensor_msgs/Image encodings the nodelet accepts, in the order given in error messages.
const std::vector<std::string>& supportedEncodings();

/// Converts an image message to what the core takes: CV_8UC3 BGR for colour encodings, CV_8UC1
/// for grey ones. bgr8 and mono8 frames are wrapped without a copy (the result then points into
/// `msg.data`: keep the message alive while the Mat is used); the others are converted:
/// rgb8/rgba8/bgra8 (and 8UC3/8UC4 read as BGR/BGRA) by channel reordering, mono16/16UC1 and
/// bgr16/rgb16 by the fixed full-range scaling value/257 (the core's own 16-bit rule, the same
/// for every frame so the appearance model sees stable brightness), bayer_*8 by demosaicing.
/// Returns false and fills *error for an unsupported encoding (the list is named), an empty or
/// zero-sized image, a step shorter than a row or data shorter than step·height.
bool imageToMat(const sensor_msgs::Image& msg, cv::Mat* out, std::string* error);

/// Decodes a sensor_msgs/CompressedImage (JPEG or PNG, as the compressed image_transport writes
/// them) exactly as cv::imread(IMREAD_UNCHANGED) reads the file, then reduces it to CV_8UC3 BGR
/// or CV_8UC1 as imageToMat does. False and *error for empty or undecodable data.
bool compressedToMat(const sensor_msgs::CompressedImage& msg, cv::Mat* out, std::string* error);

/// An init request decoded from a message: an axis-aligned box or an affine state.
struct InitTarget {
  bool has_state = false;  ///< true: use `state` (4-point polygon); false: use `box`
  cv::Rect2d box;          ///< x, y, width, height (0-based top-left)
  sht::AffineState state;
};

/// Decodes an init polygon: 2 points are opposite corners of an axis-aligned box (any order),
/// 4 points the corners TL, TR, BR, BL of a rotated or skewed quadrilateral (image coordinates,
/// the convention of TrackedObject.corners), fitted by the least-squares affine map of the
/// template square of side `template_size`. False and *error for another point count, a
/// non-finite coordinate, a box narrower or lower than 2 px, or a degenerate or mirrored
/// quadrilateral.
bool polygonToInit(const geometry_msgs::Polygon& polygon, int template_size, InitTarget* target,
                   std::string* error);

/// A target id from a message (uint32) as the core takes it (int): 1 .. INT_MAX. False and
/// *error naming the value otherwise (0 is no target; ids start at 1).
bool targetIdFromMsg(uint32_t id, int* out, std::string* error);

/// Decodes an ~add_target request: its id (targetIdFromMsg) and its polygon (polygonToInit,
/// against `template_size`). False and *error, naming the id when it is valid, otherwise.
bool targetInitToInit(const TargetInit& msg, int template_size, int* id, InitTarget* target,
                      std::string* error);

/// Decodes an init RegionOfInterest (x_offset, y_offset, width, height). False and *error for a
/// width or height below 2 px.
bool roiToInit(const sensor_msgs::RegionOfInterest& roi, InitTarget* target, std::string* error);

/// Decodes the start-up parameter ~init_box [x, y, w, h] (0-based top-left, pixels) into the
/// 2-point init polygon ~init takes. False and *error (naming the parameter) for another
/// length, a non-finite value, or a width or height below 2 px.
bool initBoxToPolygon(const std::vector<double>& box, geometry_msgs::Polygon* polygon,
                      std::string* error);

/// The estimate as opencv_apps/RotatedRect, the convention of cv::RotatedRect that opencv_apps'
/// CamShift publishes on its ~track_box: centre = the state's (cx, cy); size = the box's
/// rotation-free size (scale·T × scale·aspect·T, TrackedObject.box's width and height); angle =
/// the state's rotation in degrees in (-180, 180], positive from the image's x axis towards its
/// y axis (clockwise on screen). The state's skew is not represented (~polygon has the exact
/// quadrilateral); with no skew, cv::RotatedRect::points() gives the tracked corners.
opencv_apps::RotatedRect toRotatedRect(const sht::TrackResult& result);

/// Box clipped to an image of `size`, rounded outwards to whole pixels; all zero when the box
/// does not overlap the image or has a non-finite field.
sensor_msgs::RegionOfInterest clippedRoi(const cv::Rect2d& box, cv::Size size);

/// Fills the tracking fields of `out` (status, search case, confidence, state, corners, box,
/// roi, candidates, stage timings) from a core result on a frame of `size`. Header, ids,
/// counters and error strings are left to the caller. A result with status kNoTarget and no
/// estimate leaves the geometry zero.
void fillTrackedObject(const sht::TrackResult& result, cv::Size size, bool has_estimate,
                       TrackedObject* out);

}  // namespace sht_tracker
