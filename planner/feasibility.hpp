// The feasibility loop's bookkeeping (docs/method.md, "The feasibility loop"). When a solve
// ends and the dense check fails, Planner raises the weight multiplier of every (term, piece)
// the check finds violated and re-solves from where it stopped, until the check passes or the
// budget (settings.feasibility_rounds, feasibility_time) is spent. This file holds the update
// rule and the report; the loop itself is Planner::plan_with.
#pragma once

#include <string>
#include <vector>

#include "problem/plan_check.hpp"
#include "problem/problem_model.hpp"

namespace omnitraj {

struct FeasibilityRound {
  std::vector<double> violation;  // per term: the dense check's worst, physical units
  double body_outside = 0.0;      // m, the check's body-in-corridor measure
  double time_ms = 0.0;           // solve and check of this round
  int iterations = 0;
  int raised = 0;                 // (term, piece) pairs whose weight this round raised
  int refined = 0;                // pieces whose samples this round doubled
  bool verified = false;
  bool certified = false;         // verified and certified between samples
};

struct FeasibilityReport {
  // Empty when the loop is off (feasibility_rounds = 0) or the form takes constraints; else
  // one entry per solve, the first solve included.
  std::vector<FeasibilityRound> rounds;
  std::vector<double> max_multiplier;  // per term: the largest over its pieces, at the end
  // Per piece: the optimiser's samples per piece (its kappa) at the end; all
  // settings.samples_per_piece unless the loop refined a piece.
  std::vector<int> piece_samples;
  bool refined() const;  // some piece ended with more samples than samples_per_piece
  int returned_round = 0;              // index into rounds of the trajectory returned
  bool exhausted = false;  // the budget ran out and the check still fails
  bool stopped = false;    // the iteration callback stopped it (Ctrl-C)
  // The returned round is verified, but the certificate found a violation between the
  // check's samples that the rounds left did not remove.
  bool refuted = false;
  std::string budget;      // which budget ran out: "rounds", "time" or "" (none)
};

// Largest multiplier the loop sets: beyond it the objective is ill-conditioned for L-BFGS
// and a further raise is not worth its round.
inline constexpr double kMaxFeasibilityMultiplier = 1e8;

// The update of one round. `piece_worst` is check_trajectory's per-(term, piece) worst
// violation and `check` its report; `multipliers` (terms x pieces, row-major) is raised in
// place: by `growth` where the violation exceeds the term's tolerance, by sqrt(growth) where
// it exceeds half of it (a neighbour of the limit that the raise elsewhere may push over).
// Disabled terms keep theirs. Returns the number of pairs raised by the full `growth`.
int raise_multipliers(const ProblemModel& model, const CheckReport& check,
                      const std::vector<double>& piece_worst, double growth,
                      std::vector<double>& multipliers);

// The refinement of one round: piece i's level rises by one (up to max_level) where an
// enabled term's dense worst violation on it (piece_worst) exceeds the term's tolerance while
// the optimiser's samples of the piece (sampled_worst, the same layout,
// plan_check.hpp's optimiser_sample_worst) show less than half of it: there the objective
// cannot see what the check finds, and a larger weight would multiply almost nothing.
// Returns the number of pieces raised.
int refine_pieces(const ProblemModel& model, const CheckReport& check,
                  const std::vector<double>& piece_worst,
                  const std::vector<double>& sampled_worst, int max_level,
                  std::vector<int>& levels);

// How far a check is from passing: the largest ratio of an enabled term's violation to its
// tolerance, or of body_outside to the corridor tolerance (<= 1 when it passes). The loop
// returns the round where this is smallest.
double check_badness(const CheckReport& check, double corridor_tolerance);

}  // namespace omnitraj
