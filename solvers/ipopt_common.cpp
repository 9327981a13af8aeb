#include "solvers/ipopt_common.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <vector>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <fmt/format.h>

#include "solvers/tracked_objective.hpp"

namespace omnitraj {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Below nlp_lower_bound_inf (-1e19) and above nlp_upper_bound_inf: Ipopt drops the bound.
constexpr Number kNoBound = 2e19;

// The one lock for every Ipopt solve (see the header).
std::mutex& mumps_lock() {
  static std::mutex m;
  return m;
}

// min f(x) over R^n, with -inf <= c(x) <= 0 when the tracker has constraints; no bounds on
// x, no Hessian (limited-memory quasi-Newton).
class TrackedNlp final : public Ipopt::TNLP {
 public:
  TrackedNlp(TrackedObjective& tracked, const ConstrainedObjective* pattern, const VecX& x0)
      : tracked_(tracked), pattern_(pattern), x0_(x0), iterate_(x0) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = tracked_.dimension();
    m = tracked_.constraint_count();
    nnz_jac_g = tracked_.nonzeros();
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    std::fill(x_l, x_l + n, -kNoBound);
    std::fill(x_u, x_u + n, kNoBound);
    std::fill(g_l, g_l + m, -kNoBound);
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) std::copy(x0_.data(), x0_.data() + n, x);
    return true;
  }

  // false = evaluation error: Ipopt cuts the step back.
  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    obj_value = tracked_.evaluate(x, nullptr);
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const double f = tracked_.evaluate(x, grad_f);
    // Ipopt asks for the gradient at each new iterate (for its optimality error and the
    // quasi-Newton update) before it reports that iterate: remember which point that was.
    std::copy(x, x + n, iterate_.data());
    iterate_g_inf_ = tracked_.last_gradient_norm();
    return std::isfinite(f);
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return tracked_.constraints(x, g, nullptr);  // true at once without constraints
  }

  bool eval_jac_g(Index, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!pattern_) return true;  // no constraints
    if (!values) {  // the structure, once
      const auto& start = pattern_->jacobian_row_start();
      const auto& cols = pattern_->jacobian_columns();
      for (Index r = 0; r < m; ++r)
        for (int e = start[r]; e < start[r + 1]; ++e) {
          iRow[e] = r;
          jCol[e] = cols[e];
        }
      return true;
    }
    scratch_.resize(static_cast<size_t>(m));
    return tracked_.constraints(x, scratch_.data(), values);
  }

  // Never called with hessian_approximation = limited-memory.
  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*,
              Index*, Number*) override {
    return false;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number,
                             Number inf_du, Number, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    // The starting point is not an iteration, and restoration-phase iterates (after a failed
    // line search) belong to another problem: only the time limit applies to them.
    if (iter == 0 || mode == Ipopt::RestorationPhaseMode) {
      if (tracked_.time_up()) tracked_.request_stop(StopReason::time_limit);
      return !tracked_.should_stop();
    }
    // Penalty form: our tests on |grad f|_inf. Constrained: Ipopt's convergence, and the
    // callback sees Ipopt's dual infeasibility.
    if (tracked_.constrained())
      return tracked_.end_iteration(iterate_.data(), obj_value, inf_du,
                                    ConvergenceTests::backends);
    return tracked_.end_iteration(iterate_.data(), obj_value, iterate_g_inf_,
                                  ConvergenceTests::ours);
  }

 private:
  TrackedObjective& tracked_;
  const ConstrainedObjective* pattern_;  // the Jacobian's pattern; null without constraints
  const VecX& x0_;
  VecX iterate_;
  double iterate_g_inf_ = 0.0;
  std::vector<double> scratch_;
};

const char* name_of(Ipopt::ApplicationReturnStatus code) {
  switch (code) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown";
}

SolverStatus status_of_result(Ipopt::ApplicationReturnStatus code, bool constrained) {
  switch (code) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: return SolverStatus::converged;
    // Only the constrained form has a feasibility question for this to answer.
    case Ipopt::Feasible_Point_Found:
      return constrained ? SolverStatus::converged : SolverStatus::failed;
    case Ipopt::Maximum_Iterations_Exceeded: return SolverStatus::max_iterations;
    case Ipopt::Maximum_CpuTime_Exceeded: return SolverStatus::time_limit;
    case Ipopt::User_Requested_Stop: return SolverStatus::stopped;
    // Tiny steps or a failed line search (which starts the restoration phase): progress is
    // limited, the best iterate is what we have.
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Restoration_Failed: return SolverStatus::line_search_failed;
    case Ipopt::Invalid_Number_Detected: return SolverStatus::non_finite;
    default: return SolverStatus::failed;  // infeasible, diverging, errors
  }
}

