// Planner: from a ProblemSpec to a verified trajectory. Construction validates the problem
// (InputError on bad input) and builds the model, the decision-vector layout and the initial
// guess; plan() runs the chosen solver and reports on dense samples. It loads nothing: the
// plugins a problem lists are loaded by the caller (load_plugins) before the Planner is made.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "planner/feasibility.hpp"
#include "problem/certificate.hpp"
#include "problem/plan_check.hpp"
#include "problem/problem_model.hpp"
#include "problem/trajectory.hpp"
#include "problem/trajectory_objective.hpp"
#include "solvers/solver.hpp"

namespace omnitraj {

struct ReplanOptions;  // planner/replan.hpp
struct ReplanResult;

struct PlanResult {
  SolverSummary summary;
  std::string solver;
  std::string attitude_map;
  CostParts cost;          // at the returned trajectory
  Trajectory trajectory;
  CheckReport check;       // dense samples, settings' tolerances
  // The feasibility loop's rounds (empty when it is off). With more than one round, summary
  // is the returned round's status and message with iterations, evaluations and time_ms
  // summed over all rounds.
  FeasibilityReport feasibility;
  // The certificate between samples (problem/certificate.hpp): computed by plan() for a
  // verified result (Planner::certify_plans), else certificate.computed is false.
  Certificate certificate;
  bool certified() const { return usable() && certificate.certified; }
  // True when the solver returned a point and the dense check accepts it (exit status 0).
  bool usable() const { return summary.usable() && check.ok; }
};

class Planner {
 public:
  explicit Planner(ProblemSpec spec);

  const ProblemModel& model() const { return *model_; }
  const VecX& initial_guess() const { return x0_; }
  TrajectoryObjective& objective() { return *objective_; }

  // Runs settings.solver from the initial guess on the form it takes: the penalty objective,
  // or the hard-constrained form (problem/constraint_problem.hpp) for a solver that takes
  // constraints. Both are judged alike (cost parts of the penalty objective at the returned
  // point, trajectory, dense check); result.solver names the solver that ran. `on_iteration`
  // (optional) sees every iteration and may stop the run by returning false.
  // On the penalty form, when the dense check fails, the feasibility loop re-solves with
  // raised weights where it fails (settings.feasibility_*; planner/feasibility.hpp) and
  // returns the round closest to passing; a stop by `on_iteration` ends the loop too.
  PlanResult plan(std::function<bool(const IterationInfo&)> on_iteration = {});
  // The same with a solver the caller made.
  PlanResult plan_with(Solver& solver, std::function<bool(const IterationInfo&)> on_iteration = {});

  // The trajectory a decision vector stands for.
  Trajectory trajectory_of(const VecX& x);

  // The settings' iteration and time limits, tolerances and memory as solver options.
  SolverOptions solver_options() const;
  // The result of a run that ended at x: the penalty cost parts there, the trajectory and its
  // dense check (so that every solver and form is judged alike).
  // `solver` is the name the result reports.
  // `piece_worst` as for check_trajectory.
  PlanResult result_at(const VecX& x, SolverSummary summary, std::string solver,
                       std::vector<double>* piece_worst = nullptr);

  // Terms by name (TermSpec::name: by default their type). A new weight or switch holds from
  // the next plan() on; the initial guess stays the one made at construction.
  // std::out_of_range, listing the names, for a name the problem does not have.
  const Term& term(const std::string& name) const;
  const std::vector<Term>& terms() const { return model_->terms; }
  void set_weight(const std::string& name, double weight);  // > 0
  void set_enabled(const std::string& name, bool on);

  // Sample spacing of the dense check.
  double check_dt = 0.01;
  // Whether plan() certifies a verified result between samples (PlanResult::certificate).
  bool certify_plans = true;
  // The certificate of a result (whatever its verdict), on the model's corridor and terms.
  Certificate certificate_of(const PlanResult& result) const;

  // A new plan for `next` that starts on `previous` at options.t0, warm-started from its
  // remainder, within a wall-time budget: replan() in planner/replan.hpp (include it to call).
  static ReplanResult replan(const Trajectory& previous, ProblemSpec next,
                             const ReplanOptions& options);

 private:
  // plan_with without the certificate.
  PlanResult solve(Solver& solver, std::function<bool(const IterationInfo&)> on_iteration);
  // The penalty form with the feasibility loop; x starts at the initial guess.
  PlanResult solve_penalty_form(Solver& solver, SolverOptions options, VecX& x);
  std::size_t index_of(const std::string& name) const;

  std::unique_ptr<ProblemModel> model_;
  std::unique_ptr<TrajectoryObjective> objective_;
  VecX x0_;
};

// Sets spec.settings.solver / attitude_map to `solver` / `attitude_map` where these are not
// empty, after checking that they are registered: InputError("", solver_field or map_field,
// "unknown solver 'x' (known: ...)"). The command line's --solver and --attitude-map, the
// Python module's plan(solver=, attitude_map=).
void override_solver_and_map(ProblemSpec& spec, const std::string& solver,
                             const std::string& attitude_map, const std::string& solver_field,
                             const std::string& map_field);

}  // namespace omnitraj
