#include "bench_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sht {
namespace bench {
namespace {

const int kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string format(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

void putCentred(cv::Mat* img, const std::string& text, cv::Point centre, double scale, int thick) {
  int base = 0;
  const cv::Size ts = cv::getTextSize(text, kFont, scale, thick, &base);
  cv::putText(*img, text, cv::Point(centre.x - ts.width / 2, centre.y + ts.height / 2), kFont,
              scale, cv::Scalar(0, 0, 0), thick, cv::LINE_AA);
}

// Polyline with an optional dash pattern carried across segment ends.
void drawPolyline(cv::Mat* img, const std::vector<cv::Point2d>& pts, const cv::Scalar& colour,
                  int thickness, bool dashed) {
  const double on = 12.0, off = 7.0;
  double phase = 0.0;  // distance into the current on+off period
  for (size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a = pts[i - 1], b = pts[i];
    if (!dashed) {
      cv::line(*img, a, b, colour, thickness, cv::LINE_AA);
      continue;
    }
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double pos = 0.0;
    while (pos < len) {
      const double left_in_period = (phase < on ? on : on + off) - phase;
      const double step = std::min(left_in_period, len - pos);
      if (phase < on) {
        const cv::Point2d p0 = a + (b - a) * (pos / len);
        const cv::Point2d p1 = a + (b - a) * ((pos + step) / len);
        cv::line(*img, p0, p1, colour, thickness, cv::LINE_AA);
      }
      pos += step;
      phase = std::fmod(phase + step, on + off);
    }
  }
}

}  // namespace

cv::Scalar paletteColour(int index) {
  // Matplotlib's "tab10" palette, BGR.
  static const cv::Scalar palette[10] = {
      {180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
      {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  const int n = 10;
  return palette[((index % n) + n) % n];
}

cv::Mat drawPlot(const PlotSpec& spec, const std::vector<Curve>& curves) {
  const cv::Size size(std::max(spec.size.width, 400), std::max(spec.size.height, 300));
  cv::Mat img(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, top = 50, bottom = 60;
  const int legend_width = 300;
  const int right = legend_width + 20;
  const cv::Rect area(left, top, size.width - left - right, size.height - top - bottom);
  putCentred(&img, spec.title, cv::Point(area.x + area.width / 2, 22), 0.7, 2);
  const bool axes_ok = spec.x_max > spec.x_min && spec.y_max > spec.y_min && spec.x_step > 0 &&
                       spec.y_step > 0 && std::isfinite(spec.x_max - spec.x_min) &&
                       std::isfinite(spec.y_max - spec.y_min);
  if (!axes_ok) return img;

  auto px = [&](double x, double y) {
    return cv::Point2d(
        area.x + (x - spec.x_min) / (spec.x_max - spec.x_min) * area.width,
        area.y + area.height - (y - spec.y_min) / (spec.y_max - spec.y_min) * area.height);
  };
  // Grid and ticks (at most 100 per axis, so a tiny step cannot stall the drawing).
  const int nx = std::min(100, int(std::floor((spec.x_max - spec.x_min) / spec.x_step + 1e-9)));
  const int ny = std::min(100, int(std::floor((spec.y_max - spec.y_min) / spec.y_step + 1e-9)));
  for (int i = 0; i <= nx; ++i) {
    const double x = spec.x_min + i * spec.x_step;
    const cv::Point2d p = px(x, spec.y_min);
    cv::line(img, p, px(x, spec.y_max), cv::Scalar(225, 225, 225), 1);
    cv::line(img, p, p + cv::Point2d(0, 5), cv::Scalar(0, 0, 0), 1);
    putCentred(&img, format(x, spec.x_decimals), cv::Point(int(p.x), int(p.y) + 18), 0.45, 1);
  }
  for (int i = 0; i <= ny; ++i) {
    const double y = spec.y_min + i * spec.y_step;
    const cv::Point2d p = px(spec.x_min, y);
    cv::line(img, p, px(spec.x_max, y), cv::Scalar(225, 225, 225), 1);
    cv::line(img, p, p - cv::Point2d(5, 0), cv::Scalar(0, 0, 0), 1);
    const std::string t = format(y, spec.y_decimals);
    int base = 0;
    const cv::Size ts = cv::getTextSize(t, kFont, 0.45, 1, &base);
    cv::putText(img, t, cv::Point(int(p.x) - ts.width - 9, int(p.y) + ts.height / 2), kFont, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::rectangle(img, area, cv::Scalar(0, 0, 0), 1);
  putCentred(&img, spec.x_label, cv::Point(area.x + area.width / 2, size.height - 18), 0.55, 1);
  {  // y label, rotated: draw horizontally on a strip, then rotate it by 90°.
    int base = 0;
    const cv::Size ts = cv::getTextSize(spec.y_label, kFont, 0.55, 1, &base);
    cv::Mat strip(ts.height + base + 6, ts.width + 6, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(strip, spec.y_label, cv::Point(3, ts.height + 3), kFont, 0.55, cv::Scalar(0, 0, 0),
                1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x0 = 8, y0 = area.y + area.height / 2 - rotated.rows / 2;
    if (y0 >= 0 && y0 + rotated.rows <= img.rows && x0 + rotated.cols <= img.cols) {
      rotated.copyTo(img(cv::Rect(x0, y0, rotated.cols, rotated.rows)));
    }
  }

  // Curves, clipped to the plot area.
  cv::Mat plot = img(area);
  for (const Curve& c : curves) {
    std::vector<cv::Point2d> pts;
    for (size_t i = 0; i < c.x.size() && i < c.y.size(); ++i) {
      if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i])) continue;
      pts.push_back(px(c.x[i], c.y[i]) - cv::Point2d(area.x, area.y));
    }
    drawPolyline(&plot, pts, paletteColour(c.colour_index), std::max(1, c.thickness), c.dashed);
  }

  // Legend.
  const int lx = area.x + area.width + 20;
  int ly = area.y + 10;
  for (const Curve& c : curves) {
    if (ly > size.height - 10) break;
    drawPolyline(&img, {cv::Point2d(lx, ly), cv::Point2d(lx + 40, ly)},
                 paletteColour(c.colour_index), std::max(1, c.thickness), c.dashed);
    cv::putText(img, c.label, cv::Point(lx + 50, ly + 5), kFont, 0.5, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    ly += 26;
  }
  return img;
}

namespace {

// The curves of one group's success (or precision) plot, the best entry first.
std::vector<Curve> groupCurves(const BenchResults& r, const Summary& s, size_t gi, bool success) {
  const std::vector<Aggregate>& a = s.agg[gi];
  const size_t nt = r.specs.size();
  std::vector<size_t> order(nt);
  for (size_t i = 0; i < nt; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    return success ? a[x].scores.auc > a[y].scores.auc
                   : a[x].scores.precision20 > a[y].scores.precision20;
  });
  std::vector<Curve> curves;
  for (size_t ti : order) {
    Curve c;
    const sht::Scores& sc = a[ti].scores;
    c.label = r.specs[ti].name + " [" + fixed(success ? sc.auc : sc.precision20, 3) + "]";
    c.y = success ? sc.success : sc.precision;
    for (size_t k = 0; k < c.y.size(); ++k) c.x.push_back(success ? 0.05 * double(k) : double(k));
    c.colour_index = int(ti);
    c.dashed = r.specs[ti].kind != TrackerKind::kSht;
    c.thickness = r.specs[ti].name == "SHT" ? 3 : 2;
    curves.push_back(c);
  }
  return curves;
}

}  // namespace

bool writeGroupPlots(const std::string& dir, const BenchResults& r, const Summary& s,
                     std::string* failed) {
  for (size_t gi = 0; gi < r.groups.size(); ++gi) {
    PlotSpec success;
    success.title = "Success plots of OPE (" + groupLabel(r, r.groups[gi]) + ")";
    success.x_label = "Overlap threshold";
    success.y_label = "Success rate";
    PlotSpec precision;
    precision.title = "Precision plots of OPE (" + groupLabel(r, r.groups[gi]) + ")";
    precision.x_label = "Location error threshold (px)";
    precision.y_label = "Precision";
    precision.x_max = 50;
    precision.x_step = 5;
    precision.x_decimals = 0;
    for (const bool is_success : {true, false}) {
      const cv::Mat img = drawPlot(is_success ? success : precision,
                                   groupCurves(r, s, gi, is_success));
      const std::string name = plotName(r.groups[gi], is_success ? "success" : "precision");
      if (!cv::imwrite(dir + "/" + name, img)) {
        *failed = name;
        return false;
      }
    }
  }
  return true;
}

}  // namespace bench
}  // namespace sht
