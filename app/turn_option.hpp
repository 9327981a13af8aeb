// --turn YAW,TILT: a mesh world turned as a whole (frontend/mesh_worlds.hpp, turned_world), for
// `world` and `bench worlds`.
#pragma once

#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "frontend/vector_text.hpp"

namespace omnitraj::cli {

// (yaw, tilt) in degrees, each in [-180, 180]; (0, 0) for "".
inline std::pair<double, double> turn_option(const std::string& text) {
  if (text.empty()) return {0.0, 0.0};
  const auto v = parse_vector_text(text, 2);
  if (!v || !(std::abs((*v)[0]) <= 180.0) || !(std::abs((*v)[1]) <= 180.0))
    throw InputError("", "--turn", fmt::format("must be two angles YAW,TILT in degrees, each in "
                                               "[-180, 180] (got '{}')", text));
  return {(*v)[0], (*v)[1]};
}

}  // namespace omnitraj::cli
