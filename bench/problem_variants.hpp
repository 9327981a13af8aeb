// Variants of a problem for comparisons (`omnitraj bench --set`, the variants of a study):
// a setting applied to a problem document by key, the problem files of a list of files and
// folders, and the independent dense-sample check that decides "verified".
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_runner.hpp"
#include "planner/planner.hpp"
#include "problem/problem_spec.hpp"

namespace omnitraj::bench {

// Applies key = value to a problem document. Keys: a settings field ("samples_per_piece" or
// "settings.samples_per_piece"), "<term type>.<parameter>" for every penalty of that type
// ("velocity.max", "corridor.weight", "corridor.enabled"), or a dotted path to an existing
// field ("vehicle.mass", "gravity"). An unknown key is InputError(file, field, ...).
void apply_setting(nlohmann::json& doc, const std::string& key, const nlohmann::json& value,
                   const std::string& file, const std::string& field);

// `base` with every setting of `settings` applied (through its document, so each value is
// checked as the reader checks a file's); the plugins stay those of `base`. A value the
// reader refuses is InputError(file, "<its field> (from <field> k=v ...)", ...).
ProblemSpec with_settings(const ProblemSpec& base, const std::vector<Setting>& settings,
                          const std::string& file, const std::string& field);

// Files named, and the *.json files of folders named (sorted), in order. A folder without
// any is InputError(folder, field, ...).
std::vector<std::string> problem_files(const std::vector<std::string>& args,
                                       const std::string& field);

// The tests' independent check (verify/independent_check.hpp), on the trajectory file the
// plan would write.
Verification independent_verification(const PlanResult& result, const ProblemModel& model);

}  // namespace omnitraj::bench
