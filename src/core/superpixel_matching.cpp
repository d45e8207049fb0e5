// Superpixel HSV histogram matching (paper §V-A) and the joint likelihood (eq. condce).
//
// Segmentation is OpenCV's SLIC (cv::ximgproc; kPerPatch repeats its steps by hand, slicLabels);
// this file otherwise only gathers colours per label.
// Speed (the paper's slowest step, 0.40 s a frame in MATLAB). Thread CPU time of score() per
// frame for Ns = 70 candidates, 7 OTB sequences, OpenCV 4.6 on one thread (cv::setNumThreads(0)),
// on a loaded 2-core machine:
//   kPerPatch 16×16: 2.1 / 3.3 / 4.4 ms for 1 / 3 / 5 SLIC iterations
//   kPerPatch 24×24: 3.1 / 5.5 / 7.9 ms;  32×32: 4.5 / 8.5 / 12.6 ms
//   kUnion (box ≈ 24 px): 0.4 / 0.5 / 0.6 ms for 3 / 5 / 10 iterations;  32 px: 0.5 / 0.7 / 1.0
// SLIC's iterations dominate (≈ 26 µs each for a 32×32 patch, 18 µs of set-up). The plain SLIC
// variant is the fastest of the three (SLICO +20 %, MSLIC 2-6× slower and it adds superpixels),
// so it is the one used. A SLIC object is bound to its image at construction, and constructing
// one per candidate cost ~3/4 of SLIC's time on a 16×16 patch (6 Sobel filters, ~15 allocations),
// so kPerPatch runs the same SLIC steps by hand on reused buffers (slicLabels, same labels).
// enforceLabelConnectivity is not called: it cost 1.2-1.6 ms a frame and did not change the
// cue's accuracy (the histogram sums colours per label, connected or not).
#include "sht_tracker/superpixel_matching.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "sht_tracker/warp.hpp"

#include "fp_contract.hpp"
#include "work_pool.hpp"

namespace sht {
namespace {

constexpr float kBinCentres[kHistogramBins] = {0.1f, 0.3f, 0.5f, 0.7f, 0.9f};  // c_oj
// SLIC compactness for 8-bit CIELAB input (OpenCV's default ruler).
constexpr float kSlicRuler = 10.0f;
// Largest side of the resized union image (kUnion): bounds the cost when candidates spread far.
constexpr int kMaxUnionSideFactor = 4;  // × superpixel_patch_size
// kUnion: smallest share of a nominal superpixel that a box must hold to count it.
constexpr double kUnionMinShare = 0.05;
// lastSegmentation() is enlarged to at least this side for display.
constexpr int kDisplaySide = 96;

bool finiteState(const AffineState& s) {
  return std::isfinite(s.cx) && std::isfinite(s.cy) && std::isfinite(s.rotation) &&
         std::isfinite(s.scale) && std::isfinite(s.aspect) && std::isfinite(s.skew) &&
         s.scale > 0.0 && s.aspect > 0.0;
}

// Sums of BGR and pixel counts per label over `rect` of (bgr, labels); appends the mean colour
// (BGR in [0,1]) of every label with at least `min_count` pixels there to `means` (all labels
// with any pixel when none reaches it) and, when `weights` is given, the label's pixel count
// divided by `nominal_area`, capped at 1. Returns how many were appended.
int appendLabelMeans(const cv::Mat& bgr, const cv::Mat& labels, const cv::Rect& rect,
                     int num_labels, int min_count, double nominal_area,
                     std::vector<cv::Vec3d>* sums, std::vector<int>* counts,
                     std::vector<cv::Vec3f>* means, std::vector<float>* weights) {
  sums->assign(static_cast<size_t>(num_labels), cv::Vec3d(0, 0, 0));
  counts->assign(static_cast<size_t>(num_labels), 0);
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    const cv::Vec3b* c = bgr.ptr<cv::Vec3b>(y);
    const int* l = labels.ptr<int>(y);
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      const int label = l[x];
      if (label < 0 || label >= num_labels) continue;
      (*sums)[static_cast<size_t>(label)] += cv::Vec3d(c[x][0], c[x][1], c[x][2]);
      ++(*counts)[static_cast<size_t>(label)];
    }
  }
  int best_count = 0;
  for (int n : *counts) best_count = std::max(best_count, n);
  const int threshold = std::max(1, std::min(min_count, best_count));
  int appended = 0;
  for (int label = 0; label < num_labels; ++label) {
    const int n = (*counts)[static_cast<size_t>(label)];
    if (n < threshold) continue;
    const cv::Vec3d m = (*sums)[static_cast<size_t>(label)] * (1.0 / (255.0 * n));
    means->emplace_back(static_cast<float>(m[0]), static_cast<float>(m[1]),
                        static_cast<float>(m[2]));
    if (weights) weights->push_back(static_cast<float>(std::min(1.0, n / nominal_area)));
    ++appended;
  }
  return appended;
}

