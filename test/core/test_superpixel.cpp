// Superpixel HSV matching (paper §V-A) and the joint likelihood (eq. condce).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sht_tracker/geometry.hpp"
#include "sht_tracker/superpixel_matching.hpp"
#include "core/work_pool.hpp"

namespace {

// Hand-written eq. (hisbin) for one value on one channel: exp(−k (s − c_j)²), c = 0.1..0.9.
std::vector<double> binsOf(double s, double k) {
  std::vector<double> out;
  for (double c : {0.1, 0.3, 0.5, 0.7, 0.9}) out.push_back(std::exp(-k * (s - c) * (s - c)));
  return out;
}

// Same for the hue channel, distance taken around the circle (kCircularHue).
std::vector<double> circularHueBins(double hue) {
  std::vector<double> out;
  for (double c : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const double d = std::min(std::abs(hue - c), 1.0 - std::abs(hue - c));
    out.push_back(std::exp(-10.0 * d * d));
  }
  return out;
}

// 200×200 image: left half red, right half blue (BGR).
cv::Mat redBlueImage() {
  cv::Mat img(200, 200, CV_8UC3, cv::Scalar(255, 0, 0));
  img.colRange(0, 100).setTo(cv::Scalar(0, 0, 255));
  return img;
}

// Scene for the per-patch / union comparison: a three-colour target on a noisy background.
cv::Mat syntheticScene() {
  cv::Mat img(240, 320, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, cv::Scalar(60, 90, 40), cv::Scalar(120, 160, 100));
  cv::GaussianBlur(img, img, cv::Size(9, 9), 3.0);
  cv::rectangle(img, cv::Rect(140, 90, 40, 20), cv::Scalar(30, 30, 220), cv::FILLED);    // red
  cv::rectangle(img, cv::Rect(140, 110, 40, 20), cv::Scalar(40, 220, 240), cv::FILLED);  // yellow
  cv::rectangle(img, cv::Rect(140, 130, 40, 20), cv::Scalar(200, 60, 30), cv::FILLED);   // blue
  return img;
}

double spearman(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  auto ranks = [](const Eigen::VectorXf& v) {
    std::vector<int> idx(static_cast<size_t>(v.size()));
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](int i, int j) { return v(i) < v(j); });
    Eigen::VectorXd r(v.size());
    for (size_t i = 0; i < idx.size(); ++i) r(idx[i]) = static_cast<double>(i);
    return r;
  };
  const Eigen::VectorXd ra = ranks(a), rb = ranks(b);
  const Eigen::VectorXd ca = ra.array() - ra.mean(), cb = rb.array() - rb.mean();
  return ca.dot(cb) / (ca.norm() * cb.norm());
}

}  // namespace

TEST(SoftHistogram, HandComputedValues) {
  const std::vector<cv::Vec3f> colours = {cv::Vec3f(0.1f, 0.5f, 0.9f), cv::Vec3f(0.3f, 0.2f, 1.0f)};
  const Eigen::VectorXf h = sht::softHsvHistogram(colours, 10.0, /*circular_hue=*/false);
  ASSERT_EQ(h.size(), sht::kHistogramLength);
  // H: 0.1 and 0.3; S: 0.5 and 0.2; V: 0.9 and 1.0.
  const double expected[15] = {1.0 + std::exp(-0.4),
                               std::exp(-0.4) + 1.0,
                               std::exp(-1.6) + std::exp(-0.4),
                               std::exp(-3.6) + std::exp(-1.6),
                               std::exp(-6.4) + std::exp(-3.6),
                               std::exp(-1.6) + std::exp(-0.1),
                               std::exp(-0.4) + std::exp(-0.1),
                               1.0 + std::exp(-0.9),
                               std::exp(-0.4) + std::exp(-2.5),
                               std::exp(-1.6) + std::exp(-4.9),
                               std::exp(-6.4) + std::exp(-8.1),
                               std::exp(-3.6) + std::exp(-4.9),
                               std::exp(-1.6) + std::exp(-2.5),
                               std::exp(-0.4) + std::exp(-0.9),
                               1.0 + std::exp(-0.1)};
  for (int i = 0; i < 15; ++i) EXPECT_NEAR(h(i), expected[i], 1e-5) << "bin " << i;
}

