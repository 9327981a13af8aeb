#include "planner/replan.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "problem/corridor_model.hpp"

namespace omnitraj {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Spacing of the search for where the previous trajectory enters an overlap.
constexpr double kScanStep = 0.02;  // s

}  // namespace

BoundaryState state_on(const Trajectory& trajectory, double t0) {
  if (!(t0 >= 0.0 && t0 <= trajectory.duration()))
    throw InputError("", "t0",
                     fmt::format("must be within the trajectory, [0, {:.6g}] s (got {})",
                                 trajectory.duration(), t0));
  const FlatState f = trajectory.state(t0);
  BoundaryState b;
  b.position = f.position;
  b.attitude = f.attitude;
  b.velocity = f.velocity;
  b.acceleration = f.acceleration;
  b.jerk = f.jerk;
  b.angular_velocity = f.angular_velocity;
  return b;
}

std::vector<CorridorJoint> warm_joints(const Trajectory& previous, double t0,
                                       const ProblemSpec& next, int* found) {
  const CorridorModel corridor = build_corridor(next);
  std::vector<CorridorJoint> hints(corridor.overlaps.size());
  int entered = 0;
  double t = t0;
  Vec4 attitude = previous.state(t0).attitude;
  for (std::size_t k = 0; k < corridor.overlaps.size(); ++k) {
    const ConvexPolytope& overlap = corridor.overlaps[k];
    bool inside = false;
    // The middle of the first stretch the plan spends inside the overlap: its entry point
    // lies on the overlap's boundary, where the joint would start with no room to move.
    // Only the pose is taken: the durations start from the problem's own rule. Starting them
    // from the plan's times too made fewer replans verify on the hard suite (54 of 60 against
    // 57 of 60, `omnitraj bench replan`), the plan's times being those of its own goal.
    double entry = -1.0, exit = -1.0;
    for (double s = t; s <= previous.duration() + 1e-12; s += kScanStep) {
      const bool in = overlap.contains(previous.state(s).position);
      if (in && entry < 0.0) entry = s;
      if (in) exit = s;
      if (!in && entry >= 0.0) break;
    }
    if (entry >= 0.0) {
      const double s = 0.5 * (entry + exit);
      const FlatState f = previous.state(s);
      if (overlap.contains(f.position)) {
        hints[k] = CorridorJoint{f.position, f.attitude};
        attitude = f.attitude;
        t = s;
        inside = true;
      }
    }
    if (inside) {
      ++entered;
    } else if (next.corridor_joints.size() == corridor.overlaps.size()) {
      hints[k] = next.corridor_joints[k];
    } else {
      hints[k] = CorridorJoint{overlap.centroid(), attitude};
    }
  }
  if (found) *found = entered;
  return hints;
}

int first_polytope_holding(const ProblemSpec& problem, const BoundaryState& state) {
  const Mat3 R = Eigen::Quaterniond(state.attitude[0], state.attitude[1], state.attitude[2],
                                    state.attitude[3]).normalized().toRotationMatrix();
  for (std::size_t k = 0; k < problem.corridor.size(); ++k) {
    const PolytopeSpec& P = problem.corridor[k];
    bool inside = true;
    for (const Vec3& v : problem.vehicle.shape) {
      const VecX slack = P.b - P.A * (state.position + R * v);
      inside = inside && slack.minCoeff() >= -1e-9;
    }
    if (inside) return static_cast<int>(k);
  }
  return -1;
}

ReplanResult Planner::replan(const Trajectory& previous, ProblemSpec next,
                             const ReplanOptions& options) {
  return omnitraj::replan(previous, std::move(next), options);
}

ReplanResult replan(const Trajectory& previous, ProblemSpec next, const ReplanOptions& options) {
  const Clock::time_point start = Clock::now();
  if (!(options.budget > 0.0) || !std::isfinite(options.budget))
    throw InputError("", "budget", fmt::format("must be > 0 s (got {})", options.budget));
  ReplanResult r;
  r.start = state_on(previous, options.t0);  // checks t0 whether or not it is used
  if (options.measured) r.start = *options.measured;
  next.start = r.start;
  if (options.skip_passed_polytopes) {
    const int k = first_polytope_holding(next, r.start);
    if (k > 0) {
      next.corridor.erase(next.corridor.begin(), next.corridor.begin() + k);
      if (next.corridor_joints.size() >= static_cast<std::size_t>(k))
        next.corridor_joints.erase(next.corridor_joints.begin(), next.corridor_joints.begin() + k);
      r.skipped_polytopes = k;
    }
  }
  if (options.warm) next.corridor_joints = warm_joints(previous, options.t0, next, &r.warm_joints);
  r.joints = next.corridor.empty() ? 0 : static_cast<int>(next.corridor.size()) - 1;

  // The budget bounds the solver and the loop; a run still going at its end is stopped and
  // the best round kept.
  const double left = std::max(1e-3, options.budget - seconds_since(start));
  next.settings.time_limit = std::min(next.settings.time_limit, left);
  next.settings.feasibility_time = std::min(next.settings.feasibility_time, left);
  r.planner = std::make_shared<Planner>(std::move(next));
  Planner& planner = *r.planner;
  const Clock::time_point deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.budget));
  r.plan = planner.plan([deadline](const IterationInfo&) { return Clock::now() < deadline; });
  r.latency_ms = 1e3 * seconds_since(start);
  return r;
}

}  // namespace omnitraj
