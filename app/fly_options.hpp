// The options of a receding-horizon flight (fly/receding_horizon.hpp), shared by `omnitraj
// fly` and `omnitraj bench fly`.
#pragma once

#include <CLI/CLI.hpp>

#include "fly/receding_horizon.hpp"

namespace omnitraj::cli {

struct FlyArgs {
  FlyOptions options;
  double horizontal_fov_deg = 360.0, vertical_fov_deg = 60.0;
  bool cold = false;
};

void add_fly_options(CLI::App* cmd, FlyArgs& args);
// The options as the flight takes them; InputError("", "options", ...) when one is bad.
FlyOptions resolve_fly_options(const FlyArgs& args);

}  // namespace omnitraj::cli
