// The short human summary `omnitraj plan` and `omnitraj demo` print.
#pragma once

#include <ostream>

#include "planner/planner.hpp"

namespace omnitraj::cli {

void print_summary(std::ostream& out, const PlanResult& result, const ProblemModel& model,
                   double check_dt);

// An iteration callback that prints a progress line to stderr at most once a second.
std::function<bool(const IterationInfo&)> progress_printer(bool enabled);

}  // namespace omnitraj::cli
