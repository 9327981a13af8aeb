// The one interface every optimisation backend implements, with one Options struct and one
// Summary for all of them (in the style of Ceres' GradientProblemSolver).
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/registry.hpp"
#include "core/types.hpp"

namespace omnitraj {

// A smooth function R^n -> R with its gradient.
class Objective {
 public:
  virtual ~Objective() = default;
  virtual int dimension() const = 0;
  // Returns f(x) and writes grad f(x) into g (already sized). May return a non-finite value
  // for x where the function is undefined; solvers treat that as a failed trial point.
  virtual double evaluate(const VecX& x, VecX& g) = 0;
};

// min f(x) subject to m inequality constraints c_k(x) <= 0, for the solvers that take
// constraints (ConstrainedSolver). The Jacobian dc/dx has a sparsity pattern that is
// fixed for a whole solve, in compressed-row form: row k's entries are at the columns
// jacobian_columns()[jacobian_row_start()[k] .. jacobian_row_start()[k + 1]).
class ConstrainedObjective : public Objective {
 public:
  virtual int constraint_count() const = 0;
  virtual const std::vector<int>& jacobian_row_start() const = 0;  // m + 1 entries
  virtual const std::vector<int>& jacobian_columns() const = 0;
  // Writes c(x) into c (already sized m) and, when jacobian is not null, the Jacobian's
  // entries in the pattern's order. False when c is undefined at x (a failed trial point).
  virtual bool constraints(const VecX& x, VecX& c, double* jacobian) = 0;
  // The largest max_k c_k(x) that counts as feasible, in the constraints' own units.
  virtual double constraint_tolerance() const { return 1e-6; }
};

enum class SolverStatus {
  converged,           // a tolerance was met
  max_iterations,
  time_limit,
  line_search_failed,  // no acceptable step; the best iterate is returned
  stopped,             // the iteration callback asked to stop
  non_finite,          // the objective returned NaN/inf at the start or kept doing so
  failed,              // anything else (bad options, backend error)
};

const char* to_string(SolverStatus status);

struct IterationInfo {
  int iteration = 0;
  int evaluations = 0;
  double cost = 0.0;
  double gradient_norm = 0.0;  // infinity norm
  double step = 0.0;
  double elapsed_s = 0.0;
};

// The stopping rules every backend honours. A problem's Settings hold them (as their base) and
// a planner hands them to the solver whole, so each has one home and one default: the
// planner's.
struct SolverLimits {
  int max_iterations = 2000;
  double time_limit = 10.0;  // s of solver time; infinity for none
  // Converged when |g|_inf <= gradient_tolerance * max(1, |x|_inf).
  double gradient_tolerance = 1e-6;
  // Converged when (f_{k-past} - f_k) <= function_tolerance * max(1, |f_k|).
  double function_tolerance = 1e-5;
  int memory = 16;  // L-BFGS history length
};

struct SolverOptions : SolverLimits {
  SolverOptions() = default;
  explicit SolverOptions(const SolverLimits& limits) : SolverLimits(limits) {}

  int past = 3;
  double wolfe_c1 = 1e-4;      // sufficient decrease
  double wolfe_c2 = 0.9;       // curvature
  int max_line_search = 40;    // trial steps per line search
  // Called after every iteration; return false to stop (status `stopped`).
  std::function<bool(const IterationInfo&)> callback;

  // Ceres-style validation: false with a message when an option is out of range.
  bool IsValid(std::string* why) const;
};

struct SolverSummary {
  SolverStatus status = SolverStatus::failed;
  std::string message;
  int iterations = 0;
  int evaluations = 0;
  double time_ms = 0.0;
  double initial_cost = std::numeric_limits<double>::quiet_NaN();
  double final_cost = std::numeric_limits<double>::quiet_NaN();
  int raw_code = 0;  // the backend's own result code

  bool usable() const {
    return status == SolverStatus::converged || status == SolverStatus::max_iterations ||
           status == SolverStatus::time_limit || status == SolverStatus::stopped ||
           status == SolverStatus::line_search_failed;
  }
  std::string BriefReport() const;
};

class ConstrainedSolver;

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  // Minimises f from x (in/out). On return x holds the best iterate seen, whatever the status.
  virtual SolverSummary solve(Objective& f, VecX& x, const SolverOptions& options) = 0;

  // This solver's constrained interface, or null when it takes only the penalty form. A caller
  // that has the hard-constrained form of a problem (problem/constraint_problem.hpp) hands it
  // to a non-null result's solve_constrained; no flag to test, no dynamic_cast.
  virtual ConstrainedSolver* as_constrained() { return nullptr; }
  virtual const ConstrainedSolver* as_constrained() const { return nullptr; }
};

// A solver that takes the hard-constrained form (min f s.t. c(x) <= 0).
//
// Handed an Objective through solve() (as the conformance tests and any Solver& caller do):
// when f is in fact a ConstrainedObjective it is solved with its constraints, exactly as
// solve_constrained would; otherwise f is minimised without constraints, as each backend's
// header says (ipopt_constrained runs the `ipopt` backend, nlopt_slsqp_constrained runs SLSQP
// with no constraint). Either way the usual contract of solve holds (best iterate in x).
class ConstrainedSolver : public Solver {
 public:
  SolverSummary solve(Objective& f, VecX& x, const SolverOptions& options) final;
  // Minimises f subject to its constraints; x (in/out) holds the best iterate on return,
  // feasible ones first (a feasible point beats an infeasible one, then the lower cost wins,
  // among infeasible ones the smaller violation).
  virtual SolverSummary solve_constrained(ConstrainedObjective& f, VecX& x,
                                          const SolverOptions& options) = 0;

  ConstrainedSolver* as_constrained() final { return this; }
  const ConstrainedSolver* as_constrained() const final { return this; }

 protected:
  // solve() on an objective without constraints.
  virtual SolverSummary solve_without_constraints(Objective& f, VecX& x,
                                                  const SolverOptions& options) = 0;
};

using SolverRegistry = Registry<Solver>;

// The process-wide registry, holding every built-in backend from its first use on.
SolverRegistry& solvers();

// For a registry of one's own: register_builtin_solvers adds lbfgs, register_external_solvers
// (solvers/external_solvers.hpp) the NLopt, Ipopt and Ceres backends.
void register_builtin_solvers(SolverRegistry& registry);

}  // namespace omnitraj
