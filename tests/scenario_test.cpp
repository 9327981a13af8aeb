// End to end: the built-in scenarios are written to files, planned by the real `omnitraj`
// binary with every attitude map, and the written trajectories are re-checked by the
// independent dense-sample check (verify/independent_check.hpp), which shares no
// evaluation code with the planner. Also: an impossible problem is reported as such, the
// gimbal-lock warning appears when Euler angles meet it, and the check itself can fail.
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plugins/builtins.hpp"
#include "problem/scenarios.hpp"
#include "io/problem_writer.hpp"
#include "verify/independent_check.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

using testing::TempDir;

namespace fs = std::filesystem;
using nlohmann::json;
using testing::independent_check;
using testing::IndependentReport;

// ---------------------------------------------------------------- running the binary

using testing::CliRun;
using testing::omnitraj_binary;
using testing::read_json;
using testing::run_omnitraj;
using testing::slurp;
std::string quote(const std::string& s) { return testing::shell_quote(s); }

class Environment : public ::testing::Environment {
 public:
  void SetUp() override { register_builtins(); }
};
const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new Environment);

void expect_binary_present() {
  ASSERT_TRUE(fs::exists(omnitraj_binary()))
      << omnitraj_binary() << " not found: build the omnitraj_cli target or set OMNITRAJ_BIN_DIR";
}

// Plans `spec` with the binary: problem written to dir/problem.json, trajectory to
// dir/trajectory.json.
CliRun plan(const TempDir& dir, const ProblemSpec& spec, const std::string& extra_args) {
  write_problem(dir.file("problem.json"), spec);
  return run_omnitraj(dir, "plan " + quote(dir.file("problem.json")) + " -o " +
                               quote(dir.file("trajectory.json")) + " " + extra_args);
}

// One line per run, so the test log doubles as a table of worst values.
void print_worsts(const std::string& label, const IndependentReport& r) {
  std::cout << "[worst] " << label << ": corridor "
            << r.worst("corridor_penetration_m") << " m, speed " << r.worst("speed_m_s")
            << " m/s, acc " << r.worst("acceleration_m_s2") << " m/s^2, omega "
            << r.worst("angular_speed_rad_s") << " rad/s, dv " << r.worst("velocity_vs_dp_dt")
            << ", da " << r.worst("acceleration_vs_dv_dt") << ", dj " << r.worst("jerk_vs_da_dt")
            << ", dq->w " << r.worst("omega_vs_quaternion_rate") << ", dw "
            << r.worst("angular_acc_vs_domega_dt") << ", f " << r.worst("force_N") << ", tau "
            << r.worst("torque_Nm") << ", poly " << r.worst("polynomial_position_m")
            << ", duration " << r.duration << " s";
  // The difference check closest to its limit, as worst / limit.
  const testing::CheckItem* tight = nullptr;
  for (const auto& i : r.items)
    if (i.limit > 0 && i.name.find("_vs_") != std::string::npos && (!tight || i.worst / i.limit > tight->worst / tight->limit)) tight = &i;
  if (tight) std::cout << ", tightest " << tight->name << " at " << tight->worst / tight->limit;
  std::cout << "\n";
}

// ---------------------------------------------------------------- every scenario, every map

using Case = std::tuple<std::string, std::string>;  // scenario, attitude map

class ScenarioTest : public ::testing::TestWithParam<Case> {};

TEST_P(ScenarioTest, PlansAndPassesTheIndependentCheck) {
  expect_binary_present();
  const auto& [name, map] = GetParam();
  TempDir dir;
  const ProblemSpec spec = scenario(name);
  const CliRun r = plan(dir, spec, "--attitude-map " + map);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  // Nothing on stderr but the progress line printed after each second of solving (slow
  // builds such as the sanitizers' get there).
  std::istringstream err(r.err);
  for (std::string line; std::getline(err, line);)
    EXPECT_EQ(line.rfind("  ... iteration ", 0), 0u) << r.err;
  EXPECT_NE(r.out.find("verified"), std::string::npos) << r.out;

  const json traj = read_json(dir.file("trajectory.json"));
  EXPECT_EQ(traj["attitude_map"], map);
  EXPECT_EQ(traj["verified"], true);
  // Checked against the problem as built in code, not as read back: the file round trip is
  // part of what is tested.
  const IndependentReport rep = independent_check(traj, spec);
  print_worsts(name + "/" + map, rep);
  EXPECT_TRUE(rep.ok()) << rep.describe();
  EXPECT_GT(rep.samples, 100);
}

