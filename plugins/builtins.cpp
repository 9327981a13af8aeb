#include "plugins/builtins.hpp"

#include "attitude/attitude_map.hpp"
#include "penalties/penalty.hpp"
#include "solvers/solver.hpp"

namespace omnitraj {

void register_builtins() {
  // Each registry fills itself with its built-ins on first use; touching them here makes the
  // order explicit for callers that list them before anything else uses them.
  (void)attitude_maps();
  (void)penalties();
  (void)solvers();
}

}  // namespace omnitraj
