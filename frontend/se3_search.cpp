#include "core/stopwatch.hpp"
#include "frontend/se3_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "frontend/fcl_body_world.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/ompl_state.hpp"
#include "frontend/path_search.hpp"
#include "frontend/se3_guide.hpp"
#include "frontend/se3_planners.hpp"
#include "frontend/se3_sampler.hpp"
#include "math/convex_hull.hpp"

namespace omnitraj {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

// The deterministic simplification (see the header).
class Simplifier {
 public:
  Simplifier(const ob::SpaceInformationPtr& si, const Vec4& level) : si_(si), level_(level) {}

  void shortcut(std::vector<Vec3>& p, std::vector<Vec4>& q) const {
    std::vector<Vec3> sp{p.front()};
    std::vector<Vec4> sq{q.front()};
    std::size_t i = 0;
    while (i + 1 < p.size()) {
      std::size_t j = p.size() - 1;
      while (j > i + 1 && !motion(p[i], q[i], p[j], q[j])) --j;
      sp.push_back(p[j]), sq.push_back(q[j]);
      i = j;
    }
    p = std::move(sp), q = std::move(sq);
  }

  // Each inner joint takes, where its state and both motions stay free, the first of: the
  // attitude halfway (by length) between its neighbours', the start's attitude. Fewer and
  // smaller turns make a faster trajectory.
  void relax_attitudes(const std::vector<Vec3>& p, std::vector<Vec4>& q) const {
    for (int pass = 0; pass < 4; ++pass) {
      bool changed = false;
      for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        const double a = (p[i] - p[i - 1]).norm(), b = (p[i + 1] - p[i]).norm();
        const double u = a + b > 0.0 ? a / (a + b) : 0.5;
        for (const Vec4& c : {quaternion_slerp(q[i - 1], q[i + 1], u), level_}) {
          if (rotation_between(c, q[i]) < 1e-3) break;
          if (valid(p[i], c) && motion(p[i - 1], q[i - 1], p[i], c) &&
              motion(p[i], c, p[i + 1], q[i + 1])) {
            q[i] = c;
            changed = true;
            break;
          }
        }
      }
      if (!changed) break;
    }
  }

 private:
  bool valid(const Vec3& p, const Vec4& q) const {
    ob::ScopedState<ob::SE3StateSpace> s(si_);
    ompl_state::set(s.get(), p, q);
    return si_->isValid(s.get());
  }
  bool motion(const Vec3& p0, const Vec4& q0, const Vec3& p1, const Vec4& q1) const {
    ob::ScopedState<ob::SE3StateSpace> a(si_), b(si_);
    ompl_state::set(a.get(), p0, q0);
    ompl_state::set(b.get(), p1, q1);
    return si_->checkMotion(a.get(), b.get());
  }
  ob::SpaceInformationPtr si_;
  Vec4 level_;
};

std::string where(const Vec3& p) { return fmt::format("({:.3f}, {:.3f}, {:.3f})", p.x(), p.y(), p.z()); }

struct RawPath {
  std::vector<Vec3> positions;
  std::vector<Vec4> attitudes;
};

// One run of the planner at one margin: OMPL's SE(3) space bounded by the map, the world's
// collision test as validity, our sampler about `guide`.
struct Attempt {
  Attempt(const ObstacleMap& map, const FclBodyWorld& world, const Se3Guide* guide,
          const Se3SearchOptions& o, std::uint64_t seed_offset, const Se3PlannerEntry& entry)
      : world(world), entry(entry), o(o), seed_offset(seed_offset) {
    auto space = std::make_shared<ob::SE3StateSpace>();
    ob::RealVectorBounds bounds(3);
    for (int a = 0; a < 3; ++a) bounds.setLow(a, map.lo[a]), bounds.setHigh(a, map.hi[a]);
    space->setBounds(bounds);
    // A turn of angle t moves a body point at radius r by up to r t; OMPL's SO(3) distance
    // is t / 2. With the weight 2 r the state distance bounds every body point's motion.
    space->setSubspaceWeight(1, 2.0 * world.radius());
    auto allocations = std::make_shared<std::uint64_t>(0);
    const std::uint64_t seed = o.seed;
    space->setStateSamplerAllocator([guide, o, allocations, seed, seed_offset](const ob::StateSpace* s) {
      return std::make_shared<GuidedSampler>(s, guide, o,
                                             se3_derived_seed(seed, seed_offset + ++*allocations));
    });
    si = std::make_shared<ob::SpaceInformation>(space);
    const FclBodyWorld* w = &world;
    si->setStateValidityChecker([w](const ob::State* s) {
      return w->free(ompl_state::position(s), rotation_matrix(ompl_state::attitude(s)));
    });
    si->setStateValidityCheckingResolution(std::min(1.0, o.motion_step / space->getMaximumExtent()));
    si->setup();
  }

