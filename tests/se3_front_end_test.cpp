// The SE(3) front end (frontend/se3_search.hpp, frontend/body_corridor.hpp, frontend/pipeline.hpp
// with se3 and auto), on the project's mesh worlds:
//  - FCL's test of the grown hull keeps the margin it promises, checked against the map check's
//    own distances (GJK and FCL's distance), both ways;
//  - the search is deterministic per seed, and every planner it names finds a path;
//  - its failures are one clear PathNotFound naming the stage (start in collision, no path
//    within the budget), and bad options are refused;
//  - the corridor around the swept body holds the body at every sampled pose and at every joint,
//    and keeps its clearance from every obstacle;
//  - auto leaves the grid's problems exactly as they were, and plans the pairs that need a turn:
//    clear of the mesh, the planner's verdict the independent check's, most of them verified;
//  - a problem's corridor_joints are checked (count, inside the overlap) and start the joints;
//  - the command line: `corridor --front-end auto` writes a problem `plan` verifies, a search
//    that finds nothing exits 1 naming the stage and writes nothing, bad choices exit 2.
#include <cmath>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "frontend/body_corridor.hpp"
#include "frontend/convex_obstacles.hpp"
#include "frontend/fcl_body_world.hpp"
#include "frontend/gjk.hpp"
#include "frontend/map_check.hpp"
#include "frontend/mesh_worlds.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/path_search.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/se3_search.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"
#include "verify/independent_check.hpp"

