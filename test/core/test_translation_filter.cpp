// The translation filter (translation_filter.hpp): it must find where a textured target moved
// inside its window (search centre offset, image shifted, box and image scaled together), peak
// near 1 on the frame it was trained on, answer relativeResponseAt() as documented, refuse
// unusable input, be deterministic, learn through update(), follow a real target (Bird2), and
// the tracker must run and time it only when it is switched on.
//
// Geometry used for the tolerances: the window of a box w×h is w·(1+padding) × h·(1+padding)
// frame pixels, cut into grid() cells, so a cell is w·(1+padding)/grid().width frame pixels
// wide. The filter locates its peak to a cell and then to a fraction of a cell (parabola); a
// quarter of a cell is the accuracy asked of it on clean synthetic motion (never finer than half
// a pixel, the image's own resolution).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sht_tracker/params.hpp"
#include "sequence.hpp"
#include "sht_tracker/tracker.hpp"
#include "sht_tracker/translation_filter.hpp"

namespace {

const std::string kBird2 = std::string(SHT_TEST_DATA) + "/sequences/Bird2";

// Seeded random colour blocks of side `block`, rows×cols, each channel uniform in [lo, hi].
cv::Mat colourBlocks(int rows, int cols, int block, unsigned seed, int lo, int hi) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(lo, hi);
  cv::Mat small((rows + block - 1) / block, (cols + block - 1) / block, CV_8UC3);
  for (int y = 0; y < small.rows; ++y) {
    for (int x = 0; x < small.cols; ++x) {
      small.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(value(rng)),
                                            static_cast<uchar>(value(rng)),
                                            static_cast<uchar>(value(rng)));
    }
  }
  cv::Mat big;
  cv::resize(small, big, cv::Size(small.cols * block, small.rows * block), 0, 0,
             cv::INTER_NEAREST);
  return big(cv::Rect(0, 0, cols, rows)).clone();
}

// A 320×320 BGR frame: a low-contrast block background (so that every part of the window has
// texture) and a high-contrast block target filling `target`, blurred by `blur` pixels.
cv::Mat scene(unsigned seed, const cv::Rect& target = cv::Rect(130, 130, 60, 60), int block = 5,
              double blur = 1.2) {
  cv::Mat frame = colourBlocks(320, 320, block + 3, seed, 70, 180);
  colourBlocks(target.height, target.width, block, seed + 1000, 0, 255).copyTo(frame(target));
  cv::GaussianBlur(frame, frame, cv::Size(0, 0), blur);
  return frame;
}

