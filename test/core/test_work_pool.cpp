// detail::WorkPool (src/core/work_pool.hpp): the split, exceptions, resize and reuse.
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/work_pool.hpp"

using sht::detail::WorkPool;

TEST(WorkPool, EveryIndexRunsExactlyOnceInContiguousParts) {
  for (int threads : {1, 2, 3, 5}) {
    WorkPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (int n : {0, 1, 2, 3, 7, 64, 601}) {
      std::vector<int> count(static_cast<size_t>(n), 0);
      std::vector<int> part_of(static_cast<size_t>(n), -1);
      pool.runParts(n, [&](int part, int begin, int end) {
        for (int i = begin; i < end; ++i) {
          ++count[static_cast<size_t>(i)];
          part_of[static_cast<size_t>(i)] = part;
        }
      });
      const int parts = pool.parts(n);
      EXPECT_EQ(parts, n == 0 ? 0 : std::min(threads, n));
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(count[static_cast<size_t>(i)], 1) << "threads " << threads << " n " << n;
        // Deterministic split: part p = [p·n/parts, (p+1)·n/parts).
        const int p = part_of[static_cast<size_t>(i)];
        EXPECT_GE(i, static_cast<long long>(n) * p / parts);
        EXPECT_LT(i, static_cast<long long>(n) * (p + 1) / parts);
      }
    }
  }
}

TEST(WorkPool, PartsRunOnDifferentThreadsAndSizeOneInline) {
  WorkPool one(1);
  std::thread::id seen;
  one.run(10, [&](int, int) { seen = std::this_thread::get_id(); });
  EXPECT_EQ(seen, std::this_thread::get_id());

  // Part 0 runs on the caller; part 1 on the worker, which part 0 waits for here (otherwise
  // the caller may take part 1 itself when the worker is slow to wake).
  WorkPool two(2);
  std::vector<std::thread::id> ids(2);
  std::atomic<bool> second_started{false};
  two.runParts(2, [&](int part, int, int) {
    ids[static_cast<size_t>(part)] = std::this_thread::get_id();
    if (part == 1) second_started = true;
    while (part == 0 && !second_started.load()) std::this_thread::yield();
  });
  EXPECT_EQ(ids[0], std::this_thread::get_id());
  EXPECT_NE(ids[1], std::this_thread::get_id());
}

TEST(WorkPool, EveryPartIsClaimedOnceWhoeverRunsIt) {
  // Part 0 holds the caller until part 1 has run; part 2 goes to the other worker or to the
  // caller afterwards, whichever claims it first: every part of every run runs exactly once.
  WorkPool pool(3);
  for (int run = 0; run < 200; ++run) {
    std::vector<std::atomic<int>> count(3);
    std::atomic<bool> one_done{false};
    pool.runParts(3, [&](int part, int, int) {
      ++count[static_cast<size_t>(part)];
      if (part == 1) one_done = true;
      while (part == 0 && !one_done.load()) std::this_thread::yield();
    });
    for (auto& c : count) ASSERT_EQ(c.load(), 1) << "run " << run;
  }
}

TEST(WorkPool, ExceptionsPropagateAfterEveryPartFinished) {
  for (int threads : {1, 2, 3}) {
    WorkPool pool(threads);
    for (int failing = 0; failing < threads; ++failing) {
      std::atomic<int> finished{0};
      EXPECT_THROW(pool.runParts(threads, [&](int part, int, int) {
        if (part == failing) throw std::runtime_error("part failed");
        ++finished;
      }), std::runtime_error);
      if (threads > 1) {
        EXPECT_EQ(finished.load(), threads - 1);
      }
      // The pool is usable afterwards.
      std::atomic<int> sum{0};
      pool.run(100, [&](int b, int e) { sum += e - b; });
      EXPECT_EQ(sum.load(), 100);
    }
  }
}

TEST(WorkPool, ResizeAndReuseOverManyRuns) {
  WorkPool pool(1);
  for (int threads : {2, 3, 1, 3, 0}) {
    pool.resize(threads);
    EXPECT_EQ(pool.size(), std::max(1, threads));
    for (int run = 0; run < 2000; ++run) {
      const int n = run % 37;
      std::vector<int> count(static_cast<size_t>(n), 0);
      pool.run(n, [&](int b, int e) {
        for (int i = b; i < e; ++i) ++count[static_cast<size_t>(i)];
      });
      for (int c : count) ASSERT_EQ(c, 1) << "run " << run;
    }
  }
}

TEST(WorkPool, RunBothRunsEachTaskOnceAndConcurrently) {
  for (int threads : {1, 2, 3}) {
    WorkPool pool(threads);
    int f = 0, g = 0;
    pool.runBoth([&] { ++f; }, [&] { ++g; });
    EXPECT_EQ(f, 1);
    EXPECT_EQ(g, 1);
    EXPECT_THROW(pool.runBoth([] {}, [] { throw std::logic_error("g"); }), std::logic_error);
  }
  // With two threads g runs beside f: f waits for g to have started.
  WorkPool pool(2);
  std::atomic<bool> g_started{false};
  pool.runBoth([&] { while (!g_started.load()) std::this_thread::yield(); },
               [&] { g_started = true; });
  EXPECT_TRUE(g_started.load());
}

TEST(WorkPool, NestedRunsInlineWithTheSameSplit) {
  WorkPool pool(2);
  std::vector<int> count(50, 0);
  std::vector<int> inner_parts;
  pool.runBoth(
      [&] {
        pool.runParts(50, [&](int part, int b, int e) {
          inner_parts.push_back(part);
          for (int i = b; i < e; ++i) ++count[static_cast<size_t>(i)];
        });
      },
      [] {});
  for (int c : count) EXPECT_EQ(c, 1);
  EXPECT_EQ(inner_parts, (std::vector<int>{0, 1}));
}
