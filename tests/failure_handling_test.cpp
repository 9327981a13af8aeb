// Failure handling: non-finite values stop the solver with a clear status and never reach the
// output as numbers; an infeasible problem (a slot narrower than the body in every attitude,
// limits too tight for the corridor) ends with a status and an explanation naming the
// binding term and where; a time limit or Ctrl-C returns the best trajectory so far, written
// atomically; and every reader input the fuzzers ever failed on
// (fuzz/corpus/fuzz_{problem,trajectory}_reader/regression-*) is read again here without
// anything but InputError. (The map-reader and plan regressions replay through the fuzz
// targets themselves: in CI's fuzz run and in the sanitizer build's ctest.)
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plugins/builtins.hpp"
#include "planner/diagnosis.hpp"
#include "core/error.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "frontend/map_check.hpp"
#include "io/json_file.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "io/trajectory_reader.hpp"
#include "io/trajectory_writer.hpp"
#include "support/run_binary.hpp"

namespace omnitraj {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::run_omnitraj;
using testing::shell_quote;
using testing::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A term that is NaN wherever the speed exceeds `above` (0: everywhere): a stand-in for any
// evaluation that breaks down (a singular map, an overflow in a plugin).
class NanTrap final : public Penalty {
 public:
  explicit NanTrap(double above) : above_(above) {}
  unsigned needs() const override { return 0; }
  double evaluate(const SampleState& s, double, StateGradient&) const override {
    return s.v.norm() >= above_ ? kNaN : 0.0;
  }
  double violation(const SampleState& s) const override {
    return s.v.norm() >= above_ ? kNaN : -1.0;
  }
  std::string unit() const override { return "-"; }
  // The same trap as a residual, so that the hard-constrained form (which the constrained
  // solvers get) meets it too.
  int residual_count(int) const override { return 1; }
  void residuals(const SampleState& s, double* r, StateGradient*) const override {
    r[0] = s.v.norm() >= above_ ? kNaN : -1.0;
  }

