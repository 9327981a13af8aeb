#include "planner/planner.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "plugins/builtins.hpp"
#include "core/error.hpp"
#include "problem/constraint_problem.hpp"
#include "problem/initial_guess.hpp"

namespace omnitraj {
namespace {

// The limit of the first enabled term of `type` (for the initial durations), else fallback.
double limit_of(const ProblemModel& m, const char* type, double fallback) {
  for (const Term& t : m.terms)
    if (t.enabled && t.type == type && t.penalty->limit() > 0.0) return t.penalty->limit();
  return fallback;
}

// The union of the enabled terms' StateNeeds, closed under "implies".
unsigned needs_of(const std::vector<Term>& terms) {
  unsigned needs = 0;
  for (const Term& t : terms)
    if (t.enabled) needs |= t.penalty->needs();
  if (needs & kNeedAngularAcceleration) needs |= kNeedAngularVelocity;
  if (needs & kNeedAngularVelocity) needs |= kNeedAttitude;
  return needs;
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
  // A name a plugin would register is unknown until the caller loads the plugins.
  const std::string plugin_hint =
      m.spec.plugins.empty() ? ""
                             : "; the problem lists plugins: load them first (load_plugins, "
                               "plugins/plugin_loader.hpp; the command line does)";

  try {
    m.attitude = attitude_maps().create(m.spec.settings.attitude_map);
  } catch (const UnknownNameError& e) {
    throw InputError(file, "settings.attitude_map", e.what() + plugin_hint);
  }
  if (!solvers().contains(m.spec.settings.solver))
    throw InputError(file, "settings.solver",
                     fmt::format("unknown solver '{}' (known: {}){}", m.spec.settings.solver,
                                 solvers().known(), plugin_hint));

  m.corridor = build_corridor(m.spec);
  const PenaltyContext context{m.spec.vehicle, m.spec.gravity, m.corridor.given,
                               m.corridor.shrunk, m.corridor.margin};
  check_term_names(m.spec.penalties, file);
  const std::vector<std::string> names = term_names(m.spec.penalties);
  for (std::size_t k = 0; k < m.spec.penalties.size(); ++k) {
    const TermSpec& ts = m.spec.penalties[k];
    if (!(ts.weight > 0.0) || !std::isfinite(ts.weight))
      throw InputError(file, ts.field + ".weight",
                       fmt::format("must be a positive number (got {})", ts.weight));
    Term term;
    term.name = names[k];
    term.type = ts.type;
    term.weight = ts.weight;
    term.enabled = ts.enabled;
    if (ts.object) {
      term.penalty = ts.object;
    } else if (ts.maker) {
      term.penalty = ts.maker(context);
      if (!term.penalty) throw InputError(file, ts.field, "the term's maker returned no term");
    } else {
      try {
        term.penalty = penalties().create(ts.type, Params(ts.params, file, ts.field), context);
      } catch (const UnknownNameError& e) {
        throw InputError(file, ts.field + ".type", e.what() + plugin_hint);
      }
    }
    m.terms.push_back(std::move(term));
  }
  m.needs = needs_of(m.terms);

  x0_ = build_layout_and_initial_guess(m, limit_of(m, "velocity", 1.0),
                                       limit_of(m, "angular_velocity", 1.0));
  objective_ = std::make_unique<TrajectoryObjective>(m);
}

std::size_t Planner::index_of(const std::string& name) const {
  const std::vector<Term>& terms = model_->terms;
  for (std::size_t k = 0; k < terms.size(); ++k)
    if (terms[k].name == name) return k;
  std::string list;
  for (const Term& t : terms) list += (list.empty() ? "" : ", ") + t.name;
  throw std::out_of_range(fmt::format("no term named '{}' (terms: {})", name,
                                      list.empty() ? std::string("none") : list));
}

const Term& Planner::term(const std::string& name) const { return model_->terms[index_of(name)]; }

void Planner::set_weight(const std::string& name, double weight) {
  if (!(weight > 0.0) || !std::isfinite(weight))
    throw std::invalid_argument(fmt::format("set_weight('{}', {}): weights are positive", name,
                                            weight));
  const std::size_t k = index_of(name);
  // The model keeps its statement in step with the terms it evaluates.
  model_->terms[k].weight = weight;
  model_->spec.penalties[k].weight = weight;
}

void Planner::set_enabled(const std::string& name, bool on) {
  const std::size_t k = index_of(name);
  model_->terms[k].enabled = on;
  model_->spec.penalties[k].enabled = on;
  model_->needs = needs_of(model_->terms);
  // The objective sizes its work by what the enabled terms read.
  objective_ = std::make_unique<TrajectoryObjective>(*model_);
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
  ConstrainedSolver* constrained = solver.as_constrained();
  if (!constrained) {
    SolverSummary summary = solver.solve(*objective_, x, options);
    return result_at(x, std::move(summary), solver.name());
  }
  ConstraintProblem problem(*model_);
  SolverSummary summary = constrained->solve_constrained(problem, x, options);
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
