// Replanning (planner/replan.hpp): the new plan starts on the old one at t0 with the same
// state up to jerk and angular velocity; the warm start takes the old plan's poses and times
// at the new corridor's overlaps; bad t0 and budgets are refused by name; the budget ends a
// run; and the simulation flown in two parts (from / until) is the flight flown at once.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "planner/replan.hpp"
#include "problem/corridor_model.hpp"
#include "problem/scenarios.hpp"
#include "sim/simulator.hpp"

namespace omnitraj {
namespace {

ProblemSpec slot() { return slot_problem(); }

PlanResult plan_of(const ProblemSpec& spec) {
  Planner planner(spec);
  return planner.plan();
}

TEST(Replan, StartsOnThePlanAtT0) {
  const PlanResult first = plan_of(slot());
  ASSERT_TRUE(first.usable());
  const double t0 = 0.4 * first.trajectory.duration();
  ReplanOptions o;
  o.t0 = t0;
  o.budget = 5.0;
  const ReplanResult r = replan(first.trajectory, slot(), o);
  ASSERT_TRUE(r.plan.usable()) << r.plan.summary.message;
  const FlatState a = first.trajectory.state(t0), b = r.plan.trajectory.state(0.0);
  EXPECT_LT((a.position - b.position).norm(), 1e-9);
  EXPECT_LT((a.velocity - b.velocity).norm(), 1e-7);
  EXPECT_LT((a.acceleration - b.acceleration).norm(), 1e-6);
  EXPECT_LT(std::min((a.attitude - b.attitude).norm(), (a.attitude + b.attitude).norm()), 1e-9);
  EXPECT_LT((a.angular_velocity - b.angular_velocity).norm(), 1e-6);
  EXPECT_GT(r.warm_joints, 0);
  EXPECT_LE(r.warm_joints, r.joints);
  EXPECT_GT(r.latency_ms, 0.0);
  ASSERT_TRUE(r.planner);
}

TEST(Replan, WarmJointsLieInTheirOverlapsInOrderAlongThePlan) {
  const PlanResult first = plan_of(slot());
  ASSERT_TRUE(first.usable());
  const ProblemSpec next = slot();
  const double t0 = 1.0;
  int found = 0;
  const std::vector<CorridorJoint> hints = warm_joints(first.trajectory, t0, next, &found);
  const CorridorModel corridor = build_corridor(next);
  ASSERT_EQ(hints.size(), corridor.overlaps.size());
  // Each hint entered is a pose of the plan after t0, in order along it.
  double last = t0;
  for (std::size_t k = 0; k < hints.size(); ++k) {
    EXPECT_TRUE(corridor.overlaps[k].contains(hints[k].position, 1e-9)) << k;
    double best = -1.0, gap = 1e9;
    for (double t = t0; t <= first.trajectory.duration(); t += 0.001) {
      const double d = (first.trajectory.state(t).position - hints[k].position).norm();
      if (d < gap) gap = d, best = t;
    }
    if (gap < 1e-3) {
      EXPECT_GE(best, last - 1e-3) << k;
      last = best;
    }
  }
  EXPECT_GT(found, 0);
}

TEST(Replan, RefusesATimeOutsideThePlanAndABadBudget) {
  const PlanResult first = plan_of(slot());
  ReplanOptions o;
  o.t0 = first.trajectory.duration() + 0.5;
  try {
    (void)replan(first.trajectory, slot(), o);
    FAIL() << "accepted a t0 past the end";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "t0");
    EXPECT_NE(std::string(e.what()).find("must be within the trajectory"), std::string::npos);
  }
  o.t0 = -1.0;
  EXPECT_THROW((void)replan(first.trajectory, slot(), o), InputError);
  o.t0 = 0.0;
  o.budget = 0.0;
  try {
    (void)replan(first.trajectory, slot(), o);
    FAIL() << "accepted a zero budget";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "budget");
  }
}

