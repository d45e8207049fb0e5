// One-off ThreadSanitizer driver (scripts/tsan_core.sh): a MultiTracker with threads 2 runs three
// targets side by side on the bundled Jogging excerpt, with update() and with answer() + learn().
// OpenCV's own pool is off (its TBB threads are not instrumented), as in the tools and the node.
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sht_tracker/multi_tracker.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tsan_multi_tracker JOGGING_IMG_DIR\n");
    return 2;
  }
  cv::setNumThreads(0);
  std::vector<cv::Mat> frames;
  for (int i = 1; i <= 30; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "/%04d.jpg", i);
    frames.push_back(cv::imread(argv[1] + std::string(name)));
    if (frames.back().empty()) {
      std::fprintf(stderr, "tsan_multi_tracker: cannot read %s%s\n", argv[1], name);
      return 1;
    }
  }
  for (const bool halves : {false, true}) {
    sht::Params params;
    params.threads = 2;
    sht::MultiTracker multi(params);
    // The two runners' first boxes (groundtruth_rect.txt, .2.txt, 0-based), the first again.
    const cv::Rect2d boxes[] = {{82, 92, 23, 102}, {153, 82, 28, 114}, {82, 92, 23, 102}};
    for (int id = 1; id <= 3; ++id) {
      if (!multi.init(id, frames[0], boxes[id - 1]).ok) return 1;
    }
    for (size_t f = 1; f < frames.size(); ++f) {
      sht::MultiTrackResult r = halves ? multi.answer(frames[f]) : multi.update(frames[f]);
      if (halves) multi.learn(&r);
    }
    std::printf("tsan_multi_tracker: %s, %zu targets, %zu frames\n",
                halves ? "answer + learn" : "update", multi.size(), frames.size());
  }
  return 0;
}