// The frame translated by t (the content at p moves to p + t), border replicated.
cv::Mat shifted(const cv::Mat& frame, const cv::Point2d& t) {
  const cv::Matx23d m(1.0, 0.0, t.x, 0.0, 1.0, t.y);
  cv::Mat out;
  cv::warpAffine(frame, out, cv::Mat(m), frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

// The frame scaled by `factor` about (pixel-centre coordinates) `c`.
cv::Mat scaledAbout(const cv::Mat& frame, const cv::Point2d& c, double factor) {
  const cv::Mat m = cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(c.x),
                                                        static_cast<float>(c.y)),
                                            0.0, factor);
  cv::Mat out;
  cv::warpAffine(frame, out, m, frame.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

// The centre of the 60×60 target of scene() in pixel-centre coordinates (pixels 130..189).
const cv::Point2d kCentre(159.5, 159.5);
const cv::Size2d kSize(60, 60);

// Frame pixels per cell (x) of the window of a box of `size`.
double cellPx(const sht::TranslationFilter& f, const cv::Size2d& size, const sht::Params& p) {
  return size.width * (1.0 + p.translation_filter_padding) / f.grid().width;
}
double cellPxY(const sht::TranslationFilter& f, const cv::Size2d& size, const sht::Params& p) {
  return size.height * (1.0 + p.translation_filter_padding) / f.grid().height;
}

// The accuracy asked of the peak: a quarter of a cell, never finer than half a pixel.
double tolerance(const sht::TranslationFilter& f, const cv::Size2d& size, const sht::Params& p) {
  return std::max(0.5, 0.25 * std::max(cellPx(f, size, p), cellPxY(f, size, p)));
}

double distance(const cv::Point2d& a, const cv::Point2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// σ of the desired response in cells (translation_filter_sigma × √(target cells)).
double sigmaCells(const sht::TranslationFilter& f, const sht::Params& p) {
  const double tw = f.grid().width / (1.0 + p.translation_filter_padding);
  const double th = f.grid().height / (1.0 + p.translation_filter_padding);
  return std::max(0.5, p.translation_filter_sigma * std::sqrt(tw * th));
}

// The correlation filter alone, with a small λ: the colour merge (on by default) adds the
// colour model's own response, which moves the peak off the filter's closed form; test 13 is
// about the merge.
sht::Params smallLambda() {
  sht::Params p;
  p.translation_filter_lambda = 1e-4;
  p.translation_filter_colour_weight = 0.0;
  return p;
}

// The same with DSST's whole-window filter (translation_filter_support 0). The closed form of
// test 1 (on the trained window the response is the desired Gaussian filtered by real, even
// gains: its peak exactly at zero displacement, on a cell, near 1) holds for that filter only.
// The default since 08785bd cuts the spatial filter to 1.2 target sizes and keeps 0.25 of it
// outside, which breaks those gains: measured at the translation-filter defaults (small λ, seeds
// 3 / 9 / 29 of scene()), the peak on the trained window is 0.087 / 0.113 / 0.129 px off the
// centre (a tenth of the quarter-cell tolerance, 1.17 px), its value 0.765 / 0.728 / 0.734, its
// bilinear relative response 0.995 / 0.991 / 0.992, its PSR 49.9 / 51.5 / 42.4 (21,180 whole).
// So the exact figures are asserted on the whole-window filter, and the cut one is held to the
// tolerances the other tests use.
sht::Params wholeWindow(sht::Params p) {
  p.translation_filter_support = 0.0;
  return p;
}

}  // namespace

// 1. The same frame, the search centre moved by d: the target is at −d in the window and the
// peak must land on its true centre. On the trained window itself the learnt response is the
// desired Gaussian filtered by the gains B/(B+λ) ∈ (0, 1] (real, even): its maximum is at zero
// displacement exactly and is at most 1, near 1 with a small λ.
TEST(TranslationFilter, FindsTheTargetFromAnOffsetSearchCentre) {
  const sht::Params p = smallLambda();
  const cv::Mat frame = scene(3);
  sht::TranslationFilter f;
  f.init(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.initialised());
  // 128 model pixels a side in cells of translation_filter_cell pixels (square window).
  EXPECT_EQ(f.grid(), cv::Size(128 / p.translation_filter_cell, 128 / p.translation_filter_cell));
  const double tol = tolerance(f, kSize, p);

  // The closed form: the whole-window filter (wholeWindow() says why).
  ASSERT_TRUE(f.detect(frame, kCentre, kSize, wholeWindow(p)));
  ASSERT_TRUE(f.hasResponse());
  EXPECT_EQ(f.response().size(), f.grid());
  EXPECT_LT(distance(f.peak(), kCentre), 1e-3) << f.peak();
  EXPECT_LE(f.peakValue(), 1.0 + 1e-3);
  EXPECT_GT(f.peakValue(), 0.9);
  // MOSSE calls a PSR of 20 and more a strong peak (7 and less a lost target).
  EXPECT_GT(f.psr(), 20.0);

  // The default filter, cut to its support, on the same window: the peak within the tolerance.
  ASSERT_TRUE(f.detect(frame, kCentre, kSize, p));
  EXPECT_LT(distance(f.peak(), kCentre), tol) << f.peak();
  EXPECT_LE(f.peakValue(), 1.0 + 1e-3);
  const double psr_trained = f.psr();
  EXPECT_GT(psr_trained, 20.0);

  const std::vector<cv::Point2d> offsets = {{3, 0},   {0, -5},  {7, 4},   {-10, 6},
                                            {12, -12}, {-15, -9}, {18, 3}, {-4.5, 16.5}};
  for (const cv::Point2d& d : offsets) {
    ASSERT_TRUE(f.detect(frame, kCentre + d, kSize, p)) << d;
    EXPECT_LT(distance(f.peak(), kCentre), tol)
        << "search offset " << d << ": peak " << f.peak() << ", truth " << kCentre;
    EXPECT_GT(f.peakValue(), 0.3) << d;
    EXPECT_GT(f.psr(), 10.0) << d;
  }

  // An unrelated frame (other seed) at the same place: a weak, flat answer.
  ASSERT_TRUE(f.detect(scene(77), kCentre, kSize, p));
  EXPECT_LT(f.peakValue(), 0.5);
  EXPECT_LT(f.psr(), psr_trained / 2.0);
}

// 2. The frame translated by t, the search at the old centre: the peak follows t.
TEST(TranslationFilter, FollowsAShiftedImage) {
  const sht::Params p = smallLambda();
  const cv::Mat frame = scene(5);
  sht::TranslationFilter f;
  f.init(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.initialised());
  const double tol = tolerance(f, kSize, p);
  const std::vector<cv::Point2d> shifts = {{2, 0},   {0, -3},   {4.5, 2.5}, {-7, 5},
                                           {10, -8}, {-13, -11}, {16, 6},   {-2.25, 14.75}};
  for (const cv::Point2d& t : shifts) {
    ASSERT_TRUE(f.detect(shifted(frame, t), kCentre, kSize, p)) << t;
    EXPECT_LT(distance(f.peak(), kCentre + t), tol)
        << "shift " << t << ": peak " << f.peak() << ", truth " << kCentre + t;
    EXPECT_GT(f.psr(), 10.0) << t;
  }
}

// 2b. The same for other geometries: a wide box, less padding, finer cells, and small boxes
// (whose window, box × (1 + padding), is narrower than a quarter of the model grid's pixels,
// 128/4 = 32 px: the filter then cuts a wider patch, and the peak's displacement in frame
// pixels must be measured in that patch's cells, not the nominal window's).
TEST(TranslationFilter, FollowsAShiftForOtherBoxesAndParameters) {
  struct Case {
    cv::Rect target;
    double padding;
    int cell;
    int block;
    double blur;
  };
  const std::vector<Case> cases = {
      {cv::Rect(110, 140, 100, 40), 1.5, 4, 5, 1.2},  // wide
      {cv::Rect(130, 130, 60, 60), 0.5, 4, 5, 1.2},   // little padding
      {cv::Rect(130, 130, 60, 60), 1.5, 2, 5, 1.2},   // finer cells
      {cv::Rect(140, 140, 40, 40), 1.5, 4, 4, 1.0},
      {cv::Rect(150, 150, 20, 20), 1.5, 4, 2, 0.7},
      {cv::Rect(152, 152, 16, 16), 0.5, 4, 2, 0.7},   // window 24 px < 128/4
      {cv::Rect(155, 155, 10, 10), 1.5, 4, 2, 0.7},   // window 25 px < 128/4
  };
  for (const Case& c : cases) {
    sht::Params p = smallLambda();
    p.translation_filter_padding = c.padding;
    p.translation_filter_cell = c.cell;
    const cv::Mat frame = scene(11, c.target, c.block, c.blur);
    const cv::Point2d centre(c.target.x + (c.target.width - 1) / 2.0,
                             c.target.y + (c.target.height - 1) / 2.0);
    const cv::Size2d size(c.target.width, c.target.height);
    sht::TranslationFilter f;
    f.init(frame, centre, size, p);
    ASSERT_TRUE(f.initialised());
    const double tol = tolerance(f, size, p);
    // Shifts of 30 % to 50 % of the margin between the box and the window's edge.
    const double mx = 0.5 * c.padding * size.width, my = 0.5 * c.padding * size.height;
    for (const cv::Point2d& t : {cv::Point2d(0.4 * mx, -0.3 * my), cv::Point2d(-0.5 * mx, 0.45 * my)}) {
      ASSERT_TRUE(f.detect(shifted(frame, t), centre, size, p));
      EXPECT_LT(distance(f.peak(), centre + t), tol)
          << "box " << c.target << " padding " << c.padding << " cell " << c.cell << ", shift "
          << t << ": peak " << f.peak() << ", truth " << centre + t << " (tolerance " << tol
          << ", peak displacement " << f.peak() - centre << ")";
    }
  }
}

// 3. relativeResponseAt: the response, bilinear between cells, over the peak value; 1 at the
// peak, low away from it, min/peak outside the window, 0 without a response.
// 2c. A small box moved further than its window reaches (translation_filter_min_window): a
// 16×16 target shifted by 28 px lies outside the window of 2.5 × 16 = 40 px; with a window of at
// least 128 px the peak follows it.
TEST(TranslationFilter, MinWindowFollowsAShiftBeyondTheBoxWindow) {
  const cv::Rect target(152, 152, 16, 16);
  const cv::Point2d centre(159.5, 159.5);
  const cv::Size2d size(16, 16);
  const cv::Point2d t(28, -10);
  sht::Params p = smallLambda();
  const cv::Mat frame = scene(11, target, 3, 0.8);
  sht::TranslationFilter narrow, wide;
  narrow.init(frame, centre, size, p);
  sht::Params q = p;
  q.translation_filter_min_window = 128;
  wide.init(frame, centre, size, q);
  ASSERT_TRUE(narrow.initialised());
  ASSERT_TRUE(wide.initialised());
  const cv::Mat moved = shifted(frame, t);
  ASSERT_TRUE(narrow.detect(moved, centre, size, p));
  ASSERT_TRUE(wide.detect(moved, centre, size, q));
  EXPECT_GT(distance(narrow.peak(), centre + t), 10.0) << narrow.peak();
  EXPECT_LT(distance(wide.peak(), centre + t), 2.0) << wide.peak();
  EXPECT_GT(wide.psr(), 10.0);
  // Large targets keep their window: 0 and a floor below the box window train the same filter.
  sht::TranslationFilter a, b;
  sht::Params r = p;
  r.translation_filter_min_window = 100;  // the 60 px box's window is 150 px
  a.init(frame, kCentre, kSize, p);
  b.init(frame, kCentre, kSize, r);
  ASSERT_TRUE(a.detect(moved, kCentre, kSize, p));
  ASSERT_TRUE(b.detect(moved, kCentre, kSize, r));
  EXPECT_EQ(a.peak(), b.peak());
  EXPECT_EQ(a.psr(), b.psr());
}

TEST(TranslationFilter, RelativeResponseAtIsTheResponseOverThePeak) {
  const sht::Params p = smallLambda();
  const cv::Mat frame = scene(9);
  sht::TranslationFilter f;
  EXPECT_EQ(f.relativeResponseAt(kCentre), 0.0);  // never initialised
  f.init(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.initialised());
  EXPECT_FALSE(f.hasResponse());
  EXPECT_EQ(f.relativeResponseAt(kCentre), 0.0);  // no detect yet

  // The peak falls on a cell here with the whole-window filter (test 1), so its bilinear value
  // is the peak value (0.991 with the default, cut filter, whose peak is 0.11 px off a cell).
  ASSERT_TRUE(f.detect(frame, kCentre, kSize, wholeWindow(p)));
  EXPECT_NEAR(f.relativeResponseAt(f.peak()), 1.0, 1e-3);
  ASSERT_TRUE(f.detect(frame, kCentre, kSize, p));  // the rest with the default filter
  // Three σ of the desired Gaussian away (exp(−4.5) ≈ 0.01 there), in eight directions.
  const double cx = cellPx(f, kSize, p), cy = cellPxY(f, kSize, p);
  const double away = 3.0 * sigmaCells(f, p);
  for (int k = 0; k < 8; ++k) {
    const double a = k * 3.14159265358979 / 4.0;
    const cv::Point2d q = f.peak() + cv::Point2d(away * cx * std::cos(a), away * cy * std::sin(a));
    EXPECT_LT(f.relativeResponseAt(q), 0.2) << "at " << q;
  }

  // Off-centre detection: still 1 near the peak, and exactly the cells' values at the cells.
  const cv::Point2d search = kCentre + cv::Point2d(7, -5);
  ASSERT_TRUE(f.detect(frame, search, kSize, p));
  const cv::Mat& r = f.response();
  double vmin = 0.0, vmax = 0.0;
  cv::Point best;
  cv::minMaxLoc(r, &vmin, &vmax, nullptr, &best);
  EXPECT_DOUBLE_EQ(f.peakValue(), vmax);
  // The peak is within half a cell of the best cell on each axis: bilinear there is no less
  // than the response's fall over one cell allows; the desired Gaussian keeps
  // exp(−0.5·(0.5² + 0.5²)/σ²) at (½, ½) cell.
  const double sigma = sigmaCells(f, p);
  EXPECT_GT(f.relativeResponseAt(f.peak()), 0.8 * std::exp(-0.25 / (sigma * sigma)));
  EXPECT_LE(f.relativeResponseAt(f.peak()), 1.0 + 1e-6);
  const int hx = f.grid().width / 2, hy = f.grid().height / 2;
  auto cellPos = [&](double u, double v) {
    return search + cv::Point2d((u - hx) * cx, (v - hy) * cy);
  };
  EXPECT_NEAR(f.relativeResponseAt(cellPos(best.x, best.y)), 1.0, 1e-6);
  for (const cv::Point& c : {cv::Point(0, 0), cv::Point(5, 9), cv::Point(best.x + 3, best.y - 2),
                             cv::Point(f.grid().width - 1, f.grid().height - 1)}) {
    EXPECT_NEAR(f.relativeResponseAt(cellPos(c.x, c.y)), r.at<float>(c.y, c.x) / vmax, 1e-5)
        << "cell " << c;
  }
  // Half-way between two cells: their mean.
  EXPECT_NEAR(f.relativeResponseAt(cellPos(10.5, 12)),
              0.5 * (r.at<float>(12, 10) + r.at<float>(12, 11)) / vmax, 1e-5);
  // Outside the window, on each side: min / peak.
  const double w = f.grid().width, h = f.grid().height;
  for (const cv::Point2d& q : {cellPos(-1, hy), cellPos(w, hy), cellPos(hx, -0.5),
                               cellPos(hx, h - 0.5), cellPos(3 * w, 3 * h)}) {
    EXPECT_NEAR(f.relativeResponseAt(q), vmin / vmax, 1e-6) << "at " << q;
  }
  EXPECT_EQ(f.relativeResponseAt(cv::Point2d(NAN, 10)), vmin / vmax);

  // Gone after a failed detect and after reset().
  EXPECT_FALSE(f.detect(cv::Mat(), kCentre, kSize, p));
  EXPECT_EQ(f.relativeResponseAt(kCentre), 0.0);
  ASSERT_TRUE(f.detect(frame, kCentre, kSize, p));
  f.reset();
  EXPECT_FALSE(f.initialised());
  EXPECT_FALSE(f.hasResponse());
  EXPECT_EQ(f.relativeResponseAt(kCentre), 0.0);
}

// 4. The target grown or shrunk in place, the box scaled the same: the window is resampled to
// the same grid, so the peak stays on the centre, and it is stronger than with the old box.
TEST(TranslationFilter, FollowsTheBoxScale) {
  const sht::Params p = smallLambda();
  const cv::Mat frame = scene(13);
  sht::TranslationFilter f;
  f.init(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.initialised());
  for (double factor : {1.2, 1.0 / 1.2}) {
    const cv::Mat scaled = scaledAbout(frame, kCentre, factor);
    const cv::Size2d size(kSize.width * factor, kSize.height * factor);
    ASSERT_TRUE(f.detect(scaled, kCentre, size, p));
    EXPECT_LT(distance(f.peak(), kCentre), tolerance(f, size, p))
        << "scaled by " << factor << ": peak " << f.peak();
    const double matched = f.peakValue();
    ASSERT_TRUE(f.detect(scaled, kCentre, kSize, p));
    EXPECT_GT(matched, f.peakValue()) << "scaled by " << factor;
    // Scaled and moved: the box follows both.
    const cv::Point2d t(6, -4);
    ASSERT_TRUE(f.detect(shifted(scaled, t), kCentre, size, p));
    EXPECT_LT(distance(f.peak(), kCentre + t), tolerance(f, size, p))
        << "scaled by " << factor << " and shifted " << t << ": peak " << f.peak();
  }
}

// 5. Unusable input: false, no response, no crash; init on it leaves the filter uninitialised.
TEST(TranslationFilter, RefusesUnusableInput) {
  const sht::Params p;
  const cv::Mat frame = scene(17);
  cv::Mat grey, bgra;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame, bgra, cv::COLOR_BGR2BGRA);
  cv::Mat as_float;
  frame.convertTo(as_float, CV_32FC3);

  sht::TranslationFilter f;
  EXPECT_FALSE(f.detect(frame, kCentre, kSize, p));  // not initialised
  EXPECT_FALSE(f.hasResponse());
  f.update(frame, kCentre, kSize, p);  // no effect before init
  EXPECT_FALSE(f.initialised());

  struct Bad {
    const char* what;
    cv::Mat image;
    cv::Point2d centre;
    cv::Size2d size;
  };
  const std::vector<Bad> bad = {
      {"empty image", cv::Mat(), kCentre, kSize},
      {"grey image", grey, kCentre, kSize},
      {"BGRA image", bgra, kCentre, kSize},
      {"float image", as_float, kCentre, kSize},
      {"NaN centre x", frame, cv::Point2d(NAN, 100), kSize},
      {"infinite centre y", frame, cv::Point2d(100, INFINITY), kSize},
      {"zero width", frame, kCentre, cv::Size2d(0, 60)},
      {"zero height", frame, kCentre, cv::Size2d(60, 0)},
      {"negative size", frame, kCentre, cv::Size2d(-60, -60)},
      {"NaN size", frame, kCentre, cv::Size2d(NAN, 60)},
      {"infinite size", frame, kCentre, cv::Size2d(INFINITY, 60)},
      {"huge size", frame, kCentre, cv::Size2d(1e6, 1e6)},
  };
  for (const Bad& b : bad) {
    sht::TranslationFilter g;
    g.init(b.image, b.centre, b.size, p);
    EXPECT_FALSE(g.initialised()) << b.what;
    EXPECT_FALSE(g.detect(frame, kCentre, kSize, p)) << b.what;
    EXPECT_FALSE(g.hasResponse()) << b.what;
  }

  f.init(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.initialised());
  ASSERT_TRUE(f.detect(frame, kCentre, kSize, p));
  const cv::Mat before = f.response().clone();
  for (const Bad& b : bad) {
    ASSERT_TRUE(f.detect(frame, kCentre, kSize, p));
    EXPECT_FALSE(f.detect(b.image, b.centre, b.size, p)) << b.what;
    EXPECT_FALSE(f.hasResponse()) << b.what;
    EXPECT_TRUE(f.response().empty()) << b.what;
    EXPECT_EQ(f.relativeResponseAt(kCentre), 0.0) << b.what;
    // An update on it changes nothing.
    f.update(b.image, b.centre, b.size, p);
    ASSERT_TRUE(f.detect(frame, kCentre, kSize, p)) << b.what;
    EXPECT_EQ(cv::norm(f.response(), before, cv::NORM_INF), 0.0) << b.what;
  }
  // A bad init after a good one leaves it uninitialised.
  f.init(grey, kCentre, kSize, p);
  EXPECT_FALSE(f.initialised());
  EXPECT_FALSE(f.detect(frame, kCentre, kSize, p));

  // A box far outside the frame (border replicated) and a 1×1 box still give finite answers.
  f.init(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.detect(frame, cv::Point2d(-500, -500), kSize, p));
  EXPECT_TRUE(std::isfinite(f.peak().x) && std::isfinite(f.peak().y));
  EXPECT_TRUE(std::isfinite(f.peakValue()) && std::isfinite(f.psr()));
  sht::TranslationFilter tiny;
  tiny.init(frame, kCentre, cv::Size2d(1, 1), p);
  ASSERT_TRUE(tiny.initialised());
  ASSERT_TRUE(tiny.detect(frame, kCentre, cv::Size2d(1, 1), p));
  EXPECT_TRUE(std::isfinite(tiny.peak().x) && std::isfinite(tiny.peak().y));
}

// 6. Same frames, same answers: two filters, and one filter re-initialised after other use
// (its scratch buffers then hold other sizes).
TEST(TranslationFilter, IsDeterministic) {
  const sht::Params p;
  const cv::Mat frame = scene(19);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 5; ++k) frames.push_back(shifted(frame, cv::Point2d(2.5 * k, -1.5 * k)));

  sht::TranslationFilter used;
  used.init(scene(23, cv::Rect(100, 120, 90, 30)), cv::Point2d(144.5, 134.5), cv::Size2d(90, 30), p);
  ASSERT_TRUE(used.detect(frame, kCentre, cv::Size2d(90, 30), p));

  sht::TranslationFilter a, b;
  for (sht::TranslationFilter* f : {&a, &b, &used}) f->init(frames[0], kCentre, kSize, p);
  cv::Point2d ca = kCentre, cb = kCentre, cu = kCentre;
  for (size_t k = 1; k < frames.size(); ++k) {
    ASSERT_TRUE(a.detect(frames[k], ca, kSize, p));
    ASSERT_TRUE(b.detect(frames[k], cb, kSize, p));
    ASSERT_TRUE(used.detect(frames[k], cu, kSize, p));
    EXPECT_EQ(a.peak(), b.peak()) << "frame " << k;
    EXPECT_EQ(a.peak(), used.peak()) << "frame " << k;
    EXPECT_EQ(a.peakValue(), b.peakValue());
    EXPECT_EQ(a.psr(), b.psr());
    EXPECT_EQ(cv::norm(a.response(), b.response(), cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(a.response(), used.response(), cv::NORM_INF), 0.0);
    ca = a.peak();
    cb = b.peak();
    cu = used.peak();
    a.update(frames[k], ca, kSize, p);
    b.update(frames[k], cb, kSize, p);
    used.update(frames[k], cu, kSize, p);
  }
}

// 7. update(): with rate 1 the model is the one learnt on the new box (as a fresh init there);
// with rate 0 it is unchanged; repeated updates at rate r converge to the new box.
TEST(TranslationFilter, UpdateLearnsTheNewBox) {
  sht::Params p = smallLambda();
  const cv::Mat frame = scene(29);
  const cv::Point2d t(9, -6);
  const cv::Mat moved = scaledAbout(shifted(frame, t), kCentre + t, 1.1);
  const cv::Point2d c2 = kCentre + t;
  const cv::Size2d s2(kSize.width * 1.1, kSize.height * 1.1);

  sht::TranslationFilter fresh;
  fresh.init(moved, c2, s2, p);
  ASSERT_TRUE(fresh.detect(moved, c2, s2, p));

  // Before: the old model's answer on the new frame is not the fresh model's (the peak value
  // alone says little here: a linear filter's response on other features is not bounded by 1).
  sht::TranslationFilter f;
  f.init(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.detect(moved, c2, s2, p));
  EXPECT_GT(cv::norm(f.response(), fresh.response(), cv::NORM_INF), 1e-3);

  p.translation_filter_rate = 1.0;
  f.update(moved, c2, s2, p);
  // As a fresh init there: test 1's closed form on the whole-window filter (wholeWindow(); the
  // default, cut filter's peak is 0.125 px off, its value 0.733), and the very response of the
  // fresh model with the default filter.
  ASSERT_TRUE(f.detect(moved, c2, s2, wholeWindow(p)));
  EXPECT_LT(distance(f.peak(), c2), 1e-3) << f.peak();
  EXPECT_GT(f.peakValue(), 0.9);
  EXPECT_LE(f.peakValue(), 1.0 + 1e-3);
  ASSERT_TRUE(f.detect(moved, c2, s2, p));
  EXPECT_LT(cv::norm(f.response(), fresh.response(), cv::NORM_INF), 1e-5);

  // Rate 0: nothing learnt.
  p.translation_filter_rate = 0.0;
  f.update(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.detect(moved, c2, s2, p));
  EXPECT_LT(cv::norm(f.response(), fresh.response(), cv::NORM_INF), 1e-5);

  // Rate 0.5 ten times on the old frame: the new frame's share is 2⁻¹⁰, as a fresh init there.
  sht::TranslationFilter back;
  back.init(frame, kCentre, kSize, p);
  ASSERT_TRUE(back.detect(frame, kCentre, kSize, p));
  p.translation_filter_rate = 0.5;
  for (int k = 0; k < 10; ++k) f.update(frame, kCentre, kSize, p);
  ASSERT_TRUE(f.detect(frame, kCentre, kSize, p));
  EXPECT_LT(distance(f.peak(), kCentre), tolerance(f, kSize, p));
  EXPECT_NEAR(f.peakValue(), back.peakValue(), 0.02);
}

// 8. Real video: Bird2's first 25 frames, the filter alone (its peak is the next centre, an
// update every frame at the default rate). The centre error must stay below a quarter of the
// box diagonal (the box still overlaps the truth by well over half).
TEST(TranslationFilter, FollowsBird2) {
  std::vector<sht::Sequence> seqs;
  std::string err;
  ASSERT_TRUE(sht::loadSequences(kBird2, "", &seqs, &err)) << err;
  ASSERT_FALSE(seqs.empty());
  const sht::Sequence& seq = seqs[0];
  const int n = std::min<int>(25, static_cast<int>(seq.frames.size()));
  ASSERT_GE(n, 20);
  const sht::Params p;
  // OTB boxes are 1-based top-left: centre (x − 1) + (w − 1)/2 in pixel-centre coordinates.
  auto truthCentre = [&](int k) {
    const cv::Rect2d& g = seq.groundtruth[static_cast<size_t>(k)];
    return cv::Point2d(g.x - 1 + (g.width - 1) / 2.0, g.y - 1 + (g.height - 1) / 2.0);
  };
  const cv::Rect2d& g0 = seq.groundtruth[0];
  const cv::Size2d size(g0.width, g0.height);
  const double bound = 0.25 * std::hypot(size.width, size.height);
  sht::TranslationFilter f;
  f.init(cv::imread(seq.frames[0]), truthCentre(0), size, p);
  ASSERT_TRUE(f.initialised());
  cv::Point2d centre = truthCentre(0);
  double worst = 0.0;
  for (int k = 1; k < n; ++k) {
    const cv::Mat frame = cv::imread(seq.frames[static_cast<size_t>(k)]);
    ASSERT_FALSE(frame.empty());
    ASSERT_TRUE(f.detect(frame, centre, size, p)) << "frame " << k + 1;
    centre = f.peak();
    const double e = distance(centre, truthCentre(k));
    worst = std::max(worst, e);
    EXPECT_LT(e, bound) << "frame " << k + 1 << ": " << centre << ", truth " << truthCentre(k);
    f.update(frame, centre, size, p);
  }
  std::printf("Bird2, translation filter alone, %d frames: worst centre error %.2f px (bound %.1f)\n",
              n, worst, bound);
}

// 9. The tracker runs the filter only when use_translation_filter is on (stage "translation"),
// switches it off and on mid-track, and gives the same results for the same parameters.
namespace {

struct TrackerRun {
  std::vector<sht::TrackResult> results;
};

TrackerRun trackBird2(const sht::Params& p, int n, int switch_at = -1) {
  std::vector<sht::Sequence> seqs;
  std::string err;
  EXPECT_TRUE(sht::loadSequences(kBird2, "", &seqs, &err)) << err;
  TrackerRun run;
  if (seqs.empty()) return run;
  const sht::Sequence& seq = seqs[0];
  sht::Tracker t(p);
  sht::Params q = p;
  for (int k = 0; k < n && k < static_cast<int>(seq.frames.size()); ++k) {
    const cv::Mat frame = cv::imread(seq.frames[static_cast<size_t>(k)]);
    if (k == switch_at) {
      q.use_translation_filter = !q.use_translation_filter;
      EXPECT_TRUE(t.setParams(q));
    }
    if (k == 0) {
      const cv::Rect2d& g = seq.groundtruth[0];
      run.results.push_back(t.init(frame, cv::Rect2d(g.x - 1, g.y - 1, g.width, g.height)));
    } else {
      run.results.push_back(t.update(frame));
    }
    EXPECT_TRUE(run.results.back().ok) << run.results.back().error;
  }
  return run;
}

}  // namespace

TEST(TranslationFilter, TrackerRunsAndTimesItOnlyWhenOn) {
  const int n = 8;
  for (bool on : {false, true}) {
    sht::Params p;
    p.use_translation_filter = on;
    const TrackerRun a = trackBird2(p, n);
    const TrackerRun b = trackBird2(p, n);
    ASSERT_EQ(a.results.size(), static_cast<size_t>(n));
    ASSERT_EQ(b.results.size(), a.results.size());
    for (size_t k = 1; k < a.results.size(); ++k) {
      const sht::TrackResult& r = a.results[k];
      EXPECT_EQ(r.timings_ms.count("translation"), on ? 1u : 0u) << "frame " << k + 1;
      EXPECT_EQ(r.cpu_timings_ms.count("translation"), on ? 1u : 0u) << "frame " << k + 1;
      EXPECT_TRUE(std::isfinite(r.box.x) && std::isfinite(r.box.y) && std::isfinite(r.box.width));
      // Same parameters, same frames: the same results.
      EXPECT_EQ(r.box, b.results[k].box) << "on=" << on << " frame " << k + 1;
      EXPECT_EQ(r.confidence, b.results[k].confidence) << "on=" << on << " frame " << k + 1;
      EXPECT_EQ(r.status, b.results[k].status) << "on=" << on << " frame " << k + 1;
    }
  }
}

TEST(TranslationFilter, TrackerSwitchesItOffAndOnMidTrack) {
  const int n = 6, at = 3;
  for (bool start_on : {false, true}) {
    sht::Params p;
    p.use_translation_filter = start_on;
    const TrackerRun a = trackBird2(p, n, at);
    const TrackerRun b = trackBird2(p, n, at);
    ASSERT_EQ(a.results.size(), static_cast<size_t>(n));
    for (int k = 1; k < n; ++k) {
      const bool on = k < at ? start_on : !start_on;
      const sht::TrackResult& r = a.results[static_cast<size_t>(k)];
      EXPECT_EQ(r.timings_ms.count("translation"), on ? 1u : 0u)
          << "started " << (start_on ? "on" : "off") << ", frame " << k + 1;
      EXPECT_TRUE(std::isfinite(r.box.x) && std::isfinite(r.box.y) && std::isfinite(r.box.width));
      EXPECT_EQ(r.box, b.results[static_cast<size_t>(k)].box) << "frame " << k + 1;
    }
  }
}

// update_min_psr: a PSR no frame reaches stops every model learning, exactly as a confidence no
// frame reaches does; without the translation filter it changes nothing.
TEST(TranslationFilter, UpdateMinPsrStopsEveryModelLearning) {
  const int n = 12;
  sht::Params by_psr;
  by_psr.update_min_psr = 1000.0;
  sht::Params by_confidence;
  by_confidence.update_min_confidence = 1.0;
  const TrackerRun a = trackBird2(by_psr, n);
  const TrackerRun b = trackBird2(by_confidence, n);
  const TrackerRun learning = trackBird2(sht::Params(), n);
  ASSERT_EQ(a.results.size(), static_cast<size_t>(n));
  ASSERT_EQ(b.results.size(), a.results.size());
  ASSERT_EQ(learning.results.size(), a.results.size());
  int differ = 0;
  for (size_t k = 1; k < a.results.size(); ++k) {
    EXPECT_EQ(a.results[k].box, b.results[k].box) << "frame " << k + 1;
    EXPECT_EQ(a.results[k].confidence, b.results[k].confidence) << "frame " << k + 1;
    differ += a.results[k].box != learning.results[k].box;
  }
  EXPECT_GT(differ, 0) << "learning never moved a box: the comparison shows nothing";
  sht::Params off = by_psr;
  off.use_translation_filter = false;
  sht::Params off_default;
  off_default.use_translation_filter = false;
  const TrackerRun c = trackBird2(off, n);
  const TrackerRun d = trackBird2(off_default, n);
  ASSERT_EQ(c.results.size(), d.results.size());
  for (size_t k = 1; k < c.results.size(); ++k) {
    EXPECT_EQ(c.results[k].box, d.results[k].box) << "filter off, frame " << k + 1;
  }
}

// 13. Staple's colour merge (translation_filter_colour_weight, on by default): the merged peak
// still follows a shifted image; filterPsr() is the PSR of the filter alone on the same window
// (what the filter without the merge reports as psr()), and psr() is the merged map's.
TEST(TranslationFilter, ColourMergeKeepsTheFilterPsrApart) {
  sht::Params merged = smallLambda();
  merged.translation_filter_colour_weight = 0.1;
  const sht::Params alone = smallLambda();
  const cv::Mat frame = scene(5);
  sht::TranslationFilter f;
  f.init(frame, kCentre, kSize, merged);
  ASSERT_TRUE(f.initialised());
  const double tol = tolerance(f, kSize, merged);
  int merged_lower = 0;
  const std::vector<cv::Point2d> shifts = {{0, 0}, {4.5, 2.5}, {-7, 5}, {10, -8}, {-13, -11}};
  for (const cv::Point2d& t : shifts) {
    const cv::Mat moved = shifted(frame, t);
    ASSERT_TRUE(f.detect(moved, kCentre, kSize, alone)) << t;
    const double psr_alone = f.psr();
    const cv::Mat response_alone = f.response().clone();
    EXPECT_EQ(f.filterPsr(), psr_alone) << t;
    ASSERT_TRUE(f.detect(moved, kCentre, kSize, merged)) << t;
    EXPECT_LT(distance(f.peak(), kCentre + t), tol)
        << "shift " << t << ": peak " << f.peak() << ", truth " << kCentre + t;
    EXPECT_EQ(f.filterPsr(), psr_alone) << t;
    EXPECT_NE(f.psr(), psr_alone) << t;
    EXPECT_GT(cv::norm(f.response(), response_alone, cv::NORM_INF), 1e-3) << t;
    merged_lower += f.psr() < psr_alone;
  }
  EXPECT_GT(merged_lower, 0) << "the merge never lowered the PSR: the two are not told apart";
}