  void check_ends(const Vec3& start, const Vec4& qs, const Vec3& goal, const Vec4& qg,
                  const std::string& stage) const {
    for (const auto& [p, q, name] : {std::tuple{start, qs, "start"}, std::tuple{goal, qg, "goal"}})
      if (!world.free(p, rotation_matrix(q)))
        throw PathNotFound(fmt::format(
            "{}: the body at the {} {} (at its {} attitude) is within {} m of an obstacle or "
            "the bounds", stage, name, where(p), name, world.margin()));
  }

  std::optional<RawPath> solve(const Vec3& start, const Vec4& qs, const Vec3& goal, const Vec4& qg,
                               Clock::time_point deadline) const {
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0.0) return std::nullopt;
    ob::ScopedState<ob::SE3StateSpace> s0(si), s1(si);
    ompl_state::set(s0.get(), start, qs);
    ompl_state::set(s1.get(), goal, qg);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(s0, s1);
    pdef->setOptimizationObjective(se3_first_path_objective(si));
    ob::PlannerPtr planner = entry.make(si, se3_derived_seed(o.seed, seed_offset));
    planner->setProblemDefinition(pdef);
    planner->setup();
    // The first exact solution ends the search, so that the result does not depend on time.
    const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(left), ob::exactSolnPlannerTerminationCondition(pdef));
    const ob::PlannerStatus status = planner->solve(ptc);
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->getSolutionPath()) {
      planner->clear();  // (see below)
      return std::nullopt;
    }
    const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    RawPath out;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      out.positions.push_back(ompl_state::position(path.getState(i)));
      out.attitudes.push_back(ompl_state::attitude(path.getState(i)));
    }
    // The ends exactly as given (OMPL copies them, but normalises nothing else).
    out.attitudes.front() = qs.normalized();
    out.attitudes.back() = qg.normalized();
    planner->clear();  // LazyPRM (OMPL 1.5) frees the states of its graph only here
    return out;
  }

  const FclBodyWorld& world;
  const Se3PlannerEntry& entry;
  Se3SearchOptions o;
  std::uint64_t seed_offset;
  ob::SpaceInformationPtr si;
};

}  // namespace

const std::vector<std::string>& se3_planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Se3PlannerEntry& e : se3_planners()) n.push_back(e.name);
    return n;
  }();
  return names;
}

bool se3_planner_deterministic(const std::string& name) { return se3_planner(name).deterministic; }

double body_half_thickness(const std::vector<Vec3>& shape) {
  const ConvexHull hull = convex_hull(shape, "the body's shape");
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : hull.triangles) {
    const Vec3& a = hull.vertices[t[0]];
    const Vec3 n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
    if (n.norm() < 1e-12) continue;
    const Vec3 u = n.normalized();
    double lo = 1e300, hi = -1e300;
    for (const Vec3& v : hull.vertices) lo = std::min(lo, u.dot(v)), hi = std::max(hi, u.dot(v));
    best = std::min(best, 0.5 * (hi - lo));
  }
  return best;
}