INSTANTIATE_TEST_SUITE_P(
    AllMaps, ScenarioTest,
    ::testing::Combine(::testing::Values("slot", "tilted_slot", "open_space"),
                       ::testing::Values("stereographic", "euler_zyx", "lie_algebra")),
    [](const ::testing::TestParamInfo<Case>& info) {
      return std::get<0>(info.param) + "_" + std::get<1>(info.param);
    });

// The same check reads the problem from the file the planner was given (and the sample
// spacing is not fixed to 0.01 s).
TEST(Scenario, CheckFromFilesWithAnotherSampleSpacing) {
  expect_binary_present();
  TempDir dir;
  const CliRun r = plan(dir, tilted_slot_problem(), "--sample-dt 0.02");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const IndependentReport rep = testing::independent_check_files(
      dir.file("trajectory.json"), dir.file("problem.json"), 0.02);
  EXPECT_TRUE(rep.ok()) << rep.describe();
  EXPECT_NEAR(rep.dt, 0.02, 1e-12);
}

// ---------------------------------------------------------------- nothing fakes success

// The slot narrowed to 0.2 m: the body's thinnest extent is 0.35 m, so no attitude passes.
TEST(Scenario, TooNarrowSlotIsReportedAsFailure) {
  expect_binary_present();
  ProblemSpec spec = slot_problem();
  PolytopeSpec& s = spec.corridor[1];
  ASSERT_TRUE(s.A.row(2).transpose().isApprox(Vec3::UnitY()));
  ASSERT_TRUE(s.A.row(3).transpose().isApprox(-Vec3::UnitY()));
  s.b[2] = 0.1, s.b[3] = 0.1;
  TempDir dir;
  const CliRun r = plan(dir, spec, "");
  ASSERT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("NOT"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(dir.file("trajectory.json")));  // written, with its status
  const json traj = read_json(dir.file("trajectory.json"));
  EXPECT_EQ(traj["verified"], false);
  ASSERT_TRUE(traj["max_violation"]["corridor"].is_number());
  EXPECT_GT(traj["max_violation"]["corridor"].get<double>(), 0.01);
  // The independent check agrees: the body is (much) more than 1 cm into the wall somewhere.
  const IndependentReport rep = independent_check(traj, spec);
  EXPECT_FALSE(rep.ok());
  EXPECT_GT(rep.worst("corridor_penetration_m"), 0.01) << rep.describe();
  // The body cannot be in the 0.2 m slot, so the penetration is at least (0.35 - 0.2) / 2.
  EXPECT_GE(rep.worst("corridor_penetration_m"), 0.075 - 1e-9) << rep.describe();
  // And the file's own figure is no smaller than ours.
  EXPECT_GE(traj["max_violation"]["corridor"].get<double>(),
            rep.worst("corridor_penetration_m") - 1e-6);
}

// A tight angular-speed limit (0.15 rad/s) on the slot: the paper's penalty, whose pull falls
// as max^6, leaves it far exceeded at the usual weight, and says so; the normalised penalty
// holds it, and the independent check agrees.
TEST(Scenario, TightLimitIsHeldByTheNormalisedPenalty) {
  expect_binary_present();
  for (const bool normalised : {false, true}) {
    ProblemSpec spec = slot_problem();
    // The single solve: the feasibility loop raises the pressure until the paper's form holds
    // the limit too (tests/feasibility_test.cpp); here the two forms are compared as they are.
    spec.settings.feasibility_rounds = 0;
    bool found = false;
    for (TermSpec& t : spec.penalties)
      if (t.type == "angular_velocity") {
        t.params["max"] = 0.15;
        if (normalised) t.params["normalised"] = true;
        found = true;
      }
    ASSERT_TRUE(found);
    TempDir dir;
    const CliRun r = plan(dir, spec, "");
    const json traj = read_json(dir.file("trajectory.json"));
    const IndependentReport rep = independent_check(traj, spec);
    print_worsts(normalised ? "slot/0.15 rad/s/normalised" : "slot/0.15 rad/s", rep);
    if (normalised) {
      EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
      EXPECT_EQ(traj["verified"], true);
      EXPECT_TRUE(rep.ok()) << rep.describe();
      EXPECT_LE(rep.worst("angular_speed_rad_s"), 0.15 * 1.05) << rep.describe();
    } else {
      EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
      EXPECT_EQ(traj["verified"], false);
      EXPECT_GT(rep.worst("angular_speed_rad_s"), 0.15 * 1.05) << rep.describe();
      // The diagnosis names the remedy and the term it is for.
      EXPECT_NE(r.out.find("\"normalised\": true on penalties["), std::string::npos) << r.out;
    }
  }
}