TEST(SoftHistogram, CircularHueWrapsAround) {
  const std::vector<cv::Vec3f> colours = {cv::Vec3f(0.95f, 0.0f, 0.0f)};
  const Eigen::VectorXf linear = sht::softHsvHistogram(colours, 10.0, false);
  const Eigen::VectorXf circular = sht::softHsvHistogram(colours, 10.0, true);
  // Linear distances 0.85 .. 0.05; around the circle 0.15, 0.35, 0.45, 0.25, 0.05.
  EXPECT_NEAR(linear(0), std::exp(-10.0 * 0.85 * 0.85), 1e-6);
  EXPECT_NEAR(circular(0), std::exp(-10.0 * 0.15 * 0.15), 1e-6);
  EXPECT_NEAR(circular(1), std::exp(-10.0 * 0.35 * 0.35), 1e-6);
  EXPECT_NEAR(circular(2), std::exp(-10.0 * 0.45 * 0.45), 1e-6);
  EXPECT_NEAR(circular(4), linear(4), 1e-7);
  // S and V are not circular.
  EXPECT_NEAR(circular(5), std::exp(-10.0 * 0.01), 1e-6);
  EXPECT_NEAR(circular(9), linear(9), 1e-7);
  // Hue 0 and hue 1 are the same colour around the circle.
  const Eigen::VectorXf h0 = sht::softHsvHistogram({cv::Vec3f(0.0f, 1.0f, 1.0f)}, 10.0, true);
  const Eigen::VectorXf h1 = sht::softHsvHistogram({cv::Vec3f(1.0f, 1.0f, 1.0f)}, 10.0, true);
  EXPECT_LT((h0 - h1).norm(), 1e-6);
}

TEST(SoftHistogram, WeightsScaleEachSuperpixel) {
  const cv::Vec3f a(0.2f, 0.4f, 0.6f), b(0.8f, 0.1f, 0.3f);
  const std::vector<float> w = {0.5f, 2.0f};
  const Eigen::VectorXf h = sht::softHsvHistogram({a, b}, 10.0, true, &w);
  const Eigen::VectorXf expected =
      0.5f * sht::softHsvHistogram({a}, 10.0, true) + 2.0f * sht::softHsvHistogram({b}, 10.0, true);
  EXPECT_LT((h - expected).norm(), 1e-5);
  const std::vector<float> wrong_size = {3.0f};
  EXPECT_LT((sht::softHsvHistogram({a, b}, 10.0, true, &wrong_size) -
             sht::softHsvHistogram({a, b}, 10.0, true))
                .norm(),
            1e-6);
  const std::vector<float> zero_and_nan = {0.0f, std::nanf("")};
  EXPECT_EQ(sht::softHsvHistogram({a, b}, 10.0, true, &zero_and_nan).squaredNorm(), 0.0f);
}

TEST(SoftHistogram, EmptyAndNonFiniteColours) {
  EXPECT_EQ(sht::softHsvHistogram({}, 10.0).squaredNorm(), 0.0f);
  const Eigen::VectorXf h = sht::softHsvHistogram(
      {cv::Vec3f(std::nanf(""), 0.5f, 0.5f), cv::Vec3f(0.5f, 0.5f, 0.5f)}, 10.0);
  EXPECT_TRUE(h.allFinite());
  EXPECT_NEAR(h(2), 1.0, 1e-6);  // only the finite colour counts
}

TEST(Similarity, CosineAndErrorTransform) {
  Eigen::VectorXf a = Eigen::VectorXf::Zero(15), b = Eigen::VectorXf::Zero(15);
  a(0) = 1.0f;
  b(0) = 1.0f;
  b(1) = 1.0f;
  EXPECT_NEAR(sht::cosineSimilarity(a, b), 1.0 / std::sqrt(2.0), 1e-7);
  EXPECT_NEAR(sht::cosineSimilarity(b, 3.0f * b), 1.0, 1e-7);
  EXPECT_EQ(sht::cosineSimilarity(a, Eigen::VectorXf::Zero(15)), 0.0);
  EXPECT_EQ(sht::cosineSimilarity(a, Eigen::VectorXf::Ones(3)), 0.0);  // size mismatch
  Eigen::VectorXf n = a;
  n(3) = std::nanf("");
  EXPECT_EQ(sht::cosineSimilarity(n, b), 0.0);
  EXPECT_NEAR(sht::histogramError(0.5, 1.0), 1.0 / 1.5, 1e-12);  // e_h = 1/(k_h + L_h)
  EXPECT_NEAR(sht::histogramError(1.0, 0.25), 0.8, 1e-12);
  EXPECT_GT(sht::histogramError(0.2, 1.0), sht::histogramError(0.9, 1.0));  // less alike, larger
}