 private:
  double above_;
};

void register_test_terms() {
  register_builtins();
  static const bool done = [] {
    penalties().add(
        "nan_everywhere",
        [](const Params&, const PenaltyContext&) { return std::make_unique<NanTrap>(0.0); },
        "test: NaN at every sample");
    penalties().add(
        "nan_when_fast",
        [](const Params& p, const PenaltyContext&) {
          return std::make_unique<NanTrap>(p.positive("above", 1.0));
        },
        "test: NaN wherever the speed reaches 'above' m/s");
    return true;
  }();
  (void)done;
}

ProblemSpec with_term(ProblemSpec spec, const std::string& type) {
  if (spec.penalties.empty()) spec.penalties = default_penalties();
  TermSpec t;
  t.type = type;
  t.weight = 1.0;
  t.field = "penalties[" + std::to_string(spec.penalties.size()) + "]";
  spec.penalties.push_back(t);
  return spec;
}

// JSON has no NaN or infinity; some writers emit these tokens anyway.
bool mentions_nan(const std::string& text) {
  for (const char* token : {"NaN", "Infinity", "-nan", ":nan", ":inf", ":-inf"})
    if (text.find(token) != std::string::npos) return true;
  return false;
}

// ---------------------------------------------------------------- non-finite values

class NonFinite : public ::testing::TestWithParam<std::string> {};

TEST_P(NonFinite, EverywhereStopsTheSolverWithAClearStatus) {
  register_test_terms();
  ProblemSpec spec = with_term(scenario("slot"), "nan_everywhere");
  spec.settings.solver = GetParam();
  spec.settings.max_iterations = 50;
  Planner planner(spec);
  const PlanResult r = planner.plan();
  EXPECT_FALSE(r.summary.usable()) << to_string(r.summary.status) << ": " << r.summary.message;
  EXPECT_FALSE(r.usable());
  EXPECT_FALSE(r.check.ok);
  EXPECT_FALSE(r.summary.message.empty());
  // The trajectory returned is the initial guess: finite, and the file says what happened
  // without writing a single NaN or infinity as a number.
  EXPECT_TRUE(r.trajectory.coefficients().allFinite());
  const std::string text = trajectory_to_json(r, planner.model(), 0.01).dump();
  EXPECT_FALSE(mentions_nan(text)) << text.substr(0, 400);
  const json parsed = json::parse(text);
  EXPECT_TRUE(parsed["cost"]["total"].is_null());  // NaN is written as null, never as a number
  const Diagnosis why = diagnose(r, planner.model());
  EXPECT_NE(why.summary.find(to_string(r.summary.status)), std::string::npos) << why.summary;
}

INSTANTIATE_TEST_SUITE_P(EverySolver, NonFinite, ::testing::ValuesIn([] {
                           register_builtins();
                           std::vector<std::string> names;
                           for (const auto& e : solvers().entries()) names.push_back(e.name);
                           return names;
                         }()));

TEST(NonFiniteFast, TrialPointsThatBreakDownAreBackedOffNotPropagated) {
  register_test_terms();
  ProblemSpec spec = scenario("open_space");
  for (TermSpec& t : spec.penalties)
    if (t.type == "velocity") t.enabled = false;  // the solver wants to go fast ...
  // ... but the objective is undefined 20 % above the initial guess's top speed.
  double top0 = 0.0;
  {
    Planner probe(spec);
    const Trajectory t0 = probe.trajectory_of(probe.initial_guess());
    for (int k = 0; k <= 400; ++k)
      top0 = std::max(top0, t0.state(k * t0.duration() / 400).velocity.norm());
  }
  const double above = 1.2 * top0;
  spec = with_term(spec, "nan_when_fast");
  spec.penalties.back().params = {{"type", "nan_when_fast"}, {"above", above}};
  Planner planner(spec);
  const PlanResult r = planner.plan();
  std::cout << "[nan_when_fast] NaN above " << above << " m/s: " << to_string(r.summary.status)
            << " after " << r.summary.iterations << " iterations: " << r.summary.message << "\n";
  EXPECT_GT(r.summary.iterations, 0);
  EXPECT_TRUE(r.summary.usable()) << to_string(r.summary.status);
  EXPECT_TRUE(std::isfinite(r.cost.total));  // the returned point is a finite one
  EXPECT_TRUE(r.trajectory.coefficients().allFinite());
  double top = 0.0;
  for (int k = 0; k <= 400; ++k)
    top = std::max(top, r.trajectory.state(k * r.trajectory.duration() / 400).velocity.norm());
  // Never where the objective is undefined: below `above` at every quadrature sample (that is
  // what cost.total being finite says), so densely at most a hair above it between samples.
  EXPECT_LT(top, 1.02 * above);
  EXPECT_GT(top, top0);   // and it did move towards the limit
}

// ---------------------------------------------------------------- infeasible problems

ProblemSpec narrow_slot(double width) {
  ProblemSpec spec = scenario("slot");
  PolytopeSpec& s = spec.corridor[1];  // rows 2, 3: across the slot (y), +-0.3 m
  s.b[2] = width / 2;
  s.b[3] = width / 2;
  spec.settings.max_iterations = 300;
  return spec;
}

TEST(Diagnosis, MinimumWidthIsExact) {
  const Vehicle paper = paper_vehicle();
  Vec3 d;
  EXPECT_NEAR(minimum_width(paper.shape, &d), 0.35, 1e-12);
  EXPECT_NEAR(std::abs(d.z()), 1.0, 1e-12);
  // Any rotation of the body has the same width.
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vec3> turned;
  for (const Vec3& v : paper.shape) turned.push_back(R * v);
  EXPECT_NEAR(minimum_width(turned, &d), 0.35, 1e-12);
  // A regular tetrahedron of edge a is a / sqrt(2) wide (between opposite edges), less than
  // any of its heights (a sqrt(2/3)): the edge-edge case.
  const std::vector<Vec3> tet = {Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)};
  EXPECT_NEAR(minimum_width(tet, &d), std::sqrt(8.0) / std::sqrt(2.0), 1e-12);
}

TEST(Diagnosis, GeometryAloneShowsASlotNarrowerThanTheBody) {
  register_builtins();
  EXPECT_TRUE(geometric_infeasibility(Planner(scenario("slot")).model()).empty());
  const Planner tight(narrow_slot(0.2));  // the body is 0.35 m thick
  const auto facts = geometric_infeasibility(tight.model());
  ASSERT_FALSE(facts.empty());
  EXPECT_NE(facts[0].find("corridor[1]"), std::string::npos) << facts[0];
  EXPECT_NE(facts[0].find("no attitude fits"), std::string::npos) << facts[0];
  // 0.38 m fits the body but not after the 3 cm safety margin on each side.
  const auto margin = geometric_infeasibility(Planner(narrow_slot(0.38)).model());
  ASSERT_FALSE(margin.empty());
  EXPECT_NE(margin[0].find("safety margin"), std::string::npos) << margin[0];
}

