// Replanning: a new plan that starts on the current one at time t0 (so the reference the
// controller follows stays continuous), toward a new corridor or goal, warm-started from the
// remainder of the current plan and bounded in wall time. What `omnitraj replan` and the
// receding-horizon flight (`omnitraj fly`) call.
#pragma once

#include <memory>
#include <optional>

#include "planner/planner.hpp"

namespace omnitraj {

struct ReplanOptions {
  double t0 = 0.0;  // s on the previous trajectory where the new one starts
  // s of wall time for the whole replan (solver rounds and the feasibility loop). It is
  // anytime: when the budget ends the best round so far is returned (a verified one if any
  // round verified); the certificate, when computed, comes on top.
  double budget = 0.1;
  // Start the joints where the previous trajectory crossed each overlap of the new corridor,
  // at its attitude there (the durations from the problem's own rule); false: the problem's
  // own initial guess (a cold start).
  bool warm = true;
  // Start from this state instead of the plan's state at t0 (a measured one). A jump in the
  // reference is then the caller's choice.
  std::optional<BoundaryState> measured;
  // Drop the corridor's polytopes before the first that holds the body at the start (and
  // their joints), so that the problem a plan was made for can be replanned from any time on
  // it. A corridor whose first polytope holds it is unchanged.
  bool skip_passed_polytopes = true;
};

struct ReplanResult {
  PlanResult plan;         // the new trajectory starts at the previous one's t0
  BoundaryState start;     // the state it starts from
  int joints = 0;          // overlaps of the new corridor
  int skipped_polytopes = 0;  // dropped before the one holding the start
  int warm_joints = 0;     // of them started from the previous trajectory
  double latency_ms = 0.0; // wall time of the whole replan, model building included
  // The planner that made it: its model writes the trajectory file (io/trajectory_writer).
  std::shared_ptr<Planner> planner;
};

// The start state a replan at t0 takes from `trajectory`: its position, attitude and
// derivatives there. InputError("", "t0", ...) when t0 is not in [0, duration].
BoundaryState state_on(const Trajectory& trajectory, double t0);

// The joint hints that warm-start `next` from `previous` after t0: for each overlap of next's
// corridor (in order), previous's pose in the middle of its first stretch inside it after the
// previous hint. An overlap it never enters keeps the hint next already has, or its centre
// at the last attitude found. `found` (optional) counts the overlaps it entered.
std::vector<CorridorJoint> warm_joints(const Trajectory& previous, double t0,
                                       const ProblemSpec& next, int* found = nullptr);

// The index of the first polytope of `problem`'s corridor that holds its vehicle's body at
// `state` (within 1e-9 m), or -1 when none does.
int first_polytope_holding(const ProblemSpec& problem, const BoundaryState& state);

// Replans `next` (its corridor, goal, terms and settings; its start is replaced) from
// `previous` at options.t0. The plugins `next` names must be loaded by the caller. InputError
// for a t0 outside the trajectory or a budget that is not > 0, and whatever Planner refuses.
ReplanResult replan(const Trajectory& previous, ProblemSpec next, const ReplanOptions& options);

}  // namespace omnitraj
