// The feasibility loop's per-piece refinement (planner/feasibility.hpp, refine_pieces): the
// objective with pieces sampled more finely (its gradient against finite differences, equal to
// the objective sampled so everywhere, bit-identical once reset), and a problem whose violation
// lies between the optimiser's samples: the rolled tilt-rotor through the slot with rotor
// thrusts of at most 6 N and tilt rates of at most 4 rad/s, at 4 samples per piece. With the
// refinement off the loop raises weights on a violation its samples cannot see and fails; on,
// it verifies, with each attitude map (judged by the independent check of the written file).
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/planner.hpp"
#include "problem/scenarios.hpp"
#include "support/active_point.hpp"
#include "verify/independent_check.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;

ProblemSpec slot_at(int samples) {
  ProblemSpec spec = slot_problem();
  spec.settings.samples_per_piece = samples;
  return spec;
}

TEST(Refinement, EveryPieceRefinedEqualsTheObjectiveSampledSoEverywhere) {
  Planner coarse(slot_at(4)), fine(slot_at(16));
  const VecX x = testing::active_point(coarse, 3);
  VecX g4(x.size()), g16(x.size());
  TrajectoryObjective& f = coarse.objective();
  const double unrefined = f.evaluate(x, g4);
  for (int i = 0; i < coarse.model().layout.pieces; ++i) f.set_refinement(i, 2);  // 4 * 2^2
  EXPECT_EQ(f.samples_of(0), 16);
  const double refined = f.evaluate(x, g4);
  const double at16 = fine.objective().evaluate(x, g16);
  EXPECT_NE(refined, unrefined);
  EXPECT_NEAR(refined, at16, 1e-12 * std::abs(at16));
  EXPECT_LT((g4 - g16).norm(), 1e-10 * std::max(1.0, g16.norm()));
  // Reset: every bit as before.
  f.reset_refinement();
  VecX g(x.size());
  EXPECT_EQ(f.evaluate(x, g), unrefined);
  EXPECT_THROW(f.set_refinement(0, TrajectoryObjective::kMaxRefinement + 1),
               std::invalid_argument);
  EXPECT_THROW(f.set_refinement(coarse.model().layout.pieces, 1), std::invalid_argument);
}

TEST(Refinement, GradientWithMixedLevelsMatchesFiniteDifferences) {
  Planner planner(slot_at(4));
  TrajectoryObjective& f = planner.objective();
  const VecX x = testing::active_point(planner, 3);
  for (int i = 0; i < planner.model().layout.pieces; ++i) f.set_refinement(i, i % 4);
  testing::expect_gradient_matches_differences(f, x);
}

TEST(Refinement, PiecesWhereTheSamplesMissAViolationAreRefined) {
  Planner planner(slot_at(4));
  const ProblemModel& m = planner.model();
  const std::size_t terms = m.terms.size();
  const std::size_t pieces = static_cast<std::size_t>(m.layout.pieces);
  CheckReport check;
  for (const Term& t : m.terms) {
    TermReport r;
    r.allowed = 0.05 * std::max(t.penalty->limit(), 1.0);
    check.terms.push_back(r);
  }
  std::vector<double> dense(terms * pieces, -1.0), seen(terms * pieces, -1.0);
  dense[0 * pieces + 1] = 1.0;  // piece 1: violated, its samples show nothing
  seen[0 * pieces + 1] = 0.0;
  dense[0 * pieces + 2] = 1.0;  // piece 2: violated, its samples show most of it
  seen[0 * pieces + 2] = 0.8;
  std::vector<int> levels(pieces, 0);
  levels[3] = 3;                // piece 3: at the cap already
  dense[0 * pieces + 3] = 1.0;
  EXPECT_EQ(refine_pieces(m, check, dense, seen, 3, levels), 1);
  EXPECT_EQ(levels[1], 1);
  EXPECT_EQ(levels[2], 0) << "the weight, not the samples, is what a visible violation needs";
  EXPECT_EQ(levels[3], 3);
  EXPECT_EQ(refine_pieces(m, check, dense, seen, 0, levels), 0) << "max_level 0: off";
}

