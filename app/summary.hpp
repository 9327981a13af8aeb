// The short human summary `omnitraj plan` and `omnitraj demo` print.
#pragma once

#include <cstddef>
#include <ostream>

#include "planner/planner.hpp"

namespace omnitraj::cli {

// A problem of at most kSummaryTermLines terms gets one entry per term; a larger one gets one
// per term type (the worst term of each), at most kSummaryTermLines of them, so the summary
// stays short whatever the problem. At most kSummaryWarnings warnings are printed.
inline constexpr std::size_t kSummaryTermLines = 12;
inline constexpr std::size_t kSummaryWarnings = 12;

void print_summary(std::ostream& out, const PlanResult& result, const ProblemModel& model,
                   double check_dt);

// An iteration callback that prints a progress line to stderr at most once a second.
std::function<bool(const IterationInfo&)> progress_printer(bool enabled);

}  // namespace omnitraj::cli