namespace omnitraj {
namespace {

const Vehicle& vehicle() {
  static const Vehicle v = paper_vehicle();
  return v;
}

const MeshWorld& world(const std::string& kind, std::uint64_t seed) {
  static std::map<std::pair<std::string, std::uint64_t>, MeshWorld> cache;
  auto it = cache.find({kind, seed});
  if (it == cache.end())
    it = cache.emplace(std::make_pair(kind, seed), make_world(kind, seed, world_body_of(vehicle().shape))).first;
  return it->second;
}

// The first pair of that label.
const WorldPair& pair_of(const MeshWorld& w, Passage label) {
  for (const WorldPair& p : w.pairs)
    if (p.label == label) return p;
  throw std::runtime_error("no pair of that label");
}

Vec4 random_attitude(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Vec4 q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

TEST(FclBodyWorld, KeepsTheMarginItPromisesAndNoMore) {
  const MeshWorld& w = world("rooms", 1);
  const double margin = 0.1;
  const FclBodyWorld grown(w.map, vehicle().shape, margin);
  MapCheckOptions mo;
  mo.exact_within = 10.0;
  const MapChecker exact(w.map, vehicle().shape, mo);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int free = 0, blocked = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = w.map.lo + (w.map.hi - w.map.lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    const Mat3 R = rotation_matrix(random_attitude(rng));
    const double clearance = exact.clearance(p, R);
    if (grown.free(p, R)) {
      ++free;
      // Free with the margin: every obstacle and the bounds at least that far.
      EXPECT_GE(clearance, margin - 1e-6) << p.transpose();
    } else {
      ++blocked;
      // Not free: something within the margin grown along the cube's diagonals.
      EXPECT_LE(clearance, std::sqrt(3.0) * margin + 1e-6) << p.transpose();
    }
  }
  EXPECT_GT(free, 100);
  EXPECT_GT(blocked, 100);
}

TEST(Se3Search, TheSameSeedGivesTheSamePathAndAnotherSeedAnother) {
  const MeshWorld& w = world("rooms", 1);
  const WorldPair& p = pair_of(w, Passage::needs_turn);
  Se3SearchOptions o;
  o.time_budget = 30.0;
  const Se3Path a = find_se3_path(w.map, vehicle().shape, p.start, Vec4(1, 0, 0, 0), p.goal,
                                  Vec4(1, 0, 0, 0), o);
  const Se3Path b = find_se3_path(w.map, vehicle().shape, p.start, Vec4(1, 0, 0, 0), p.goal,
                                  Vec4(1, 0, 0, 0), o);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    EXPECT_EQ(a.positions[i], b.positions[i]) << i;
    EXPECT_EQ(a.attitudes[i], b.attitudes[i]) << i;
  }
  EXPECT_EQ(a.checks, b.checks);
  o.seed = 2;
  const Se3Path c = find_se3_path(w.map, vehicle().shape, p.start, Vec4(1, 0, 0, 0), p.goal,
                                  Vec4(1, 0, 0, 0), o);
  bool differs = c.positions.size() != a.positions.size();
  for (std::size_t i = 0; !differs && i < a.positions.size(); ++i) differs = c.positions[i] != a.positions[i];
  EXPECT_TRUE(differs);
  // The ends as given; a door narrower than the body's width means a turn on the way.
  EXPECT_EQ(a.positions.front(), p.start);
  EXPECT_EQ(a.positions.back(), p.goal);
  EXPECT_GE(a.turns, 1);
  EXPECT_TRUE(a.guided);
}

TEST(Se3Search, EveryPlannerItNamesFindsAPath) {
  const MeshWorld& w = world("rooms", 1);
  const WorldPair& p = pair_of(w, Passage::passable);
  for (const std::string& name : se3_planner_names()) {
    Se3SearchOptions o;
    o.planner = name;
    o.time_budget = 30.0;
    const Se3Path a = find_se3_path(w.map, vehicle().shape, p.start, Vec4(1, 0, 0, 0), p.goal,
                                    Vec4(1, 0, 0, 0), o);
    EXPECT_EQ(a.planner, name);
    EXPECT_GE(a.positions.size(), 2u) << name;
    if (se3_planner_deterministic(name)) {
      const Se3Path b = find_se3_path(w.map, vehicle().shape, p.start, Vec4(1, 0, 0, 0), p.goal,
                                      Vec4(1, 0, 0, 0), o);
      EXPECT_EQ(a.positions, b.positions) << name;
    }
  }
  EXPECT_THROW(se3_planner_deterministic("rrt_sharp"), std::invalid_argument);
}

TEST(Se3Search, FailuresNameTheStage) {
  const MeshWorld& w = world("rooms", 1);
  const WorldPair& blocked = pair_of(w, Passage::blocked);
  Se3SearchOptions o;
  o.time_budget = 0.3;
  try {
    find_se3_path(w.map, vehicle().shape, blocked.start, Vec4(1, 0, 0, 0), blocked.goal,
                  Vec4(1, 0, 0, 0), o);
    FAIL() << "a path between rooms that are not joined";
  } catch (const PathNotFound& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("SE(3) search (rrt_connect)"), std::string::npos) << m;
    EXPECT_NE(m.find("within the budget of 0.3 s"), std::string::npos) << m;
  }
  // The body at the start inside a wall.
  const WorldPair& p = pair_of(w, Passage::passable);
  const Vec3 in_wall = w.map.lo + Vec3(0.05, 0.05, 1.0);
  try {
    find_se3_path(w.map, vehicle().shape, in_wall, Vec4(1, 0, 0, 0), p.goal, Vec4(1, 0, 0, 0), o);
    FAIL() << "a start in collision";
  } catch (const PathNotFound& e) {
    EXPECT_NE(std::string(e.what()).find("the body at the start"), std::string::npos) << e.what();
  }
  Se3SearchOptions bad;
  bad.planner = "rrt_sharp";
  EXPECT_THROW(find_se3_path(w.map, vehicle().shape, p.start, Vec4(1, 0, 0, 0), p.goal,
                             Vec4(1, 0, 0, 0), bad),
               std::invalid_argument);
  bad = Se3SearchOptions{};
  bad.time_budget = 0.0;
  EXPECT_THROW(find_se3_path(w.map, vehicle().shape, p.start, Vec4(1, 0, 0, 0), p.goal,
                             Vec4(1, 0, 0, 0), bad),
               std::invalid_argument);
}

Vec4 slerp(const Vec4& a, const Vec4& b, double u) {
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(a[0], a[1], a[2], a[3]).slerp(u, Eigen::Quaterniond(b[0], b[1], b[2], b[3]));
  return Vec4(q.w(), q.x(), q.y(), q.z());
}

TEST(BodyCorridor, HoldsTheSweptBodyAndKeepsItsClearance) {
  for (const char* kind : {"rooms", "shaft", "thin_walls"}) {
    const MeshWorld& w = world(kind, 1);
    const WorldPair& p = pair_of(w, Passage::needs_turn);
    Se3SearchOptions so;
    so.time_budget = 30.0;
    const Se3Path path = find_se3_path(w.map, vehicle().shape, p.start, Vec4(1, 0, 0, 0), p.goal,
                                       Vec4(1, 0, 0, 0), so);
    BodyCorridorOptions o;
    o.corridor.clearance = 0.02;
    o.corridor.joint_margin = 0.07;
    o.segment_margin = 0.06;
    const Corridor c = generate_body_corridor(w.map, path.positions, path.attitudes,
                                              vehicle().shape, o);
    ASSERT_EQ(c.path.size(), c.polytopes.size() + 1) << kind;
    ASSERT_EQ(c.attitudes.size(), c.path.size());
    ASSERT_EQ(c.joints.size(), c.polytopes.size() - 1);
    // Every sampled pose of a segment inside its polytope by the segment margin.
    for (std::size_t k = 0; k < c.polytopes.size(); ++k)
      for (int i = 0; i <= 20; ++i) {
        const double u = i / 20.0;
        const Vec3 x = c.path[k] + u * (c.path[k + 1] - c.path[k]);
        const Mat3 R = rotation_matrix(slerp(c.attitudes[k], c.attitudes[k + 1], u));
        // Between the construction's own samples the body may bulge a little: 1 cm of slack.
        EXPECT_LE(c.polytopes[k].signed_distance(vehicle().shape, x, R), -o.segment_margin + 0.01)
            << kind << " polytope " << k << " u " << u;
      }
    // Every joint: the body at the path's pose in both polytopes by the joint margin.
    for (std::size_t k = 0; k < c.joints.size(); ++k) {
      const Mat3 R = rotation_matrix(c.joints[k].attitude);
      for (std::size_t m : {k, k + 1})
        EXPECT_LE(c.polytopes[m].signed_distance(vehicle().shape, c.joints[k].position, R),
                  -o.corridor.joint_margin + 1e-9)
            << kind << " joint " << k;
      EXPECT_EQ(c.joints[k].position, c.path[k + 1]);
    }
    // Every polytope keeps the clearance from every obstacle: GJK between its vertices and
    // each solid.
    const std::vector<ConvexObstacle> solids = convex_cover(w.map, 24);
    for (std::size_t k = 0; k < c.polytopes.size(); ++k) {
      const std::vector<Vec3>& V = c.polytopes[k].vertices;
      auto support = [&V](const Vec3& d) {
        std::size_t best = 0;
        for (std::size_t i = 1; i < V.size(); ++i)
          if (d.dot(V[i]) > d.dot(V[best])) best = i;
        return V[best];
      };
      for (const ConvexObstacle& s : solids) {
        const GjkResult g = gjk_distance(support, [&s](const Vec3& d) { return s.support(d); });
        EXPECT_GE(g.upper, o.corridor.clearance - 1e-6) << kind << " polytope " << k;
      }
    }
  }
}

TEST(BodyCorridor, RefusesAPathThroughAWallNamingTheSegment) {
  const MeshWorld& w = world("rooms", 1);
  const WorldPair& p = pair_of(w, Passage::blocked);
  try {
    generate_body_corridor(w.map, {p.start, p.goal}, {Vec4(1, 0, 0, 0), Vec4(1, 0, 0, 0)},
                           vehicle().shape, BodyCorridorOptions{});
    FAIL() << "a corridor through a wall";
  } catch (const CorridorError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("body corridor, segment 0"), std::string::npos) << m;
    EXPECT_NE(m.find("mesh.faces["), std::string::npos) << m;
  }
}

