// The parts of the solver interface shared by every backend: status names, option checks,
// the one-line report and the process-wide registry.
#include "solvers/solver.hpp"

#include <cmath>

#include <fmt/format.h>

#include "solvers/external_solvers.hpp"
#include "solvers/lbfgs.hpp"

namespace omnitraj {

const char* to_string(SolverStatus status) {
  switch (status) {
    case SolverStatus::converged: return "converged";
    case SolverStatus::max_iterations: return "max_iterations";
    case SolverStatus::time_limit: return "time_limit";
    case SolverStatus::line_search_failed: return "line_search_failed";
    case SolverStatus::stopped: return "stopped";
    case SolverStatus::non_finite: return "non_finite";
    case SolverStatus::failed: return "failed";
  }
  return "failed";
}

bool SolverOptions::IsValid(std::string* why) const {
  // Every problem is reported, not just the first, so one run shows all that must be fixed.
  // Comparisons are written so that NaN fails them.
  std::string problems;
  auto bad = [&problems](const std::string& text) {
    problems += (problems.empty() ? "" : "; ") + text;
  };
  if (max_iterations < 0)
    bad(fmt::format("max_iterations must be >= 0 (got {})", max_iterations));
  if (!(time_limit > 0.0))
    bad(fmt::format("time_limit must be > 0 s, or infinity for none (got {})", time_limit));
  if (!(gradient_tolerance >= 0.0) || std::isinf(gradient_tolerance))
    bad(fmt::format("gradient_tolerance must be finite and >= 0 (got {})", gradient_tolerance));
  if (!(function_tolerance >= 0.0) || std::isinf(function_tolerance))
    bad(fmt::format("function_tolerance must be finite and >= 0 (got {})", function_tolerance));
  if (past < 0) bad(fmt::format("past must be >= 0, 0 disables the test (got {})", past));
  if (memory < 1) bad(fmt::format("memory must be >= 1 (got {})", memory));
  if (!(wolfe_c1 > 0.0 && wolfe_c1 < 1.0))
    bad(fmt::format("wolfe_c1 must lie in (0, 1) (got {})", wolfe_c1));
  if (!(wolfe_c2 > 0.0 && wolfe_c2 < 1.0))
    bad(fmt::format("wolfe_c2 must lie in (0, 1) (got {})", wolfe_c2));
  else if (wolfe_c1 > 0.0 && wolfe_c1 < 1.0 && !(wolfe_c1 < wolfe_c2))
    bad(fmt::format("wolfe_c1 must be < wolfe_c2 (got c1 = {}, c2 = {})", wolfe_c1, wolfe_c2));
  if (max_line_search < 1)
    bad(fmt::format("max_line_search must be >= 1 (got {})", max_line_search));
  if (why) *why = problems;
  return problems.empty();
}

std::string SolverSummary::BriefReport() const {
  std::string report = fmt::format(
      "{}: {} iterations, {} evaluations, {:.3f} ms, cost {:.6e} -> {:.6e}", to_string(status),
      iterations, evaluations, time_ms, initial_cost, final_cost);
  if (!message.empty()) report += " (" + message + ")";
  return report;
}

SolverSummary ConstrainedSolver::solve(Objective& f, VecX& x, const SolverOptions& options) {
  // The one place that asks what f is, so that a Solver& caller gets the documented behaviour.
  if (auto* constrained = dynamic_cast<ConstrainedObjective*>(&f))
    return solve_constrained(*constrained, x, options);
  return solve_without_constraints(f, x, options);
}

SolverRegistry& solvers() {
  // Filled with the built-ins on first use, so no caller can meet an empty registry.
  static SolverRegistry registry("solver");
  static const bool filled = (register_builtin_solvers(registry),
                              register_external_solvers(registry), true);
  (void)filled;
  return registry;
}

void register_builtin_solvers(SolverRegistry& registry) {
  registry.add(
      "lbfgs", [] { return std::unique_ptr<Solver>(new LbfgsSolver()); },
      "limited-memory BFGS with a strong-Wolfe line search (built in)");
}

}  // namespace omnitraj
