#include "solvers/external_solvers.hpp"

#include "solvers/ceres_backend.hpp"
#include "solvers/ipopt_backend.hpp"
#include "solvers/ipopt_constrained.hpp"
#include "solvers/nlopt_backend.hpp"
#include "solvers/nlopt_constrained.hpp"

namespace omnitraj {

namespace {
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
}  // namespace

void register_external_solvers(SolverRegistry& registry) {
  add_nlopt(registry, "nlopt_lbfgs", NloptAlgorithm::lbfgs,
            "NLopt's low-storage BFGS (NLOPT_LD_LBFGS)");
  add_nlopt(registry, "nlopt_tnewton", NloptAlgorithm::tnewton,
            "NLopt's preconditioned truncated Newton with restarts "
            "(NLOPT_LD_TNEWTON_PRECOND_RESTART)");
  add_nlopt(registry, "nlopt_mma", NloptAlgorithm::mma,
            "NLopt's method of moving asymptotes (NLOPT_LD_MMA)");
  registry.add(
      "ipopt", [] { return std::unique_ptr<Solver>(new IpoptSolver()); },
      "Ipopt interior point with a limited-memory quasi-Newton Hessian");
  registry.add(
      "ceres_lbfgs", [] { return std::unique_ptr<Solver>(new CeresLbfgsSolver()); },
      "Ceres GradientProblemSolver, L-BFGS with a Wolfe line search");
  // On the hard-constrained form (problem/constraint_problem.hpp).
  registry.add(
      "ipopt_constrained",
      [] { return std::unique_ptr<Solver>(new IpoptConstrainedSolver()); },
      "Ipopt with the sampled limits and corridor as inequality constraints (Jacobian in compressed rows)");
  registry.add(
      "nlopt_slsqp_constrained", [] { return std::unique_ptr<Solver>(new NloptSlsqpSolver()); },
      "NLopt's SLSQP with the sampled limits and corridor as inequality constraints");
}

}  // namespace omnitraj
