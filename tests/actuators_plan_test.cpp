// Planning against the rotors (issue 15): the built-in slot and a random-map problem with the
// tilt-rotor preset plan verified with every rotor's thrust and tilt inside its range on the
// 0.01 s samples, and a fast climb with a low f_max exceeds it without `rotor_thrust` and keeps
// it with the term. The thrusts and tilts are checked by an allocation written here from the
// written problem's rotors and each written sample's force and torque, not by the planner's.
#include <cmath>
#include <cstdio>
#include <optional>

#include <Eigen/QR>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frontend/path_search.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "sim/simulator.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;

Vec3 vec3(const json& j) { return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); }

// Per sample: each rotor's thrust and tilt from the written force and torque, by the
// minimum-norm solution of [f; tau] = M x, x = (u_1, v_1, ...) with the rotor force
// u n + v (a x n) and its torque p x F - spin c F (tilt-rotor), or M t (fixed-tilt).
struct Allocated {
  std::vector<std::vector<double>> thrust, tilt;
  double worst_over = -1e300, worst_tilt_over = -1e300;  // excess over the ranges
};

Allocated allocate_written(const json& problem, const json& trajectory) {
  const json& rotors = problem["vehicle"]["actuators"]["rotors"];
  const int n = static_cast<int>(rotors.size());
  const bool tilting = rotors[0].contains("tilt_axis");
  const int cols = tilting ? 2 * n : n;
  Eigen::MatrixXd M(6, cols);
  for (int i = 0; i < n; ++i) {
    const json& r = rotors[i];
    const Vec3 p = vec3(r["position"]), d = vec3(r["direction"]);
    const double c = r["drag_ratio"].get<double>(), spin = r["spin"].get<double>();
    const auto column = [&](const Vec3& F) {
      Eigen::Matrix<double, 6, 1> col;
      col << F, p.cross(F) - spin * c * F;
      return col;
    };
    if (tilting) {
      M.col(2 * i) = column(d);
      M.col(2 * i + 1) = column(vec3(r["tilt_axis"]).cross(d));
    } else {
      M.col(i) = column(d);
    }
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver(M);
  Allocated out;
  for (const json& s : trajectory["samples"]) {
    Eigen::Matrix<double, 6, 1> w;
    w << vec3(s["force"]), vec3(s["torque"]);
    const Eigen::VectorXd x = solver.solve(w);
    std::vector<double> T(n), a(n);
    for (int i = 0; i < n; ++i) {
      T[i] = tilting ? std::hypot(x[2 * i], x[2 * i + 1]) : x[i];
      a[i] = tilting ? std::atan2(x[2 * i + 1], x[2 * i]) : 0.0;
      const json& r = rotors[i];
      out.worst_over = std::max({out.worst_over, T[i] - r["thrust_range"][1].get<double>(),
                                 r["thrust_range"][0].get<double>() - T[i]});
      if (tilting)
        out.worst_tilt_over = std::max({out.worst_tilt_over, a[i] - r["tilt_range"][1].get<double>(),
                                        r["tilt_range"][0].get<double>() - a[i]});
      // The file's own rotor_thrust is the same allocation.
      EXPECT_NEAR(s["rotor_thrust"][i].get<double>(), T[i], 1e-6);
    }
    out.thrust.push_back(T);
    out.tilt.push_back(a);
  }
  return out;
}

struct Planned {
  bool verified = false;
  json problem, trajectory;
  std::optional<Trajectory> flight;
};

Planned plan(const ProblemSpec& spec) {
  Planner planner(spec);
  const PlanResult r = planner.plan();
  Planned p;
  p.flight = r.trajectory;
  p.verified = r.usable();
  p.problem = problem_to_json(spec);
  p.trajectory = trajectory_to_json(r, planner.model(), 0.01);
  return p;
}

// The slot (rolled by about 90 degrees through it) and a random map, tilt-rotor preset with
// the tilts held within +-2 rad by tilt_angle.
TEST(ActuatorsPlan, SlotAndRandomMapPlanVerifiedWithinTheRotorRanges) {
  const json actuators = {{"preset", "tilt_rotor_hexarotor"}, {"tilt_min", -2.0}, {"tilt_max", 2.0}};
  std::vector<ProblemSpec> problems;
  {
    ProblemSpec slot = slot_problem();
    slot.vehicle.actuators = parse_problem([&] {
      json doc = problem_to_json(slot);
      doc["vehicle"]["actuators"] = actuators;
      return doc;
    }(), "slot", "").vehicle.actuators;
    problems.push_back(slot);
  }
  {
    RandomMapOptions o;
    o.size = Vec3(18, 14, 4);
    o.cylinders = 30;
    o.rings = 4;
    o.free_radius = 2.0;
    for (o.seed = 1; o.seed < 10 && problems.size() < 2; ++o.seed) {
      const ObstacleMap map = random_map(o);
      try {
        FrontendResult fr = run_frontend(map, *map.start, *map.goal, FrontendOptions{}, paper_vehicle());
        json doc = problem_to_json(fr.problem);
        doc["vehicle"]["actuators"] = actuators;
        problems.push_back(parse_problem(doc, "map", ""));
      } catch (const PathNotFound&) {
      }
    }
    ASSERT_EQ(problems.size(), 2u) << "no random map with a path";
  }
  for (std::size_t k = 0; k < problems.size(); ++k) {
    ProblemSpec& spec = problems[k];
    spec.add_term("rotor_thrust", 1e3);
    spec.add_term("tilt_angle", 1e3);
    const Planned p = plan(spec);
    EXPECT_TRUE(p.verified) << k;
    const Allocated a = allocate_written(p.problem, p.trajectory);
    EXPECT_LE(a.worst_over, 0.0) << k << ": a thrust outside [0, 15] N";
    EXPECT_LE(a.worst_tilt_over, 0.0) << k << ": a tilt outside [-2, 2] rad";
    // The body really turns: some rotor tilts by more than 45 degrees in the slot.
    double most = 0.0;
    for (const auto& tilts : a.tilt)
      for (double t : tilts) most = std::max(most, std::abs(t));
    if (k == 0) EXPECT_GT(most, 0.8) << "the slot is passed rolled";
  }
}

// Straight up 9 m as fast as a high time weight asks, rotors of 4 N (hover 3.27 N each):
// without the term the climb needs more, with it the thrusts stay within the check's 5 %.
TEST(ActuatorsPlan, AFastClimbExceedsALowThrustLimitWithoutTheTermAndKeepsItWithIt) {
  ProblemSpec spec = scenario("open_space");
  spec.corridor = {PolytopeSpec{}};
  Eigen::Matrix<double, 6, 3> A;
  A << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  spec.corridor[0].A = A;
  spec.corridor[0].b = (VecX(6) << 1.5, 1.5, 1.5, 1.5, 12, 0).finished();
  spec.start.position = Vec3(0, 0, 1);
  spec.goal.position = Vec3(0, 0, 10);
  spec.settings.time_weight = 1000;
  for (TermSpec& t : spec.penalties)
    if (t.type == "velocity") t.params["max"] = 4.0;
  json doc = problem_to_json(spec);
  doc["vehicle"]["actuators"] = {{"preset", "tilt_rotor_hexarotor"}, {"f_max", 4.0}};
  ProblemSpec without = parse_problem(doc, "climb", "");
  ProblemSpec with = without;
  with.add_term("rotor_thrust", 1e3);

  const Planned off = plan(without);
  const Allocated a_off = allocate_written(off.problem, off.trajectory);
  EXPECT_TRUE(off.verified);  // nothing limits the thrust: the plan is "verified" and unflyable
  EXPECT_GT(a_off.worst_over, 0.2) << "the climb should need more than 4.2 N per rotor";

  const Planned on = plan(with);
  const Allocated a_on = allocate_written(on.problem, on.trajectory);
  EXPECT_TRUE(on.verified);
  EXPECT_LE(a_on.worst_over, 0.05 * 4.0) << "within the check's tolerance of f_max";

  // Flown with 30 ms motors (the preset's) that saturate at 4 N: the planned climb stays in the
  // corridor; the unlimited plan asks the rotors for more, longer, and tracks worse.
  SimulationOptions o;
  ASSERT_EQ(with.vehicle.actuators.motor_time_constant, 0.03);
  const SimulationReport sim_on = simulate(*on.flight, with, o);
  const SimulationReport sim_off = simulate(*off.flight, without, o);
  ASSERT_TRUE(sim_on.motors);
  EXPECT_TRUE(sim_on.completed);
  EXPECT_TRUE(sim_on.inside_corridor) << sim_on.penetration.value;
  EXPECT_GT(sim_off.max_commanded_thrust, sim_on.max_commanded_thrust);
  EXPECT_GT(sim_off.saturated_time, sim_on.saturated_time);
  EXPECT_GT(sim_off.position_error.value, 2.0 * sim_on.position_error.value);
  // The motors' thrusts never leave their range.
  for (const SimulationSample& s : sim_off.samples)
    for (double T : s.rotor_thrust) EXPECT_LE(T, 4.0 + 1e-9);
  // With the ideal wrench (no rotors in the loop) nothing saturates.
  o.motors = false;
  EXPECT_FALSE(simulate(*off.flight, without, o).motors);
}

// The tilt rates of the written samples, by central differences of the tilts allocated above
// (unwrapped) over the evenly spaced samples (the last, shorter interval is left out), and the
// largest difference from the file's own rotor_tilt_rate.
struct Rates {
  double worst = 0.0, file_gap = 0.0;
};
Rates tilt_rates_written(const Allocated& a, const json& trajectory) {
  const json& samples = trajectory["samples"];
  const double kPi = 3.14159265358979323846;
  Rates out;
  for (std::size_t k = 1; k + 2 < samples.size(); ++k) {
    const double dt = samples[k + 1]["t"].get<double>() - samples[k - 1]["t"].get<double>();
    for (std::size_t i = 0; i < a.tilt[k].size(); ++i) {
      double d = a.tilt[k + 1][i] - a.tilt[k - 1][i];
      d -= 2.0 * kPi * std::round(d / (2.0 * kPi));
      const double rate = d / dt;
      out.worst = std::max(out.worst, std::abs(rate));
      out.file_gap = std::max(out.file_gap,
                              std::abs(rate - samples[k]["rotor_tilt_rate"][i].get<double>()));
    }
  }
  return out;
}

// Through the slot rolled by about 90 degrees, the tilt-rotor's tilts turn fast (about 0.55
// rad/s); with a tilt rate limit of 0.35 rad/s they exceed it without `tilt_rate` and keep it
// with the term (checked on the written samples by differences of the tilts allocated here).
TEST(ActuatorsPlan, ATiltRateLimitIsExceededWithoutTheTermAndKeptWithIt) {
  const double limit = 0.35;
  ProblemSpec without = slot_problem();
  without.vehicle.actuators = parse_problem([&] {
    json doc = problem_to_json(without);
    doc["vehicle"]["actuators"] = {{"preset", "tilt_rotor_hexarotor"}, {"tilt_rate_limit", limit}};
    return doc;
  }(), "slot", "").vehicle.actuators;
  without.add_term("rotor_thrust", 1e3);
  ProblemSpec with = without;
  with.add_term("tilt_rate", 1e3);

  const Planned off = plan(without);
  const Allocated a_off = allocate_written(off.problem, off.trajectory);
  const Rates r_off = tilt_rates_written(a_off, off.trajectory);
  EXPECT_TRUE(off.verified);
  EXPECT_GT(r_off.worst, 1.3 * limit) << "without the term the tilts should turn faster";
  EXPECT_LT(r_off.file_gap, 0.02 * std::max(1.0, r_off.worst)) << "the file's tilt rates";
  EXPECT_EQ(off.trajectory["rotor_limits"]["tilt_rate_limit"].get<double>(), limit);

  const Planned on = plan(with);
  const Allocated a_on = allocate_written(on.problem, on.trajectory);
  const Rates r_on = tilt_rates_written(a_on, on.trajectory);
  EXPECT_TRUE(on.verified);
  EXPECT_LE(r_on.worst, 1.05 * limit + 0.01) << "within the check's 5 % (and the differences')";
  EXPECT_LT(r_on.file_gap, 0.02);
  EXPECT_LE(a_on.worst_over, 0.0) << "a thrust outside [0, 15] N";
  std::printf("tilt rate without the term %.3f rad/s, with it %.3f (limit %.2f)\n", r_off.worst,
              r_on.worst, limit);
}

}  // namespace
}  // namespace omnitraj