// |cos(pitch)| of the Z-Y-X angles of q, from R(q) written out here: hypot(R00, R10).
double cos_pitch(const json& q) {
  const Vec4 v(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
  const Eigen::Matrix3d R = testing::independent_detail::rotation(v);
  return std::hypot(R(0, 0), R(1, 0));
}

TEST(Scenario, PitchUpWithEulerAnglesIsHonestAboutGimbalLock) {
  expect_binary_present();
  const ProblemSpec spec = pitch_up_problem();
  TempDir dir;
  const CliRun r = plan(dir, spec, "--attitude-map euler_zyx");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.exit_code << r.out << r.err;
  const json traj = read_json(dir.file("trajectory.json"));
  const IndependentReport rep = independent_check(traj, spec);
  print_worsts("pitch_up/euler_zyx", rep);

  double min_cos = 1.0;
  for (const json& s : traj["samples"]) min_cos = std::min(min_cos, cos_pitch(s["attitude"]));
  // The goal is pitched by exactly 90 degrees, so the trajectory ends in gimbal lock.
  EXPECT_LT(min_cos, 1e-6);
  if (min_cos < std::cos(80.0 * M_PI / 180.0)) {
    ASSERT_TRUE(traj.contains("warnings")) << traj.dump().substr(0, 400);
    ASSERT_TRUE(traj["warnings"].is_array());
    ASSERT_FALSE(traj["warnings"].empty());
    EXPECT_NE(traj["warnings"][0].get<std::string>().find("gimbal"), std::string::npos);
    EXPECT_NE(r.out.find("warning"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("gimbal"), std::string::npos) << r.out;
  }
  if (r.exit_code == 0) {
    EXPECT_EQ(traj["verified"], true);
    EXPECT_TRUE(rep.ok()) << rep.describe();
  } else {
    // Not verified: the file must say why (a term over its tolerance, or a solver status that
    // is not a result), and the summary must say so.
    EXPECT_EQ(traj["verified"], false);
    EXPECT_NE(r.out.find("NOT"), std::string::npos) << r.out;
    EXPECT_FALSE(traj["message"].get<std::string>().empty());
  }
}

// The other maps have no singularity at 90 degrees of pitch.
TEST(Scenario, PitchUpWithSingularityFreeMapsPassesWithoutWarning) {
  expect_binary_present();
  const ProblemSpec spec = pitch_up_problem();
  for (const std::string map : {"stereographic", "lie_algebra"}) {
    TempDir dir;
    const CliRun r = plan(dir, spec, "--attitude-map " + map);
    ASSERT_EQ(r.exit_code, 0) << map << r.out << r.err;
    const json traj = read_json(dir.file("trajectory.json"));
    const IndependentReport rep = independent_check(traj, spec);
    print_worsts("pitch_up/" + map, rep);
    EXPECT_TRUE(rep.ok()) << map << "\n" << rep.describe();
    EXPECT_FALSE(traj.contains("warnings") && !traj["warnings"].empty())
        << map << ": " << traj["warnings"].dump();
  }
}

// ---------------------------------------------------------------- the check can fail

class TamperTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(omnitraj_binary())) return;
    dir_ = new TempDir;
    const CliRun r = plan(*dir_, slot_problem(), "");
    if (r.exit_code == 0) good_ = new json(read_json(dir_->file("trajectory.json")));
  }
  static void TearDownTestSuite() {
    delete good_;
    delete dir_;
    good_ = nullptr, dir_ = nullptr;
  }
  void SetUp() override {
    expect_binary_present();
    ASSERT_NE(good_, nullptr) << "planning the slot failed";
    ASSERT_TRUE(independent_check(*good_, slot_problem()).ok());
  }
  static const testing::CheckItem& item(const IndependentReport& r, const std::string& name) {
    const testing::CheckItem* i = r.item(name);
    if (!i) throw std::runtime_error("no check item " + name);
    return *i;
  }
  static inline TempDir* dir_ = nullptr;
  static inline json* good_ = nullptr;
};