TEST(Infeasible, NarrowSlotEndsNotVerifiedAndSaysWhy) {
  register_builtins();
  Planner planner(narrow_slot(0.2));
  const PlanResult r = planner.plan();
  EXPECT_TRUE(r.summary.usable()) << r.summary.message;  // a trajectory, honestly rejected
  EXPECT_FALSE(r.check.ok);
  EXPECT_FALSE(r.usable());
  const Diagnosis why = diagnose(r, planner.model());
  std::cout << "[narrow slot] " << why.summary << "\n";
  for (const auto& d : why.details) std::cout << "    " << d << "\n";
  EXPECT_EQ(why.binding_term, "corridor");
  EXPECT_NE(why.summary.find("at t = "), std::string::npos);
  EXPECT_NE(why.summary.find("corridor["), std::string::npos);
  bool geometric = false, contact = false;
  for (const auto& d : why.details) {
    geometric = geometric || d.find("no attitude fits") != std::string::npos;
    contact = contact || d.find("crosses face") != std::string::npos;
  }
  EXPECT_TRUE(geometric);
  EXPECT_TRUE(contact);
}

TEST(Infeasible, LimitsTooTightForTheCorridorNameTheBindingTerm) {
  register_builtins();
  ProblemSpec spec = scenario("slot");
  spec.start.velocity = Vec3(2.0, 0.0, 0.0);  // towards the wall, 4 m away ...
  for (TermSpec& t : spec.penalties) {
    if (t.type == "velocity") t.params["max"] = 3.0;
    if (t.type == "acceleration") t.params["max"] = 0.2;  // ... braking takes 10 m
  }
  spec.settings.max_iterations = 300;
  Planner planner(spec);
  const PlanResult r = planner.plan();
  ASSERT_FALSE(r.usable());
  const Diagnosis why = diagnose(r, planner.model());
  std::cout << "[tight limits] " << why.summary << "\n";
  ASSERT_FALSE(why.binding_term.empty());
  bool failing = false;
  for (const TermReport& t : r.check.terms) failing = failing || (t.type == why.binding_term && !t.ok);
  EXPECT_TRUE(failing) << why.binding_term;
  EXPECT_NE(why.summary.find("at t = "), std::string::npos);
  EXPECT_NE(why.summary.find(why.binding_term), std::string::npos);
}

TEST(Infeasible, TheCommandPrintsTheExplanationAndExitsOne) {
  register_builtins();
  TempDir dir;
  write_problem(dir.file("p.json"), narrow_slot(0.2));
  const testing::CliRun r = run_omnitraj(
      dir, "plan " + shell_quote(dir.file("p.json")) + " -o " + shell_quote(dir.file("t.json")));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("why: corridor is the binding term"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no attitude fits"), std::string::npos) << r.out;
  EXPECT_EQ(testing::read_json(dir.file("t.json"))["verified"], false);
}

// ---------------------------------------------------------------- time limit, Ctrl-C

TEST(Stopping, TimeLimitReturnsTheBestTrajectorySoFar) {
  register_builtins();
  TempDir dir;
  ProblemSpec spec = scenario("slot");
  spec.settings.time_limit = 1e-6;  // over before the first line search ends
  write_problem(dir.file("p.json"), spec);
  const testing::CliRun r = run_omnitraj(
      dir, "plan " + shell_quote(dir.file("p.json")) + " -o " + shell_quote(dir.file("t.json")));
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out << r.err;
  const json t = testing::read_json(dir.file("t.json"));
  EXPECT_EQ(t["status"], "time_limit");
  EXPECT_TRUE(t["cost"]["total"].is_number());
  EXPECT_NO_THROW(make_trajectory(parse_trajectory(t, "t.json"), spec));
}

// A problem heavy enough to run for a minute: Ctrl-C must end it early with the best
// trajectory so far written and status "stopped".
TEST(Stopping, CtrlCWritesTheBestTrajectorySoFar) {
  register_builtins();
  TempDir dir;
  ProblemSpec spec = scenario("slot");
  spec.settings.piece_length = 0.1;
  spec.settings.samples_per_piece = 256;
  spec.settings.max_iterations = 1000000;
  spec.settings.gradient_tolerance = 1e-300;
  spec.settings.function_tolerance = 1e-300;
  spec.settings.time_limit = 120.0;
  write_problem(dir.file("p.json"), spec);
  const std::string err = dir.file("err.txt");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string bin = testing::omnitraj_binary(), p = dir.file("p.json"),
                      out = dir.file("t.json");
    std::freopen("/dev/null", "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    ::execl(bin.c_str(), bin.c_str(), "plan", p.c_str(), "-o", out.c_str(), (char*)nullptr);
    ::_exit(127);
  }
  // Wait for the first progress line (printed after one second of solving), then interrupt.
  bool solving = false;
  for (int i = 0; i < 600 && !solving; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    solving = testing::slurp(err).find("... iteration") != std::string::npos;
    int status = 0;
    if (!solving && ::waitpid(pid, &status, WNOHANG) == pid)
      GTEST_SKIP() << "the plan ended before it could be interrupted: " << testing::slurp(err);
  }
  ASSERT_TRUE(solving) << testing::slurp(err);
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 1) << WEXITSTATUS(status);
  EXPECT_NE(testing::slurp(err).find("interrupted"), std::string::npos) << testing::slurp(err);
  const json t = testing::read_json(dir.file("t.json"));
  EXPECT_EQ(t["status"], "stopped");
  EXPECT_GT(t["iterations"].get<int>(), 0);
  EXPECT_NO_THROW(make_trajectory(parse_trajectory(t, "t.json"), spec));
}

