#include "frontend/se3_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "frontend/convex_obstacles.hpp"
#include "frontend/fcl_body_world.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/path_search.hpp"
#include "math/convex_hull.hpp"

namespace omnitraj {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The rotation angle between two attitudes, in [0, pi].
double turn_angle(const Vec4& a, const Vec4& b) {
  return 2.0 * std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

Vec4 slerp(const Vec4& a, const Vec4& b, double u) {
  const Eigen::Quaterniond qa(a[0], a[1], a[2], a[3]), qb(b[0], b[1], b[2], b[3]);
  const Eigen::Quaterniond q = qa.normalized().slerp(u, qb.normalized());
  return Vec4(q.w(), q.x(), q.y(), q.z());
}

void to_state(ob::State* s, const Vec3& p, const Vec4& q) {
  auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  se3->setXYZ(p.x(), p.y(), p.z());
  const Vec4 u = q.normalized();
  auto& r = se3->rotation();
  r.w = u[0], r.x = u[1], r.y = u[2], r.z = u[3];
}

Vec3 position_of(const ob::State* s) {
  const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  return Vec3(se3->getX(), se3->getY(), se3->getZ());
}

Vec4 attitude_of(const ob::State* s) {
  const auto& r = s->as<ob::SE3StateSpace::StateType>()->rotation();
  return Vec4(r.w, r.x, r.y, r.z);
}

// The guide: points along the grid route every 0.1 m, each with the spread of the samples
// drawn about it (the obstacles' distance there, at most options.guide_spread) and the
// attitudes of a fixed set (one body axis vertical, yaw in 15 degree steps) at which the body
// is free there. A point where some but at most a third of them are free is narrow for the
// body (an opening it passes only turned): it gets nine times the samples of any other, and a
// sample about it takes one of its free attitudes most of the time.
struct Guide {
  std::vector<Vec3> points;
  std::vector<double> spread;
  std::vector<double> cumulative;  // of the weights, ending at 1
  std::vector<std::vector<Vec4>> free_attitudes;
  // How a sample about a point with free attitudes is drawn: how often it takes one, how far
  // off the point (m) and how far turned from the attitude (rad), both standard deviations.
  double fit_share = 0.8, fit_spread = 0.05, fit_jitter = M_PI / 180.0;

  Guide() = default;
  // The tube about a path found with a smaller margin: points every 0.1 m of any body point's
  // motion, each with the path's attitude there; every guided sample takes it, turned by a few
  // degrees and moved by a few centimetres, to find the poses that keep the larger margin.
  Guide(const std::vector<Vec3>& positions, const std::vector<Vec4>& attitudes, double radius) {
    for (std::size_t i = 0; i + 1 < positions.size(); ++i) {
      const double move = std::max((positions[i + 1] - positions[i]).norm(),
                                   radius * turn_angle(attitudes[i], attitudes[i + 1]));
      const int n = std::max(1, static_cast<int>(std::ceil(move / 0.1)));
      for (int k = 0; k < n; ++k) {
        const double u = double(k) / n;
        points.push_back(positions[i] + u * (positions[i + 1] - positions[i]));
        free_attitudes.push_back({slerp(attitudes[i], attitudes[i + 1], u)});
      }
    }
    points.push_back(positions.back());
    free_attitudes.push_back({attitudes.back()});
    spread.assign(points.size(), 0.1);
    for (std::size_t k = 0; k < points.size(); ++k)
      cumulative.push_back(double(k + 1) / double(points.size()));
    fit_share = 1.0, fit_spread = 0.08, fit_jitter = 3.0 * M_PI / 180.0;
  }
  Guide(const ObstacleMap& map, const FclBodyWorld& world, const std::vector<Vec3>& route,
        double max_spread) {
    const double step = 0.1;
    for (std::size_t i = 0; i + 1 < route.size(); ++i) {
      const int n = std::max(1, static_cast<int>(std::ceil((route[i + 1] - route[i]).norm() / step)));
      for (int k = 0; k < n; ++k) points.push_back(route[i] + (double(k) / n) * (route[i + 1] - route[i]));
    }
    points.push_back(route.back());
    const std::vector<Vec4> candidates = upright_attitudes(Mat3::Identity());
    const std::vector<ConvexObstacle> solids = convex_cover(map, 24);
    double total = 0.0;
    for (const Vec3& p : points) {
      const double d = std::min(distance_to_obstacles(map, p),
                                std::min((p - map.lo).minCoeff(), (map.hi - p).minCoeff()));
      spread.push_back(std::clamp(d, 0.05, max_spread));
      std::vector<Vec4> fits;
      std::size_t tried = candidates.size();
      if (d < world.radius()) {  // farther, every attitude is free: not narrow
        for (const Vec4& q : candidates)
          if (world.free(p, rotation_matrix(q))) fits.push_back(q);
        // None of them free (walls at angles to the axes, say): the same set in the frame of
        // the surfaces around p.
        if (fits.empty())
          if (const std::optional<Mat3> F = local_frame(solids, p, world.radius())) {
            const std::vector<Vec4> local = upright_attitudes(*F);
            tried += local.size();
            for (const Vec4& q : local)
              if (world.free(p, rotation_matrix(q))) fits.push_back(q);
          }
      }
      const bool narrow = !fits.empty() && 3 * fits.size() <= tried;
      if (!narrow) fits.clear();
      free_attitudes.push_back(std::move(fits));
      total += narrow ? 9.0 : 1.0;
      cumulative.push_back(total);
    }
    for (double& c : cumulative) c /= total;
  }
  // The frame of the surfaces near p: the principal axes of the directions from the solids
  // within `radius` to p (each weighted by the inverse of its distance), when they are not the
  // world's axes already (within about 2 degrees); a door's jambs, lintel and wall faces give
  // its own axes.
  static std::optional<Mat3> local_frame(const std::vector<ConvexObstacle>& solids,
                                         const Vec3& p, double radius) {
    Mat3 S = Mat3::Zero();
    int n = 0;
    for (const ConvexObstacle& s : solids) {
      if (((s.lo - p).array() > radius).any() || ((p - s.hi).array() > radius).any()) continue;
      const Vec3 v = p - s.project(p);
      const double d = v.norm();
      if (!(d > 1e-9) || d > radius) continue;
      S += (v / d) * (v / d).transpose() / (d + 0.05);
      ++n;
    }
    if (n < 2) return std::nullopt;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(S);
    Mat3 F = eig.eigenvectors();
    if (F.determinant() < 0.0) F.col(0) = -F.col(0);
    // The world's axes already: each column within about 2 degrees of one of them.
    bool aligned = true;
    for (int c = 0; c < 3; ++c) aligned = aligned && F.col(c).cwiseAbs().maxCoeff() > std::cos(2.0 * M_PI / 180.0);
    if (aligned) return std::nullopt;
    // Upright in that frame: its axis nearest the world's vertical.
    int up = 0;
    for (int c = 1; c < 3; ++c) if (std::abs(F(2, c)) > std::abs(F(2, up))) up = c;
    Mat3 G;
    G.col(2) = F(2, up) >= 0.0 ? F.col(up) : Vec3(-F.col(up));
    G.col(0) = F.col((up + 1) % 3);
    G.col(1) = G.col(2).cross(G.col(0));
    return G;
  }

  // Level, rolled and pitched by 90 degrees, each at yaws 0, 15, ..., 345 degrees, in the
  // frame F (world axes for the identity).
  static std::vector<Vec4> upright_attitudes(const Mat3& F) {
    const Eigen::Quaterniond f(F);
    std::vector<Vec4> out;
    for (int up = 0; up < 3; ++up)
      for (int y = 0; y < 24; ++y) {
        const Eigen::Quaterniond base =
            up == 0 ? Eigen::Quaterniond::Identity()
                    : Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, up == 1 ? Vec3::UnitX() : Vec3::UnitY()));
        const Eigen::Quaterniond q = f * Eigen::Quaterniond(Eigen::AngleAxisd(y * M_PI / 12.0, Vec3::UnitZ())) * base;
        out.emplace_back(q.w(), q.x(), q.y(), q.z());
      }
    return out;
  }
  std::size_t pick(double u) const {
    return std::min<std::size_t>(points.size() - 1,
                                 std::lower_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
  }
};

// Positions around the guide (or uniform in the bounds), attitudes uniform on SO(3); near and
// Gaussian samples as OMPL's SE(3) sampler draws them, from this sampler's own generator.
class GuidedSampler : public ob::StateSampler {
 public:
  GuidedSampler(const ob::StateSpace* space, const Guide* guide, const Se3SearchOptions& o,
                std::uint32_t seed)
      : ob::StateSampler(space), guide_(guide), share_(o.guide_share) {
    rng_.setLocalSeed(seed);
    const auto& b = space->as<ob::SE3StateSpace>()->getBounds();
    for (int a = 0; a < 3; ++a) lo_[a] = b.low[a], hi_[a] = b.high[a];
  }
  void sampleUniform(ob::State* s) override {
    Vec3 p;
    if (guide_ && rng_.uniform01() < share_) {
      const std::size_t k = guide_->pick(rng_.uniform01());
      p = guide_->points[k];
      const std::vector<Vec4>& fits = guide_->free_attitudes[k];
      // At a narrow point, mostly a free attitude there, a few centimetres off the route: the
      // openings leave the turned body about that much.
      const bool fit = !fits.empty() && rng_.uniform01() < guide_->fit_share;
      const double spread = fit ? guide_->fit_spread : guide_->spread[k];
      for (int a = 0; a < 3; ++a)
        p[a] = std::clamp(p[a] + rng_.gaussian(0.0, spread), lo_[a], hi_[a]);
      if (fit) {
        const Vec4& q = fits[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(fits.size()) - 1))];
        to_state(s, p, turned(q, std::abs(rng_.gaussian(0.0, guide_->fit_jitter))));
        return;
      }
    } else {
      for (int a = 0; a < 3; ++a) p[a] = rng_.uniformReal(lo_[a], hi_[a]);
    }
    to_state(s, p, attitude());
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    Vec3 p = position_of(near);
    for (int a = 0; a < 3; ++a)
      p[a] = std::clamp(p[a] + rng_.uniformReal(-distance, distance), lo_[a], hi_[a]);
    to_state(s, p, turned(attitude_of(near), rng_.uniformReal(0.0, distance)));
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override {
    Vec3 p = position_of(mean);
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a] + rng_.gaussian(0.0, sd), lo_[a], hi_[a]);
    to_state(s, p, turned(attitude_of(mean), std::abs(rng_.gaussian(0.0, sd))));
  }

 private:
  // Half of the attitudes uniform on SO(3); the other half with one body axis vertical (level,
  // rolled or pitched by 90 degrees) at a yaw in 15 degree steps or uniform, jittered by about
  // a degree: a body passes a narrow opening in a building's wall at such attitudes, and a
  // uniform sample comes within a few degrees of one too rarely.
  Vec4 attitude() {
    if (rng_.uniform01() < 0.5) {
      double xyzw[4];
      rng_.quaternion(xyzw);
      return Vec4(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
    }
    const int up = rng_.uniformInt(0, 2);
    const Eigen::Quaterniond base =
        up == 0 ? Eigen::Quaterniond::Identity()
                : Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, up == 1 ? Vec3::UnitX() : Vec3::UnitY()));
    const double yaw = rng_.uniform01() < 0.5 ? rng_.uniformInt(0, 23) * M_PI / 12.0
                                              : rng_.uniformReal(-M_PI, M_PI);
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) * base;
    const Vec4 v(q.w(), q.x(), q.y(), q.z());
    return turned(v, std::abs(rng_.gaussian(0.0, M_PI / 180.0)));
  }
  // q turned by `angle` about a random axis.
  Vec4 turned(const Vec4& q, double angle) {
    Vec3 axis(rng_.gaussian01(), rng_.gaussian01(), rng_.gaussian01());
    if (axis.norm() < 1e-12) axis = Vec3::UnitZ();
    axis.normalize();
    const Eigen::Quaterniond d(Eigen::AngleAxisd(std::min(angle, M_PI), axis));
    const Eigen::Quaterniond r = d * Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    return Vec4(r.w(), r.x(), r.y(), r.z());
  }
  const Guide* guide_;
  double share_;
  Vec3 lo_, hi_;
};