TEST(Superpixels, RegionSize) {
  EXPECT_EQ(sht::slicRegionSize(32, 16), 8);
  EXPECT_EQ(sht::slicRegionSize(24, 16), 6);
  EXPECT_EQ(sht::slicRegionSize(100, 25), 20);
  EXPECT_EQ(sht::slicRegionSize(8, 400), 2);  // never below 2
}

TEST(Superpixels, UniformPatchGivesItsColour) {
  sht::Params p;
  const cv::Mat patch(32, 32, CV_8UC3, cv::Scalar(0, 0, 255));  // pure red: HSV (0, 1, 1)
  cv::Mat labels;
  const std::vector<cv::Vec3f> colours =
      sht::SuperpixelMatcher::superpixelColours(patch, p, &labels);
  ASSERT_GE(colours.size(), 4u);
  EXPECT_EQ(labels.type(), CV_32S);
  EXPECT_EQ(labels.size(), patch.size());
  for (const cv::Vec3f& c : colours) {
    EXPECT_NEAR(c[0], 0.0, 1e-6);
    EXPECT_NEAR(c[1], 1.0, 1e-6);
    EXPECT_NEAR(c[2], 1.0, 1e-6);
  }
  // Hue scaling: OpenCV's 8-bit hue is 0..180; here H must be in [0, 1]. Pure green is 1/3.
  const cv::Mat green(32, 32, CV_8UC3, cv::Scalar(0, 255, 0));
  const std::vector<cv::Vec3f> g = sht::SuperpixelMatcher::superpixelColours(green, p);
  ASSERT_FALSE(g.empty());
  EXPECT_NEAR(g[0][0], 1.0 / 3.0, 1e-5);
  // Grey: saturation 0, value = grey level.
  const cv::Mat grey(32, 32, CV_8UC3, cv::Scalar(51, 51, 51));
  const std::vector<cv::Vec3f> gr = sht::SuperpixelMatcher::superpixelColours(grey, p);
  ASSERT_FALSE(gr.empty());
  EXPECT_NEAR(gr[0][1], 0.0, 1e-6);
  EXPECT_NEAR(gr[0][2], 0.2, 1e-6);
}

