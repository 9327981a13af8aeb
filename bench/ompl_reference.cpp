#include "bench/ompl_reference.hpp"

#include <chrono>

#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "core/stopwatch.hpp"
#include "frontend/fcl_body_world.hpp"
#include "frontend/ompl_state.hpp"

namespace omnitraj::bench {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

}  // namespace

OmplReference ompl_rrt_connect_reference(const ObstacleMap& map, const std::vector<Vec3>& shape,
                                         const Vec3& start, const Vec4& start_attitude,
                                         const Vec3& goal, const Vec4& goal_attitude,
                                         double time_budget) {
  ompl::msg::noOutputHandler();
  OmplReference out;
  auto t0 = Clock::now();
  const FclBodyWorld world(map, shape, 0.0);
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  for (int a = 0; a < 3; ++a) bounds.setLow(a, map.lo[a]), bounds.setHigh(a, map.hi[a]);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([&world](const ob::State* s) {
    return world.free(ompl_state::position(s), rotation_matrix(ompl_state::attitude(s)));
  });
  ob::ScopedState<ob::SE3StateSpace> s0(space), s1(space);
  ompl_state::set(s0.get(), start, start_attitude);
  ompl_state::set(s1.get(), goal, goal_attitude);
  ss.setStartAndGoalStates(s0, s1);
  auto planner = std::make_shared<og::RRTConnect>(ss.getSpaceInformation());
  ss.setPlanner(planner);
  // Seeded as OMPL seeds itself (from the clock, once per process): the reference's time is
  // a distribution over runs, not one run's.
  const ob::PlannerStatus status = ss.solve(time_budget);
  out.t_solve_ms = ms_since(t0);
  out.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!out.solved) return out;
  t0 = Clock::now();
  ss.simplifySolution();
  out.t_simplify_ms = ms_since(t0);
  const og::PathGeometric& path = ss.getSolutionPath();
  out.states = static_cast<int>(path.getStateCount());
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    out.length += (ompl_state::position(path.getState(i)) - ompl_state::position(path.getState(i - 1))).norm();
  }
  return out;
}

}  // namespace omnitraj::bench
