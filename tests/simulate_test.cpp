// The flight simulation (sim/simulator.hpp, `omnitraj simulate`): with the feed-forward alone
// and no disturbance the rigid body flies the plan (which checks the flatness maps end to
// end, for every attitude map), a wrong mass or inertia makes it drift (so the check can
// fail), RK4 converges at fourth order, disturbances stay bounded under the PD law, and the
// command reads, writes and rejects files as documented.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plugins/builtins.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "sim/simulator.hpp"
#include "io/problem_writer.hpp"
#include "io/trajectory_writer.hpp"
#include "support/run_binary.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;
using testing::run_omnitraj;
using testing::shell_quote;
using testing::TempDir;

constexpr double kDeg = M_PI / 180.0;

// One planned slot trajectory per attitude map, planned once for the whole file.
const PlanResult& planned(const std::string& map) {
  static std::map<std::string, PlanResult> cache;
  auto it = cache.find(map);
  if (it == cache.end()) {
    register_builtins();
    ProblemSpec spec = scenario("slot");
    spec.settings.attitude_map = map;
    Planner planner(spec);
    it = cache.emplace(map, planner.plan()).first;
  }
  return it->second;
}

SimulationOptions feed_forward_only() {
  SimulationOptions o;
  o.feedback = false;
  return o;
}

class FeedForward : public ::testing::TestWithParam<std::string> {};

TEST_P(FeedForward, AloneReproducesThePlannedFlight) {
  const PlanResult& r = planned(GetParam());
  ASSERT_TRUE(r.usable()) << r.summary.message;
  const ProblemSpec spec = scenario("slot");
  const SimulationReport sim = simulate(r.trajectory, spec, feed_forward_only());
  ASSERT_TRUE(sim.completed) << sim.message;
  std::cout << "[feed-forward] " << GetParam() << ": max position error "
            << sim.position_error.value * 1e3 << " mm, max attitude error "
            << sim.attitude_error.value / kDeg << " deg over " << sim.duration << " s\n";
  // The promise is "a few millimetres and a fraction of a degree"; RK4 at 1 ms does far
  // better, so a bound 1000x tighter than the promise still leaves a wide margin.
  EXPECT_LT(sim.position_error.value, 1e-5);
  EXPECT_LT(sim.attitude_error.value, 1e-4 * kDeg);
  EXPECT_TRUE(sim.inside_corridor);
  EXPECT_LT(sim.penetration.value, 0.0);
  // The reported samples: every output_dt, both ends, and the reference is the plan's.
  ASSERT_EQ(sim.samples.size(),
            static_cast<size_t>(std::ceil(r.trajectory.duration() / 0.01 - 1e-9)) + 1);
  EXPECT_DOUBLE_EQ(sim.samples.back().t, r.trajectory.duration());
  const FlatState mid = r.trajectory.state(sim.samples[300].t);
  EXPECT_LT((sim.samples[300].reference_position - mid.position).norm(), 1e-12);
  EXPECT_LT((sim.samples[300].force - mid.force).norm(), 1e-12);  // no feedback: the plan's
}

INSTANTIATE_TEST_SUITE_P(AllMaps, FeedForward,
                         ::testing::Values("stereographic", "euler_zyx", "lie_algebra"));

// The check can fail: a vehicle 5 % heavier (or with 50 % more inertia) than the one the
// feed-forward was computed for drifts off the plan by far more than the bounds above.
TEST(Simulate, WrongMassOrInertiaDriftsAway) {
  const PlanResult& r = planned("stereographic");
  ProblemSpec heavier = scenario("slot");
  heavier.vehicle.mass *= 1.05;
  const SimulationReport a = simulate(r.trajectory, heavier, feed_forward_only());
  EXPECT_GT(a.position_error.value, 0.5);
  ProblemSpec sluggish = scenario("slot");
  sluggish.vehicle.inertia *= 1.5;
  const SimulationReport b = simulate(r.trajectory, sluggish, feed_forward_only());
  EXPECT_GT(b.attitude_error.value, 5.0 * kDeg);
}

// Classical RK4: halving the step divides the error by about 2^4 = 16.
TEST(Simulate, Rk4ConvergesAtFourthOrder) {
  const PlanResult& r = planned("stereographic");
  const ProblemSpec spec = scenario("slot");
  SimulationOptions coarse = feed_forward_only(), fine = feed_forward_only();
  coarse.dt = coarse.output_dt = 0.08;
  fine.dt = fine.output_dt = 0.04;
  const double e_coarse = simulate(r.trajectory, spec, coarse).position_error.value;
  const double e_fine = simulate(r.trajectory, spec, fine).position_error.value;
  ASSERT_GT(e_fine, 1e-12);  // still above rounding, so the ratio means something
  const double ratio = e_coarse / e_fine;
  std::cout << "[rk4] error " << e_coarse << " m at 0.08 s, " << e_fine << " m at 0.04 s, ratio "
            << ratio << "\n";
  EXPECT_GT(ratio, 10.0);
  EXPECT_LT(ratio, 24.0);
}

