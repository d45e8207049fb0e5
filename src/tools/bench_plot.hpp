// Line plots drawn with OpenCV (the OTB success and precision plots of sht_bench).
//
// Written on cv::line/cv::putText: contrib's cv::plot::Plot2d draws a single series with no tick
// labels and no legend, and the package takes no plotting dependency (gnuplot, matplotlib) just
// for two figures.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bench_results.hpp"

namespace sht {
namespace bench {

/// One curve: points (x[i], y[i]), a legend label, a style.
struct Curve {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  int colour_index = 0;  ///< into a fixed 10-colour palette (cycled)
  bool dashed = false;
  int thickness = 2;
};

/// Axes, ticks and labels of a plot.
struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  double x_min = 0.0, x_max = 1.0, x_step = 0.1;  ///< tick spacing along x
  double y_min = 0.0, y_max = 1.0, y_step = 0.1;
  int x_decimals = 1, y_decimals = 1;  ///< digits of the tick labels
  cv::Size size{1000, 620};            ///< canvas in pixels
};

/// Draws the curves on a white canvas (CV_8UC3) with a grid, tick labels, axis titles and a
/// legend right of the plot, in the order given. Points outside the axes are clipped. Curves
/// with fewer than two points only appear in the legend. Throws nothing: a spec with
/// x_max ≤ x_min or y_max ≤ y_min or a non-positive step gives a blank canvas with the title.
cv::Mat drawPlot(const PlotSpec& spec, const std::vector<Curve>& curves);

/// BGR colour `index` of the palette (cycled).
cv::Scalar paletteColour(int index);

/// sht_bench's success and precision plots of every group (success.png, precision.png for all
/// sequences, success_NAME.png ... for group NAME) into `dir`: the per-sequence curves averaged,
/// as the OTB toolkit does, best entry first. False with *failed (the file name) when one
/// cannot be written.
bool writeGroupPlots(const std::string& dir, const BenchResults& r, const Summary& s,
                     std::string* failed);

}  // namespace bench
}  // namespace sht