// One sample, in the middle of the slot, pushed sideways until the body is 5 cm into the wall.
TEST_F(TamperTest, SamplePushedIntoTheWallFails) {
  json t = *good_;
  const ProblemSpec spec = slot_problem();
  json* mid = nullptr;
  for (json& s : t["samples"])
    if (!mid || std::abs(s["position"][0].get<double>() - 4.5) <
                    std::abs((*mid)["position"][0].get<double>() - 4.5))
      mid = &s;
  ASSERT_NE(mid, nullptr);
  const json& q = (*mid)["attitude"];
  const Eigen::Matrix3d R = testing::independent_detail::rotation(
      Vec4(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>()));
  double reach = -1e9;  // how far the body reaches in +y from its centre
  for (const Vec3& v : spec.vehicle.shape) reach = std::max(reach, (R * v).y());
  (*mid)["position"][1] = 0.3 - reach + 0.05;  // the slot's +y wall is at y = 0.3
  const IndependentReport rep = independent_check(t, spec);
  EXPECT_FALSE(rep.ok());
  EXPECT_FALSE(item(rep, "corridor_penetration_m").ok);
  EXPECT_NEAR(rep.worst("corridor_penetration_m"), 0.05, 1e-9) << rep.describe();
  EXPECT_FALSE(item(rep, "polynomial_position_m").ok);
  EXPECT_FALSE(item(rep, "velocity_vs_dp_dt").ok);
}

// Velocities scaled by 1.2: too fast, and no longer the derivative of the positions.
TEST_F(TamperTest, ScaledVelocitiesFail) {
  json t = *good_;
  for (json& s : t["samples"])
    for (json& c : s["velocity"]) c = 1.2 * c.get<double>();
  const IndependentReport rep = independent_check(t, slot_problem());
  EXPECT_FALSE(rep.ok());
  EXPECT_FALSE(item(rep, "speed_m_s").ok) << rep.describe();
  EXPECT_FALSE(item(rep, "velocity_vs_dp_dt").ok);
  EXPECT_FALSE(item(rep, "acceleration_vs_dv_dt").ok);
  EXPECT_FALSE(item(rep, "polynomial_derivatives").ok);
}

// Angular velocity with the wrong sign: inconsistent with the quaternions' rate.
TEST_F(TamperTest, FlippedAngularVelocityFails) {
  json t = *good_;
  for (json& s : t["samples"])
    for (json& c : s["angular_velocity"]) c = -c.get<double>();
  const IndependentReport rep = independent_check(t, slot_problem());
  EXPECT_FALSE(item(rep, "omega_vs_quaternion_rate").ok) << rep.describe();
  EXPECT_FALSE(item(rep, "angular_acc_vs_domega_dt").ok);
}

// Gravity left out of the force.
TEST_F(TamperTest, ForceWithoutGravityFails) {
  json t = *good_;
  for (json& s : t["samples"]) s["force"][2] = s["force"][2].get<double>() - 2.0 * 9.81;
  const IndependentReport rep = independent_check(t, slot_problem());
  EXPECT_FALSE(item(rep, "force_N").ok) << rep.describe();
}

// A dropped end point, and a goal attitude that is not the problem's.
TEST_F(TamperTest, MissingEndPointAndWrongGoalFail) {
  json t = *good_;
  t["samples"].erase(t["samples"].size() - 1);
  IndependentReport rep = independent_check(t, slot_problem());
  EXPECT_FALSE(item(rep, "time_grid_s").ok) << rep.describe();
  ProblemSpec other = slot_problem();
  other.goal.attitude = Vec4(std::cos(0.05), std::sin(0.05), 0.0, 0.0);  // 0.1 rad of roll
  rep = independent_check(*good_, other);
  EXPECT_FALSE(item(rep, "goal_attitude_rad").ok) << rep.describe();
  EXPECT_NEAR(rep.worst("goal_attitude_rad"), 0.1, 1e-6);
}

// ---------------------------------------------------------------- the check on known maths

// A trajectory written from closed forms, no planner involved: p = p0 + d s(t/T), q =
// qz(A s) qx(B s) with the septic smoothstep s (zero rate, acceleration and jerk at both ends).
// World-frame omega = A s' e_z + B s' Rz(A s) e_x. The check must accept it, and must reject
// the same file with omega in the body frame (which differs here, the axis is not fixed).
struct Analytic {
  static constexpr double T = 4.0, A = 0.5, B = 0.5;
  static double s(double u) { return u * u * u * u * (35 - 84 * u + 70 * u * u - 20 * u * u * u); }
  static double ds(double u) { return 140 * u * u * u * (1 - u) * (1 - u) * (1 - u) / T; }
  static double dds(double u) {
    return 420 * u * u * (1 - u) * (1 - u) * (1 - 2 * u) / (T * T);
  }
  static double ddds(double u) {
    return 840 * u * (1 - u) * (1 - 5 * u + 5 * u * u) / (T * T * T);
  }
  static Vec4 qz(double a) { return Vec4(std::cos(a / 2), 0, 0, std::sin(a / 2)); }
  static Vec4 qx(double a) { return Vec4(std::cos(a / 2), std::sin(a / 2), 0, 0); }
};