// The slot with the tilt-rotor preset (rolled by about 90 degrees through it), thrusts of at
// most 6 N, tilt rates of at most 4 rad/s, at 4 samples per piece.
ProblemSpec rolled_tilt_rotor(const std::string& map, int refinement) {
  ProblemSpec spec = slot_at(4);
  json doc = problem_to_json(spec);
  doc["vehicle"]["actuators"] = {
      {"preset", "tilt_rotor_hexarotor"}, {"f_max", 6.0}, {"tilt_rate_limit", 4.0}};
  doc["penalties"].push_back({{"type", "rotor_thrust"}, {"weight", 1000.0}});
  doc["penalties"].push_back({{"type", "tilt_rate"}, {"weight", 1000.0}});
  doc["settings"]["attitude_map"] = map;
  doc["settings"]["feasibility_refinement"] = refinement;
  return parse_problem(doc, "rolled", "");
}

TEST(Refinement, AViolationBetweenTheOptimisersSamplesFailsUnrefinedAndVerifiesRefined) {
  for (const std::string map : {"stereographic", "euler_zyx", "lie_algebra"}) {
    SCOPED_TRACE(map);
    Planner off(rolled_tilt_rotor(map, 0));
    const PlanResult r_off = off.plan();
    EXPECT_FALSE(r_off.feasibility.refined());
    // With the stereographic map the unrefined loop fails on tilt_rate (measured: its
    // samples miss a spike of about 50 rad/s); with the others it verifies unrefined too.
    if (map == "stereographic") {
      EXPECT_FALSE(r_off.usable()) << "the violation should lie between the samples";
      bool tilt_rate_fails = false;
      for (const TermReport& t : r_off.check.terms)
        tilt_rate_fails |= t.type == "tilt_rate" && !t.ok;
      EXPECT_TRUE(tilt_rate_fails);
    }

    const ProblemSpec spec = rolled_tilt_rotor(map, 3);
    Planner on(spec);
    const PlanResult r_on = on.plan();
    ASSERT_TRUE(r_on.usable()) << r_on.summary.message;
    if (r_off.usable()) continue;  // refined only where the samples missed something
    ASSERT_TRUE(r_on.feasibility.refined());
    int refined = 0;
    for (int k : r_on.feasibility.piece_samples) {
      EXPECT_TRUE(k == 4 || k == 8 || k == 16 || k == 32) << k;
      refined += k > 4;
    }
    EXPECT_GE(refined, 1);
    // The written file says which pieces, and the independent check agrees with "verified".
    const json traj = trajectory_to_json(r_on, on.model(), 0.01);
    ASSERT_TRUE(traj.contains("feasibility"));
    ASSERT_EQ(traj["feasibility"]["refined_pieces"].size(), static_cast<std::size_t>(refined));
    for (const json& p : traj["feasibility"]["refined_pieces"])
      EXPECT_GT(p["samples"].get<int>(), 4);
    const testing::IndependentReport ind = testing::independent_check(traj, spec);
    EXPECT_TRUE(ind.ok()) << ind.describe();
  }
}

TEST(Refinement, ASettingOutOfRangeIsRefusedByName) {
  json doc = problem_to_json(slot_problem());
  doc["settings"]["feasibility_refinement"] = 4;
  try {
    parse_problem(doc, "p.json", "");
    FAIL() << "accepted feasibility_refinement 4";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("settings.feasibility_refinement"), std::string::npos)
        << e.what();
  }
  ProblemSpec spec = slot_problem();
  spec.settings.feasibility_refinement = -1;
  EXPECT_THROW(Planner{spec}, InputError);
}

}  // namespace
}  // namespace omnitraj