// What a plan of the front end's problem gives, checked as the benches check it.
struct Verdict {
  bool limits_ok = false, collision_free = false, independent_ok = false;
};

Verdict plan_and_check(const MeshWorld& w, const ProblemSpec& spec) {
  Planner planner(spec);
  const PlanResult r = planner.plan();
  Verdict v;
  v.limits_ok = r.usable();
  v.collision_free = MapChecker(w.map, spec.vehicle.shape, MapCheckOptions{}).check(r.trajectory).collision_free;
  v.independent_ok =
      testing::independent_check(trajectory_to_json(r, planner.model(), 0.01), spec, 0.01).ok();
  return v;
}

TEST(FrontEnd, AutoLeavesTheGridsProblemsAsTheyWere) {
  const MeshWorld& w = world("rooms", 1);
  const WorldPair& p = pair_of(w, Passage::passable);
  FrontendOptions grid;
  FrontendOptions automatic;
  automatic.front_end = FrontEnd::automatic;
  const FrontendResult a = run_frontend(w.map, p.start, p.goal, grid, vehicle());
  const FrontendResult b = run_frontend(w.map, p.start, p.goal, automatic, vehicle());
  EXPECT_EQ(b.front_end, "grid");
  EXPECT_TRUE(b.grid_failure.empty());
  EXPECT_FALSE(b.se3.has_value());
  ASSERT_EQ(a.problem.corridor.size(), b.problem.corridor.size());
  for (std::size_t k = 0; k < a.problem.corridor.size(); ++k) {
    EXPECT_EQ(a.problem.corridor[k].A, b.problem.corridor[k].A);
    EXPECT_EQ(a.problem.corridor[k].b, b.problem.corridor[k].b);
  }
  EXPECT_TRUE(b.problem.corridor_joints.empty());
  EXPECT_THROW(parse_front_end("rrt"), std::invalid_argument);
  EXPECT_STREQ(front_end_name(parse_front_end("auto")), "auto");
}

