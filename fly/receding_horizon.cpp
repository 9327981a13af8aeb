#include "fly/receding_horizon.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "fly/revealed_map.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/path_search.hpp"
#include "planner/replan.hpp"

namespace omnitraj {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

Eigen::Quaterniond quaternion(const Vec4& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

// The rotation vector r (body frame) with q_from exp(r) = q_to, the shorter way round.
Vec3 rotation_between_as_vector(const Vec4& q_from, const Vec4& q_to) {
  const Eigen::AngleAxisd d(quaternion(q_from).conjugate() * quaternion(q_to));
  const double angle = d.angle() > M_PI ? d.angle() - 2.0 * M_PI : d.angle();
  return angle * d.axis();
}

Mat3 rotation(const Vec4& q) {
  return quaternion(q).toRotationMatrix();
}

struct Body {
  Vec3 p, v;
  Vec4 q;
  Vec3 w;  // body frame
};

// Whether the vehicle may aim at c: inside the local bounds and clear of the revealed
// obstacles by `keep`.
bool open_at(const ObstacleMap& local, const Vec3& c, double keep) {
  for (int a = 0; a < 3; ++a)
    if (c[a] - local.lo[a] < keep || local.hi[a] - c[a] < keep) return false;
  return distance_to_obstacles(local, c) >= keep;
}

// The points to aim at, best first: the goal when it is within `reach`, else the point
// `reach` toward it, then the same turned about z by 20 degree steps either way and at
// shorter reaches.
std::vector<Vec3> goal_candidates(const ObstacleMap& local, const Vec3& p, const Vec3& goal,
                                  double reach, double keep) {
  std::vector<Vec3> out;
  const Vec3 d = goal - p;
  if (d.norm() <= reach && open_at(local, goal, keep)) out.push_back(goal);
  Vec3 u = d.norm() > 1e-9 ? Vec3(d / d.norm()) : Vec3::UnitX();
  for (double scale : {1.0, 0.6, 0.35}) {
    const double r = std::min(reach, d.norm()) * scale;
    if (r < 1.0) continue;
    for (int k = 0; k <= 8; ++k)
      for (int sign : {1, -1}) {
        if (k == 0 && sign < 0) continue;
        const double a = sign * k * 20.0 * M_PI / 180.0;
        const Vec3 v(std::cos(a) * u.x() - std::sin(a) * u.y(),
                     std::sin(a) * u.x() + std::cos(a) * u.y(), u.z());
        const Vec3 c = p + r * v;
        if (open_at(local, c, keep)) out.push_back(c);
      }
  }
  return out;
}

// The clearances a blocked start is tried again at: the front end's, then less by these.
constexpr double kClearanceSteps[] = {0.0, 0.1, 0.2, 0.3};
constexpr double kLeastClearance = 0.2;  // m: never below this
constexpr double kSe3Budget = 0.3;       // s for the SE(3) search of a blocked start
constexpr double kUrgentLead = 0.1;      // s: how soon an urgent replan switches
constexpr double kGuideResolution = 0.3;  // m, the coarse grid of the route toward the goal
constexpr double kGuideClearance = 0.5;   // m it keeps

// One try of the front end and the replan.
struct Attempt {
  std::optional<Trajectory> plan;  // verified
  ProblemSpec problem;
  Vec3 aim = Vec3::Zero();
  std::string why;                 // why there is no plan
  bool start_blocked = false;      // the start itself was refused
  bool approach = false;           // on the final approach: nothing was tried
};

// The point `reach` along the route from `from` to `goal` through everything revealed so far
// (the unknown counted free) on a coarse grid: aiming there goes round a wall of obstacles
// near the vehicle instead of pressing against it. Empty when the coarse grid has no route.
std::optional<Vec3> guide_point(const RevealedMap& revealed, const Vec3& from, const Vec3& goal,
                                double clearance, double reach) {
  try {
    const OccupancyGrid grid(revealed.all(), kGuideResolution, clearance);
    const GridPath path = find_path(grid, from, goal);
    double left = reach;
    for (std::size_t k = 1; k < path.points.size(); ++k) {
      const Vec3 d = path.points[k] - path.points[k - 1];
      if (d.norm() >= left) return Vec3(path.points[k - 1] + d * (left / d.norm()));
      left -= d.norm();
    }
    return path.points.back();
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::string FlyOptions::validate() const {
  if (const std::string s = sensor.validate(); !s.empty()) return "sensor: " + s;
  if (!(replan_period > 0.0 && replan_period <= 60.0))
    return fmt::format("replan period must be in (0, 60] s (got {})", replan_period);
  if (!(budget > 0.0 && budget <= 600.0))
    return fmt::format("budget must be in (0, 600] s (got {})", budget);
  if (!(horizon >= 2.0 && horizon <= 1000.0))
    return fmt::format("horizon must be in [2, 1000] m (got {})", horizon);
  if (!(voxel > 0.0 && voxel <= 2.0)) return fmt::format("voxel must be in (0, 2] m (got {})", voxel);
  if (!(safety_margin >= 0.0 && safety_margin <= 1.0))
    return fmt::format("safety margin must be in [0, 1] m (got {})", safety_margin);
  if (!(goal_tolerance > 0.0)) return fmt::format("goal tolerance must be > 0 m (got {})", goal_tolerance);
  if (!(time_limit >= 0.0 && time_limit <= 1e5))
    return fmt::format("time limit must be in [0, 1e5] s (got {})", time_limit);
  return sim.validate();
}

FlightLog fly(const ObstacleMap& world, const Vec3& start, const Vec3& goal,
              const Vehicle& vehicle, const FlyOptions& o,
              const std::function<void(const ReplanRecord&, const FlightLog&)>& progress) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError("", "options", why);
  FlightLog log;
  RangeSensor sensor(world, o.sensor);
  RevealedMap revealed(world.lo, world.hi, o.voxel);
  Body body{start, Vec3::Zero(), Vec4(1, 0, 0, 0), Vec3::Zero()};
  const double limit = o.time_limit > 0.0 ? o.time_limit : 60.0 + 4.0 * (goal - start).norm();
  // Aim this far inside the local box, and this far from what has been seen.
  const double reach = std::max(1.0, o.horizon - 1.5);
  const double keep = o.front.clearance + 0.2;

  std::optional<Trajectory> plan;
  ProblemSpec plan_problem;  // the current plan's problem (for the simulation's corridor)
  double plan_t0 = 0.0;      // flight time of the plan's t = 0
  bool plan_to_goal = false;
  double now = 0.0;
  log.t.push_back(0.0);
  log.p.push_back(body.p);
  log.q.push_back(body.q);

  while (true) {
    // Scan, then replan for the switch one period ahead (the first plan starts at once, from
    // hover).
    revealed.add(sensor.scan(body.p, rotation(body.q)).hits);
    const Clock::time_point started = Clock::now();
    // The front end and the replan for a switch at `switch_time`.
    const auto attempt = [&](double switch_time, ReplanRecord& rec) {
      const double t0 = switch_time - plan_t0;
      const BoundaryState from = plan ? state_on(*plan, std::min(t0, plan->duration()))
                                      : BoundaryState{body.p};
      // On the final approach the plan already ends at the goal: nothing to replan.
      const bool approach = plan && plan_to_goal && (from.position - goal).norm() < 1.0;
      Attempt out;
      out.approach = approach;
      const Vec3 half(o.horizon, o.horizon, 0.0);
      const ObstacleMap local = revealed.local(
          from.position - half - Vec3(0, 0, 1e9), from.position + half + Vec3(0, 0, 1e9));
      std::optional<FrontendResult> front;
      std::string& why = out.why;
      why = "no open point to aim at within the horizon";
      FrontendOptions fo = o.front;
      fo.settings.safety_margin = o.safety_margin;
      fo.start_attitude = from.attitude;
      fo.goal_attitude = Vec4(1, 0, 0, 0);
      Vec3& aim = out.aim;
      aim = goal;
      std::vector<Vec3> candidates;
      if (!approach && (goal - from.position).norm() > reach)
        if (const std::optional<Vec3> g =
                guide_point(revealed, from.position, goal, kGuideClearance, reach);
            g && open_at(local, *g, keep))
          candidates.push_back(*g);
      for (const Vec3& c : goal_candidates(local, from.position, goal, reach, keep))
        candidates.push_back(c);
      // A start that newly revealed returns put within the grid's clearance is tried again at
      // smaller clearances (the corridor must still hold the body there, and the check decides).
      for (double less : kClearanceSteps) {
        if (approach) break;
        fo.clearance = o.front.clearance - less;
        bool start_blocked = false;
        for (const Vec3& c : candidates) {
          try {
            front = run_frontend(local, from.position, c, fo, vehicle);
            aim = c;
            break;
          } catch (const std::exception& e) {
            why = e.what();
            // The start's problems do not depend on the point aimed at.
            start_blocked = why.find("the start") != std::string::npos;
            if (start_blocked) break;
          }
        }
        if (front || !start_blocked || fo.clearance <= kLeastClearance) break;
        rec.reduced_clearance = true;
      }
      // Still blocked: the whole body's SE(3) search (OMPL, FCL), which needs no clearance
      // about the centre, only the body clear of the returns, within a short budget.
      if (!front && !approach && why.find("the start") != std::string::npos &&
          se3_front_end_built()) {
        fo.clearance = o.front.clearance;
        fo.front_end = FrontEnd::automatic;
        fo.se3.time_budget = std::min(fo.se3.time_budget, kSe3Budget);
        for (const Vec3& c : candidates) {
          try {
            front = run_frontend(local, from.position, c, fo, vehicle);
            aim = c;
            rec.se3 = true;
            break;
          } catch (const std::exception& e) {
            why = e.what();
            if (why.find("start") != std::string::npos) break;
          }
        }
      }
      rec.frontend_ms = ms_since(started);
      std::optional<Trajectory>& next_plan = out.plan;
      ProblemSpec& next_problem = out.problem;
      if (front) {
        const Clock::time_point planning = Clock::now();
        try {
          next_problem = front->problem;
          if (plan) {
            ReplanOptions ro;
            ro.t0 = std::min(t0, plan->duration());
            ro.budget = o.budget;
            ro.warm = o.warm;
            ReplanResult r = replan(*plan, next_problem, ro);
            rec.iterations = r.plan.summary.iterations;
            rec.verified = r.plan.usable();
            rec.certified = r.plan.certified();
            rec.warm_joints = r.warm_joints;
            rec.joints = r.joints;
            if (rec.verified) next_plan = r.plan.trajectory;
            else why = "the replan did not verify: " + r.plan.summary.message;
            next_problem.start = r.start;
            if (o.compare_cold) {
              ro.warm = false;
              const ReplanResult c = replan(*plan, next_problem, ro);
              rec.cold_iterations = c.plan.summary.iterations;
              rec.cold_verified = c.plan.usable();
            }
          } else {
            next_problem.settings.time_limit = std::min(next_problem.settings.time_limit, o.budget);
            next_problem.settings.feasibility_time = std::min(next_problem.settings.feasibility_time, o.budget);
            Planner planner(next_problem);
            const PlanResult r = planner.plan();
            rec.iterations = r.summary.iterations;
            rec.verified = r.usable();
            rec.certified = r.certified();
            rec.joints = static_cast<int>(next_problem.corridor.size()) - 1;
            if (rec.verified) next_plan = r.trajectory;
            else why = "the first plan did not verify: " + r.summary.message;
          }
        } catch (const std::exception& e) {
          why = e.what();
        }
        rec.plan_ms = ms_since(planning);
      }
      out.start_blocked = !front && why.find("start") != std::string::npos;
      return out;
    };
    ReplanRecord rec;
    rec.t = now;
    rec.revealed_voxels = revealed.voxels();
    rec.distance_to_goal = (goal - body.p).norm();
    double switch_time = plan ? now + o.replan_period : now;
    Attempt tried = attempt(switch_time, rec);
    // A start one period ahead that the new returns block: switch sooner, from where the
    // vehicle is about to be (the replan takes far less than kUrgentLead).
    if (plan && !tried.plan && tried.start_blocked && o.replan_period > kUrgentLead) {
      switch_time = now + kUrgentLead;
      tried = attempt(switch_time, rec);
      rec.urgent = true;
    }
    const bool approach = tried.approach;
    std::optional<Trajectory>& next_plan = tried.plan;
    ProblemSpec& next_problem = tried.problem;
    const Vec3 aim = tried.aim;
    const std::string why = tried.why;
    rec.latency_ms = ms_since(started);
    rec.late = plan && rec.latency_ms > 1e3 * (switch_time - now);
    rec.switched = next_plan.has_value();
    if (!rec.switched) rec.failure = why;
    if (!approach) {
      log.replans.push_back(rec);
      if (progress) progress(rec, log);
    }

    if (!plan) {
      if (!next_plan) {
        log.outcome = "no first plan: " + why;
        break;
      }
      plan = std::move(next_plan);
      plan_problem = next_problem;
      plan_t0 = now;
      plan_to_goal = (aim - goal).norm() < 1e-9;
      continue;  // scan again, and plan the next switch while this one flies
    }

    // With no new plan, the current one must still be clear of what has been revealed
    // since it was made; where it is not, the flight stops here (a failure, not a crash).
    if (!next_plan) {
      const Vec3 half(o.horizon, o.horizon, 1e9);
      const ObstacleMap around = revealed.local(body.p - half, body.p + half);
      const MapChecker checker(around, vehicle.shape, MapCheckOptions{});
      const double a = now - plan_t0, b = std::min(plan->duration(), a + 2.0 * o.replan_period);
      std::vector<double> ts;
      std::vector<Vec3> ps;
      std::vector<Vec4> qs;
      for (double s = a; s <= b + 1e-9; s += 0.02) {
        const FlatState f = plan->state(s);
        ts.push_back(s);
        ps.push_back(f.position);
        qs.push_back(f.attitude);
      }
      if (ts.size() >= 2 && !checker.check(ts, ps, qs).collision_free) {
        log.outcome = fmt::format(
            "stopped at t = {:.1f} s: the current plan meets a revealed obstacle and no replan "
            "verified ({})", now, why);
        break;
      }
    }

    // Fly the current plan until the switch.
    SimulationOptions so = o.sim;
    so.from = now - plan_t0;
    so.until = so.from + (switch_time - now);
    so.hold = 1e4;  // past its end a plan holds its final state
    const FlatState ref = plan->state(so.from);
    so.initial_position_offset = body.p - ref.position;
    so.initial_velocity_offset = body.v - ref.velocity;
    so.initial_attitude_offset = rotation_between_as_vector(ref.attitude, body.q);
    so.initial_angular_velocity_offset =
        body.w - rotation(body.q).transpose() * ref.angular_velocity;
    const SimulationReport flown = simulate(*plan, plan_problem, so);
    for (std::size_t k = 1; k < flown.samples.size(); ++k) {
      const SimulationSample& s = flown.samples[k];
      log.path_length += (s.position - log.p.back()).norm();
      log.t.push_back(now + (s.t - so.from));
      log.p.push_back(s.position);
      log.q.push_back(s.attitude);
    }
    if (!flown.completed) {
      log.outcome = "the simulated flight stopped: " + flown.message;
      break;
    }
    const SimulationSample& last = flown.samples.back();
    body = Body{last.position, last.velocity, last.attitude, last.angular_velocity};
    now = switch_time;
    if (next_plan) {
      plan = std::move(next_plan);
      plan_problem = next_problem;
      plan_t0 = now;
      plan_to_goal = (aim - goal).norm() < 1e-9;
    }
    if (plan_to_goal && (body.p - goal).norm() <= o.goal_tolerance && body.v.norm() < 0.2) {
      log.reached = true;
      log.outcome = "reached";
      break;
    }
    if (now >= limit) {
      log.outcome = fmt::format("time limit: {:.0f} s flown, {:.2f} m from the goal", now,
                                (body.p - goal).norm());
      break;
    }
  }
  log.flight_time = now;
  const MapChecker checker(world, vehicle.shape, MapCheckOptions{});
  log.hidden_check = checker.check(log.t, log.p, log.q);
  log.collision_free = log.hidden_check.collision_free;
  log.revealed = revealed.all();
  return log;
}

}  // namespace omnitraj