json vec_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

TEST(IndependentCheck, AcceptsAnAnalyticTrajectoryAndCatchesABodyFrameOmega) {
  using testing::independent_detail::qmul;
  using testing::independent_detail::rotation;
  using X = Analytic;
  const Vec3 p0(0.0, 0.0, 1.5), d(1.0, 0.0, 0.0);
  ProblemSpec spec = open_space_problem();
  spec.start.position = p0;
  spec.goal.position = p0 + d;
  spec.goal.attitude = qmul(X::qz(X::A), X::qx(X::B));

  json traj = {{"format", "omnitraj-trajectory/1"}, {"duration", X::T}};
  // One piece, degree 7: s(t/T) = 35 u^4 - 84 u^5 + 70 u^6 - 20 u^7.
  const double cs[8] = {0, 0, 0, 0, 35, -84, 70, -20};
  json rows = json::array();
  for (int k = 0; k < 8; ++k) {
    const Vec3 c = (k == 0 ? p0 : Vec3::Zero()) + d * cs[k] / std::pow(X::T, k);
    rows.push_back({c.x(), c.y(), c.z(), 0.0, 0.0, 0.0});
  }
  traj["pieces"] = json::array({{{"duration", X::T}, {"polytope", 0}, {"coefficients", rows}}});
  const Eigen::Matrix3d J = spec.vehicle.inertia;
  const double m = spec.vehicle.mass;
  json samples = json::array(), body = json::array();
  for (int k = 0; k <= 400; ++k) {
    const double t = k == 400 ? X::T : k * 0.01, u = t / X::T;
    const double a = X::A * X::s(u), b = X::B * X::s(u);
    const double da = X::A * X::ds(u), db = X::B * X::ds(u);
    const double dda = X::A * X::dds(u), ddb = X::B * X::dds(u);
    const Vec4 q = qmul(X::qz(a), X::qx(b));
    const Eigen::Matrix3d R = rotation(q);
    const Vec3 ex_rot(std::cos(a), std::sin(a), 0.0);  // Rz(a) e_x
    const Vec3 w = da * Vec3::UnitZ() + db * ex_rot;
    const Vec3 dw = dda * Vec3::UnitZ() + ddb * ex_rot + db * da * Vec3::UnitZ().cross(ex_rot);
    const Vec3 acc = d * X::dds(u), g(0, 0, -spec.gravity);
    const Vec3 wb = R.transpose() * w, dwb = R.transpose() * dw;
    json s = {{"t", t},
              {"position", vec_json(p0 + d * X::s(u))},
              {"attitude", vec_json(q)},
              {"velocity", vec_json(d * X::ds(u))},
              {"acceleration", vec_json(acc)},
              {"jerk", vec_json(d * X::ddds(u))},
              {"angular_velocity", vec_json(w)},
              {"angular_acceleration", vec_json(dw)},
              {"force", vec_json(m * R.transpose() * (acc - g))},
              {"torque", vec_json(wb.cross(J * wb) + J * dwb)}};
    samples.push_back(s);
    s["angular_velocity"] = vec_json(wb);  // the frame mistake
    body.push_back(s);
  }
  traj["samples"] = samples;
  const IndependentReport good = independent_check(traj, spec);
  EXPECT_TRUE(good.ok()) << good.describe();
  // 3-point differences: the error of dp/dt is h^2/6 |p'''| to leading order.
  double peak_jerk = 0.0;
  for (const json& s : samples)
    peak_jerk = std::max(peak_jerk, std::hypot(s["jerk"][0].get<double>(), s["jerk"][1].get<double>(),
                                               s["jerk"][2].get<double>()));
  EXPECT_LT(good.worst("velocity_vs_dp_dt"), 1.01 * 0.01 * 0.01 / 6 * peak_jerk + 1e-12);
  EXPECT_LT(good.worst("omega_vs_quaternion_rate"), 1e-4);

  traj["samples"] = body;
  const IndependentReport bad = independent_check(traj, spec);
  EXPECT_FALSE(bad.ok());
  EXPECT_FALSE(bad.item("omega_vs_quaternion_rate")->ok) << bad.describe();
}

}  // namespace
}  // namespace omnitraj