TEST(Replan, TheBudgetStopsTheRun) {
  const PlanResult first = plan_of(slot());
  ReplanOptions o;
  o.t0 = 0.5;
  o.budget = 1e-4;  // far less than one solve
  const ReplanResult r = replan(first.trajectory, slot(), o);
  EXPECT_LT(r.plan.summary.iterations, 40);
  EXPECT_LT(r.latency_ms, 500.0);  // the budget, model building and one check; not a timing
}

TEST(Replan, PolytopesPassedBeforeT0AreDropped) {
  const PlanResult first = plan_of(slot());
  ASSERT_TRUE(first.usable());
  const double t0 = 0.95 * first.trajectory.duration();
  const BoundaryState at = state_on(first.trajectory, t0);
  const int k = first_polytope_holding(slot(), at);
  ASSERT_GT(k, 0) << "the slot's plan should have left corridor[0] near its end";
  ReplanOptions o;
  o.t0 = t0;
  o.budget = 5.0;
  const ReplanResult r = replan(first.trajectory, slot(), o);
  EXPECT_EQ(r.skipped_polytopes, k);
  EXPECT_TRUE(r.plan.usable()) << r.plan.summary.message;
  o.skip_passed_polytopes = false;
  EXPECT_THROW((void)replan(first.trajectory, slot(), o), InputError);
  EXPECT_EQ(first_polytope_holding(slot(), state_on(first.trajectory, 0.0)), 0);
}

TEST(Replan, MeasuredStateReplacesThePlans) {
  const PlanResult first = plan_of(slot());
  ReplanOptions o;
  o.t0 = 0.0;
  o.budget = 5.0;
  BoundaryState measured = state_on(first.trajectory, 0.0);
  measured.position += Vec3(0.01, 0.0, 0.0);
  o.measured = measured;
  const ReplanResult r = replan(first.trajectory, slot(), o);
  EXPECT_LT((r.plan.trajectory.state(0.0).position - measured.position).norm(), 1e-9);
}

TEST(Simulation, FlownInTwoPartsIsFlownAtOnce) {
  const PlanResult first = plan_of(slot());
  ASSERT_TRUE(first.usable());
  const ProblemSpec spec = slot();
  SimulationOptions whole;
  whole.until = 2.0;
  const SimulationReport all = simulate(first.trajectory, spec, whole);
  SimulationOptions a = whole;
  a.until = 1.0;
  const SimulationReport part = simulate(first.trajectory, spec, a);
  const SimulationSample& mid = part.samples.back();
  EXPECT_NEAR(mid.t, 1.0, 1e-12);
  SimulationOptions b = whole;
  b.from = 1.0;
  const FlatState ref = first.trajectory.state(1.0);
  b.initial_position_offset = mid.position - ref.position;
  b.initial_velocity_offset = mid.velocity - ref.velocity;
  const Eigen::Quaterniond qr(ref.attitude[0], ref.attitude[1], ref.attitude[2], ref.attitude[3]);
  const Eigen::Quaterniond qb(mid.attitude[0], mid.attitude[1], mid.attitude[2], mid.attitude[3]);
  const Eigen::AngleAxisd d(qr.conjugate() * qb);
  b.initial_attitude_offset = d.angle() * d.axis();
  b.initial_angular_velocity_offset =
      mid.angular_velocity - qb.toRotationMatrix().transpose() * ref.angular_velocity;
  const SimulationReport rest = simulate(first.trajectory, spec, b);
  ASSERT_FALSE(rest.samples.empty());
  EXPECT_NEAR(rest.samples.front().t, 1.0, 1e-12);
  EXPECT_NEAR(rest.samples.back().t, 2.0, 1e-12);
  // Motors (none here) aside, the state carries over: the two flights agree to rounding.
  EXPECT_LT((rest.samples.back().position - all.samples.back().position).norm(), 1e-6);
  EXPECT_LT((rest.samples.back().velocity - all.samples.back().velocity).norm(), 1e-6);
}

}  // namespace
}  // namespace omnitraj
