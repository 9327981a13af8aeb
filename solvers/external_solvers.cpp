#include "solvers/external_solvers.hpp"

#include <initializer_list>

#include "core/build_config.hpp"
#if OMNITRAJ_WITH_CERES
#include "solvers/ceres_backend.hpp"
#endif
#if OMNITRAJ_WITH_IPOPT
#include "solvers/ipopt_backend.hpp"
#include "solvers/ipopt_constrained.hpp"
#endif
#if OMNITRAJ_WITH_NLOPT
#include "solvers/nlopt_backend.hpp"
#include "solvers/nlopt_constrained.hpp"
#endif

namespace omnitraj {

namespace {

// A backend of a library this build does not have: its name stays unregistered, and asking
// for it says what it takes. (Unused when every library is built in.)
[[maybe_unused]] void leave_out(SolverRegistry& registry, const build::OptionalLibrary& library,
                                std::initializer_list<const char*> names) {
  for (const char* name : names) registry.add_left_out(name, library.what_it_takes);
}

#if OMNITRAJ_WITH_NLOPT
void add_nlopt(SolverRegistry& registry, const char* name, NloptAlgorithm algorithm,
               const char* description) {
  const std::string solver_name = name;
  registry.add(
      solver_name,
      [solver_name, algorithm] {
        return std::unique_ptr<Solver>(new NloptSolver(solver_name, algorithm));
      },
      description);
}
#endif

}  // namespace

void register_external_solvers(SolverRegistry& registry) {
#if OMNITRAJ_WITH_NLOPT
  add_nlopt(registry, "nlopt_lbfgs", NloptAlgorithm::lbfgs,
            "NLopt's low-storage BFGS (NLOPT_LD_LBFGS)");
  add_nlopt(registry, "nlopt_tnewton", NloptAlgorithm::tnewton,
            "NLopt's preconditioned truncated Newton with restarts "
            "(NLOPT_LD_TNEWTON_PRECOND_RESTART)");
  add_nlopt(registry, "nlopt_mma", NloptAlgorithm::mma,
            "NLopt's method of moving asymptotes (NLOPT_LD_MMA)");
  // On the hard-constrained form (problem/constraint_problem.hpp).
  registry.add(
      "nlopt_slsqp_constrained", [] { return std::unique_ptr<Solver>(new NloptSlsqpSolver()); },
      "NLopt's SLSQP with the sampled limits and corridor as inequality constraints");
#else
  leave_out(registry, build::kNlopt,
            {"nlopt_lbfgs", "nlopt_tnewton", "nlopt_mma", "nlopt_slsqp_constrained"});
#endif
#if OMNITRAJ_WITH_IPOPT
  registry.add(
      "ipopt", [] { return std::unique_ptr<Solver>(new IpoptSolver()); },
      "Ipopt interior point with a limited-memory quasi-Newton Hessian");
  registry.add(
      "ipopt_constrained",
      [] { return std::unique_ptr<Solver>(new IpoptConstrainedSolver()); },
      "Ipopt with the sampled limits and corridor as inequality constraints (Jacobian in compressed rows)");
#else
  leave_out(registry, build::kIpopt, {"ipopt", "ipopt_constrained"});
#endif
#if OMNITRAJ_WITH_CERES
  registry.add(
      "ceres_lbfgs", [] { return std::unique_ptr<Solver>(new CeresLbfgsSolver()); },
      "Ceres GradientProblemSolver, L-BFGS with a Wolfe line search");
#else
  leave_out(registry, build::kCeres, {"ceres_lbfgs"});
#endif
}

}  // namespace omnitraj
