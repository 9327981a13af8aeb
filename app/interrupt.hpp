// Ctrl-C (SIGINT) and SIGTERM during a long run: the first one only raises a flag that the
// solver's iteration callback reads, so the run stops at the end of the current iteration
// and the best trajectory so far is still written (status "stopped"); a second one ends the
// process the ordinary way.
#pragma once

#include <functional>

#include "solvers/solver.hpp"

namespace omnitraj::cli {

// Installs the handlers (idempotent) and clears the flag.
void install_interrupt_handler();
// True once a signal has arrived since install_interrupt_handler().
bool interrupted();

// `inner` (may be empty) followed by a stop request when interrupted.
std::function<bool(const IterationInfo&)> stop_on_interrupt(
    std::function<bool(const IterationInfo&)> inner);

}  // namespace omnitraj::cli