// In-place BGR in [0,1] → HSV in [0,1]. OpenCV's float conversion gives H in degrees [0, 360).
void bgrToHsvUnit(std::vector<cv::Vec3f>* colours) {
  if (colours->empty()) return;
  cv::Mat m(1, static_cast<int>(colours->size()), CV_32FC3, colours->data());
  cv::cvtColor(m, m, cv::COLOR_BGR2HSV);
  for (cv::Vec3f& c : *colours) c[0] = std::min(std::max(c[0] / 360.0f, 0.0f), 1.0f);
}

// Draws the SLIC contours of `slic` (cropped to `rect` of its image) over the colour crop,
// enlarged by an integer factor (nearest neighbour) to at least kDisplaySide pixels a side.
void drawSegmentation(const cv::Mat& bgr_crop, const cv::ximgproc::SuperpixelSLIC& slic,
                      const cv::Rect& rect, cv::Mat* out) {
  cv::Mat mask;
  slic.getLabelContourMask(mask, false);
  const int side = std::max(1, std::max(rect.width, rect.height));
  const int factor = std::max(1, (kDisplaySide + side - 1) / side);
  cv::Mat big_mask;
  cv::resize(bgr_crop, *out, cv::Size(), factor, factor, cv::INTER_NEAREST);
  cv::resize(mask(rect), big_mask, cv::Size(), factor, factor, cv::INTER_NEAREST);
  out->setTo(cv::Scalar(0, 255, 255), big_mask);
}

}  // namespace

// The steps below are those of OpenCV 4.6's SuperpixelSLICImpl (ximgproc/src/slic.cpp, algorithm
// SLIC, 8-bit input) in its order of float operations; fused multiply-adds would round differently.
SHT_FP_CONTRACT_OFF

static bool slicMatchesOpenCv(int rows, int cols, int region) {
  // Seeds' colour and position sums stay below 2^24 (exact in float, so their order in OpenCV's
  // parallel_reduce does not matter), and every side has at least one seed strip.
  const double area = static_cast<double>(rows) * cols;
  return region >= 1 && 2 * cols >= region && 2 * rows >= region &&
         area * 255.0 < 16777216.0 && area * std::max(rows, cols) < 16777216.0;
}

namespace {

// DetectChEdges: squared gradient over the three channels (Sobel, ksize 1, reflect-101
// border), exact in int.
void slicEdges(const cv::Mat& lab, std::vector<int>* edge) {
  const int h = lab.rows, w = lab.cols;
  edge->assign(static_cast<size_t>(h) * w, 0);
  auto reflect = [](int i, int n) {
    return n == 1 ? 0 : (i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i));
  };
  for (int y = 0; y < h; ++y) {
    const uchar* up = lab.ptr<uchar>(reflect(y - 1, h));
    const uchar* row = lab.ptr<uchar>(y);
    const uchar* down = lab.ptr<uchar>(reflect(y + 1, h));
    for (int x = 0; x < w; ++x) {
      const int l = 3 * reflect(x - 1, w), r = 3 * reflect(x + 1, w);
      int sum = 0;
      for (int c = 0; c < 3; ++c) {
        const int dx = row[r + c] - row[l + c], dy = down[3 * x + c] - up[3 * x + c];
        sum += dx * dx + dy * dy;
      }
      (*edge)[static_cast<size_t>(y) * w + x] = sum;
    }
  }
}

// GetChSeedsS: seeds (L, a, b, x, y each) on a regular grid; seeds past the image stay at
// (0, 0) with colour 0. Returns the number of seeds.
int slicSeeds(const cv::Mat& lab, int region, std::vector<float>* seeds) {
  const int h = lab.rows, w = lab.cols;
  const int xstrips = static_cast<int>(0.5f + float(w) / float(region));
  const int ystrips = static_cast<int>(0.5f + float(h) / float(region));
  const float xerrperstrip = float(w - region * xstrips) / float(xstrips);
  const float yerrperstrip = float(h - region * ystrips) / float(ystrips);
  const int num = xstrips * ystrips;
  seeds->assign(static_cast<size_t>(num) * 5, 0.0f);
  int n = 0;
  for (int sy = 0; sy < ystrips; ++sy) {
    const int yy = sy * region + region / 2 + sy * static_cast<int>(yerrperstrip);
    if (yy > h - 1) continue;
    for (int sx = 0; sx < xstrips; ++sx) {
      const int xx = sx * region + region / 2 + sx * static_cast<int>(xerrperstrip);
      if (xx > w - 1) continue;
      float* s = &(*seeds)[static_cast<size_t>(n) * 5];
      for (int c = 0; c < 3; ++c) s[c] = lab.ptr<uchar>(yy)[3 * xx + c];
      s[3] = static_cast<float>(xx);
      s[4] = static_cast<float>(yy);
      ++n;
    }
  }
  return num;
}

