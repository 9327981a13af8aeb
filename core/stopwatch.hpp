// Milliseconds of wall time since a point of the steady clock: how the stages of the front end,
// the demo and the benches time themselves.
#pragma once

#include <chrono>

namespace omnitraj {

inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace omnitraj
