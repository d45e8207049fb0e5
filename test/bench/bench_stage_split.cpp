// Microbenchmark of the stage functions that take a detail::WorkPool (docs/PERFORMANCE.md,
// "One frame over two threads"): each called serially (pool nullptr) and with a pool of 2,
// interleaved call by call so that the machine's drift hits both alike. Prints per stage the
// median wall time and the median CPU critical path: max(the calling thread's CPU time, the
// other threads' CPU time) during the call, which is what the call takes on two idle cores
// (less the wake-up) and, unlike the wall time, is not inflated by other processes.
//   bench_stage_split [reps]   (default 100)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/work_pool.hpp"
#include "sht_tracker/l2rls.hpp"
#include "sht_tracker/saliency.hpp"
#include "sht_tracker/scale_filter.hpp"
#include "sht_tracker/superpixel_matching.hpp"
#include "sht_tracker/warp.hpp"

namespace {

double cpuMs(clockid_t id) {
  timespec t;
  clock_gettime(id, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct Run {
  double wall, path;
};

Run once(const std::function<void()>& f) {
  const double p0 = cpuMs(CLOCK_PROCESS_CPUTIME_ID), t0 = cpuMs(CLOCK_THREAD_CPUTIME_ID);
  const auto w0 = std::chrono::steady_clock::now();
  f();
  const double wall =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
  const double own = cpuMs(CLOCK_THREAD_CPUTIME_ID) - t0;
  const double all = cpuMs(CLOCK_PROCESS_CPUTIME_ID) - p0;
  return {wall, std::max(own, all - own)};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void compare(const char* name, int reps, const std::function<void()>& serial,
             const std::function<void()>& split) {
  std::vector<double> ws, wp, cs, cp;
  for (int r = 0; r < reps; ++r) {
    const Run a = once(serial), b = once(split);
    ws.push_back(a.wall);
    cs.push_back(a.path);
    wp.push_back(b.wall);
    cp.push_back(b.path);
  }
  const double a = median(ws), b = median(wp), c = median(cs), d = median(cp);
  std::printf("%-32s wall %6.3f -> %6.3f ms (%.2fx)   cpu path %6.3f -> %6.3f ms (%.2fx)\n", name,
              a, b, a / b, c, d, c / d);
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(0);  // as the tools and the nodelet
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 100;
  sht::detail::WorkPool pool(2);
  sht::Params params;
  cv::RNG rng(3);

  // 600 particles of 32×32 around a target of a 640×480 frame; a model with a full basis.
  cv::Mat grey(480, 640, CV_32F);
  rng.fill(grey, cv::RNG::UNIFORM, 0.0, 1.0);
  std::vector<sht::AffineState> states(600);
  for (sht::AffineState& s : states) {
    s.cx = 320 + rng.gaussian(8);
    s.cy = 240 + rng.gaussian(8);
    s.scale = 2.0 + rng.gaussian(0.05);
    s.aspect = 1.0;
    s.rotation = rng.gaussian(0.02);
    s.skew = rng.gaussian(0.01);
  }
  Eigen::MatrixXf patches;
  cv::Mat map;
  sht::samplePatches(grey, states, 32, &patches, &map);
  compare("samplePatches (600)", reps, [&] { sht::samplePatches(grey, states, 32, &patches, &map); },
          [&] { sht::samplePatches(grey, states, 32, &patches, &map, &pool); });
  sht::L2RlsModel model;
  model.init(patches.col(0), 32, params);
  for (int k = 1; k < 40; ++k) model.addTrackedPatch(patches.col(k), params);
  sht::L2RlsScores scores;
  compare("L2RlsModel::evaluate (600)", reps, [&] { model.evaluate(patches, params, &scores); },
          [&] { model.evaluate(patches, params, &scores, nullptr, &pool); });

  // 70 superpixel candidates; the scale filter at a 60×70 box (update at a rescaled box, so
  // that it computes its samples again); the saliency maps of a 640×360 frame.
  cv::Mat bgr(480, 640, CV_8UC3), grey8;
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(bgr, bgr, cv::Size(9, 9), 3);
  cv::cvtColor(bgr, grey8, cv::COLOR_BGR2GRAY);
  const sht::AffineState target = sht::boxToState(cv::Rect2d(300, 200, 50, 60), 32);
  std::vector<sht::AffineState> candidates(70, target);
  for (sht::AffineState& c : candidates) {
    c.cx += rng.gaussian(8);
    c.cy += rng.gaussian(8);
  }
  sht::SuperpixelMatcher matcher;
  matcher.init(bgr, target, params);
  Eigen::MatrixXf histograms;
  Eigen::VectorXf errors;
  compare("SuperpixelMatcher::score (70)", reps,
          [&] { matcher.score(bgr, candidates, params, &histograms, &errors); },
          [&] { matcher.score(bgr, candidates, params, &histograms, &errors, &pool); });
  const cv::Point2d centre(320, 240);
  const cv::Size2d size(60, 70), moved(63, 73.5);
  sht::ScaleFilter serial_filter, split_filter;
  serial_filter.init(grey8, centre, size, params);
  split_filter.init(grey8, centre, size, params);
  compare("ScaleFilter::detect", reps, [&] { serial_filter.detect(grey8, centre, size, params); },
          [&] { split_filter.detect(grey8, centre, size, params, &pool); });
  compare("ScaleFilter detect + update", reps,
          [&] {
            serial_filter.detect(grey8, centre, size, params);
            serial_filter.update(grey8, centre, moved, params);
          },
          [&] {
            split_filter.detect(grey8, centre, size, params, &pool);
            split_filter.update(grey8, centre, moved, params, &pool);
          });
  cv::Mat frame = bgr.rowRange(0, 360).clone();
  sht::SaliencySearch serial_search, split_search;
  serial_search.computeFeatures(frame, params);
  split_search.computeFeatures(frame, params, &pool);
  compare("SaliencySearch::computeFeatures", reps,
          [&] { serial_search.computeFeatures(frame, params); },
          [&] { split_search.computeFeatures(frame, params, &pool); });

  std::vector<double> empty;
  for (int r = 0; r < 10 * reps; ++r) empty.push_back(once([&] { pool.run(2, [](int, int) {}); }).wall);
  std::printf("an empty 2-part run: %.1f us\n", 1000.0 * median(empty));
  return 0;
}
