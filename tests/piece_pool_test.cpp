// PiecePool: the blocks cover every piece once, in the documented even partition, on the
// threads asked for; the balanced partition follows the block times; an exception in any block reaches the caller; many runs in a row (as a
// solve makes them) neither lose nor repeat a block.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "problem/piece_pool.hpp"

namespace omnitraj {
namespace {

TEST(PiecePool, BlocksCoverEveryPieceOnceInTheFixedPartition) {
  for (int threads : {1, 2, 3, 5}) {
    PiecePool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int pieces : {0, 1, 2, 7, 100}) {
      std::vector<int> hits(pieces, 0);
      std::mutex m;
      std::vector<std::pair<int, int>> blocks;
      std::set<std::thread::id> ids;
      pool.run(pieces, [&](int begin, int end) {
        for (int i = begin; i < end; ++i) ++hits[i];  // disjoint blocks: no race
        std::lock_guard<std::mutex> lock(m);
        blocks.emplace_back(begin, end);
        ids.insert(std::this_thread::get_id());
      });
      for (int i = 0; i < pieces; ++i) EXPECT_EQ(hits[i], 1) << threads << " " << pieces;
      const int n = std::min(threads, std::max(pieces, 1));
      EXPECT_EQ(static_cast<int>(blocks.size()), n);
      EXPECT_EQ(static_cast<int>(ids.size()), n);
      std::set<std::pair<int, int>> expected, got(blocks.begin(), blocks.end());
      for (int w = 0; w < n; ++w) expected.emplace(w * pieces / n, (w + 1) * pieces / n);
      EXPECT_EQ(got, expected);
    }
  }
}

// Balanced: every run still covers every piece once in non-empty contiguous blocks in order,
// the first run of a size is the even split, and when the first half of the pieces costs ten
// times more the boundary moves into it. (The costs are busy waits of fixed length, so the
// measured block times follow them even on a loaded machine; the check allows for noise.)
TEST(PiecePool, BalancedMovesTheBoundaryTowardsEqualTimes) {
  PiecePool pool(2);
  PiecePool::Balance balance(pool);
  auto spin = [](int microseconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(microseconds);
    while (std::chrono::steady_clock::now() < until) {
    }
  };
  int below_half = 0;
  for (int run = 0; run < 40; ++run) {
    std::mutex m;
    std::vector<std::pair<int, int>> blocks;
    std::vector<int> hits(100, 0);
    pool.run(100, balance, [&](int begin, int end, int w) {
      for (int i = begin; i < end; ++i) ++hits[i], spin(i < 50 ? 40 : 4);
      std::lock_guard<std::mutex> lock(m);
      blocks.emplace_back(w, begin);
      blocks.emplace_back(w, end);
    });
    for (int i = 0; i < 100; ++i) ASSERT_EQ(hits[i], 1) << "run " << run;
    std::sort(blocks.begin(), blocks.end());
    ASSERT_EQ(blocks.size(), 4u);
    EXPECT_EQ(blocks[0].second, 0);
    EXPECT_EQ(blocks[1].second, blocks[2].second);  // block 0 ends where block 1 begins
    EXPECT_EQ(blocks[3].second, 100);
    EXPECT_GT(blocks[1].second, 0);
    EXPECT_LT(blocks[1].second, 100);
    if (run == 0) EXPECT_EQ(blocks[1].second, 50);  // the even split first
    if (run >= 30 && blocks[1].second < 40) ++below_half;
  }
  EXPECT_GE(below_half, 5) << "the boundary did not move towards the costly pieces";
  // A run of another size starts again from the even split.
  std::vector<std::pair<int, int>> blocks;
  std::mutex m;
  pool.run(10, balance, [&](int begin, int end) {
    std::lock_guard<std::mutex> lock(m);
    blocks.emplace_back(begin, end);
  });
  std::sort(blocks.begin(), blocks.end());
  EXPECT_EQ(blocks, (std::vector<std::pair<int, int>>{{0, 5}, {5, 10}}));
  // Runs without the Balance in between keep the even split and do not disturb it.
  blocks.clear();
  pool.run(100, [&](int begin, int end) {
    std::lock_guard<std::mutex> lock(m);
    blocks.emplace_back(begin, end);
  });
  std::sort(blocks.begin(), blocks.end());
  EXPECT_EQ(blocks, (std::vector<std::pair<int, int>>{{0, 50}, {50, 100}}));
}

TEST(PiecePool, ABalanceOfASmallerPoolIsRefused) {
  PiecePool small(1), big(3);
  PiecePool::Balance balance(small);
  EXPECT_THROW(big.run(30, balance, [](int, int) {}), std::invalid_argument);
}

TEST(PiecePool, AnExceptionInAnyBlockReachesTheCaller) {
  PiecePool pool(3);
  for (int bad = 0; bad < 3; ++bad) {
    EXPECT_THROW(pool.run(30,
                          [&](int begin, int) {
                            if (begin == bad * 10) throw std::runtime_error("block failed");
                          }),
                 std::runtime_error);
  }
  // And the pool still works afterwards.
  std::atomic<int> sum{0};
  pool.run(30, [&](int begin, int end) { sum += end - begin; });
  EXPECT_EQ(sum.load(), 30);
}

TEST(PiecePool, ManyRunsInARow) {
  PiecePool pool(2);
  std::atomic<long> total{0};
  for (int r = 0; r < 20000; ++r) pool.run(10, [&](int begin, int end) { total += end - begin; });
  EXPECT_EQ(total.load(), 200000);
  EXPECT_GE(PiecePool::resolve(0), 1);
  EXPECT_EQ(PiecePool::resolve(4), 4);
}

// Runs with fewer pieces than threads (workers without a block, which still acknowledge the
// run), runs right after one another (the workers poll) and runs after a pause longer than
// the workers poll (they sleep, and the next run wakes them), in one sequence. Every piece is
// visited exactly once per run, and no block sees another run's fields.
TEST(PiecePool, RunsOfAnySizeAfterPollingAndAfterSleeping) {
  PiecePool pool(3);
  std::vector<int> hits(80, 0);
  const int sizes[] = {1, 2, 3, 80, 5};
  for (int r = 0; r < 400; ++r) {
    if (r % 40 == 39) std::this_thread::sleep_for(std::chrono::milliseconds(12));
    const int pieces = sizes[r % 5];
    std::fill(hits.begin(), hits.end(), 0);
    std::atomic<int> blocks{0};
    pool.run(pieces, [&](int begin, int end, int w) {
      ASSERT_LT(w, std::min(3, pieces));
      for (int i = begin; i < end; ++i) ++hits[static_cast<std::size_t>(i)];
      ++blocks;
    });
    EXPECT_EQ(blocks.load(), std::min(3, pieces));
    for (int i = 0; i < 80; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)], i < pieces ? 1 : 0);
  }
}

}  // namespace
}  // namespace omnitraj