// PerturbSeeds: each seed moves to its lowest-gradient 8-neighbour (OpenCV moves only
// diagonally).
void perturbSeeds(const cv::Mat& lab, const std::vector<int>& edge, int num,
                  std::vector<float>* seeds) {
  const int h = lab.rows, w = lab.cols;
  const int dx8[8] = {-1, -1, 0, 1, 1, 1, 0, -1};
  const int dy8[8] = {0, -1, -1, -1, 0, 1, 1, 1};
  for (int k = 0; k < num; ++k) {
    float* s = &(*seeds)[static_cast<size_t>(k) * 5];
    const int ox = static_cast<int>(s[3]), oy = static_cast<int>(s[4]);
    int bx = ox, by = oy;
    for (int i = 0; i < 8; ++i) {
      const int nx = ox + dx8[i], ny = oy + dy8[i];
      if (nx >= 0 && nx < w && ny >= 0 && ny < h &&
          edge[static_cast<size_t>(ny) * w + nx] < edge[static_cast<size_t>(by) * w + bx]) {
        bx = nx;
        by = ny;
      }
    }
    if (bx != ox && by != oy) {
      s[3] = static_cast<float>(bx);
      s[4] = static_cast<float>(by);
      for (int c = 0; c < 3; ++c) s[c] = lab.ptr<uchar>(by)[3 * bx + c];
    }
  }
}

// PerformSLIC's assignment: each seed claims the pixels of its 2·region window that are
// closer to it (colour distance + spatial distance / xywt) than to any seed before.
void assignToSeeds(const cv::Mat& lab, const std::vector<float>& seeds, int num, int region,
                   float xywt, cv::Mat* labels, std::vector<float>* dist) {
  const int h = lab.rows, w = lab.cols;
  dist->assign(static_cast<size_t>(h) * w, FLT_MAX);
  for (int k = 0; k < num; ++k) {
    const float* s = &seeds[static_cast<size_t>(k) * 5];
    const int y1 = std::max(0, static_cast<int>(s[4]) - region);
    const int y2 = std::min(h, static_cast<int>(s[4]) + region);
    const int x1 = std::max(0, static_cast<int>(s[3]) - region);
    const int x2 = std::min(w, static_cast<int>(s[3]) + region);
    for (int y = y1; y < y2; ++y) {
      const uchar* p = lab.ptr<uchar>(y);
      int* l = labels->ptr<int>(y);
      float* d = &(*dist)[static_cast<size_t>(y) * w];
      for (int x = x1; x < x2; ++x) {
        float e = 0;
        for (int c = 0; c < 3; ++c) {
          const float diff = p[3 * x + c] - s[c];
          e += diff * diff;
        }
        const float difx = x - s[3], dify = y - s[4];
        const float distxy = difx * difx + dify * dify;
        e += distxy / xywt;
        if (e < d[x]) {
          d[x] = e;
          l[x] = k;
        }
      }
    }
  }
}

// SeedsCenters, SeedNormInvoker: seeds move to their pixels' mean colour and position (the
// sums are integers, exact in double as in OpenCV's float).
void moveSeeds(const cv::Mat& lab, const cv::Mat& labels, int num, std::vector<double>* sums,
               std::vector<float>* seeds) {
  sums->assign(static_cast<size_t>(num) * 6, 0.0);
  for (int y = 0; y < lab.rows; ++y) {
    const uchar* p = lab.ptr<uchar>(y);
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < lab.cols; ++x) {
      double* t = &(*sums)[static_cast<size_t>(l[x]) * 6];
      for (int c = 0; c < 3; ++c) t[c] += p[3 * x + c];
      t[3] += x;
      t[4] += y;
      t[5] += 1;
    }
  }
  for (int k = 0; k < num; ++k) {
    const double* t = &(*sums)[static_cast<size_t>(k) * 6];
    const float count = static_cast<float>(std::max(1, static_cast<int>(t[5])));
    for (int c = 0; c < 5; ++c) {
      (*seeds)[static_cast<size_t>(k) * 5 + c] = static_cast<float>(t[c]) / count;
    }
  }
}

}  // namespace