TEST(FrontEnd, AutoPlansThePairsThatNeedATurnWhereTheGridCannot) {
  int pairs = 0, verified = 0;
  for (const char* kind : {"rooms", "shaft", "warehouse", "thin_walls"}) {
    const MeshWorld& w = world(kind, 1);
    const WorldPair& p = pair_of(w, Passage::needs_turn);
    FrontendOptions grid;
    EXPECT_ANY_THROW(run_frontend(w.map, p.start, p.goal, grid, vehicle())) << kind;
    FrontendOptions o;
    o.front_end = FrontEnd::automatic;
    o.se3.time_budget = 30.0;
    const FrontendResult r = run_frontend(w.map, p.start, p.goal, o, vehicle());
    EXPECT_EQ(r.front_end, "se3") << kind;
    EXPECT_FALSE(r.grid_failure.empty()) << kind;
    ASSERT_TRUE(r.se3.has_value());
    EXPECT_EQ(r.problem.corridor_joints.size(), r.problem.corridor.size() - 1) << kind;
    EXPECT_GT(r.t_se3_ms, 0.0);
    // Whatever the optimiser makes of the limits, the corridor keeps the body clear of the
    // mesh, and the planner's verdict is the independent check's.
    const Verdict v = plan_and_check(w, r.problem);
    EXPECT_TRUE(v.collision_free) << kind;
    EXPECT_EQ(v.limits_ok, v.independent_ok) << kind;
    verified += v.limits_ok && v.collision_free && v.independent_ok;
    ++pairs;
  }
  EXPECT_EQ(pairs, 4);
  // Another compiler's rounding takes the search down another path, and a plan may end a limit
  // over its tolerance (bench worlds measures the share: docs/performance.md#turned-passages);
  // most plans verify on any build.
  EXPECT_GE(verified, 2);
}

TEST(FrontEnd, AutoSaysWhyNeitherFrontEndFoundAPath) {
  const MeshWorld& w = world("rooms", 1);
  const WorldPair& p = pair_of(w, Passage::blocked);
  FrontendOptions o;
  o.front_end = FrontEnd::automatic;
  o.se3.time_budget = 0.3;
  try {
    run_frontend(w.map, p.start, p.goal, o, vehicle());
    FAIL();
  } catch (const PathNotFound& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("grid: no path", 0), 0u) << m;
    EXPECT_NE(m.find("; then SE(3) search (rrt_connect)"), std::string::npos) << m;
  }
}

