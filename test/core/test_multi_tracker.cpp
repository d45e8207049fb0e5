// MultiTracker on the bundled Jogging excerpt (two runners, test/data/sequences/Jogging_occlusion):
// each target tracked among others gets the boxes it gets alone, and adding, removing,
// re-initialising or failing one target leaves the others' boxes as they are.
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sequence.hpp"
#include "sht_tracker/multi_tracker.hpp"
#include "sht_tracker/tracker.hpp"

namespace {

const std::string kJogging = std::string(SHT_TEST_DATA) + "/sequences/Jogging_occlusion";

struct Jogging {
  std::vector<cv::Mat> frames;
  std::vector<cv::Rect2d> truth1, truth2;  // 0-based top-left
};

const Jogging& jogging() {
  static const Jogging j = [] {
    Jogging out;
    std::vector<sht::Sequence> seqs;
    std::string err;
    auto load = [&](const std::string& gt, std::vector<cv::Rect2d>* truth) {
      seqs.clear();
      EXPECT_TRUE(sht::loadSequences(kJogging, kJogging + "/" + gt, &seqs, &err)) << err;
      if (seqs.empty()) return;
      for (const cv::Rect2d& g : seqs[0].groundtruth) {
        truth->emplace_back(g.x - 1, g.y - 1, g.width, g.height);
      }
      if (out.frames.empty()) {
        for (const std::string& f : seqs[0].frames) out.frames.push_back(cv::imread(f));
      }
    };
    load("groundtruth_rect.txt", &out.truth1);
    load("groundtruth_rect.2.txt", &out.truth2);
    return out;
  }();
  return j;
}

// One target's answer per frame (an empty box where it was not tracked).
using Track = std::vector<sht::TrackResult>;

// The events that shape one target's run: init at a frame (with a box), stop (removed).
struct Plan {
  std::map<int, cv::Rect2d> inits;  // frame → box
  int remove_at = -1;               // frame before which it is removed (-1: never)
};

// One target alone on a Tracker of its own, following `plan`.
Track alone(const Plan& plan, const sht::Params& params = sht::Params()) {
  const Jogging& j = jogging();
  sht::Tracker tracker(params);
  Track out(j.frames.size());
  bool started = false;
  for (size_t f = 0; f < j.frames.size(); ++f) {
    if (static_cast<int>(f) == plan.remove_at) break;
    const auto init = plan.inits.find(static_cast<int>(f));
    if (init != plan.inits.end()) {
      const sht::TrackResult r = tracker.init(j.frames[f], init->second);
      if (r.ok || started) {  // a rejected re-init: the target tracks on this frame as before
        started = true;
        out[f] = r.ok ? r : tracker.update(j.frames[f]);
      }
      continue;
    }
    if (started) out[f] = tracker.update(j.frames[f]);
  }
  return out;
}

void expectSameTrack(const Track& a, const Track& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t f = 0; f < a.size(); ++f) {
    SCOPED_TRACE(what + ", frame " + std::to_string(f));
    EXPECT_EQ(a[f].ok, b[f].ok);
    EXPECT_EQ(a[f].box, b[f].box);  // exact: the same computation
    EXPECT_EQ(a[f].confidence, b[f].confidence);
    EXPECT_EQ(static_cast<int>(a[f].status), static_cast<int>(b[f].status));
    EXPECT_EQ(a[f].candidates.size(), b[f].candidates.size());
  }
}

double meanIou(const Track& track, const std::vector<cv::Rect2d>& truth) {
  double sum = 0.0;
  for (size_t f = 0; f < track.size(); ++f) {
    const cv::Rect2d& a = track[f].box;
    const double inter = (a & truth[f]).area();
    const double uni = a.area() + truth[f].area() - inter;
    sum += uni > 0.0 ? inter / uni : 0.0;
  }
  return sum / track.size();
}

