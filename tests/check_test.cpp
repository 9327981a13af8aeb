// `omnitraj check` and the gradient checker behind it (verify/gradient_checker.hpp):
// every built-in term and the example plugins pass with every attitude map; a plugin with a
// deliberately wrong gradient is caught (exit 1, the term, the error and where); and each
// contract fault a term author can make is reported as such, including an error as small as
// 1e-4 relative.
#include <stdlib.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plugins/builtins.hpp"
#include "verify/gradient_checker.hpp"

namespace omnitraj {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::check_penalty;
using testing::check_term;
using testing::TermCheck;

// ---------------------------------------------------------------- the program

fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }
std::string plugin(const std::string& name) {
  return (bin_dir().parent_path() / "plugins" / ("lib" + name + ".so")).string();
}
fs::path source_dir() {
  const char* s = std::getenv("OMNITRAJ_SOURCE_DIR");
  return s && *s ? fs::path(s) : bin_dir().parent_path().parent_path();
}
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
struct CliRun {
  int exit_code = -1;
  std::string out, err;
};
// Runs `omnitraj <args>`, output captured in files next to `scratch`.
CliRun omnitraj(const std::string& args, const std::string& scratch) {
  const std::string out = scratch + ".out", err = scratch + ".err";
  const std::string cmd = quote((bin_dir() / "omnitraj").string()) + " " + args + " >" +
                          quote(out) + " 2>" + quote(err);
  const int status = std::system(cmd.c_str());
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  fs::remove(out);
  fs::remove(err);
  return r;
}
std::string scratch(const std::string& name) {
  return (fs::temp_directory_path() / ("omnitraj_check_test_" + name + "_" + std::to_string(::getpid())))
      .string();
}

// The report line of one term ("  <term> <verdict> worst ...").
std::string line_of(const std::string& out, const std::string& term) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  " + term + " ", 0) == 0) return line;
  return "";
}

class Environment : public ::testing::Environment {
 public:
  void SetUp() override { register_builtins(); }
};
const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new Environment);

TEST(CheckCommand, BuiltInTermsPassWithEveryMap) {
  for (const char* example : {"slot", "tilted_slot", "open_space", "pitch_up"}) {
    for (const char* map : {"stereographic", "euler_zyx", "lie_algebra"}) {
      const std::string problem = (source_dir() / "examples" / (std::string(example) + ".json")).string();
      // A third of the default states: twelve problem-map pairs, each term still compared on
      // many states (the test below keeps the defaults).
      const CliRun r = omnitraj("check " + quote(problem) + " --attitude-map " + map +
                                    " --along 16 --random 16",
                                scratch("builtin"));
      EXPECT_EQ(r.exit_code, 0) << example << " " << map << "\n" << r.out << r.err;
      EXPECT_NE(r.out.find("all 4 terms pass"), std::string::npos) << r.out;
    }
  }
}