TEST(Superpixels, HalfRedHalfBlueThroughTheWholePath) {
  sht::Params p;
  p.superpixel_mode = static_cast<int>(sht::SuperpixelMode::kPerPatch);
  const cv::Mat img = redBlueImage();
  // Box x = 68..131 (width 64) straddles the edge at x = 100 evenly.
  const sht::AffineState s = sht::boxToState(cv::Rect2d(68, 68, 64, 64), p.template_size);
  sht::SuperpixelMatcher matcher;
  Eigen::MatrixXf h;
  Eigen::VectorXf e;
  matcher.score(img, {s}, p, &h, &e);
  ASSERT_EQ(h.rows(), sht::kHistogramLength);
  ASSERT_EQ(h.cols(), 1);
  // Every superpixel is pure red (H 0) or pure blue (H 240/360), S = V = 1. N follows from
  // the V bin 0.9 (each superpixel adds exp(−10·0.1²)), N_blue from the hue bin 0.7.
  const double n = h(14) / std::exp(-0.1);
  EXPECT_NEAR(n, std::round(n), 1e-3);
  EXPECT_GE(n, 12.0);  // about num_superpixels = 16
  EXPECT_LE(n, 20.0);
  const std::vector<double> red = circularHueBins(0.0), blue = circularHueBins(2.0 / 3.0);
  const double n_blue = (h(3) - std::round(n) * red[3]) / (blue[3] - red[3]);
  EXPECT_NEAR(n_blue, std::round(n_blue), 1e-3);
  EXPECT_NEAR(n_blue, n / 2.0, 1.01);  // the edge halves the patch
  const double n_red = std::round(n) - std::round(n_blue);
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(
        h(j),
        n_red * red[static_cast<size_t>(j)] + std::round(n_blue) * blue[static_cast<size_t>(j)],
        1e-3)
        << "hue bin " << j;
  }
  // Red (hue 0) lands equally in bins 0.1 and 0.9 around the circle; blue peaks at 0.7.
  EXPECT_NEAR(red[0], red[4], 1e-12);
  EXPECT_GT(h(3), h(2));
  EXPECT_GT(h(3), h(1));
  // S and V: every superpixel has S = V = 1.
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(h(5 + j), n * binsOf(1.0, 10.0)[static_cast<size_t>(j)], 1e-3);
    EXPECT_NEAR(h(10 + j), n * binsOf(1.0, 10.0)[static_cast<size_t>(j)], 1e-3);
  }
  // Before init the histogram cue is neutral: e_h = 1/(k_h + 0).
  EXPECT_NEAR(e(0), 1.0 / p.histogram_error_offset, 1e-6);
  // The display image is the patch with contours.
  const cv::Mat& seg = matcher.lastSegmentation();
  ASSERT_EQ(seg.type(), CV_8UC3);
  // Enlarged by an integer factor to at least 96 pixels: 32 → 96.
  EXPECT_EQ(seg.size(), cv::Size(96, 96));
  cv::Mat yellow;
  cv::inRange(seg, cv::Scalar(0, 255, 255), cv::Scalar(0, 255, 255), yellow);
  EXPECT_GT(cv::countNonZero(yellow), 0);
}

TEST(Superpixels, TemplateFromInitAndUpdate) {
  sht::Params p;
  p.template_anchor = 0.0;  // the paper's eq. (htupdate)
  const cv::Mat img = redBlueImage();
  const sht::AffineState on_red = sht::boxToState(cv::Rect2d(10, 50, 60, 60), p.template_size);
  const sht::AffineState on_blue = sht::boxToState(cv::Rect2d(130, 50, 60, 60), p.template_size);
  const sht::AffineState straddle = sht::boxToState(cv::Rect2d(68, 50, 64, 64), p.template_size);
  sht::SuperpixelMatcher matcher;
  EXPECT_FALSE(matcher.initialised());
  matcher.init(img, on_red, p);
  ASSERT_TRUE(matcher.initialised());
  Eigen::MatrixXf h;
  Eigen::VectorXf e;
  matcher.score(img, {on_red, straddle, on_blue}, p, &h, &e);
  EXPECT_NEAR(e(0), 1.0 / (p.histogram_error_offset + 1.0), 1e-5);  // same colours: L_h = 1
  EXPECT_LT(e(0), e(1));
  EXPECT_LT(e(1), e(2));
  // H_t ← γH_t + (1 − γ)H*.
  const Eigen::VectorXf before = matcher.histogramTemplate();
  matcher.updateTemplate(h.col(2), p);
  const Eigen::VectorXf expected = 0.95f * before + 0.05f * h.col(2);
  EXPECT_LT((matcher.histogramTemplate() - expected).norm(), 1e-5);
  // Bad updates are ignored.
  matcher.updateTemplate(Eigen::VectorXf::Ones(3), p);
  Eigen::VectorXf nan_h = h.col(1);
  nan_h(2) = std::nanf("");
  matcher.updateTemplate(nan_h, p);
  EXPECT_LT((matcher.histogramTemplate() - expected).norm(), 1e-5);
}