// Feeds every frame to `multi`, calling `before(frame)` first, and collects target `id`'s answers;
// `halves`: answer() each frame, and learn() on every other one (else the next call runs it).
template <class Before>
std::map<int, Track> together(sht::MultiTracker* multi, Before before, bool halves = false) {
  const Jogging& j = jogging();
  std::map<int, Track> out;
  for (size_t f = 0; f < j.frames.size(); ++f) {
    std::map<int, sht::TrackResult> inits = before(static_cast<int>(f));
    for (auto& i : inits) {
      out[i.first].resize(j.frames.size());
      out[i.first][f] = i.second;
    }
    std::vector<int> to_track;
    for (int id : multi->ids()) {
      if (!inits.count(id) || !inits[id].ok) to_track.push_back(id);
    }
    sht::MultiTrackResult r =
        halves ? multi->answer(j.frames[f], to_track) : multi->update(j.frames[f], to_track);
    if (halves && f % 2 == 0) multi->learn(&r);
    for (const sht::TargetResult& t : r.targets) {
      out[t.id].resize(j.frames.size());
      out[t.id][f] = t.result;
    }
  }
  return out;
}

// Targets 1 and 2, the two runners, started on frame 0: their init answers.
std::map<int, sht::TrackResult> startRunners(sht::MultiTracker* multi) {
  const Jogging& j = jogging();
  std::map<int, sht::TrackResult> r;
  r[1] = multi->init(1, j.frames[0], j.truth1[0]);
  r[2] = multi->init(2, j.frames[0], j.truth2[0]);
  return r;
}

}  // namespace

TEST(MultiTracker, TwoJoggersTogetherGetTheBoxesTheyGetAlone) {
  const Jogging& j = jogging();
  ASSERT_EQ(j.frames.size(), 60u);
  ASSERT_EQ(j.truth2.size(), 60u);
  const Track one = alone({{{0, j.truth1[0]}}});
  const Track two = alone({{{0, j.truth2[0]}}});
  sht::MultiTracker multi;
  const auto runs = together(&multi, [&](int f) {
    return f == 0 ? startRunners(&multi) : std::map<int, sht::TrackResult>();
  });
  expectSameTrack(runs.at(1), one, "target 1");
  expectSameTrack(runs.at(2), two, "target 2");
  // Two real tracks: the first runner is followed (the second is lost behind the pole, as it
  // is alone), and the two targets' boxes differ on every frame after the init.
  EXPECT_GT(meanIou(one, j.truth1), 0.3);
  for (size_t f = 1; f < j.frames.size(); ++f) {
    EXPECT_TRUE(one[f].ok && two[f].ok);
    EXPECT_NE(one[f].box, two[f].box) << "frame " << f;
  }
}

// answer() and learn() give every target the boxes of update(), also with a target
// re-initialised, and another added, while the others' updates are pending.
TEST(MultiTracker, AnswerThenLearnGivesTheBoxesOfUpdate) {
  const Jogging& j = jogging();
  const Track one = alone({{{0, j.truth1[0]}}});
  const Track two = alone({{{0, j.truth2[0]}, {30, j.truth2[30]}}});
  const Track three = alone({{{44, j.truth1[44]}}});
  sht::MultiTracker multi;
  const auto runs = together(
      &multi,
      [&](int f) {
        std::map<int, sht::TrackResult> r;
        if (f == 0) r = startRunners(&multi);
        if (f == 30) {
          EXPECT_TRUE(multi.learningPending());
          r[2] = multi.init(2, j.frames[30], j.truth2[30]);
        }
        if (f == 44) {
          EXPECT_TRUE(multi.learningPending());
          r[3] = multi.init(3, j.frames[44], j.truth1[44]);
        }
        return r;
      },
      true);
  EXPECT_TRUE(multi.learningPending());  // the last frame (59) was left to learn
  multi.learn();
  EXPECT_FALSE(multi.learningPending());
  expectSameTrack(runs.at(1), one, "target 1");
  expectSameTrack(runs.at(2), two, "target 2");
  expectSameTrack(runs.at(3), three, "target 3");
}

// With threads > 1 the targets run side by side on the MultiTracker's pool (each one's stages
// inline): every target gets its one-thread boxes, with update() and with answer() + learn(),
// for as many targets as threads and for more.
TEST(MultiTracker, TargetsSideBySideGetTheBoxesTheyGetAlone) {
  const Jogging& j = jogging();
  const Track one = alone({{{0, j.truth1[0]}}});  // one thread
  const Track two = alone({{{0, j.truth2[0]}}});
  const Track three = alone({{{0, j.truth1[0]}, {20, j.truth2[20]}}});
  for (const int threads : {2, 3}) {
    for (const bool halves : {false, true}) {
      SCOPED_TRACE("threads " + std::to_string(threads) + (halves ? ", answer + learn" : ""));
      sht::Params params;
      params.threads = threads;
      sht::MultiTracker multi(params);
      const auto runs = together(
          &multi,
          [&](int f) {
            std::map<int, sht::TrackResult> r;
            if (f == 0) {
              r = startRunners(&multi);
              r[3] = multi.init(3, j.frames[0], j.truth1[0]);
            }
            if (f == 20) r[3] = multi.init(3, j.frames[20], j.truth2[20]);
            return r;
          },
          halves);
      expectSameTrack(runs.at(1), one, "target 1");
      expectSameTrack(runs.at(2), two, "target 2");
      expectSameTrack(runs.at(3), three, "target 3");
    }
  }
}

