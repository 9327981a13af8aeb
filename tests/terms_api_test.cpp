// The public API of terms and plugins: terms have names (default: their type), are added in
// code by type or as objects, switched and reweighted by name with the weight in one place;
// reading a problem loads no plugin; plan() reports the solver that ran.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "planner/planner.hpp"
#include "plugins/plugin_loader.hpp"
#include "problem/scenarios.hpp"
#include "solvers/solver.hpp"
#include "support/optional_solvers.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;

// A term of the test's own: (z - height)^2 where z is above `height`; reads only p.
class Ceiling final : public Penalty {
 public:
  explicit Ceiling(double height) : height_(height) {}
  unsigned needs() const override { return 0; }
  double evaluate(const SampleState& s, double scale, StateGradient& g) const override {
    const double e = s.p.z() - height_;
    if (e <= 0.0) return 0.0;
    g.p.z() += scale * 2.0 * e;
    return e * e;
  }
  double violation(const SampleState& s) const override { return s.p.z() - height_; }
  std::string unit() const override { return "m"; }

 private:
  double height_;
};

std::size_t index_in(const Planner& p, const std::string& name) {
  for (std::size_t k = 0; k < p.terms().size(); ++k)
    if (p.terms()[k].name == name) return k;
  ADD_FAILURE() << "no term " << name;
  return 0;
}

// The cost of term `name` near the planner's initial guess (moved off it, where the slot's
// corridor term is active: the guess itself turns the body to fit).
double term_cost(Planner& p, const std::string& name) {
  const VecX x = p.initial_guess() + VecX::Constant(p.initial_guess().size(), 0.3);
  VecX g(x.size());
  p.objective().evaluate(x, g);
  return p.objective().parts().terms[index_in(p, name)];
}

