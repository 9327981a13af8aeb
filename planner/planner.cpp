#include "planner/planner.hpp"

#include <algorithm>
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
  if (needs & kNeedAngularJerk) needs |= kNeedAngularAcceleration;
  if (needs & kNeedAngularAcceleration) needs |= kNeedAngularVelocity;
  if (needs & kNeedAngularVelocity) needs |= kNeedAttitude;
  return needs;
}

// check_badness beyond which a round starts again from the initial guess (5: e.g. the body
// 5 cm outside the corridor with its 1 cm tolerance).
constexpr double kRestartBadness = 5.0;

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
                     solvers().unknown(m.spec.settings.solver) + plugin_hint);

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
    term.params = ts.params;
    term.field = ts.field;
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
    // Checked for every term, enabled or not: set_enabled may switch it on later.
    if ((term.penalty->needs() & kNeedAngularJerk) && !m.attitude->has_angular_jerk())
      throw InputError(file, ts.field + ".type",
                       fmt::format("the term '{}' reads the angular jerk, which the attitude map "
                                   "'{}' does not give (has_angular_jerk() is false); use a "
                                   "built-in map (settings.attitude_map)",
                                   ts.type, m.attitude->name()));
    m.terms.push_back(std::move(term));
  }
  m.spec.penalties.clear();  // the statement's terms live in m.terms from here on
  m.needs = needs_of(m.terms);
  // Code-built problems skip the reader, and the reader's rules know no "> 1".
  const Settings& S = m.spec.settings;
  if (S.feasibility_rounds < 0)
    throw InputError(file, "settings.feasibility_rounds",
                     fmt::format("must be >= 0 (got {})", S.feasibility_rounds));
  if (!(S.feasibility_growth > 1.0) || !std::isfinite(S.feasibility_growth))
    throw InputError(file, "settings.feasibility_growth",
                     fmt::format("must be a number > 1 (got {})", S.feasibility_growth));
  if (!(S.feasibility_time > 0.0))
    throw InputError(file, "settings.feasibility_time",
                     fmt::format("must be > 0 s (got {})", S.feasibility_time));
  if (S.feasibility_refinement < 0 || S.feasibility_refinement > TrajectoryObjective::kMaxRefinement)
    throw InputError(file, "settings.feasibility_refinement",
                     fmt::format("must be an integer in [0, {}] (got {})",
                                 TrajectoryObjective::kMaxRefinement, S.feasibility_refinement));
  // The reader's range, for specs built in code (a negative count would mean every core).
  if (S.threads < 0 || S.threads > 1024)
    throw InputError(file, "settings.threads",
                     fmt::format("must be an integer in [0, 1024] (got {})", S.threads));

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
  model_->terms[index_of(name)].weight = weight;
}