TEST(MultiTracker, AddRemoveAndReinitLeaveTheOthersAsAlone) {
  const Jogging& j = jogging();
  // Target 1 from frame 0, re-initialised on frame 40; target 2 added on frame 10 and removed
  // before frame 30; target 3 (the first runner again) added on frame 20.
  const Track one = alone({{{0, j.truth1[0]}, {40, j.truth1[40]}}});
  const Track two = alone({{{10, j.truth2[10]}}, 30});
  const Track three = alone({{{20, j.truth1[20]}}});
  sht::MultiTracker multi;
  const auto runs = together(&multi, [&](int f) {
    std::map<int, sht::TrackResult> r;
    if (f == 0) r[1] = multi.init(1, j.frames[f], j.truth1[f]);
    if (f == 10) r[2] = multi.init(2, j.frames[f], j.truth2[f]);
    if (f == 20) r[3] = multi.init(3, j.frames[f], j.truth1[f]);
    if (f == 30) {
      EXPECT_TRUE(multi.remove(2));
    }
    if (f == 40) r[1] = multi.init(1, j.frames[f], j.truth1[f]);
    return r;
  });
  expectSameTrack(runs.at(1), one, "target 1");
  expectSameTrack(runs.at(2), two, "target 2");
  expectSameTrack(runs.at(3), three, "target 3");
  EXPECT_FALSE(multi.has(2));
  EXPECT_FALSE(multi.remove(2));
  EXPECT_EQ(multi.ids(), (std::vector<int>{1, 3}));
  EXPECT_TRUE(runs.at(1)[40].ok);
  EXPECT_EQ(runs.at(1)[40].box, j.truth1[40]);  // the re-init box itself
}

