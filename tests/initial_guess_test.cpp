// The initial guess: pieces per polytope, joints inside their regions, a body that fits at
// every joint where it can, and a warning where an overlap cannot hold the body.
#include <gtest/gtest.h>

#include <vector>

#include "attitude_calls.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"

namespace omnitraj {
namespace {

TEST(InitialGuess, PiecesFollowTheDocumentedRule) {
  ProblemSpec spec = slot_problem();
  spec.settings.piece_length = 1.0;
  spec.settings.min_pieces_per_polytope = 2;
  Planner planner(spec);
  const auto& L = planner.model().layout;
  std::vector<int> count(3, 0);
  for (int p : L.piece_polytope) ++count[p];
  // Segments: start (0,0,1.5) -> centre of overlap 0 -> centre of overlap 1 -> goal (9,0,1.5).
  const auto& C = planner.model().corridor;
  const Vec3 a = C.overlaps[0].centroid(), b = C.overlaps[1].centroid();
  const double len[3] = {(a - spec.start.position).norm(), (b - a).norm(),
                         (spec.goal.position - b).norm()};
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(count[k], std::max(2, static_cast<int>(std::ceil(len[k] - 1e-9)))) << k;
  EXPECT_TRUE(planner.model().warnings.empty());
}

TEST(InitialGuess, InnerJointsAreFreeOrHullsAndOverlapJointsAlwaysHulls) {
  // settings.inner_waypoints: a joint inside one polytope is a plain position ("free", the
  // default) or the polytope's hull map ("hull"); a joint in an overlap is its hull either
  // way. A free joint starts off the hull's start point (the point on the initial path) by
  // more than nothing and at most 1e-3 of its clearance there.
  ProblemSpec spec = slot_problem();
  spec.settings.inner_waypoints = "hull";
  const Planner hull(spec);
  spec.settings.inner_waypoints = "free";
  const Planner free(spec);
  const VecX xh = hull.initial_guess(), xf = free.initial_guess();
  for (const Planner* planner : {&hull, &free}) {
    const bool is_free = planner == &free;
    SCOPED_TRACE(is_free ? "free" : "hull");
    const ProblemModel& m = planner->model();
    const DecisionLayout& L = m.layout;
    const DecisionLayout& H = hull.model().layout;
    ASSERT_EQ(L.pieces, H.pieces);
    const VecX& x = is_free ? xf : xh;
    int inner = 0, overlap = 0;
    for (int j = 0; j + 1 < L.pieces; ++j) {
      const bool in_overlap = L.piece_polytope[j] != L.piece_polytope[j + 1];
      const HullMap& h = L.hulls[j];
      const Vec3 q = h.forward(x.data() + L.xi_offset[j]);
      const Vec3 on_path = H.hulls[j].forward(xh.data() + H.xi_offset[j]);
      if (in_overlap) {
        ++overlap;
        EXPECT_FALSE(h.is_free()) << "joint " << j;
        EXPECT_EQ(h.vertices(), m.corridor.overlaps[L.piece_polytope[j]].vertices);
        EXPECT_EQ(q, on_path) << "joint " << j;
      } else {
        ++inner;
        EXPECT_EQ(h.is_free(), is_free) << "joint " << j;
        const ConvexPolytope& P = m.corridor.shrunk[L.piece_polytope[j]];
        if (!is_free) EXPECT_EQ(h.vertices(), P.vertices);
        EXPECT_LT(P.signed_distance(q), 0.0) << "joint " << j << " starts inside";
        if (is_free) {
          EXPECT_GT((q - on_path).norm(), 0.0) << "joint " << j;
          EXPECT_LE((q - on_path).norm(), 1e-3 * inner_slack(P, on_path) + 1e-9) << j;
        }
      }
      // The blocks of x follow one another: each joint's xi as long as its map needs.
      const int next = j + 2 < L.pieces ? L.xi_offset[j + 1] : L.sigma_offset;
      EXPECT_EQ(next - L.xi_offset[j], h.dimension()) << "joint " << j;
    }
    EXPECT_GT(inner, 0);
    EXPECT_GT(overlap, 0);
  }
}

TEST(InitialGuess, BodyIsTurnedToFitTheSlotAtTheOverlapJoints) {
  // The slot: polytope 0 is the free space, polytope 1 the slot, so the layout has a joint
  // between a piece in 0 and the next one in 1 (asserted, so that the test cannot pass on a
  // layout without one).
  Planner planner(slot_problem());
  TrajectoryObjective& f = planner.objective();
  Minco::RowMat points;
  VecX T;
  f.decode(planner.initial_guess(), points, T);
  const auto& m = planner.model();
  std::vector<int> joints;
  for (int j = 0; j + 1 < m.layout.pieces; ++j)
    if (m.layout.piece_polytope[j] == 0 && m.layout.piece_polytope[j + 1] == 1) joints.push_back(j);
  ASSERT_FALSE(joints.empty()) << "no joint between polytopes 0 and 1 in the slot's layout";
  AttitudeState a;
  for (int j : joints) {
    // The joint between the free space and the slot: the body must fit in the slot there.
    forward2(*m.attitude, points.row(j).tail<3>().transpose(), Vec3::Zero(), Vec3::Zero(), a);
    const Vec3 p = points.row(j).head<3>().transpose();
    for (const Vec3& v : m.spec.vehicle.shape)
      EXPECT_LE(m.corridor.given[1].signed_distance(p + a.R * v), 1e-9) << "joint " << j;
  }
}

TEST(InitialGuess, WarnsWhenAnOverlapCannotHoldTheBody) {
  ProblemSpec spec = slot_problem();
  spec.corridor[1].b[1] = -3.4;  // the slot now reaches only 0.6 m out of the wall
  Planner planner(spec);
  ASSERT_FALSE(planner.model().warnings.empty());
  EXPECT_NE(planner.model().warnings[0].find("corridor[0] and corridor[1]"), std::string::npos);
}

}  // namespace
}  // namespace omnitraj