TEST(Superpixels, AnchoredTemplateKeepsTheFirstHistogram) {
  const cv::Mat img = redBlueImage();
  sht::Params p;
  const sht::AffineState on_red = sht::boxToState(cv::Rect2d(10, 50, 60, 60), p.template_size);
  const sht::AffineState on_blue = sht::boxToState(cv::Rect2d(130, 50, 60, 60), p.template_size);
  Eigen::MatrixXf h;
  Eigen::VectorXf e;
  for (double rho : {0.0, 0.3, 0.8, 1.0}) {
    p.template_anchor = rho;
    sht::SuperpixelMatcher matcher;
    matcher.init(img, on_red, p);
    ASSERT_TRUE(matcher.initialised());
    matcher.score(img, {on_red, on_blue}, p, &h, &e);
    const Eigen::VectorXf red = h.col(0), blue = h.col(1);
    EXPECT_LT((matcher.initialTemplate() - red).norm(), 1e-5);
    // One update: H_t ← γH_t + (1 − γ)((1 − ρ)H* + ρH_1), H_t = H_1 = red before it.
    matcher.updateTemplate(blue, p);
    const float r = static_cast<float>(rho);
    const Eigen::VectorXf one = 0.95f * red + 0.05f * ((1.0f - r) * blue + r * red);
    EXPECT_LT((matcher.histogramTemplate() - one).norm(), 1e-5) << "rho " << rho;
    // Learning blue for ever converges to (1 − ρ)·blue + ρ·red, not to blue.
    for (int i = 0; i < 2000; ++i) matcher.updateTemplate(blue, p);
    const Eigen::VectorXf limit = (1.0f - r) * blue + r * red;
    EXPECT_LT((matcher.histogramTemplate() - limit).norm(), 1e-3 * limit.norm()) << "rho " << rho;
    EXPECT_LT((matcher.initialTemplate() - red).norm(), 1e-5);  // H_1 itself never moves
  }
}

TEST(Superpixels, PerPatchAndUnionAgreeRoughly) {
  const cv::Mat img = syntheticScene();
  sht::Params per, uni;
  per.superpixel_mode = static_cast<int>(sht::SuperpixelMode::kPerPatch);
  uni.superpixel_mode = static_cast<int>(sht::SuperpixelMode::kUnion);
  // The bounds below were set at 32 px patches and 5 SLIC iterations (the defaults until the
  // 16 px / 1 iteration ones); at 16 px / 1 iteration the two modes agree less closely
  // (mean cosine 0.960, two candidates at 0.88-0.90), so the comparison keeps its settings.
  for (sht::Params* q : {&per, &uni}) {
    q->superpixel_patch_size = 32;
    q->slic_iterations = 5;
  }
  const sht::AffineState target = sht::boxToState(cv::Rect2d(140, 90, 40, 60), 32);
  std::vector<sht::AffineState> candidates;
  std::mt19937 rng(4);
  std::normal_distribution<double> shift(0.0, 12.0);
  candidates.push_back(target);
  for (int i = 0; i < 40; ++i) {
    sht::AffineState s = target;
    s.cx += shift(rng);
    s.cy += shift(rng);
    candidates.push_back(s);
  }
  sht::SuperpixelMatcher a, b;
  a.init(img, target, per);
  b.init(img, target, uni);
  Eigen::MatrixXf ha, hb;
  Eigen::VectorXf ea, eb;
  a.score(img, candidates, per, &ha, &ea);
  b.score(img, candidates, uni, &hb, &eb);
  // The two templates describe the same colours.
  EXPECT_GT(sht::cosineSimilarity(a.histogramTemplate(), b.histogramTemplate()), 0.97);
  // Candidate by candidate the histograms agree, the candidates are ranked alike, e_h grows
  // with the distance to the target, and the target scores (near) best in both.
  double mean_cos = 0.0;
  Eigen::VectorXf distance(static_cast<int>(candidates.size()));
  for (int i = 0; i < distance.size(); ++i) {
    const double c = sht::cosineSimilarity(ha.col(i), hb.col(i));
    EXPECT_GT(c, 0.9) << "candidate " << i;
    mean_cos += c / distance.size();
    distance(i) = static_cast<float>(std::hypot(candidates[static_cast<size_t>(i)].cx - target.cx,
                                                candidates[static_cast<size_t>(i)].cy - target.cy));
  }
  EXPECT_GT(mean_cos, 0.98);
  EXPECT_GT(spearman(ea, eb), 0.7);
  EXPECT_GT(spearman(ea, distance), 0.6);
  EXPECT_GT(spearman(eb, distance), 0.6);
  int best_a = 0, best_b = 0;
  ea.minCoeff(&best_a);
  eb.minCoeff(&best_b);
  for (int best : {best_a, best_b}) {
    EXPECT_LT(std::hypot(candidates[static_cast<size_t>(best)].cx - target.cx,
                         candidates[static_cast<size_t>(best)].cy - target.cy),
              8.0);
  }
  EXPECT_FALSE(b.lastSegmentation().empty());
}