// By hand since OpenCV has no SLIC object reusable on a new image (set-up ~16 of 26 µs a patch).
int SuperpixelMatcher::slicLabels(const cv::Mat& lab, int region, float ruler, int iterations,
                                  cv::Mat* labels, SlicScratch* scratch) {
  labels->create(lab.rows, lab.cols, CV_32S);
  labels->setTo(0);
  slicEdges(lab, &scratch->edge);
  const int num = slicSeeds(lab, region, &scratch->seeds);
  perturbSeeds(lab, scratch->edge, num, &scratch->seeds);
  const float xywt = (region / ruler) * (region / ruler);
  for (int it = 0; it < iterations; ++it) {
    assignToSeeds(lab, scratch->seeds, num, region, xywt, labels, &scratch->dist);
    moveSeeds(lab, *labels, num, &scratch->sums, &scratch->seeds);
  }
  return num;
}

SHT_FP_CONTRACT_RESTORE

Eigen::VectorXf softHsvHistogram(const std::vector<cv::Vec3f>& superpixel_hsv, double k_o,
                                 bool circular_hue, const std::vector<float>* weights) {
  Eigen::VectorXf h = Eigen::VectorXf::Zero(kHistogramLength);
  const float k = static_cast<float>(k_o);
  const bool weighted = weights && weights->size() == superpixel_hsv.size();
  for (size_t i = 0; i < superpixel_hsv.size(); ++i) {
    const cv::Vec3f& s = superpixel_hsv[i];
    if (!(std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2]))) continue;
    const float w = weighted ? (*weights)[i] : 1.0f;
    if (!(std::isfinite(w) && w > 0.0f)) continue;
    for (int o = 0; o < 3; ++o) {
      for (int j = 0; j < kHistogramBins; ++j) {
        float diff = std::abs(s[o] - kBinCentres[j]);
        // Hue (o = 0) is an angle scaled to [0, 1): its distance wraps around the circle.
        if (o == 0 && circular_hue) diff = std::min(diff, 1.0f - diff);
        h(o * kHistogramBins + j) += w * std::exp(-k * diff * diff);  // eq. (hisbin)
      }
    }
  }
  return h;
}

double cosineSimilarity(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  if (a.size() != b.size() || a.size() == 0) return 0.0;
  const double na = a.cast<double>().norm(), nb = b.cast<double>().norm();
  if (!(na > 0.0) || !(nb > 0.0) || !std::isfinite(na) || !std::isfinite(nb)) return 0.0;
  const double c = a.cast<double>().dot(b.cast<double>()) / (na * nb);  // L_h
  return std::isfinite(c) ? std::min(std::max(c, -1.0), 1.0) : 0.0;
}

double histogramError(double similarity, double k_h) { return 1.0 / (k_h + similarity); }

int slicRegionSize(int side, int num_superpixels) {
  const double area = static_cast<double>(side) * side;
  const int region = static_cast<int>(std::lround(std::sqrt(area / std::max(1, num_superpixels))));
  return std::max(2, region);
}

std::vector<cv::Vec3f> SuperpixelMatcher::superpixelColours(const cv::Mat& bgr_patch,
                                                            const Params& params, cv::Mat* labels) {
  std::vector<cv::Vec3f> colours;
  if (bgr_patch.empty() || bgr_patch.type() != CV_8UC3) return colours;
  cv::Mat lab, lab_labels;
  cv::cvtColor(bgr_patch, lab, cv::COLOR_BGR2Lab);
  const int region =
      slicRegionSize(std::min(bgr_patch.rows, bgr_patch.cols), params.num_superpixels);
  cv::Ptr<cv::ximgproc::SuperpixelSLIC> slic =
      cv::ximgproc::createSuperpixelSLIC(lab, cv::ximgproc::SLIC, region, kSlicRuler);
  slic->iterate(std::max(1, params.slic_iterations));
  slic->getLabels(lab_labels);
  std::vector<cv::Vec3d> sums;
  std::vector<int> counts;
  appendLabelMeans(bgr_patch, lab_labels, cv::Rect(0, 0, bgr_patch.cols, bgr_patch.rows),
                   slic->getNumberOfSuperpixels(), 1, 1.0, &sums, &counts, &colours, nullptr);
  bgrToHsvUnit(&colours);
  if (labels) *labels = lab_labels;
  return colours;
}