// A planner whose own generator (OMPL keeps it protected) is seeded from ours.
template <class P>
class Seeded : public P {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint32_t seed) : P(si) {
    this->rng_.setLocalSeed(seed);
  }
};

// Path length, as the planners that optimise take by default, but with informed samples drawn
// by rejection from our sampler (OMPL's direct informed sampler for SE(3) would draw around
// the guide): BIT* then samples the guide too.
class GuidedPathLength : public ob::PathLengthOptimizationObjective {
 public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& problem,
                                                   unsigned int max_calls) const override {
    return std::make_shared<ob::RejectionInfSampler>(problem, max_calls);
  }
};

struct PlannerEntry {
  const char* name;
  bool deterministic;
  std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&, std::uint32_t)> make;
};

const std::vector<PlannerEntry>& planners() {
  static const std::vector<PlannerEntry> list = {
      {"rrt_connect", true, [](auto si, std::uint32_t s) { return std::make_shared<Seeded<og::RRTConnect>>(si, s); }},
      {"rrt", true, [](auto si, std::uint32_t s) { return std::make_shared<Seeded<og::RRT>>(si, s); }},
      // PRM grows its roadmap in a thread of its own while another looks for a solution: what
      // it holds when one is found depends on timing.
      {"prm", false, [](auto si, std::uint32_t s) { return std::make_shared<Seeded<og::PRM>>(si, s); }},
      // LazyPRM draws only from the sampler.
      {"lazy_prm", true, [](auto si, std::uint32_t) { return std::make_shared<og::LazyPRM>(si); }},
      {"kpiece", true, [](auto si, std::uint32_t s) { return std::make_shared<Seeded<og::KPIECE1>>(si, s); }},
      // BIT*'s implicit graph keeps a generator of its own that no subclass reaches.
      {"bit_star", false, [](auto si, std::uint32_t) { return std::make_shared<og::BITstar>(si); }},
  };
  return list;
}