// ---------------------------------------------------------------- output files

// An L-shaped corridor 1 m wide, flown fast: without a corridor term the flight cuts the
// inner corner.
ProblemSpec corner_problem() {
  ProblemSpec spec = scenario("open_space");
  spec.corridor = {box(Vec3(0, 0, 0), Vec3(6, 1, 2)), box(Vec3(5, 0, 0), Vec3(6, 6, 2))};
  spec.start = BoundaryState{};
  spec.goal = BoundaryState{};
  spec.start.position = Vec3(0.5, 0.5, 1.0);
  spec.goal.position = Vec3(5.5, 5.5, 1.0);
  spec.vehicle.shape.clear();
  for (int i = 0; i < 8; ++i)
    spec.vehicle.shape.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? 0.05 : -0.05);
  return spec;
}

// "Verified" promises the body inside the corridor even when no corridor term asks for it:
// with the term switched off, or not listed at all, the flight is judged all the same.
TEST(Verification, TheBodyIsJudgedInsideTheCorridorWhateverTheTerms) {
  register_builtins();
  for (const bool remove : {false, true}) {
    ProblemSpec spec = corner_problem();
    spec.penalties = default_penalties();
    for (auto it = spec.penalties.begin(); it != spec.penalties.end(); ++it)
      if (it->type == "corridor") {
        if (remove) {
          spec.penalties.erase(it);
        } else {
          it->enabled = false;
          it->params["enabled"] = false;
        }
        break;
      }
    Planner planner(spec);
    const PlanResult r = planner.plan();
    EXPECT_TRUE(r.summary.usable()) << r.summary.message;
    EXPECT_FALSE(r.check.body_inside) << "remove " << remove;
    EXPECT_GT(r.check.body_outside, 0.05) << "remove " << remove;
    EXPECT_FALSE(r.check.ok) << "remove " << remove;
    EXPECT_FALSE(r.usable());
    const json j = trajectory_to_json(r, planner.model(), 0.01);
    EXPECT_EQ(j["verified"], false);
    EXPECT_NEAR(j["body_outside_m"].get<double>(), r.check.body_outside, 1e-12);
  }
  // With the term on, the same number is the corridor term's violation.
  Planner planner(corner_problem());
  const PlanResult r = planner.plan();
  EXPECT_TRUE(r.check.body_inside);
  for (const TermReport& t : r.check.terms)
    if (t.type == "corridor") EXPECT_DOUBLE_EQ(t.max_violation, r.check.body_outside);
}