void SuperpixelMatcher::init(const cv::Mat& bgr, const AffineState& target, const Params& params) {
  template_.resize(0);
  initial_.resize(0);
  last_segmentation_.release();
  if (bgr.empty() || bgr.type() != CV_8UC3 || !finiteState(target)) return;
  Eigen::MatrixXf histograms;
  Eigen::VectorXf errors;
  score(bgr, {target}, params, &histograms, &errors);
  // H_t starts from the init box; a zero histogram (no pixel in the image) leaves it unset.
  if (histograms.cols() == 1 && histograms.col(0).norm() > 0.0f) {
    template_ = histograms.col(0);
    initial_ = template_;
  }
}

void SuperpixelMatcher::score(const cv::Mat& bgr, const std::vector<AffineState>& states,
                              const Params& params, Eigen::MatrixXf* histograms,
                              Eigen::VectorXf* errors, detail::WorkPool* pool) {
  const int n = static_cast<int>(states.size());
  histograms->setZero(kHistogramLength, n);
  if (n > 0 && !bgr.empty() && bgr.type() == CV_8UC3) {
    if (params.superpixel_mode == static_cast<int>(SuperpixelMode::kUnion)) {
      scoreUnion(bgr, states, params, histograms);  // one SLIC over the union: not split
    } else {
      scorePerPatch(bgr, states, params, histograms, pool);
    }
  }
  errors->resize(n);
  int best = -1;
  double best_similarity = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const double similarity =
        initialised() ? cosineSimilarity(histograms->col(k), template_) : 0.0;  // L_h
    (*errors)(k) = static_cast<float>(histogramError(similarity, params.histogram_error_offset));
    if (similarity > best_similarity && histograms->col(k).squaredNorm() > 0.0f) {
      best_similarity = similarity;
      best = k;
    }
  }
  // Display image of the best-scored candidate.
  if (best < 0) return;
  if (params.superpixel_mode == static_cast<int>(SuperpixelMode::kUnion)) {
    if (!slic_.empty() && static_cast<size_t>(best) < union_rects_.size() &&
        union_rects_[static_cast<size_t>(best)].area() > 0) {
      const cv::Rect r = union_rects_[static_cast<size_t>(best)];
      drawSegmentation(stack_(r), *slic_[0], r, &last_segmentation_);
    }
  } else if (best * stack_.cols < lab_.rows) {
    // Only the displayed patch needs OpenCV's SLIC object (same labels as slicLabels).
    const int side = stack_.cols;
    const cv::Range rows(best * side, (best + 1) * side);
    cv::Ptr<cv::ximgproc::SuperpixelSLIC> slic = cv::ximgproc::createSuperpixelSLIC(
        lab_.rowRange(rows), cv::ximgproc::SLIC,
        slicRegionSize(side, params.num_superpixels), kSlicRuler);
    slic->iterate(std::max(1, params.slic_iterations));
    drawSegmentation(stack_.rowRange(rows), *slic, cv::Rect(0, 0, side, side),
                     &last_segmentation_);
  }
}

// The superpixel labels of one Lab patch into `labels` (its rows of labels_): by hand where
// that gives OpenCV's labels, else with OpenCV's SLIC. Returns the number of labels.
int SuperpixelMatcher::segmentPatch(const cv::Mat& lab, int region, int iterations, bool by_hand,
                                    cv::Mat* labels, SlicScratch* scratch) {
  if (by_hand) return slicLabels(lab, region, kSlicRuler, iterations, labels, scratch);
  cv::Ptr<cv::ximgproc::SuperpixelSLIC> slic =
      cv::ximgproc::createSuperpixelSLIC(lab, cv::ximgproc::SLIC, region, kSlicRuler);
  slic->iterate(iterations);
  slic->getLabels(*labels);  // copies into the rows (no reallocation)
  return slic->getNumberOfSuperpixels();
}

