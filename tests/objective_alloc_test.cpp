// TrajectoryObjective::evaluate allocates nothing once warmed up (docs/architecture.md: the
// workspace lives in the objective), for every attitude map, with every term active so that
// the backward passes run too. This binary replaces the global operator new/delete with
// counting versions, and on glibc also malloc (Eigen's dynamic matrices use std::malloc, not
// operator new).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "attitude/attitude_map.hpp"
#include "planner/planner.hpp"
#include "plugins/builtins.hpp"
#include "problem/scenarios.hpp"

#include "support/active_point.hpp"
#include "support/allocation_counter.hpp"

namespace omnitraj {
namespace {

struct Counts {
  long news, mallocs;
};
Counts now() { return {g_news.load(), g_mallocs.load()}; }

// The counters see what they must: a new expression and an Eigen vector.
TEST(ObjectiveAllocations, CountersSeeAllocations) {
#ifndef OMNITRAJ_COUNTS_NEW
  GTEST_SKIP() << "allocation counting needs a build without sanitizers";
#endif
  const Counts before = now();
  auto* p = new std::vector<int>(100);
  EXPECT_GT(now().news, before.news);
  delete p;
#ifdef OMNITRAJ_COUNTS_MALLOC
  const long m = now().mallocs;
  VecX v = VecX::Random(64);
  EXPECT_GT(now().mallocs, m);
  EXPECT_TRUE(v.allFinite());
#endif
}

using testing::active_point;  // support/active_point.hpp

TEST(ObjectiveAllocations, EvaluateAllocatesNothingAfterAWarmUp) {
#ifndef OMNITRAJ_COUNTS_NEW
  GTEST_SKIP() << "allocation counting needs a build without sanitizers";
#endif
  register_builtins();
  std::vector<std::string> maps;
  for (const auto& e : attitude_maps().entries()) maps.push_back(e.name);
  ASSERT_GE(maps.size(), 3u);  // stereographic, lie_algebra, euler_zyx at least
  for (const std::string& map : maps)
  for (int threads : {1, 2}) {  // the piece pool allocates nothing per run either
    SCOPED_TRACE(map + " threads " + std::to_string(threads));
    ProblemSpec spec = slot_problem();
    spec.settings.attitude_map = map;
    spec.settings.threads = threads;
    Planner planner(spec);
    TrajectoryObjective& f = planner.objective();
    // Three different points (so that the samples that are active differ), all made first.
    const std::vector<VecX> points = {active_point(planner, 11), active_point(planner, 12),
                                      planner.initial_guess()};
    VecX g(f.dimension());
    f.evaluate(points[0], g);  // the warm-up
    double sum = 0.0;
    const Counts before = now();
    for (int repeat = 0; repeat < 2; ++repeat)
      for (const VecX& x : points) sum += f.evaluate(x, g);
    const Counts after = now();
    EXPECT_TRUE(std::isfinite(sum));
    EXPECT_EQ(after.news - before.news, 0) << "operator new calls in 6 evaluations";
    EXPECT_EQ(after.mallocs - before.mallocs, 0) << "malloc calls in 6 evaluations";
    // Pieces sampled more finely (the feasibility loop's refinement) use samplers made at
    // construction: not even the first evaluation after set_refinement allocates.
    ASSERT_EQ(f.max_refinement(), TrajectoryObjective::kMaxRefinement);
    for (int i = 0; i < planner.model().layout.pieces; ++i) f.set_refinement(i, i % 4);
    const Counts refined = now();
    for (const VecX& x : points) sum += f.evaluate(x, g);
    const Counts refined_after = now();
    EXPECT_TRUE(std::isfinite(sum));
    EXPECT_EQ(refined_after.news - refined.news, 0) << "operator new with refined pieces";
    EXPECT_EQ(refined_after.mallocs - refined.mallocs, 0) << "malloc with refined pieces";
  }
}

}  // namespace
}  // namespace omnitraj