// Sets every option; false with the name of the first one Ipopt refused.
bool set_options(Ipopt::OptionsList& list, const SolverOptions& options,
                 const TrackedObjective& tracked, std::string* refused) {
  const double tol = std::max(options.gradient_tolerance, 1e-300);  // Ipopt needs tol > 0
  bool ok = true;
  auto check = [&](bool set, const char* name) {
    if (!set && ok) {
      ok = false;
      *refused = name;
    }
  };
  check(list.SetIntegerValue("print_level", 0), "print_level");
  check(list.SetStringValue("sb", "yes"), "sb");  // no banner
  check(list.SetStringValue("hessian_approximation", "limited-memory"), "hessian_approximation");
  check(list.SetIntegerValue("limited_memory_max_history", options.memory),
        "limited_memory_max_history");
  check(list.SetIntegerValue("max_iter", options.max_iterations), "max_iter");
  if (std::isfinite(options.time_limit))
    check(list.SetNumericValue("max_cpu_time", options.time_limit), "max_cpu_time");
  check(list.SetNumericValue("tol", tol), "tol");
  if (tracked.constrained()) {
    check(list.SetNumericValue("constr_viol_tol", tracked.tolerance()), "constr_viol_tol");
    // The cost's scale (1e3..1e5 with gradients to 1e5) says nothing about the constraints':
    // Ipopt's gradient-based scaling brings both to O(100) at the start.
    check(list.SetStringValue("nlp_scaling_method", "gradient-based"), "nlp_scaling_method");
  } else {
    // Unscaled, so that tol means |grad f|_inf as in SolverOptions.
    check(list.SetStringValue("nlp_scaling_method", "none"), "nlp_scaling_method");
    check(list.SetNumericValue("dual_inf_tol", tol), "dual_inf_tol");
  }
  // No "acceptable level" shortcut: converged means our tolerances.
  check(list.SetIntegerValue("acceptable_iter", 0), "acceptable_iter");
  return ok;
}

// The solve once the lock is held and the tracker made.
SolverSummary run(const std::string& name, TrackedObjective& tracked,
                  const ConstrainedObjective* pattern, VecX& x, const SolverOptions& options) {
  SolverSummary summary;
  if (!prepare_run(name, tracked, x, options, summary)) return summary;

  // No console journal: Ipopt prints nothing at all.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
  std::string refused;
  Ipopt::ApplicationReturnStatus code = Ipopt::Invalid_Option;
  const bool options_ok = set_options(*app->Options(), options, tracked, &refused);
  if (options_ok) {
    std::istringstream no_option_file;  // never read ./ipopt.opt
    code = app->Initialize(no_option_file);
    if (code == Ipopt::Solve_Succeeded) {
      Ipopt::SmartPtr<Ipopt::TNLP> nlp = new TrackedNlp(tracked, pattern, x);
      code = app->OptimizeTNLP(nlp);
    }
  }
  tracked.finish(summary, x);  // rethrows an exception from the objective

  const StopReason reason = tracked.stop_reason();
  summary.status = reason != StopReason::none ? status_of(reason)
                                              : status_of_result(code, tracked.constrained());
  summary.raw_code = static_cast<int>(code);
  summary.message = fmt::format("{}: Ipopt {} ({})", name, name_of(code), static_cast<int>(code));
  if (tracked.constrained())
    summary.message += fmt::format(", {} constraints", tracked.constraint_count());
  if (reason != StopReason::none) summary.message += std::string(": ") + describe(reason);
  if (!options_ok) summary.message += ": option '" + refused + "' refused";
  tracked.vet_convergence(summary);
  tracked.vet_feasibility(summary);  // nothing to say without constraints
  return summary;
}

}  // namespace

SolverSummary solve_with_ipopt(const std::string& name, Objective& f, VecX& x,
                               const SolverOptions& options) {
  const std::lock_guard<std::mutex> one_at_a_time(mumps_lock());
  TrackedObjective tracked(f, options);
  return run(name, tracked, nullptr, x, options);
}

SolverSummary solve_with_ipopt(const std::string& name, ConstrainedObjective& f, VecX& x,
                               const SolverOptions& options) {
  const std::lock_guard<std::mutex> one_at_a_time(mumps_lock());
  TrackedObjective tracked(f, options);
  return run(name, tracked, &f, x, options);
}

}  // namespace omnitraj