// Segments every valid patch of stack_ (side × side each, stacked) on its own rows of lab_ /
// labels_, so chunks of candidates can go to a pool's threads (each with SLIC buffers and colour
// list of its own); the lists are joined in candidate order, as the serial loop builds them.
SuperpixelMatcher::PatchColours SuperpixelMatcher::segmentPatches(const std::vector<bool>& valid,
                                                                  int side, const Params& params,
                                                                  int parts,
                                                                  detail::WorkPool* pool) {
  const int n = static_cast<int>(valid.size());
  if (parts <= 1) {
    cv::cvtColor(stack_, lab_, cv::COLOR_BGR2Lab);  // SLIC segments in CIELAB
  } else {
    lab_.create(stack_.size(), CV_8UC3);  // converted by each part below, its own rows
  }
  labels_.create(side * n, side, CV_32S);
  slic_.clear();
  const int region = slicRegionSize(side, params.num_superpixels);
  const int iterations = std::max(1, params.slic_iterations);
  const bool by_hand = slicMatchesOpenCv(side, side, region);
  if (static_cast<int>(part_scratch_.size()) < parts - 1) {
    part_scratch_.resize(static_cast<size_t>(parts - 1));
  }
  std::vector<std::vector<cv::Vec3f>> part_colours(static_cast<size_t>(std::max(parts, 1)));
  std::vector<int> appended(static_cast<size_t>(n), 0);
  auto segment = [&](int part, int begin, int end) {
    SlicScratch& scratch = part == 0 ? slic_scratch_ : part_scratch_[static_cast<size_t>(part - 1)];
    std::vector<cv::Vec3d> sums;
    std::vector<int> counts;
    if (parts > 1) {  // the 8-bit Lab conversion is per pixel: its rows alone give the same
      cv::Mat lab_rows = lab_.rowRange(begin * side, end * side);
      cv::cvtColor(stack_.rowRange(begin * side, end * side), lab_rows, cv::COLOR_BGR2Lab);
    }
    for (int k = begin; k < end; ++k) {
      if (!valid[static_cast<size_t>(k)]) continue;
      const cv::Range rows(k * side, (k + 1) * side);
      cv::Mat patch_labels = labels_.rowRange(rows);  // this patch's rows of labels_
      const int num_labels =
          segmentPatch(lab_.rowRange(rows), region, iterations, by_hand, &patch_labels, &scratch);
      appended[static_cast<size_t>(k)] = appendLabelMeans(
          stack_.rowRange(rows), patch_labels, cv::Rect(0, 0, side, side), num_labels, 1, 1.0,
          &sums, &counts, &part_colours[static_cast<size_t>(part)], nullptr);
    }
  };
  if (parts <= 1) {
    segment(0, 0, n);
  } else {
    pool->runParts(n, segment);
  }
  PatchColours out;
  out.colours.swap(part_colours[0]);
  for (size_t p = 1; p < part_colours.size(); ++p) {
    out.colours.insert(out.colours.end(), part_colours[p].begin(), part_colours[p].end());
  }
  out.first.assign(static_cast<size_t>(n) + 1, 0);
  for (int k = 0; k < n; ++k) {
    out.first[static_cast<size_t>(k) + 1] =
        out.first[static_cast<size_t>(k)] + appended[static_cast<size_t>(k)];
  }
  return out;
}

void SuperpixelMatcher::scorePerPatch(const cv::Mat& bgr, const std::vector<AffineState>& states,
                                      const Params& params, Eigen::MatrixXf* histograms,
                                      detail::WorkPool* pool) {
  const int n = static_cast<int>(states.size());
  const int side = std::max(8, params.superpixel_patch_size);
  // Non-finite states are not sampled; their histogram stays zero (L_h = 0, worst e_h).
  std::vector<AffineState> sampled(states);
  std::vector<bool> valid(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    valid[static_cast<size_t>(k)] = finiteState(states[static_cast<size_t>(k)]);
    if (!valid[static_cast<size_t>(k)]) sampled[static_cast<size_t>(k)] = AffineState();
  }
  sampleColourPatches(bgr, sampled, side, &stack_, pool);  // (side·n) × side, CV_8UC3
  const int parts = pool ? pool->parts(n) : 1;
  PatchColours patches = segmentPatches(valid, side, params, parts, pool);
  const std::vector<cv::Vec3f>& colours = patches.colours;
  const std::vector<int>& first = patches.first;
  // One conversion for all patches, on this thread (cvtColor's SIMD body and scalar tail are
  // not known to round alike, so the list is not cut differently from the serial call).
  bgrToHsvUnit(&patches.colours);
  auto histogram = [&](int begin, int end) {
    std::vector<cv::Vec3f> one;
    for (int k = begin; k < end; ++k) {
      one.assign(colours.begin() + first[static_cast<size_t>(k)],
                 colours.begin() + first[static_cast<size_t>(k) + 1]);
      histograms->col(k) = softHsvHistogram(one, params.histogram_sharpness);
    }
  };
  if (parts <= 1) {
    histogram(0, n);
  } else {
    pool->run(n, histogram);
  }
}