TEST(Superpixels, ScoresWithAPoolEqualTheSerialCallBitForBit) {
  // kPerPatch hands chunks of candidates to the pool's threads: for 1-3 threads, candidate
  // counts not a multiple of the thread count, some candidates invalid or outside the image,
  // three patch sizes, every histogram and error equals the serial call's.
  const cv::Mat img = syntheticScene();
  const sht::AffineState target = sht::boxToState(cv::Rect2d(140, 90, 40, 60), 32);
  sht::detail::WorkPool pools[] = {sht::detail::WorkPool(1), sht::detail::WorkPool(2),
                                   sht::detail::WorkPool(3)};
  std::mt19937 rng(9);
  std::normal_distribution<double> shift(0.0, 20.0);
  for (int patch : {16, 9, 32}) {
    sht::Params p;
    p.superpixel_mode = static_cast<int>(sht::SuperpixelMode::kPerPatch);
    p.superpixel_patch_size = patch;
    for (int n : {1, 2, 7, 70}) {
      std::vector<sht::AffineState> candidates;
      for (int i = 0; i < n; ++i) {
        sht::AffineState s = target;
        s.cx += shift(rng);
        s.cy += shift(rng);
        if (i % 11 == 5) s.scale = std::nan("");  // invalid: zero histogram
        if (i % 13 == 6) s.cx = -500.0;           // outside the image
        candidates.push_back(s);
      }
      sht::SuperpixelMatcher serial_matcher;
      serial_matcher.init(img, target, p);
      Eigen::MatrixXf serial_h;
      Eigen::VectorXf serial_e;
      serial_matcher.score(img, candidates, p, &serial_h, &serial_e);
      for (auto& pool : pools) {
        sht::SuperpixelMatcher m;
        m.init(img, target, p);
        Eigen::MatrixXf h;
        Eigen::VectorXf e;
        for (int repeat = 0; repeat < 2; ++repeat) {  // the second call reuses the buffers
          m.score(img, candidates, p, &h, &e, &pool);
          ASSERT_TRUE(h == serial_h) << "patch " << patch << " n " << n << " threads " << pool.size();
          ASSERT_TRUE(e == serial_e) << "patch " << patch << " n " << n << " threads " << pool.size();
        }
        const cv::Mat& a = m.lastSegmentation();
        const cv::Mat& b = serial_matcher.lastSegmentation();
        ASSERT_EQ(a.size(), b.size());
        if (!b.empty()) {
          EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
        }
      }
    }
  }
}

TEST(Superpixels, BadInputDoesNotCrash) {
  sht::Params p;
  const cv::Mat img = redBlueImage();
  const sht::AffineState s = sht::boxToState(cv::Rect2d(68, 68, 64, 64), p.template_size);
  for (int mode : {0, 1}) {
    p.superpixel_mode = mode;
    sht::SuperpixelMatcher m;
    m.init(cv::Mat(), s, p);
    EXPECT_FALSE(m.initialised());
    m.init(cv::Mat(50, 50, CV_8UC1, cv::Scalar(3)), s, p);
    EXPECT_FALSE(m.initialised());
    sht::AffineState nan_state = s;
    nan_state.cx = std::nan("");
    m.init(img, nan_state, p);
    EXPECT_FALSE(m.initialised());
    m.init(img, s, p);
    ASSERT_TRUE(m.initialised());
    Eigen::MatrixXf h;
    Eigen::VectorXf e;
    m.score(img, {}, p, &h, &e);
    EXPECT_EQ(h.rows(), sht::kHistogramLength);
    EXPECT_EQ(h.cols(), 0);
    EXPECT_EQ(e.size(), 0);
    m.score(cv::Mat(), {s, s}, p, &h, &e);  // empty image: neutral scores
    ASSERT_EQ(e.size(), 2);
    EXPECT_NEAR(e(0), 1.0 / p.histogram_error_offset, 1e-6);
    EXPECT_EQ(h.squaredNorm(), 0.0f);
    sht::AffineState far = s;
    far.cx = -5000.0;  // entirely outside the image
    m.score(img, {nan_state, s, far}, p, &h, &e);
    ASSERT_EQ(e.size(), 3);
    EXPECT_TRUE(e.allFinite());
    EXPECT_EQ(h.col(0).squaredNorm(), 0.0f);
    EXPECT_LT(e(1), e(0));
    sht::AffineState zero_scale = s;
    zero_scale.scale = 0.0;
    m.score(img, {zero_scale}, p, &h, &e);
    EXPECT_TRUE(e.allFinite());
  }
}

