// Registers the built-in penalties, attitude maps and solvers, once per process. Every entry
// point (the command line, the library's Planner, tests) calls it before using a registry.
#pragma once

namespace omnitraj {
void register_builtins();
}  // namespace omnitraj