// A world turned as a whole (walls, doors and windows at angles to the axes) is the same world
// moved: the pairs keep their distances, the old bounds are a closed surface of the mesh; the
// pair that needs a turn still plans with auto, clear of the mesh, and the rooms the labels
// call unjoined are still unjoined at the body's half thickness.
TEST(TurnedWorld, IsTheWorldMovedAndStillPlans) {
  const MeshWorld& w = world("rooms", 1);
  const MeshWorld t = turned_world(w, 20.0, 10.0);
  EXPECT_EQ(t.map.mesh.faces.size(), w.map.mesh.faces.size() + 12);
  ASSERT_EQ(t.pairs.size(), w.pairs.size());
  for (std::size_t i = 0; i < w.pairs.size(); ++i) {
    EXPECT_NEAR((t.pairs[i].goal - t.pairs[i].start).norm(),
                (w.pairs[i].goal - w.pairs[i].start).norm(), 1e-9);
    EXPECT_NEAR((t.pairs[i].start - t.turn_centre).norm(), (w.pairs[i].start - t.turn_centre).norm(), 1e-9);
    EXPECT_EQ(t.pairs[i].label, w.pairs[i].label);
  }
  EXPECT_NEAR(std::acos(std::clamp((t.turn.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI, 22.3, 0.1);
  EXPECT_THROW(turned_world(t, 5.0, 0.0), std::invalid_argument);
  EXPECT_EQ(turned_world(w, 0.0, 0.0).map.mesh.faces.size(), w.map.mesh.faces.size());

  const WorldPair& turn = pair_of(t, Passage::needs_turn);
  FrontendOptions o;
  o.front_end = FrontEnd::automatic;
  o.se3.time_budget = 30.0;
  const FrontendResult r = run_frontend(t.map, turn.start, turn.goal, o, vehicle());
  EXPECT_EQ(r.front_end, "se3");
  const Verdict v = plan_and_check(t, r.problem);
  EXPECT_TRUE(v.collision_free);
  EXPECT_EQ(v.limits_ok, v.independent_ok);
  const WorldPair& blocked = pair_of(t, Passage::blocked);
  const OccupancyGrid grid(t.map, 0.1, body_half_thickness(vehicle().shape));
  EXPECT_THROW(find_path(grid, blocked.start, blocked.goal), PathNotFound);
}

TEST(CorridorJoints, AreCheckedAndStartTheJoints) {
  const MeshWorld& w = world("shaft", 1);
  const WorldPair& p = pair_of(w, Passage::needs_turn);
  FrontendOptions o;
  o.front_end = FrontEnd::se3;
  o.se3.time_budget = 30.0;
  const FrontendResult r = run_frontend(w.map, p.start, p.goal, o, vehicle());
  ProblemSpec spec = r.problem;
  // The initial guess puts a joint at each of the front end's poses: the position, and the
  // attitude where the body fits there (the front end's, as it does).
  {
    Planner planner(spec);
    Minco::RowMat points;
    VecX durations;
    planner.model().layout.decode(planner.initial_guess(), points, durations);
    for (const CorridorJoint& j : spec.corridor_joints) {
      double nearest = 1e300, turn = 0.0;
      for (int r = 0; r < points.rows(); ++r) {
        const double d = (points.row(r).head<3>().transpose() - j.position).norm();
        if (d >= nearest) continue;
        nearest = d;
        AttitudeState a;
        planner.model().attitude->forward({points.row(r).tail<3>().transpose(), Vec3::Zero()},
                                          AttitudeOrder::second, a, nullptr);
        turn = 2.0 * std::acos(std::min(1.0, std::abs(a.q.dot(j.attitude))));
      }
      EXPECT_LT(nearest, 1e-6);
      EXPECT_LT(turn, 1e-6);
    }
  }
  ProblemSpec fewer = spec;
  fewer.corridor_joints.pop_back();
  try {
    Planner planner(fewer);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "corridor_joints");
  }
  ProblemSpec outside = spec;
  outside.corridor_joints[0].position = w.map.hi + Vec3::Constant(5.0);
  try {
    Planner planner(outside);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "corridor_joints[0].position");
  }
}

std::string xyz(const Vec3& p) { return fmt::format("{:.17g},{:.17g},{:.17g}", p.x(), p.y(), p.z()); }

TEST(FrontEndCli, CorridorWithAutoThenPlan) {
  testing::TempDir dir;
  const std::string mesh = dir.file("rooms.json"), pairs = dir.file("pairs.json");
  ASSERT_EQ(testing::run_omnitraj(dir, fmt::format("world rooms -o {} --pairs {} -q", mesh, pairs)).exit_code, 0);
  const WorldPair& turn = pair_of(world("rooms", 1), Passage::needs_turn);
  const std::string problem = dir.file("problem.json");
  const testing::CliRun c = testing::run_omnitraj(
      dir, fmt::format("corridor {} -o {} --start={} --goal={} --front-end auto --se3-budget 30",
                       mesh, problem, xyz(turn.start), xyz(turn.goal)));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("grid      no:"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("SE(3) path (rrt_connect, guided)"), std::string::npos) << c.out;
  const nlohmann::json doc = testing::read_json(problem);
  ASSERT_TRUE(doc.contains("corridor_joints"));
  EXPECT_EQ(doc["corridor_joints"].size() + 1, doc["corridor"].size());
  const testing::CliRun p = testing::run_omnitraj(
      dir, fmt::format("plan {} -o {} -q", problem, dir.file("trajectory.json")));
  EXPECT_EQ(p.exit_code, 0) << p.out << p.err;

  // No path within the budget: exit 1, the stage named, no file written.
  const WorldPair& blocked = pair_of(world("rooms", 1), Passage::blocked);
  const std::string none = dir.file("none.json");
  const testing::CliRun f = testing::run_omnitraj(
      dir, fmt::format("corridor {} -o {} --start={} --goal={} --front-end se3 --se3-budget 0.2",
                       mesh, none, xyz(blocked.start), xyz(blocked.goal)));
  EXPECT_EQ(f.exit_code, 1);
  EXPECT_NE(f.err.find("omnitraj corridor: no path: SE(3) search (rrt_connect): no path for the "
                       "body"), std::string::npos) << f.err;
  EXPECT_FALSE(std::filesystem::exists(none));

  for (const char* bad : {"--front-end rrt", "--front-end se3 --se3-planner rrt_sharp",
                          "--front-end se3 --se3-budget 0"}) {
    const testing::CliRun b = testing::run_omnitraj(
        dir, fmt::format("corridor {} -o {} {}", mesh, none, bad));
    EXPECT_EQ(b.exit_code, 2) << bad << "\n" << b.err;
    EXPECT_NE(b.err.find(std::string(bad).find("planner") != std::string::npos ? "--se3-planner"
                         : std::string(bad).find("budget") != std::string::npos ? "--se3-budget"
                                                                               : "--front-end"),
              std::string::npos) << b.err;
    EXPECT_FALSE(std::filesystem::exists(none));
  }
  // A bad turn of a world, a bad front end for the bench: exit 2, naming the option.
  const std::string turned = dir.file("turned.json");
  const testing::CliRun t = testing::run_omnitraj(dir, fmt::format("world rooms -o {} --turn 500,0", turned));
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("--turn"), std::string::npos) << t.err;
  EXPECT_FALSE(std::filesystem::exists(turned));
  const testing::CliRun w = testing::run_omnitraj(dir, "bench worlds --front-end rrt --seeds 1");
  EXPECT_EQ(w.exit_code, 2);
  EXPECT_NE(w.err.find("--front-end"), std::string::npos) << w.err;
  // A turned world as the command writes it: its pairs moved with it, the shell added.
  ASSERT_EQ(testing::run_omnitraj(dir, fmt::format("world rooms -o {} --turn 20,10 -q", turned)).exit_code, 0);
  const nlohmann::json turned_doc = testing::read_json(turned);
  EXPECT_EQ(turned_doc["generator"]["turned"]["yaw_degrees"], 20.0);
  EXPECT_EQ(turned_doc["mesh"]["faces"].size(), world("rooms", 1).map.mesh.faces.size() + 12);
}

}  // namespace
}  // namespace omnitraj