Se3Path find_se3_path(const ObstacleMap& map, const std::vector<Vec3>& shape, const Vec3& start,
                      const Vec4& start_attitude, const Vec3& goal, const Vec4& goal_attitude,
                      const Se3SearchOptions& o) {
  const Se3PlannerEntry& entry = se3_planner(o.planner);
  if (!(o.time_budget > 0.0) || !(o.margin >= 0.0) || !(o.motion_step > 0.0) ||
      !(o.guide_share >= 0.0 && o.guide_share <= 1.0) || !(o.guide_spread > 0.0) ||
      !(o.guide_resolution > 0.0))
    throw std::invalid_argument(
        "SE(3) search options: need time_budget > 0, margin >= 0, motion_step > 0, guide_share "
        "in [0, 1], guide_spread > 0, guide_resolution > 0");
  // OMPL's messages (every planner's "Starting planning with ...") would go to stdout.
  ompl::msg::noOutputHandler();
  const std::string stage = fmt::format("SE(3) search ({})", o.planner);
  Se3Path out;
  out.planner = o.planner;

  // The guide: the grid route at the body's half thickness.
  auto t0 = Clock::now();
  const double coarse_margin = std::min(o.margin, o.coarse_margin);
  const FclBodyWorld coarse_world(map, shape, coarse_margin);
  Se3Guide guide;
  if (o.guide_share > 0.0) {
    try {
      // At most about two million cells: a large map gets a coarser guide.
      const Vec3 extent = map.hi - map.lo;
      const double resolution =
          std::max(o.guide_resolution, std::cbrt(extent.prod() / 2e6));
      const OccupancyGrid grid(map, resolution, body_half_thickness(shape));
      const std::vector<Vec3> route = shorten_path(grid, find_path(grid, start, goal).points);
      if (route.size() >= 2 && polyline_length(route) > 0.0) {
        guide = Se3Guide(map, coarse_world, route, o.guide_spread);
        out.guided = true;
      }
    } catch (const PathNotFound&) {
      out.guided = false;  // uniform samples only
    }
  }
  out.t_guide_ms = ms_since(t0);

  // First with the small margin, where the openings leave room to find the way and the turns;
  // then, when more is asked, with the full margin in the tube about that path.
  t0 = Clock::now();
  const Clock::time_point deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.time_budget));
  Attempt coarse(map, coarse_world, out.guided ? &guide : nullptr, o, 0, entry);
  coarse.check_ends(start, start_attitude, goal, goal_attitude, stage);
  std::optional<RawPath> raw = coarse.solve(start, start_attitude, goal, goal_attitude, deadline);
  std::size_t queries = coarse_world.queries();
  auto not_found = [&](double margin, const char* what) {
    return PathNotFound(fmt::format(
        "{}: no path for the body from {} to {} within the budget of {} s ({} collision tests, "
        "margin {} m{}; {})", stage, where(start), where(goal), o.time_budget, queries, margin,
        what, out.guided ? "guided by the grid route at the body's half thickness"
                         : "no grid route at the body's half thickness: uniform samples"));
  };
  if (!raw) {
    out.t_search_ms = ms_since(t0);
    throw not_found(coarse_margin, "");
  }
  std::optional<FclBodyWorld> fine_world;
  std::optional<Se3Guide> tube;
  std::optional<Attempt> fine;
  if (o.margin > coarse_margin) {
    fine_world.emplace(map, shape, o.margin);
    tube.emplace(raw->positions, raw->attitudes, fine_world->radius());
    fine.emplace(map, *fine_world, &*tube, o, 1000, entry);
    fine->check_ends(start, start_attitude, goal, goal_attitude, stage);
    raw = fine->solve(start, start_attitude, goal, goal_attitude, deadline);
    queries += fine_world->queries();
    if (!raw) {
      out.t_search_ms = ms_since(t0);
      throw not_found(o.margin, fmt::format(" (a path was found with {} m)", coarse_margin).c_str());
    }
  }
  out.t_search_ms = ms_since(t0);
  const Attempt& final_attempt = fine ? *fine : coarse;

  t0 = Clock::now();
  out.raw_states = static_cast<int>(raw->positions.size());
  out.positions = std::move(raw->positions);
  out.attitudes = std::move(raw->attitudes);
  const Simplifier simplify(final_attempt.si, start_attitude.normalized());
  simplify.shortcut(out.positions, out.attitudes);
  simplify.relax_attitudes(out.positions, out.attitudes);
  simplify.shortcut(out.positions, out.attitudes);
  out.t_simplify_ms = ms_since(t0);
  for (std::size_t i = 1; i < out.positions.size(); ++i) {
    out.length += (out.positions[i] - out.positions[i - 1]).norm();
    const double t = rotation_between(out.attitudes[i - 1], out.attitudes[i]);
    out.rotation += t;
    out.turns += t > 10.0 * M_PI / 180.0;
  }
  out.checks = coarse_world.queries() + (fine_world ? fine_world->queries() : 0);
  return out;
}

}  // namespace omnitraj
