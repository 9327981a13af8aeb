#include "solvers/ipopt_constrained.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <fmt/format.h>

#include "solvers/ipopt_backend.hpp"
#include "solvers/tracked_constrained.hpp"

namespace omnitraj {

namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr Number kNoBound = 2e19;  // beyond nlp_{lower,upper}_bound_inf: no bound

// min f(x) s.t. -inf <= c(x) <= 0, no bounds on x, no Hessian.
class ConstrainedNlp final : public Ipopt::TNLP {
 public:
  ConstrainedNlp(ConstrainedTracker& tracked, const ConstrainedObjective& f, const VecX& x0)
      : tracked_(tracked), f_(f), x0_(x0), iterate_(x0) {}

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

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    obj_value = tracked_.cost(x, nullptr);
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const double f = tracked_.cost(x, grad_f);
    // Asked at every new iterate before it is reported: remember it for the callback.
    std::copy(x, x + n, iterate_.data());
    return std::isfinite(f);
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return tracked_.constraints(x, g, nullptr);
  }

  bool eval_jac_g(Index, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {  // the structure, once
      const auto& start = f_.jacobian_row_start();
      const auto& cols = f_.jacobian_columns();
      for (Index r = 0; r < m; ++r)
        for (int e = start[r]; e < start[r + 1]; ++e) {
          iRow[e] = r;
          jCol[e] = cols[e];
        }
      return true;
    }
    scratch_.resize(tracked_.constraint_count());
    return tracked_.constraints(x, scratch_.data(), values);
  }

  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*,
              Index*, Number*) override {
    return false;  // limited-memory Hessian: never called
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number,
                             Number inf_du, Number, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (iter == 0 || mode == Ipopt::RestorationPhaseMode) {
      if (tracked_.time_up()) tracked_.request_stop(StopReason::time_limit);
      return !tracked_.should_stop();
    }
    return tracked_.end_iteration(iterate_.data(), obj_value, inf_du);
  }

 private:
  ConstrainedTracker& tracked_;
  const ConstrainedObjective& f_;
  const VecX& x0_;
  VecX iterate_;
  std::vector<double> scratch_;
};

SolverStatus status_of_result(Ipopt::ApplicationReturnStatus code) {
  switch (code) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found: return SolverStatus::converged;
    case Ipopt::Maximum_Iterations_Exceeded: return SolverStatus::max_iterations;
    case Ipopt::Maximum_CpuTime_Exceeded: return SolverStatus::time_limit;
    case Ipopt::User_Requested_Stop: return SolverStatus::stopped;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Restoration_Failed: return SolverStatus::line_search_failed;
    case Ipopt::Invalid_Number_Detected: return SolverStatus::non_finite;
    default: return SolverStatus::failed;  // infeasible, diverging, errors
  }
}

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
    default: return "error";
  }
}

bool set_options(Ipopt::OptionsList& list, const SolverOptions& options, double constraint_tol,
                 std::string* refused) {
  bool ok = true;
  auto check = [&](bool set, const char* name) {
    if (!set && ok) {
      ok = false;
      *refused = name;
    }
  };
  check(list.SetIntegerValue("print_level", 0), "print_level");
  check(list.SetStringValue("sb", "yes"), "sb");
  check(list.SetStringValue("hessian_approximation", "limited-memory"), "hessian_approximation");
  check(list.SetIntegerValue("limited_memory_max_history", options.memory),
        "limited_memory_max_history");
  check(list.SetIntegerValue("max_iter", options.max_iterations), "max_iter");
  if (std::isfinite(options.time_limit))
    check(list.SetNumericValue("max_cpu_time", options.time_limit), "max_cpu_time");
  check(list.SetNumericValue("tol", std::max(options.gradient_tolerance, 1e-300)), "tol");
  check(list.SetNumericValue("constr_viol_tol", constraint_tol), "constr_viol_tol");
  // The cost's scale (1e3..1e5 with gradients to 1e5) says nothing about the constraints':
  // Ipopt's gradient-based scaling brings both to O(100) at the start.
  check(list.SetStringValue("nlp_scaling_method", "gradient-based"), "nlp_scaling_method");
  check(list.SetIntegerValue("acceptable_iter", 0), "acceptable_iter");
  return ok;
}

// One Ipopt solve at a time (MUMPS' sequential build is not thread-safe).
std::mutex& mumps_lock() {
  static std::mutex m;
  return m;
}

}  // namespace

SolverSummary IpoptConstrainedSolver::solve(Objective& f, VecX& x, const SolverOptions& options) {
  if (auto* constrained = dynamic_cast<ConstrainedObjective*>(&f))
    return solve_constrained(*constrained, x, options);
  SolverSummary summary = IpoptSolver().solve(f, x, options);
  summary.message = "ipopt_constrained (no constraints, as ipopt): " + summary.message;
  return summary;
}

SolverSummary IpoptConstrainedSolver::solve_constrained(ConstrainedObjective& f, VecX& x,
                                                        const SolverOptions& options) {
  const std::lock_guard<std::mutex> one_at_a_time(mumps_lock());
  SolverSummary summary;
  ConstrainedTracker tracked(f, options);
  if (!prepare_constrained_run(name(), tracked, x, options, summary)) return summary;

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
  std::string refused;
  Ipopt::ApplicationReturnStatus code = Ipopt::Invalid_Option;
  const bool options_ok =
      set_options(*app->Options(), options, f.constraint_tolerance(), &refused);
  if (options_ok) {
    std::istringstream no_option_file;
    code = app->Initialize(no_option_file);
    if (code == Ipopt::Solve_Succeeded) {
      Ipopt::SmartPtr<Ipopt::TNLP> nlp = new ConstrainedNlp(tracked, f, x);
      code = app->OptimizeTNLP(nlp);
    }
  }
  tracked.finish(summary, x);

  const StopReason reason = tracked.stop_reason();
  summary.status = reason != StopReason::none ? status_of(reason) : status_of_result(code);
  summary.raw_code = static_cast<int>(code);
  summary.message = fmt::format("ipopt_constrained: Ipopt {} ({}), {} constraints",
                                name_of(code), static_cast<int>(code), tracked.constraint_count());
  if (reason != StopReason::none) summary.message += std::string(": ") + describe(reason);
  if (!options_ok) summary.message += ": option '" + refused + "' refused";
  tracked.vet_progress(summary);
  tracked.vet_feasibility(summary);
  return summary;
}

}  // namespace omnitraj
