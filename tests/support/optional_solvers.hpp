// Tests of a solver from an optional library (NLopt, Ipopt, Ceres; OMNITRAJ_WITH_NLOPT, _IPOPT,
// _CERES) skip, saying why, in a build that leaves it out:
//   OMNITRAJ_SKIP_WITHOUT_SOLVERS("ipopt_constrained", "nlopt_slsqp_constrained");
#pragma once

#include <initializer_list>
#include <string>

#include "solvers/solver.hpp"

namespace omnitraj::testing {

// Why the first of `names` that is not registered is missing ("solver 'x' is not built in:
// ..."), or "" when every one is registered.
inline std::string missing_solver(std::initializer_list<std::string> names) {
  for (const std::string& name : names)
    if (!solvers().contains(name)) return solvers().unknown(name);
  return "";
}

}  // namespace omnitraj::testing

#define OMNITRAJ_SKIP_WITHOUT_SOLVERS(...)                                               \
  do {                                                                                   \
    const std::string omnitraj_missing_ = ::omnitraj::testing::missing_solver({__VA_ARGS__}); \
    if (!omnitraj_missing_.empty()) GTEST_SKIP() << omnitraj_missing_;                   \
  } while (0)