// An unconverged run can stand for a flight of years (a few bad steps in the durations'
// variables). It is never "verified" for want of samples, and its file stays bounded.
TEST(Output, AnAbsurdlyLongFlightIsNotCheckedAndItsFileIsBounded) {
  register_builtins();
  Planner planner(scenario("open_space"));
  VecX x = planner.initial_guess();
  const int M = planner.trajectory_of(x).pieces();
  ASSERT_GT(M, 0);
  x.tail(M).setConstant(1e5);  // T(tau) ~ tau^2 / 2: 5e9 s per piece
  SolverSummary summary;
  summary.status = SolverStatus::max_iterations;
  const PlanResult r = planner.result_at(x, summary, "lbfgs");
  ASSERT_GT(r.trajectory.duration(), 1e9);
  EXPECT_FALSE(r.check.ok);
  EXPECT_EQ(r.check.samples, 0);
  EXPECT_NE(r.check.warning.find("not checked"), std::string::npos) << r.check.warning;
  for (const TermReport& t : r.check.terms)
    if (t.enabled) EXPECT_FALSE(t.ok) << t.type;

  const json j = trajectory_to_json(r, planner.model(), 0.01);
  EXPECT_EQ(j["verified"], false);
  EXPECT_EQ(j["samples"].size(), static_cast<std::size_t>(kMaxWrittenSamples) + 1);
  EXPECT_GT(j["sample_dt"].get<double>(), 1e3);
  EXPECT_NEAR(j["samples"].back()["t"].get<double>(), r.trajectory.duration(), 1e-6 * r.trajectory.duration());
  bool said = false;
  for (const auto& w : j["warnings"]) said = said || w.get<std::string>().find("samples") != std::string::npos;
  EXPECT_TRUE(said) << j["warnings"].dump();

  // Nor does the obstacle check call it collision-free.
  ObstacleMap map;
  map.lo = Vec3(-100, -100, -100), map.hi = Vec3(100, 100, 100);
  const MapCheckReport m = MapChecker(map, planner.model().spec.vehicle.shape, {}).check(r.trajectory);
  EXPECT_FALSE(m.collision_free);
  EXPECT_NE(m.describe().find("not checked"), std::string::npos) << m.describe();
}

TEST(Output, ATrajectoryFileIsReplacedWholeOrNotAtAll) {
  register_builtins();
  TempDir dir;
  write_problem(dir.file("p.json"), scenario("open_space"));
  std::ofstream(dir.file("t.json")) << "old content\n";
  // Bad input: the old file stays as it was.
  std::ofstream(dir.file("bad.json")) << "{\"format\": \"omnitraj-problem/1\"}";
  EXPECT_EQ(run_omnitraj(dir, "plan " + shell_quote(dir.file("bad.json")) + " -o " +
                                  shell_quote(dir.file("t.json")))
                .exit_code,
            2);
  EXPECT_EQ(testing::slurp(dir.file("t.json")), "old content\n");
  // A good run replaces it, and leaves no temporary file behind.
  EXPECT_EQ(run_omnitraj(dir, "plan " + shell_quote(dir.file("p.json")) + " -q -o " +
                                  shell_quote(dir.file("t.json")))
                .exit_code,
            0);
  EXPECT_NO_THROW(read_trajectory_file(dir.file("t.json")));
  for (const auto& entry : fs::directory_iterator(fs::path(dir.file("t.json")).parent_path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos)
        << entry.path();
}

// ---------------------------------------------------------------- fuzz regressions

// Every input a fuzzer once failed on is kept as fuzz/corpus/<target>/regression-*; the
// readers must take each with nothing but InputError (the sanitizer build replays them
// under ASan/UBSan through the fuzz targets themselves).
TEST(FuzzRegressions, ReadersTakeEveryKeptInput) {
  register_builtins();
  const fs::path corpus = fs::path(testing::source_dir()) / "fuzz" / "corpus";
  ASSERT_TRUE(fs::is_directory(corpus)) << corpus;
  int replayed = 0;
  for (const char* target : {"fuzz_problem_reader", "fuzz_trajectory_reader"}) {
    if (!fs::is_directory(corpus / target)) continue;
    for (const auto& entry : fs::directory_iterator(corpus / target)) {
      const std::string text = testing::slurp(entry.path().string());
      const std::string name = entry.path().filename().string();
      try {
        const json doc = parse_json_text(text, name);
        if (std::string(target) == "fuzz_problem_reader") {
          const ProblemSpec spec = parse_problem(doc, name, "");
          if (spec.plugins.empty()) Planner planner(spec);
        } else {
          make_trajectory(parse_trajectory(doc, name), scenario("slot"));
        }
      } catch (const InputError&) {
      }
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 0);
}

}  // namespace
}  // namespace omnitraj