SimulationOptions disturbed() {
  SimulationOptions o;
  o.wind_force = Vec3(1.0, 0.5, 0.0);  // N on a 2 kg vehicle
  o.torque_noise = 0.05;               // N m per axis, a new value every 20 ms
  o.initial_position_offset = Vec3(0.05, -0.03, 0.02);
  o.initial_attitude_offset = Vec3(2.0, -2.0, 1.0) * kDeg;
  o.seed = 7;
  return o;
}

TEST(Simulate, DisturbancesStayBoundedUnderThePdLaw) {
  const PlanResult& r = planned("stereographic");
  const ProblemSpec spec = scenario("slot");
  SimulationOptions o = disturbed();
  o.hold = 3.0;
  const SimulationReport with = simulate(r.trajectory, spec, o);
  ASSERT_TRUE(with.completed) << with.message;
  std::cout << "[disturbed] PD: max " << with.position_error.value * 1e3 << " mm, final "
            << with.final_position_error * 1e3 << " mm, max " << with.attitude_error.value / kDeg
            << " deg, final " << with.final_attitude_error / kDeg << " deg, penetration "
            << with.penetration.value << " m\n";
  // Wind w on a PD loop of natural frequency w_p leaves a steady offset |w| / (m w_p^2):
  // 1.118 N / (2 kg * 16 s^-2) = 35 mm. The error never grows beyond the initial offset plus
  // that, and the body stays in the corridor.
  const double steady = o.wind_force.norm() / (spec.vehicle.mass * 16.0);
  EXPECT_LT(with.position_error.value, o.initial_position_offset.norm() + 1.5 * steady);
  EXPECT_LT(with.final_position_error, 1.2 * steady);
  EXPECT_GT(with.final_position_error, 0.8 * steady);
  EXPECT_LE(with.attitude_error.value, o.initial_attitude_offset.norm() + 0.5 * kDeg);
  EXPECT_LT(with.final_attitude_error, 0.5 * kDeg);
  EXPECT_TRUE(with.inside_corridor);
  // The same disturbances without feedback: the body is lost, so the bound above is the
  // controller's doing.
  SimulationOptions open = o;
  open.feedback = false;
  const SimulationReport without = simulate(r.trajectory, spec, open);
  EXPECT_GT(without.position_error.value, 1.0);
  EXPECT_FALSE(without.inside_corridor);
}

TEST(Simulate, SameSeedSameFlightOtherSeedOtherNoise) {
  const PlanResult& r = planned("stereographic");
  const ProblemSpec spec = scenario("slot");
  const SimulationReport a = simulate(r.trajectory, spec, disturbed());
  const SimulationReport b = simulate(r.trajectory, spec, disturbed());
  SimulationOptions other = disturbed();
  other.seed = 8;
  const SimulationReport c = simulate(r.trajectory, spec, other);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].position, b.samples[k].position) << k;
    ASSERT_EQ(a.samples[k].attitude, b.samples[k].attitude) << k;
  }
  EXPECT_NE(a.samples.back().attitude, c.samples.back().attitude);
}

TEST(Simulate, CorridorPenetrationOfABoxInABox) {
  std::vector<Planes> planes(1, Planes(6, 3));
  std::vector<VecX> offsets(1, VecX::Constant(6, 1.0));
  for (int k = 0; k < 3; ++k) {
    planes[0].row(2 * k) = Vec3::Unit(k).transpose();
    planes[0].row(2 * k + 1) = -Vec3::Unit(k).transpose();
  }
  std::vector<Vec3> cube;
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5})
      for (double z : {-0.5, 0.5}) cube.emplace_back(x, y, z);
  EXPECT_NEAR(corridor_penetration(planes, offsets, cube, Vec3::Zero(), Mat3::Identity()), -0.5,
              1e-15);
  EXPECT_NEAR(corridor_penetration(planes, offsets, cube, Vec3(0.7, 0, 0), Mat3::Identity()), 0.2,
              1e-15);
  const Mat3 yaw45 = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(corridor_penetration(planes, offsets, cube, Vec3::Zero(), yaw45),
              0.5 * std::sqrt(2.0) - 1.0, 1e-12);
  // Two polytopes: the better one counts.
  planes.push_back(planes[0]);
  offsets.push_back(VecX::Constant(6, 3.0));
  EXPECT_NEAR(corridor_penetration(planes, offsets, cube, Vec3(0.7, 0, 0), Mat3::Identity()), -1.8,
              1e-15);
}

