// Shared by the fuzz targets: one-time set-up and a check that aborts (a libFuzzer finding)
// with a message naming the broken invariant.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "plugins/builtins.hpp"

#define FUZZ_CHECK(condition)                                                          \
  do {                                                                                 \
    if (!(condition)) {                                                                \
      std::fprintf(stderr, "%s:%d: invariant broken: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                    \
    }                                                                                  \
  } while (0)

namespace omnitraj::fuzz {

inline void init_once() {
  static const bool done = [] {
    register_builtins();
    return true;
  }();
  (void)done;
}

}  // namespace omnitraj::fuzz