TEST(MultiTracker, BadInitOfOneTargetLeavesTheOthersUntouched) {
  const Jogging& j = jogging();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Target 1 alone, with a rejected re-init on frame 15 (it tracks on as before).
  const Track one = alone({{{0, j.truth1[0]}, {15, cv::Rect2d(nan, 0, 10, 10)}}});
  const Track two = alone({{{0, j.truth2[0]}}});
  sht::MultiTracker multi;
  std::vector<std::string> errors;
  const auto runs = together(&multi, [&](int f) {
    std::map<int, sht::TrackResult> r;
    if (f == 0) {
      r[1] = multi.init(1, j.frames[f], j.truth1[f]);
      r[2] = multi.init(2, j.frames[f], j.truth2[f]);
    }
    if (f == 5) {  // a new target outside the frame, and one with a bad id: neither is added
      const sht::TrackResult outside = multi.init(3, j.frames[f], cv::Rect2d(5000, 5000, 20, 20));
      const sht::TrackResult bad_id = multi.init(0, j.frames[f], j.truth1[f]);
      EXPECT_FALSE(outside.ok);
      EXPECT_FALSE(bad_id.ok);
      errors.push_back(outside.error);
      errors.push_back(bad_id.error);
    }
    if (f == 15) {
      const sht::TrackResult bad = multi.init(1, j.frames[f], cv::Rect2d(nan, 0, 10, 10));
      EXPECT_FALSE(bad.ok);
      errors.push_back(bad.error);
    }
    return r;
  });
  expectSameTrack(runs.at(1), one, "target 1");
  expectSameTrack(runs.at(2), two, "target 2");
  EXPECT_EQ(multi.ids(), (std::vector<int>{1, 2}));
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("less than half inside"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("target id 0"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("non-finite"), std::string::npos) << errors[2];
}

TEST(MultiTracker, BadFramesAreRejectedForEveryTargetAndTrackingGoesOn) {
  const Jogging& j = jogging();
  const Track one = alone({{{0, j.truth1[0]}}});
  sht::MultiTracker multi;
  ASSERT_TRUE(multi.init(1, j.frames[0], j.truth1[0]).ok);
  ASSERT_TRUE(multi.init(2, j.frames[0], j.truth2[0]).ok);
  for (size_t f = 1; f < 20; ++f) {
    if (f == 5) {
      const sht::MultiTrackResult empty = multi.update(cv::Mat());
      ASSERT_EQ(empty.targets.size(), 2u);
      for (const sht::TargetResult& t : empty.targets) {
        EXPECT_FALSE(t.result.ok);
        EXPECT_EQ(t.result.error, "empty image");
        if (t.id == 1) {
          EXPECT_EQ(t.result.box, one[4].box);  // the last estimate
        }
      }
      const sht::MultiTrackResult floats = multi.update(cv::Mat(288, 352, CV_32FC1, 0.5f));
      for (const sht::TargetResult& t : floats.targets) {
        EXPECT_FALSE(t.result.ok);
        EXPECT_NE(t.result.error.find("depth 32F"), std::string::npos) << t.result.error;
      }
    }
    const sht::MultiTrackResult r = multi.update(j.frames[f]);
    ASSERT_NE(r.find(1), nullptr);
    EXPECT_EQ(r.find(1)->box, one[f].box) << "frame " << f;
  }
  // A frame of another size stops every target, as it stops a Tracker.
  cv::Mat small;
  cv::resize(j.frames[20], small, cv::Size(176, 144));
  const sht::MultiTrackResult resized = multi.update(small);
  for (const sht::TargetResult& t : resized.targets) {
    EXPECT_FALSE(t.result.ok);
    EXPECT_EQ(static_cast<int>(t.result.status), static_cast<int>(sht::TrackStatus::kNoTarget));
  }
  EXPECT_FALSE(multi.target(1)->tracking());
  EXPECT_FALSE(multi.target(2)->tracking());
  // An unknown id is answered, not dropped.
  const sht::MultiTrackResult unknown = multi.update(j.frames[21], {7});
  ASSERT_EQ(unknown.targets.size(), 1u);
  EXPECT_FALSE(unknown.targets[0].result.ok);
  EXPECT_EQ(unknown.targets[0].result.error, "no target with id 7");
}

TEST(MultiTracker, ParametersGoToEveryTargetOrToNone) {
  const Jogging& j = jogging();
  sht::MultiTracker multi;
  ASSERT_TRUE(multi.init(1, j.frames[0], j.truth1[0]).ok);
  ASSERT_TRUE(multi.init(2, j.frames[0], j.truth2[0]).ok);
  sht::Params bad;
  bad.template_size = -3;
  std::string error;
  EXPECT_FALSE(multi.setParams(bad, &error));
  EXPECT_NE(error.find("template_size"), std::string::npos) << error;
  EXPECT_EQ(multi.target(1)->pendingParams().template_size, sht::Params().template_size);
  sht::Params live;
  live.use_global_search = false;  // a live value: every target takes it now
  ASSERT_TRUE(multi.setParams(live, &error)) << error;
  EXPECT_FALSE(multi.target(1)->params().use_global_search);
  EXPECT_FALSE(multi.target(2)->params().use_global_search);
  const sht::MultiTrackResult r = multi.update(j.frames[1]);
  for (const sht::TargetResult& t : r.targets) {
    EXPECT_TRUE(t.result.ok) << t.result.error;
    EXPECT_TRUE(t.result.candidates.empty());  // no global search ran
  }
}

TEST(MultiTracker, MovedTrackerKeepsItsTargets) {
  const Jogging& j = jogging();
  const Track one = alone({{{0, j.truth1[0]}}});
  sht::MultiTracker first;
  ASSERT_TRUE(first.init(1, j.frames[0], j.truth1[0]).ok);
  ASSERT_EQ(first.update(j.frames[1]).find(1)->box, one[1].box);
  sht::MultiTracker second(std::move(first));
  EXPECT_EQ(first.size(), 0u);  // NOLINT(bugprone-use-after-move): a moved-from one is empty
  for (size_t f = 2; f < 10; ++f) {
    EXPECT_EQ(second.update(j.frames[f]).find(1)->box, one[f].box) << "frame " << f;
  }
}