namespace {

// kUnion's image: the candidates' rotation-free boxes, the part of the frame their union
// covers (clipped to it) and the size that part is resized to.
struct UnionCrop {
  std::vector<cv::Rect2d> boxes;  // per candidate, in the frame (empty for a non-finite state)
  cv::Rect crop;                  // in the frame; empty: nothing to segment
  cv::Size size;
  double f = 1.0;                 // the scale before size's clamp (chooses the interpolation)
};

UnionCrop unionCrop(cv::Size frame, const std::vector<AffineState>& states, const Params& params,
                    int side, int region) {
  UnionCrop u;
  const int n = static_cast<int>(states.size());
  u.boxes.assign(static_cast<size_t>(n), cv::Rect2d());
  cv::Rect2d bound;
  double area_sum = 0.0;
  int count = 0;
  for (int k = 0; k < n; ++k) {
    if (!finiteState(states[static_cast<size_t>(k)])) continue;
    const cv::Rect2d b = stateBox(states[static_cast<size_t>(k)], params.template_size);
    u.boxes[static_cast<size_t>(k)] = b;
    bound = count == 0 ? b : (bound | b);
    area_sum += b.area();
    ++count;
  }
  if (count == 0) return u;
  const cv::Rect2d clipped = bound & cv::Rect2d(0, 0, frame.width, frame.height);
  const cv::Rect crop(
      cv::Point(static_cast<int>(std::floor(clipped.x)), static_cast<int>(std::floor(clipped.y))),
      cv::Point(static_cast<int>(std::ceil(clipped.x + clipped.width)),
                static_cast<int>(std::ceil(clipped.y + clipped.height))));
  const cv::Rect crop_in = crop & cv::Rect(0, 0, frame.width, frame.height);
  if (crop_in.width < 1 || crop_in.height < 1) return u;
  u.crop = crop_in;
  // Scale so that a mean candidate box spans about side × side pixels, bounded for far spreads.
  double f = side / std::sqrt(std::max(area_sum / count, 1.0));
  const int max_side = kMaxUnionSideFactor * side;
  f = std::min(f, max_side / static_cast<double>(std::max(crop_in.width, crop_in.height)));
  u.f = f;
  // At least one SLIC region a side: OpenCV 4.6's SLIC reads outside an image whose side is under
  // region/2 (found by the fuzzer, docs/RELIABILITY.md bug 2). The boxes follow the clamped
  // size, so a thin crop is stretched, not misplaced.
  u.size = cv::Size(std::max(region, static_cast<int>(std::lround(crop_in.width * f))),
                    std::max(region, static_cast<int>(std::lround(crop_in.height * f))));
  return u;
}

// Superpixel colours and weights per candidate (appendLabelMeans on the candidate's box in the
// resized crop), candidate after candidate: candidate k's from first[k]; the boxes into rects.
struct UnionColours {
  std::vector<cv::Vec3f> colours;
  std::vector<float> weights;
  std::vector<int> first;
};

UnionColours unionColours(const cv::Mat& resized, const cv::Mat& labels, int num_labels,
                          const UnionCrop& u, const std::vector<AffineState>& states, int region,
                          std::vector<cv::Rect>* rects) {
  const int n = static_cast<int>(states.size());
  const double fx = u.size.width / static_cast<double>(u.crop.width);
  const double fy = u.size.height / static_cast<double>(u.crop.height);
  // A candidate's box clips the superpixels at its edges: each enters the histogram with the
  // mean colour of its pixels inside the box, weighted by their count relative to a nominal
  // superpixel (region²), capped at 1, so slivers weigh little (whole superpixels weigh 1, as in
  // the paper's unweighted sum). Slivers under kUnionMinShare of a nominal superpixel are
  // dropped. Measured on the 7 OTB sequences against the unweighted sum with a 25 % cut: rank
  // correlation of e_h with IoU 0.33 vs 0.21 (candidates σ = 4 px), 0.60 vs 0.53 (σ = 12 px).
  const double nominal_area = static_cast<double>(region) * region;
  const int min_count = std::max(1, static_cast<int>(std::lround(kUnionMinShare * nominal_area)));
  UnionColours out;
  out.first.assign(static_cast<size_t>(n) + 1, 0);
  std::vector<cv::Vec3d> sums;
  std::vector<int> counts;
  const cv::Rect all(0, 0, u.size.width, u.size.height);
  for (int k = 0; k < n; ++k) {
    out.first[static_cast<size_t>(k)] = static_cast<int>(out.colours.size());
    if (!finiteState(states[static_cast<size_t>(k)])) continue;
    const cv::Rect2d& b = u.boxes[static_cast<size_t>(k)];
    const cv::Rect r =
        cv::Rect(cv::Point(static_cast<int>(std::lround((b.x - u.crop.x) * fx)),
                           static_cast<int>(std::lround((b.y - u.crop.y) * fy))),
                 cv::Point(static_cast<int>(std::lround((b.x + b.width - u.crop.x) * fx)),
                           static_cast<int>(std::lround((b.y + b.height - u.crop.y) * fy)))) &
        all;
    (*rects)[static_cast<size_t>(k)] = r;
    if (r.area() <= 0) continue;
    appendLabelMeans(resized, labels, r, num_labels, min_count, nominal_area, &sums, &counts,
                     &out.colours, &out.weights);
  }
  out.first[static_cast<size_t>(n)] = static_cast<int>(out.colours.size());
  return out;
}

}  // namespace

