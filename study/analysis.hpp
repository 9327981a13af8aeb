// Quantities derived from a study's runs that no single run knows: the time to target (how
// long a run took to come within the target gap of the best verified cost of its group) and
// the per-variant, per-problem summaries the report and the exports are made of.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "study/results_db.hpp"

namespace omnitraj::study {

// The group of a run for its target: problem, attitude map and settings (not the solver and
// not the repeat), as bench::set_time_to_target defines it for `omnitraj bench`. Costs of
// different maps or settings are of different objectives, so only solvers share a target.
std::string target_group(const RunRecord& run, const std::string& variant_settings);

// Per run (same order): the first traced time (ms) at which its cost was at most
// f* + gap * max(1, |f*|), f* the lowest cost of a verified penalty-form run of its group;
// NaN for a run that is not verified, is of the constrained form (its iterations see another
// objective), has no trace, or never got there. `settings_of` maps variant names to their
// settings (as written in the database).
std::vector<double> times_to_target(const std::vector<RunRecord>& runs,
                                    const std::map<std::string, std::string>& settings_of,
                                    double gap);

}  // namespace omnitraj::study
