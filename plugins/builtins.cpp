#include "plugins/builtins.hpp"

#include <mutex>

#include "attitude/attitude_map.hpp"
#include "penalties/penalty.hpp"
#include "solvers/external_solvers.hpp"
#include "solvers/solver.hpp"

namespace omnitraj {

void register_builtins() {
  static std::once_flag once;
  std::call_once(once, [] {
    register_builtin_attitude_maps(attitude_maps());
    register_builtin_penalties(penalties());
    register_builtin_solvers(solvers());
    register_external_solvers(solvers());
  });
}

}  // namespace omnitraj