TEST(CheckCommand, ExamplePluginsAndTheOmavLimitsPass) {
  // The clearance example plus every OMAV limit, in one problem.
  json j = json::parse(slurp(source_dir() / "examples" / "plugins" / "clearance" / "problem.json"));
  for (const json& t : json::array({{{"type", "jerk"}, {"max", 1.0}},
                                    {{"type", "angular_acceleration"}, {"max", 0.5}},
                                    {{"type", "body_force"}, {"max", {3.0, 3.0, 25.0}}},
                                    {{"type", "body_torque"}, {"max", 0.05}},
                                    {{"type", "body_force_cone"}, {"half_angle", 0.2}},
                                    {{"type", "tilt"}, {"max", 0.3}}}))
    j["penalties"].push_back(t);
  const std::string file = scratch("omav") + ".json";
  std::ofstream(file) << j.dump();
  for (const char* map : {"stereographic", "euler_zyx", "lie_algebra"}) {
    const CliRun r = omnitraj("check " + quote(file) + " --json --attitude-map " + map +
                                  " --plugin " + quote(plugin("clearance")),
                              scratch("omav"));
    EXPECT_EQ(r.exit_code, 0) << map << "\n" << r.out << r.err;
    const json report = json::parse(r.out);
    EXPECT_EQ(report["attitude_map"], map);
    EXPECT_EQ(report["terms"].size(), 11u);
    for (const auto& t : report["terms"]) {
      EXPECT_TRUE(t["ok"].get<bool>()) << t.dump(2);
      EXPECT_TRUE(t["exercised"].get<bool>()) << t.dump(2);
      EXPECT_GT(t["compared"].get<int>(), 100) << t.dump(2);
      EXPECT_LT(t["worst_relative_error"].get<double>(), 1e-5) << t.dump(2);
    }
  }
  fs::remove(file);
  const std::string camera = (source_dir() / "examples" / "plugins" / "camera_target" / "problem.json").string();
  const CliRun r = omnitraj("check " + quote(camera) + " --plugin " + quote(plugin("camera_target")),
                            scratch("camera"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(CheckCommand, CatchesAPluginsWrongGradient) {
  json j = json::parse(slurp(source_dir() / "examples" / "plugins" / "clearance" / "problem.json"));
  j["penalties"].back()["type"] = "bad_clearance";
  j["plugins"] = {plugin("test_extras")};
  const std::string file = scratch("bad") + ".json";
  std::ofstream(file) << j.dump();
  const CliRun r = omnitraj("check " + quote(file), scratch("bad"));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const std::string bad = line_of(r.out, "bad_clearance");
  EXPECT_NE(bad.find(" WRONG "), std::string::npos) << r.out;
  EXPECT_NE(bad.find(" worst 1.67e-01 "), std::string::npos) << r.out;  // 1 - 1 / radius(1.2)
  EXPECT_NE(bad.find(", d/dp["), std::string::npos) << r.out;  // where: a position derivative
  EXPECT_NE(r.out.find("1 of 5 terms have a wrong gradient"), std::string::npos) << r.out;
  EXPECT_NE(line_of(r.out, "velocity").find(" ok "), std::string::npos) << r.out;
  const CliRun js = omnitraj("check " + quote(file) + " --json", scratch("bad"));
  EXPECT_EQ(js.exit_code, 1);
  const json report = json::parse(js.out);
  EXPECT_FALSE(report["ok"].get<bool>());
  EXPECT_FALSE(report["terms"][4]["ok"].get<bool>());
  EXPECT_NEAR(report["terms"][4]["worst_relative_error"].get<double>(), 1.0 - 1.0 / 1.2, 1e-6);
  fs::remove(file);
}

TEST(CheckCommand, BadInputExitsTwo) {
  const std::string slot = (source_dir() / "examples" / "slot.json").string();
  struct Case {
    std::string args, error;
  };
  const Case cases[] = {
      {"check /nonexistent/p.json", "omnitraj: error: /nonexistent/p.json: cannot read"},
      {"check " + quote(slot) + " --along 0", "omnitraj: error: --along: must be in [1, 100000]"},
      {"check " + quote(slot) + " --tolerance 2", "omnitraj: error: --tolerance: must be in (0, 1)"},
      {"check " + quote(slot) + " --attitude-map nope", "omnitraj: error: --attitude-map: unknown"},
      {"check " + quote(slot) + " --plugin /nonexistent.so",
       "omnitraj: error: --plugin: cannot load plugin '/nonexistent.so'"},
  };
  for (const Case& c : cases) {
    const CliRun r = omnitraj(c.args, scratch("input"));
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out << r.err;
    EXPECT_EQ(r.err.substr(0, c.error.size()), c.error) << r.err;
  }
}

// ---------------------------------------------------------------- the checker's contract checks

// A correct term to start from: |v| <= 1 and R_zz >= -0.5, C2, reading v and R.
class Good : public Penalty {
 public:
  unsigned needs() const override { return kNeedAttitude; }
  double evaluate(const SampleState& s, double scale, StateGradient& g) const override {
    double f = 0.0;
    const double a = s.v.squaredNorm() - 1.0;
    if (a > 0.0) {
      f += a * a * a;
      g.v += scale * 6.0 * a * a * s.v;
    }
    const double b = -0.5 - s.R(2, 2);
    if (b > 0.0) {
      f += b * b * b;
      g.R(2, 2) -= scale * 3.0 * b * b;
    }
    return f;
  }
  double violation(const SampleState& s) const override { return s.v.norm() - 1.0; }
  std::string unit() const override { return "-"; }
};

struct Scaled final : Good {  // the gradient off by a relative 1e-4
  double evaluate(const SampleState& s, double scale, StateGradient& g) const override {
    StateGradient own;
    own.setZero();
    const double f = Good::evaluate(s, scale * (1.0 + 1e-4), own);
    g.v += own.v;
    g.R += own.R;
    return f;
  }
};
struct Overwrites final : Good {
  double evaluate(const SampleState& s, double scale, StateGradient& g) const override {
    StateGradient own;
    own.setZero();
    const double f = Good::evaluate(s, scale, own);
    if (f > 0.0) g.v = own.v, g.R = own.R;  // "=" instead of "+="
    return f;
  }
};
struct ReturnsScaled final : Good {
  double evaluate(const SampleState& s, double scale, StateGradient& g) const override {
    return scale * Good::evaluate(s, scale, g);
  }
};
struct Undeclared final : Good {  // reads omega without kNeedAngularVelocity
  double evaluate(const SampleState& s, double scale, StateGradient& g) const override {
    const double w = s.omega.squaredNorm() - 1.0;
    if (w > 0.0) g.omega += scale * 6.0 * w * w * s.omega;
    return Good::evaluate(s, scale, g) + (w > 0.0 ? w * w * w : 0.0);
  }
};
struct ReadsQuaternion final : Good {  // q has no gradient: only the map-level check sees this
  unsigned needs() const override { return kNeedAttitude; }
  double evaluate(const SampleState& s, double, StateGradient&) const override {
    const double b = 0.2 - s.q[0] * s.q[0];
    return b > 0.0 ? b * b * b : 0.0;
  }
};
struct StrayGradient final : Good {  // a non-zero gradient where f = 0
  double evaluate(const SampleState& s, double scale, StateGradient& g) const override {
    const double f = Good::evaluate(s, scale, g);
    if (f == 0.0) g.p.x() += 1e-3;
    return f;
  }
};
struct Negative final : Good {
  double evaluate(const SampleState& s, double scale, StateGradient& g) const override {
    return Good::evaluate(s, scale, g) - 1e-3;
  }
};
struct WrongResidual final : Good {  // its residual's row has the wrong sign in R_zz
  int residual_count(int) const override { return 2; }
  void residuals(const SampleState& s, double* r, StateGradient* rows) const override {
    r[0] = 0.5 * (s.v.squaredNorm() - 1.0);
    r[1] = -0.5 - s.R(2, 2);
    if (rows) rows[0].v += s.v, rows[1].R(2, 2) += 1.0;
  }
};
struct Inactive final : Good {
  double evaluate(const SampleState&, double, StateGradient&) const override { return 0.0; }
};

TermCheck check(const Penalty& term, const char* map = "stereographic") {
  const auto m = attitude_maps().create(map);
  testing::FlatPoint centre;
  centre.p = Vec3(0, 0, 1);
  return check_term("t", term, *m, testing::random_points({centre}, *m, 60, 3));
}

bool has_fault(const TermCheck& c, const std::string& text) {
  for (const auto& f : c.faults)
    if (f.find(text) != std::string::npos) return true;
  return false;
}

TEST(GradientChecker, ACorrectTermPassesWithEveryMap) {
  for (const char* map : {"stereographic", "euler_zyx", "lie_algebra"}) {
    const TermCheck c = check(Good(), map);
    EXPECT_TRUE(c.ok()) << c.describe();
    EXPECT_TRUE(c.exercised());
    EXPECT_GT(c.active, 20);
    EXPECT_LT(c.active, c.points);
    EXPECT_LT(c.worst_error, 1e-6) << c.describe();
  }
}

TEST(GradientChecker, CatchesEachFault) {
  {
    const TermCheck c = check(Scaled());
    EXPECT_FALSE(c.ok());
    EXPECT_NEAR(c.worst_error, 1e-4, 2e-6) << c.describe();
    EXPECT_TRUE(c.faults.empty()) << c.describe();
  }
  {
    const TermCheck c = check(Overwrites());
    EXPECT_FALSE(c.ok());
    EXPECT_TRUE(has_fault(c, "does not ADD its gradient to grad")) << c.describe();
  }
  {
    const TermCheck c = check(ReturnsScaled());
    EXPECT_FALSE(c.ok());
    EXPECT_TRUE(has_fault(c, "returned a value that depends on scale")) << c.describe();
  }
  {
    const TermCheck c = check(Undeclared());
    EXPECT_FALSE(c.ok());
    EXPECT_TRUE(has_fault(c, "reads omega (kNeedAngularVelocity), which needs() does not declare"))
        << c.describe();
  }
  {
    const TermCheck c = check(ReadsQuaternion());
    EXPECT_FALSE(c.ok());
    EXPECT_NE(c.worst_where.find("d/dsigma"), std::string::npos) << c.describe();
    EXPECT_NEAR(c.worst_error, 1.0, 1e-9) << c.describe();  // no gradient at all
  }
  {
    const TermCheck c = check(StrayGradient());
    EXPECT_FALSE(c.ok());
    EXPECT_TRUE(has_fault(c, "has f = 0 but a non-zero gradient")) << c.describe();
  }
  {
    const TermCheck c = check(Negative());
    EXPECT_FALSE(c.ok());
    EXPECT_TRUE(has_fault(c, "must be finite and >= 0")) << c.describe();
  }
  {
    const TermCheck c = check(WrongResidual());
    EXPECT_FALSE(c.ok());
    EXPECT_NE(c.worst_where.find("residual 1, d/dR[2][2]"), std::string::npos) << c.describe();
    EXPECT_NEAR(c.worst_error, 2.0, 1e-9) << c.describe();  // +1 against -1
  }
  {
    const TermCheck c = check(Inactive());
    EXPECT_TRUE(c.ok());
    EXPECT_FALSE(c.exercised());
    EXPECT_NE(c.describe().find("never active"), std::string::npos);
  }
}

// The helper for one registered term (what a plugin's own test calls), on the OMAV limits.
TEST(GradientChecker, CheckPenaltyOnTheOmavLimits) {
  const std::pair<const char*, json> terms[] = {
      {"jerk", {{"max", 8.0}}},
      {"angular_acceleration", {{"max", 3.0}}},
      {"body_force", {{"max", {10.0, 10.0, 30.0}}, {"min", {-10.0, -10.0, 5.0}}}},
      {"body_torque", {{"max", {0.2, 0.2, 0.1}}}},
      {"body_force_cone", {{"half_angle", 0.4}}},
      {"tilt", {{"max", 0.6}}}};
  for (const auto& [type, params] : terms) {
    for (const char* map : {"stereographic", "euler_zyx", "lie_algebra"}) {
      const TermCheck c = check_penalty(type, params, map);
      EXPECT_TRUE(c.ok()) << map << ": " << c.describe();
      EXPECT_TRUE(c.active > 10 && c.active < c.points) << map << ": " << c.describe();
    }
  }
}

}  // namespace
}  // namespace omnitraj