TEST(JointLikelihood, HandExampleOrdering) {
  Eigen::VectorXf e1(3), e2(3);
  e1 << 1.0f, 2.0f, 3.0f;
  e2 << 0.6f, 0.5f, 0.9f;
  // Normalised: e1 → (0, 0.5, 1), e2 → (0.25, 0, 1).
  const Eigen::VectorXf p = sht::jointLikelihood(e1, e2, 0.5);
  ASSERT_EQ(p.size(), 3);
  EXPECT_NEAR(p(0), std::exp(-0.125), 1e-6);
  EXPECT_NEAR(p(1), std::exp(-0.25), 1e-6);
  EXPECT_NEAR(p(2), std::exp(-1.0), 1e-6);
  // μ1 = 0.1 lets the colour cue win: candidate 1 first.
  const Eigen::VectorXf q = sht::jointLikelihood(e1, e2, 0.1);
  EXPECT_GT(q(1), q(0));
  EXPECT_NEAR(q(1), std::exp(-0.05), 1e-6);
  // μ1 = 1: the L2-RLS error alone.
  const Eigen::VectorXf r = sht::jointLikelihood(e1, e2, 1.0);
  EXPECT_NEAR(r(0), 1.0, 1e-7);
  EXPECT_NEAR(r(1), std::exp(-0.5), 1e-6);
}

TEST(JointLikelihood, ZeroRangeAndBadInput) {
  Eigen::VectorXf e1(3), e2 = Eigen::VectorXf::Constant(3, 0.7f);
  e1 << 0.1f, 0.3f, 0.2f;
  const Eigen::VectorXf p = sht::jointLikelihood(e1, e2, 0.5);  // e2 has zero range: 0
  EXPECT_TRUE(p.allFinite());
  EXPECT_NEAR(p(0), 1.0, 1e-7);
  EXPECT_NEAR(p(1), std::exp(-0.5), 1e-6);
  EXPECT_NEAR(p(2), std::exp(-0.25), 1e-6);
  const Eigen::VectorXf all = sht::jointLikelihood(e2, e2, 0.3);  // both constant
  for (int i = 0; i < 3; ++i) EXPECT_EQ(all(i), 1.0f);
  EXPECT_EQ(sht::jointLikelihood(Eigen::VectorXf(0), Eigen::VectorXf(0), 0.5).size(), 0);
  // A non-finite entry is the worst of its component; the others keep their order.
  Eigen::VectorXf bad = e1;
  bad(1) = std::nanf("");
  const Eigen::VectorXf b = sht::jointLikelihood(bad, e2, 0.5);
  EXPECT_TRUE(b.allFinite());
  EXPECT_NEAR(b(0), 1.0, 1e-7);
  EXPECT_NEAR(b(1), std::exp(-0.5), 1e-6);
  EXPECT_NEAR(b(2), std::exp(-0.5), 1e-6);  // 0.2 is now the maximum of the finite e1
  // Sizes differ: e2 is ignored.
  const Eigen::VectorXf s = sht::jointLikelihood(e1, Eigen::VectorXf::Ones(2), 0.5);
  ASSERT_EQ(s.size(), 3);
  EXPECT_NEAR(s(1), std::exp(-0.5), 1e-6);
  // μ1 outside [0, 1] or NaN does not produce NaN.
  EXPECT_TRUE(sht::jointLikelihood(e1, e1, std::nan("")).allFinite());
  EXPECT_TRUE(sht::jointLikelihood(e1, e1, 7.0).allFinite());
}
