#include "planner/planner.hpp"

#include <chrono>

#include <fmt/format.h>

#include "plugins/builtins.hpp"
#include "core/error.hpp"
#include "problem/constraint_problem.hpp"
#include "problem/initial_guess.hpp"
#include "plugins/plugin_loader.hpp"

namespace omnitraj {
namespace {

// The limit of the first enabled term of `type` (for the initial durations), else fallback.
double limit_of(const ProblemModel& m, const char* type, double fallback) {
  for (const Term& t : m.terms)
    if (t.enabled && t.type == type && t.penalty->limit() > 0.0) return t.penalty->limit();
  return fallback;
}

SolverOptions options_from(const Settings& S) {
  SolverOptions o;
  o.max_iterations = S.max_iterations;
  o.time_limit = S.time_limit;
  o.gradient_tolerance = S.gradient_tolerance;
  o.function_tolerance = S.function_tolerance;
  o.memory = S.memory;
  return o;
}

}  // namespace

Planner::Planner(ProblemSpec spec) : model_(std::make_unique<ProblemModel>()) {
  register_builtins();
  ProblemModel& m = *model_;
  m.spec = std::move(spec);
  const std::string& file = m.spec.source;
  load_plugins(m.spec.plugins, file, "plugins");  // no-op for files already loaded
  if (m.spec.penalties.empty()) m.spec.penalties = default_penalties();

  try {
    m.attitude = attitude_maps().create(m.spec.settings.attitude_map);
  } catch (const UnknownNameError& e) {
    throw InputError(file, "settings.attitude_map", e.what());
  }
  if (!solvers().contains(m.spec.settings.solver))
    throw InputError(file, "settings.solver",
                     fmt::format("unknown solver '{}' (known: {})", m.spec.settings.solver,
                                 solvers().known()));

  m.corridor = build_corridor(m.spec);
  const PenaltyContext context{m.spec.vehicle, m.spec.gravity, m.corridor.given,
                               m.corridor.shrunk, m.corridor.margin};
  for (const TermSpec& ts : m.spec.penalties) {
    Term term;
    term.type = ts.type;
    term.weight = ts.weight;
    term.enabled = ts.enabled;
    try {
      term.penalty = penalties().create(ts.type, Params(ts.params, file, ts.field), context);
    } catch (const UnknownNameError& e) {
      throw InputError(file, ts.field + ".type", e.what());
    }
    if (term.enabled) m.needs |= term.penalty->needs();
    m.terms.push_back(std::move(term));
  }
  if (m.needs & kNeedAngularAcceleration) m.needs |= kNeedAngularVelocity;
  if (m.needs & kNeedAngularVelocity) m.needs |= kNeedAttitude;

  x0_ = build_layout_and_initial_guess(m, limit_of(m, "velocity", 1.0),
                                       limit_of(m, "angular_velocity", 1.0));
  objective_ = std::make_unique<TrajectoryObjective>(m);
}

Trajectory Planner::trajectory_of(const VecX& x) {
  const Minco& minco = objective_->trajectory_of(x);
  return Trajectory(minco.order(), minco.coefficients(), minco.durations(),
                    model_->layout.piece_polytope, model_->attitude, model_->spec.vehicle,
                    model_->spec.gravity);
}

SolverOptions Planner::solver_options() const { return options_from(model_->spec.settings); }

PlanResult Planner::result_at(const VecX& x, SolverSummary summary, std::string solver) {
  PlanResult result;
  result.summary = std::move(summary);
  result.solver = std::move(solver);
  result.attitude_map = model_->attitude->name();
  VecX g(x.size());
  objective_->evaluate(x, g);
  result.cost = objective_->parts();
  result.trajectory = trajectory_of(x);
  result.check = check_trajectory(*model_, result.trajectory, check_dt);
  return result;
}

PlanResult Planner::plan(std::function<bool(const IterationInfo&)> on_iteration) {
  std::unique_ptr<Solver> solver = solvers().create(model_->spec.settings.solver);
  return plan_with(*solver, std::move(on_iteration));
}

PlanResult Planner::plan_with(Solver& solver,
                              std::function<bool(const IterationInfo&)> on_iteration) {
  SolverOptions options = solver_options();
  options.callback = std::move(on_iteration);
  VecX x = x0_;
  if (!solver.takes_constraints()) {
    SolverSummary summary = solver.solve(*objective_, x, options);
    return result_at(x, std::move(summary), solver.name());
  }
  ConstraintProblem problem(*model_);
  SolverSummary summary = solver.solve_constrained(problem, x, options);
  // Say which enabled terms this form left out (they have no residuals); the dense check
  // still judges them.
  const std::vector<std::string> absent = problem.absent_terms();
  if (!absent.empty()) {
    std::string names;
    for (const std::string& a : absent) names += (names.empty() ? "" : ", ") + a;
    summary.message += "; left out, no residuals: " + names;
  }
  return result_at(x, std::move(summary), solver.name());
}

}  // namespace omnitraj
