// One run of a study: the problem as the variant changes it, planned once, checked on dense
// samples by the independent check (and, on a map, against the obstacles themselves), and
// reported as one JSON object. The command line calls execute_run in a child process with a
// deadline (app/isolated_run.hpp), so that a crash or a hang is a result, not the end of the
// study.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "study/problem_source.hpp"
#include "study/study_spec.hpp"

namespace omnitraj::study {

// The problem a run plans: `problem` with the study's common settings, then the variant's,
// its solver and attitude map (unless "own"), the variant's added terms, the study's time
// limit and iteration limit; its model is made once to check every term's parameters. A
// setting or term the problem refuses is InputError(study file, "... (from variants (name))",
// ...).
ProblemSpec run_spec(const StudySpec& study, const BuiltProblem& problem, const StudyVariant& variant);

// Plans `spec` once. The object holds bench::to_json's fields of the row (status, verified,
// iterations, cost, ...), "outcome" ("verified", "not_verified" or "error"), "trace"
// ([[ms, cost], ...] from the start and after every iteration), and with a map
// "collision_free" and "min_clearance_m". "verified" needs the planner's check, the
// independent check and, with a map, no collision.
nlohmann::json execute_run(const ProblemSpec& spec, const std::string& problem_name,
                           const StudyVariant& variant, const ObstacleMap* map);

}  // namespace omnitraj::study