void Planner::set_enabled(const std::string& name, bool on) {
  const std::size_t k = index_of(name);
  model_->terms[k].enabled = on;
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

SolverOptions Planner::solver_options() const { return SolverOptions(model_->spec.settings); }

PlanResult Planner::result_at(const VecX& x, SolverSummary summary, std::string solver,
                              std::vector<double>* piece_worst) {
  PlanResult result;
  result.summary = std::move(summary);
  result.solver = std::move(solver);
  result.attitude_map = model_->attitude->name();
  VecX g(x.size());
  objective_->evaluate(x, g);
  result.cost = objective_->parts();
  result.trajectory = trajectory_of(x);
  result.check = check_trajectory(*model_, result.trajectory, check_dt, piece_worst);
  return result;
}

PlanResult Planner::plan(std::function<bool(const IterationInfo&)> on_iteration) {
  std::unique_ptr<Solver> solver = solvers().create(model_->spec.settings.solver);
  return plan_with(*solver, std::move(on_iteration));
}

Certificate Planner::certificate_of(const PlanResult& result) const {
  return certify(*model_, result.trajectory);
}

PlanResult Planner::plan_with(Solver& solver,
                              std::function<bool(const IterationInfo&)> on_iteration) {
  PlanResult result = solve(solver, std::move(on_iteration));
  if (certify_plans && result.usable() && !result.certificate.computed)
    result.certificate = certificate_of(result);
  return result;
}

namespace {

// A verified round that the certificate refutes: the violation it found between the check's
// samples goes into the per-(term, piece) worst, so that the next round presses there. False
// when no enabled term measures what it violates (then a new round would change nothing).
bool add_refutation(const ProblemModel& model, const Certificate& c,
                    std::vector<double>& piece_worst) {
  if (c.refuted_at < 0.0 || c.refuted_piece < 0 || piece_worst.empty()) return false;
  const std::size_t terms = model.terms.size(), pieces = piece_worst.size() / terms;
  bool any = false;
  for (std::size_t k = 0; k < terms; ++k) {
    const Term& t = model.terms[k];
    const bool here = static_cast<int>(k) == c.refuted_term ||
                      (c.refuted_term < 0 && c.refuted_claim == "corridor" &&
                       t.penalty->measures_body_in_corridor());
    if (!t.enabled || !here) continue;
    double& w = piece_worst[k * pieces + static_cast<std::size_t>(c.refuted_piece)];
    w = std::max(w, c.refuted_violation);
    any = true;
  }
  return any;
}

}  // namespace

PlanResult Planner::solve(Solver& solver, std::function<bool(const IterationInfo&)> on_iteration) {
  SolverOptions options = solver_options();
  options.callback = std::move(on_iteration);
  VecX x = x0_;
  ConstrainedSolver* constrained = solver.as_constrained();
  if (!constrained) return solve_penalty_form(solver, options, x);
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

PlanResult Planner::solve_penalty_form(Solver& solver, SolverOptions options, VecX& x) {
  using Clock = std::chrono::steady_clock;
  const Settings& S = model_->spec.settings;
  const auto start = Clock::now();
  const auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  objective_->reset_multipliers();
  objective_->reset_refinement();
  if (S.feasibility_rounds == 0) {  // the loop off: one solve, as before it existed
    SolverSummary summary = solver.solve(*objective_, x, options);
    return result_at(x, std::move(summary), solver.name());
  }
  // A stop by the caller's callback ends the loop as well as the round.
  bool stopped = false;
  if (options.callback) {
    options.callback = [inner = std::move(options.callback), &stopped](const IterationInfo& i) {
      if (inner(i)) return true;
      stopped = true;
      return false;
    };
  }
  const std::size_t terms = model_->terms.size();
  const int pieces = model_->layout.pieces;
  std::vector<double> multipliers(terms * static_cast<std::size_t>(pieces), 1.0);
  // Per piece: its refinement level (TrajectoryObjective::set_refinement), at most the
  // settings' and the objective's cap.
  std::vector<int> levels(static_cast<std::size_t>(pieces), 0);
  const int max_level = std::min(S.feasibility_refinement, objective_->max_refinement());
  const auto kappas = [&] {
    std::vector<int> k(levels.size());
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = S.samples_per_piece << levels[i];
    return k;
  };
  std::vector<double> piece_worst, sampled_worst;
  FeasibilityReport report;
  PlanResult best;
  double best_badness = 0.0;
  int best_rank = 0;
  SolverSummary total;  // work summed over the rounds
  CheckReport last_check;
  double last_badness = 0.0;
  for (int round = 0;; ++round) {
    const auto round_start = Clock::now();
    int raised = 0, refined = 0;
    if (round > 0) {
      raised = raise_multipliers(*model_, last_check, piece_worst,
                                 S.feasibility_growth, multipliers);
      refined = refine_pieces(*model_, last_check, piece_worst, sampled_worst, max_level, levels);
      for (std::size_t k = 0; k < terms; ++k)
        for (int i = 0; i < pieces; ++i)
          objective_->set_multiplier(k, i, multipliers[k * pieces + i]);
      for (int i = 0; i < pieces; ++i)
        objective_->set_refinement(i, levels[static_cast<std::size_t>(i)]);
    }
    const VecX x_before = x;
    // Far from passing (the body never turned, say), the warm start holds the optimiser in
    // that basin: start again from the initial guess, under the raised weights.
    // (Measured on the suite: restarting every such round verifies more than restarting once.)
    if (round > 0 && last_badness > kRestartBadness) x = x0_;
    SolverSummary summary = solver.solve(*objective_, x, options);
    total.iterations += summary.iterations;
    total.evaluations += summary.evaluations;
    total.time_ms += summary.time_ms;
    if (round > 0 && !summary.usable()) x = x_before;  // keep the last usable point
    // Cost parts at unit multipliers and the stated samples: the objective as the problem
    // states it.
    objective_->reset_multipliers();
    objective_->reset_refinement();
    PlanResult r = result_at(x, summary, solver.name(), &piece_worst);
    // A verified round is certified too; one the certificate refutes (a violation between
    // the check's samples) is kept, but the loop goes on to press where it was found.
    bool refuted = false;
    if (certify_plans && r.usable()) {
      r.certificate = certificate_of(r);
      refuted = add_refutation(*model_, r.certificate, piece_worst);
    }
    const int rank = r.usable() ? (refuted ? 1 : 2) : 0;
    // What the optimiser's own samples see, for the next round's refinement: not needed
    // when this round ends the loop.
    if (rank < 2 && max_level > 0 && !piece_worst.empty())
      sampled_worst = optimiser_sample_worst(*model_, r.trajectory, kappas());
    last_check = r.check;
    last_badness = check_badness(r.check, S.check_corridor_tolerance);
    FeasibilityRound fr;
    for (const TermReport& t : r.check.terms) fr.violation.push_back(t.max_violation);
    fr.body_outside = r.check.body_outside;
    fr.iterations = summary.iterations;
    fr.raised = raised;
    fr.refined = refined;
    fr.verified = r.usable();
    fr.certified = r.certified();
    fr.time_ms = ms_since(round_start);
    report.rounds.push_back(fr);
    // Verified and not refuted, then verified, then the closest to passing.
    if (round == 0 || (r.summary.usable() &&
                       (rank > best_rank || (rank == best_rank && (rank == 1 || last_badness < best_badness))))) {
      best = std::move(r);
      best_badness = last_badness;
      best_rank = rank;
      report.returned_round = round;
    }
    if (stopped) {
      report.stopped = true;
      break;
    }
    // max_iterations bounds each solve and the loop's budget bounds the rounds, so a solve
    // that spent its iterations is re-solved like one that converged (measured on the suite:
    // such runs are near-feasible, 2 cm out). time_limit is the user's bound on solver time:
    // a solve it cut short ends the loop.
    const bool finished = summary.status == SolverStatus::converged ||
                          summary.status == SolverStatus::line_search_failed ||
                          summary.status == SolverStatus::max_iterations;
    if (best_rank == 2 || !finished || piece_worst.empty()) break;
    if (round >= S.feasibility_rounds) {
      report.budget = "rounds";
      break;
    }
    if (ms_since(start) >= 1e3 * S.feasibility_time) {
      report.budget = "time";
      break;
    }
  }
  report.exhausted = !report.budget.empty() && !best.usable();
  // Verified, and the rounds spent on a refutation did not remove it: say so.
  report.refuted = best.usable() && best_rank == 1;
  report.piece_samples = kappas();
  report.max_multiplier.assign(terms, 1.0);
  for (std::size_t k = 0; k < terms; ++k)
    for (int i = 0; i < pieces; ++i)
      report.max_multiplier[k] = std::max(report.max_multiplier[k], multipliers[k * pieces + i]);
  if (report.rounds.size() > 1) {
    best.summary.iterations = total.iterations;
    best.summary.evaluations = total.evaluations;
    best.summary.time_ms = total.time_ms;
    best.summary.message += fmt::format(
        "; feasibility loop: {} rounds, returned round {}{}{}", report.rounds.size(),
        report.returned_round + 1,
        report.refined() ? fmt::format(", {} pieces sampled more finely", [&] {
          int n = 0;
          for (int k : report.piece_samples) n += k != S.samples_per_piece;
          return n;
        }()) : std::string(),
        report.exhausted ? fmt::format(", budget ({}) exhausted", report.budget) : "");
  }
  best.feasibility = std::move(report);
  objective_->reset_multipliers();
  objective_->reset_refinement();
  return best;
}

void override_solver_and_map(ProblemSpec& spec, const std::string& solver,
                             const std::string& attitude_map, const std::string& solver_field,
                             const std::string& map_field) {
  if (!solver.empty() && !solvers().contains(solver))
    throw InputError("", solver_field, solvers().unknown(solver));
  if (!attitude_map.empty() && !attitude_maps().contains(attitude_map))
    throw InputError("", map_field, attitude_maps().unknown(attitude_map));
  if (!solver.empty()) spec.settings.solver = solver;
  if (!attitude_map.empty()) spec.settings.attitude_map = attitude_map;
}

}  // namespace omnitraj