TEST(Simulate, OptionsAreValidated) {
  SimulationOptions o;
  EXPECT_EQ(o.validate(), "");
  o.dt = 0.0;
  EXPECT_NE(o.validate().find("dt"), std::string::npos);
  o = SimulationOptions{};
  o.torque_noise = -1.0;
  EXPECT_NE(o.validate().find("torque_noise"), std::string::npos);
  o = SimulationOptions{};
  o.wind_force.x() = std::nan("");
  EXPECT_NE(o.validate().find("wind_force"), std::string::npos);
}

// ---------------------------------------------------------------- the command

class SimulateCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    register_builtins();
    write_problem(dir.file("problem.json"), scenario("slot"));
    const testing::CliRun r =
        run_omnitraj(dir, "plan " + q("problem.json") + " -o " + q("traj.json") + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  }
  std::string q(const std::string& name) const { return shell_quote(dir.file(name)); }
  TempDir dir;
};

TEST_F(SimulateCommand, FeedForwardOnlyFileAndExitStatus) {
  const testing::CliRun r = run_omnitraj(
      dir, "simulate " + q("problem.json") + " " + q("traj.json") + " --feed-forward-only -o " +
               q("sim.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("feed-forward only"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("inside"), std::string::npos) << r.out;
  const json sim = testing::read_json(dir.file("sim.json"));
  EXPECT_EQ(sim["format"], "omnitraj-simulation/1");
  EXPECT_EQ(sim["options"]["controller"]["feedback"], false);
  EXPECT_LT(sim["summary"]["max_position_error_m"].get<double>(), 1e-5);
  EXPECT_LT(sim["summary"]["max_attitude_error_deg"].get<double>(), 1e-4);
  EXPECT_EQ(sim["summary"]["inside_corridor"], true);
  const json traj = testing::read_json(dir.file("traj.json"));
  EXPECT_EQ(sim["samples"].size(), traj["samples"].size());  // same 0.01 s grid
  const json& s = sim["samples"][100];
  for (const char* key : {"t", "position", "attitude", "reference_position",
                          "reference_attitude", "position_error_m", "attitude_error_deg",
                          "force", "torque", "penetration_m"})
    EXPECT_TRUE(s.contains(key)) << key;
}

TEST_F(SimulateCommand, TrackingFigure) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib (Debian: python3-matplotlib)";
  const testing::CliRun r = run_omnitraj(
      dir, "simulate " + q("problem.json") + " " + q("traj.json") +
               " --wind 0.5 0 0 --offset-position 0.05 0 0 -q -o " + q("sim.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string script = testing::source_dir() + "/tools/plot_simulation.py";
  const std::string cmd = "/usr/bin/python3 " + shell_quote(script) + " " + q("sim.json") +
                          " -o " + q("tracking.png") + " --quiet";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream png(dir.file("tracking.png"), std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  // A file that is not a simulation is refused with a message, not a traceback.
  const std::string bad = "/usr/bin/python3 " + shell_quote(script) + " " + q("traj.json") +
                          " -o " + q("bad.png") + " 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.png")));
}

TEST_F(SimulateCommand, LeavingTheCorridorExitsOne) {
  const testing::CliRun r = run_omnitraj(
      dir, "simulate " + q("problem.json") + " " + q("traj.json") +
               " --feed-forward-only --wind 3 0 0 -o " + q("sim.json"));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("LEFT THE CORRIDOR"), std::string::npos) << r.out;
  EXPECT_EQ(testing::read_json(dir.file("sim.json"))["summary"]["inside_corridor"], false);
}

TEST_F(SimulateCommand, BadInputExitsTwoNamingTheFieldAndWritesNothing) {
  json traj = testing::read_json(dir.file("traj.json"));
  traj["pieces"][2]["coefficients"][1][4] = nullptr;  // what the writer makes of a NaN
  std::ofstream(dir.file("nan.json")) << traj.dump();
  testing::CliRun r = run_omnitraj(
      dir, "simulate " + q("problem.json") + " " + q("nan.json") + " -o " + q("sim.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("pieces[2].coefficients[1][4]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("sim.json")));

  traj = testing::read_json(dir.file("traj.json"));
  traj["pieces"][0]["polytope"] = 7;
  std::ofstream(dir.file("poly.json")) << traj.dump();
  r = run_omnitraj(dir, "simulate " + q("problem.json") + " " + q("poly.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("pieces[0].polytope"), std::string::npos) << r.err;

  r = run_omnitraj(dir, "simulate " + q("problem.json") + " " + q("traj.json") + " --dt -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("dt"), std::string::npos) << r.err;

  r = run_omnitraj(dir, "simulate " + q("problem.json") + " " + q("problem.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("format"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace omnitraj
