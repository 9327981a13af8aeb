// PiecePool: the blocks cover every piece once, in the documented fixed partition, on the
// threads asked for; an exception in any block reaches the caller; many runs in a row (as a
// solve makes them) neither lose nor repeat a block.
#include <atomic>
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

}  // namespace
}  // namespace omnitraj