TEST(TermNames, DefaultToTheTypeAndNumberRepeats) {
  ProblemSpec spec = scenario("slot");
  EXPECT_EQ(term_names(spec.penalties),
            (std::vector<std::string>{"velocity", "acceleration", "angular_velocity", "corridor"}));
  TermSpec& second = spec.add_term("velocity", 5.0, {{"max", 2.0}});
  EXPECT_EQ(second.name, "velocity_2");
  EXPECT_EQ(spec.term("velocity_2").params, (json{{"max", 2.0}}));
  EXPECT_TRUE(spec.has_term("velocity_2"));
  spec.remove_term("velocity_2");
  EXPECT_FALSE(spec.has_term("velocity_2"));
  try {
    spec.term("speed");
    FAIL() << "no error for an unknown name";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("no term named 'speed'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("angular_velocity"), std::string::npos) << e.what();
  }
}

TEST(TermNames, ATakenNameIsRefusedNamingTheField) {
  ProblemSpec spec = scenario("slot");
  TermSpec t;
  t.name = "fast";
  t.type = "velocity";
  t.params = {{"max", 1.0}};
  for (const char* field : {"penalties[4]", "penalties[5]"}) {
    t.field = field;
    spec.penalties.push_back(t);
  }
  try {
    Planner planner(spec);
    FAIL() << "no error for a repeated name";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("penalties[5].name"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("taken by penalties[4]"), std::string::npos) << e.what();
  }
  // A default name steps aside for an explicit one: the explicit "corridor" keeps its name.
  ProblemSpec other = scenario("slot");
  t.name = "corridor";
  other.penalties.push_back(t);
  EXPECT_EQ(term_names(other.penalties).back(), "corridor");
  EXPECT_EQ(term_names(other.penalties)[3], "corridor_2");
}

TEST(TermWeights, LiveInOnePlaceAndScaleTheCost) {
  ProblemSpec spec = scenario("slot");
  Planner base(spec);
  const double c0 = term_cost(base, "corridor");
  ASSERT_GT(c0, 0.0) << "the slot's initial guess should press on the corridor";

  spec.set_weight("corridor", 2.0 * spec.term("corridor").weight);
  Planner doubled(spec);
  EXPECT_NEAR(term_cost(doubled, "corridor"), 2.0 * c0, 1e-9 * c0);

  // Reweighting the planner between solves: the next evaluation uses it, and the model's
  // statement says the same.
  base.set_weight("corridor", 4.0 * base.term("corridor").weight);
  EXPECT_NEAR(term_cost(base, "corridor"), 4.0 * c0, 1e-9 * c0);
  EXPECT_EQ(stated_problem(base.model()).penalties[index_in(base, "corridor")].weight,
            base.term("corridor").weight);
  EXPECT_TRUE(base.model().spec.penalties.empty()) << "the model's terms are the one list";
  EXPECT_THROW(base.set_weight("corridor", 0.0), std::invalid_argument);
  EXPECT_THROW(base.set_weight("nope", 1.0), std::out_of_range);
}

TEST(TermSwitches, ByNameOnTheSpecAndThePlanner) {
  ProblemSpec spec = scenario("slot");
  spec.set_enabled("corridor", false);
  Planner off(spec);
  EXPECT_EQ(term_cost(off, "corridor"), 0.0);
  off.set_enabled("corridor", true);
  EXPECT_GT(term_cost(off, "corridor"), 0.0);
  // Switching the only attitude-reading terms off drops the attitude from the samples.
  Planner p(scenario("slot"));
  EXPECT_NE(p.model().needs & kNeedAttitude, 0u);
  p.set_enabled("corridor", false);
  p.set_enabled("angular_velocity", false);
  EXPECT_EQ(p.model().needs & kNeedAttitude, 0u);
}

TEST(TermObjects, AddedInCodeAsObjectOrMaker) {
  ProblemSpec spec = scenario("slot");
  spec.add_term("ceiling", std::make_unique<Ceiling>(spec.start.position.z() - 0.5), 10.0);
  int corridor_size = 0;
  spec.add_term(
      "ceiling_from_corridor",
      [&corridor_size](const PenaltyContext& c) {
        corridor_size = static_cast<int>(c.corridor.size());
        return std::make_unique<Ceiling>(-100.0);
      },
      1.0);
  Planner planner(spec);
  EXPECT_EQ(corridor_size, static_cast<int>(spec.corridor.size()));
  const double c = term_cost(planner, "ceiling");
  EXPECT_GT(c, 0.0);
  // Linear in the weight, like every other term.
  planner.set_weight("ceiling", 20.0);
  EXPECT_NEAR(term_cost(planner, "ceiling"), 2.0 * c, 1e-9 * c);
  // A term made in code has no file form: writing says so instead of writing a lie.
  EXPECT_THROW(problem_to_json(spec), InputError);
}

TEST(TermFiles, ParamsHoldOnlyTheTermsOwnKeysAndNamesRoundTrip) {
  json doc = json::parse(std::ifstream(std::string(std::getenv("OMNITRAJ_SOURCE_DIR")) +
                                       "/examples/slot.json"));
  doc["penalties"] = {{{"type", "velocity"}, {"weight", 2e4}, {"max", 1.5}, {"name", "fast"}},
                      {{"type", "velocity"}, {"max", 0.5}, {"enabled", false}},
                      {{"type", "corridor"}}};
  const ProblemSpec spec = parse_problem(doc, "p.json", "");
  EXPECT_EQ(term_names(spec.penalties), (std::vector<std::string>{"fast", "velocity", "corridor"}));
  EXPECT_EQ(spec.penalties[0].params, (json{{"max", 1.5}}));
  EXPECT_EQ(spec.penalties[0].weight, 2e4);
  EXPECT_FALSE(spec.penalties[1].enabled);
  const ProblemSpec again = parse_problem(problem_to_json(spec), "q.json", "");
  EXPECT_EQ(term_names(again.penalties), term_names(spec.penalties));
  for (std::size_t k = 0; k < spec.penalties.size(); ++k) {
    EXPECT_EQ(again.penalties[k].weight, spec.penalties[k].weight);
    EXPECT_EQ(again.penalties[k].enabled, spec.penalties[k].enabled);
    EXPECT_EQ(again.penalties[k].params, spec.penalties[k].params);
  }
  doc["penalties"][1]["name"] = "fast";
  try {
    parse_problem(doc, "p.json", "");
    FAIL() << "a repeated name was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("penalties[1].name"), std::string::npos) << e.what();
  }
  doc["penalties"][1]["name"] = "not a name!";
  EXPECT_THROW(parse_problem(doc, "p.json", ""), InputError);
  // An empty list is a problem without terms (leaving the key out gives the paper's four).
  doc["penalties"] = json::array();
  const ProblemSpec none = parse_problem(doc, "p.json", "");
  EXPECT_TRUE(none.penalties.empty());
  EXPECT_TRUE(Planner(none).terms().empty());
  doc.erase("penalties");
  EXPECT_EQ(parse_problem(doc, "p.json", "").penalties.size(), 4u);
}

TEST(Plugins, ReadingAProblemLoadsNothingLoadingIsExplicit) {
  const testing::TempDir dir;
  json doc = json::parse(std::ifstream(std::string(std::getenv("OMNITRAJ_SOURCE_DIR")) +
                                       "/examples/slot.json"));
  doc["plugins"] = {"libnot_there.so"};
  const std::string path = dir.file("p.json");
  std::ofstream(path) << doc.dump();
  const std::size_t loaded = loaded_plugins().size();
  const ProblemSpec spec = read_problem_file(path);  // no error: nothing is loaded
  EXPECT_EQ(loaded_plugins().size(), loaded);
  ASSERT_EQ(spec.plugins.size(), 1u);
  try {
    load_problem_plugins(spec);
    FAIL() << "a missing plugin loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plugins[0]"), std::string::npos) << e.what();
  }
  // A Planner made without loading them names what is missing and says what to do.
  ProblemSpec with_unknown = spec;
  with_unknown.add_term("from_a_plugin", 1.0);
  try {
    Planner planner(with_unknown);
    FAIL() << "an unregistered term was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("load them first"), std::string::npos) << e.what();
  }
}

TEST(PlanReportsTheSolverThatRan, PlanAndPlanWith) {
  OMNITRAJ_SKIP_WITHOUT_SOLVERS("nlopt_slsqp_constrained");
  ProblemSpec spec = scenario("open_space");
  spec.settings.samples_per_piece = 6;
  spec.settings.max_iterations = 3;
  spec.settings.time_limit = 1e6;  // deterministic: no wall clock
  spec.settings.solver = "nlopt_slsqp_constrained";
  Planner planner(spec);
  // Three iterations of SLSQP leave a flight of over two hours; the check is not the subject.
  planner.check_dt = 1.0;
  const PlanResult constrained = planner.plan();
  EXPECT_EQ(constrained.solver, "nlopt_slsqp_constrained");
  std::unique_ptr<Solver> lbfgs = solvers().create("lbfgs");
  const PlanResult other = planner.plan_with(*lbfgs);
  EXPECT_EQ(other.solver, "lbfgs");
  EXPECT_NE(other.summary.iterations, 0);
}

}  // namespace
}  // namespace omnitraj