const PlannerEntry& planner_entry(const std::string& name) {
  for (const PlannerEntry& e : planners())
    if (name == e.name) return e;
  throw std::invalid_argument(fmt::format("unknown SE(3) planner '{}' (known: {})", name,
                                          fmt::join(se3_planner_names(), ", ")));
}

// A seed for the k-th generator of a search seeded with `seed` (splitmix64's finaliser).
std::uint32_t derived_seed(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (k + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z % 4294967291ULL) + 1;  // OMPL refuses a seed of 0
}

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
        for (const Vec4& c : {slerp(q[i - 1], q[i + 1], u), level_}) {
          if (turn_angle(c, q[i]) < 1e-3) break;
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
    to_state(s.get(), p, q);
    return si_->isValid(s.get());
  }
  bool motion(const Vec3& p0, const Vec4& q0, const Vec3& p1, const Vec4& q1) const {
    ob::ScopedState<ob::SE3StateSpace> a(si_), b(si_);
    to_state(a.get(), p0, q0);
    to_state(b.get(), p1, q1);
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
  Attempt(const ObstacleMap& map, const FclBodyWorld& world, const Guide* guide,
          const Se3SearchOptions& o, std::uint64_t seed_offset, const PlannerEntry& entry)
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
                                             derived_seed(seed, seed_offset + ++*allocations));
    });
    si = std::make_shared<ob::SpaceInformation>(space);
    const FclBodyWorld* w = &world;
    si->setStateValidityChecker([w](const ob::State* s) {
      return w->free(position_of(s), rotation_matrix(attitude_of(s)));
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
    to_state(s0.get(), start, qs);
    to_state(s1.get(), goal, qg);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(s0, s1);
    // Any path satisfies it: the planners that optimise stop at their first solution too.
    auto objective = std::make_shared<GuidedPathLength>(si);
    objective->setCostThreshold(objective->infiniteCost());
    pdef->setOptimizationObjective(objective);
    ob::PlannerPtr planner = entry.make(si, derived_seed(o.seed, seed_offset));
    planner->setProblemDefinition(pdef);
    planner->setup();
    // The first exact solution ends the search, so that the result does not depend on time.
    const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(left), ob::exactSolnPlannerTerminationCondition(pdef));
    const ob::PlannerStatus status = planner->solve(ptc);
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->getSolutionPath()) return std::nullopt;
    const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    RawPath out;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      out.positions.push_back(position_of(path.getState(i)));
      out.attitudes.push_back(attitude_of(path.getState(i)));
    }
    // The ends exactly as given (OMPL copies them, but normalises nothing else).
    out.attitudes.front() = qs.normalized();
    out.attitudes.back() = qg.normalized();
    return out;
  }

  const FclBodyWorld& world;
  const PlannerEntry& entry;
  Se3SearchOptions o;
  std::uint64_t seed_offset;
  ob::SpaceInformationPtr si;
};

}  // namespace

const std::vector<std::string>& se3_planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const PlannerEntry& e : planners()) n.push_back(e.name);
    return n;
  }();
  return names;
}

bool se3_planner_deterministic(const std::string& name) { return planner_entry(name).deterministic; }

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
  const PlannerEntry& entry = planner_entry(o.planner);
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
  Guide guide;
  if (o.guide_share > 0.0) {
    try {
      // At most about two million cells: a large map gets a coarser guide.
      const Vec3 extent = map.hi - map.lo;
      const double resolution =
          std::max(o.guide_resolution, std::cbrt(extent.prod() / 2e6));
      const OccupancyGrid grid(map, resolution, body_half_thickness(shape));
      const std::vector<Vec3> route = shorten_path(grid, find_path(grid, start, goal).points);
      if (route.size() >= 2 && polyline_length(route) > 0.0) {
        guide = Guide(map, coarse_world, route, o.guide_spread);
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
  std::optional<Guide> tube;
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
    const double t = turn_angle(out.attitudes[i - 1], out.attitudes[i]);
    out.rotation += t;
    out.turns += t > 10.0 * M_PI / 180.0;
  }
  out.checks = coarse_world.queries() + (fine_world ? fine_world->queries() : 0);
  return out;
}

}  // namespace omnitraj