void SuperpixelMatcher::scoreUnion(const cv::Mat& bgr, const std::vector<AffineState>& states,
                                   const Params& params, Eigen::MatrixXf* histograms) {
  const int n = static_cast<int>(states.size());
  const int side = std::max(8, params.superpixel_patch_size);
  slic_.clear();
  union_rects_.assign(static_cast<size_t>(n), cv::Rect());
  const int region = slicRegionSize(side, params.num_superpixels);
  const UnionCrop u = unionCrop(bgr.size(), states, params, side, region);
  if (u.crop.empty()) return;
  cv::resize(bgr(u.crop), stack_, u.size, 0, 0, u.f < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::cvtColor(stack_, lab_, cv::COLOR_BGR2Lab);
  cv::Ptr<cv::ximgproc::SuperpixelSLIC> slic =
      cv::ximgproc::createSuperpixelSLIC(lab_, cv::ximgproc::SLIC, region, kSlicRuler);
  slic->iterate(std::max(1, params.slic_iterations));
  slic->getLabels(labels_);
  slic_.push_back(slic);
  UnionColours c = unionColours(stack_, labels_, slic->getNumberOfSuperpixels(), u, states,
                                region, &union_rects_);
  bgrToHsvUnit(&c.colours);
  std::vector<cv::Vec3f> one;
  std::vector<float> one_weights;
  for (int k = 0; k < n; ++k) {
    const auto b = static_cast<size_t>(c.first[static_cast<size_t>(k)]);
    const auto e = static_cast<size_t>(c.first[static_cast<size_t>(k) + 1]);
    one.assign(c.colours.begin() + b, c.colours.begin() + e);
    one_weights.assign(c.weights.begin() + b, c.weights.begin() + e);
    histograms->col(k) =
        softHsvHistogram(one, params.histogram_sharpness, kCircularHue, &one_weights);
  }
}

void SuperpixelMatcher::updateTemplate(const Eigen::VectorXf& best, const Params& params) {
  if (!initialised() || best.size() != kHistogramLength || !best.allFinite() ||
      !(best.squaredNorm() > 0.0f)) {
    return;
  }
  const float gamma = static_cast<float>(std::min(std::max(params.template_rate, 0.0), 1.0));
  const float rho = static_cast<float>(std::min(std::max(params.template_anchor, 0.0), 1.0));
  // eq. (htupdate), with the first frame's histogram mixed into what is learnt (params.def,
  // template_anchor): H_t keeps a share ρ of H_1 however long the box sits off the target.
  template_ = gamma * template_ + (1.0f - gamma) * ((1.0f - rho) * best + rho * initial_);
}

Eigen::VectorXf jointLikelihood(const Eigen::VectorXf& e1, const Eigen::VectorXf& e2, double mu1) {
  const int n = static_cast<int>(e1.size());
  const double m1 = std::isfinite(mu1) ? std::min(std::max(mu1, 0.0), 1.0) : 0.5;
  const double m2 = 1.0 - m1;  // μ1 + μ2 = 1
  // Normalised distance to the ideal point e* of one component: (e − e*)/(max e − e*).
  auto normalised = [n](const Eigen::VectorXf& e, Eigen::VectorXd* out) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      if (std::isfinite(e(i))) {
        lo = std::min(lo, static_cast<double>(e(i)));
        hi = std::max(hi, static_cast<double>(e(i)));
      }
    }
    out->setZero(n);
    const double range = hi - lo;
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(e(i))) {
        (*out)(i) = 1.0;  // non-finite: worst
      } else if (range > 0.0 && std::isfinite(range)) {
        (*out)(i) = (e(i) - lo) / range;
      }  // zero range: contributes 0
    }
  };
  Eigen::VectorXd d1, d2;
  normalised(e1, &d1);
  if (e2.size() == n) {
    normalised(e2, &d2);
  } else {
    d2.setZero(n);
  }
  return (-(m1 * d1 + m2 * d2)).array().exp().cast<float>().matrix();  // eq. (condce)
}

}  // namespace sht
