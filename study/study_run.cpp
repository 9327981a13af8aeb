#include "study/study_run.hpp"

#include <fmt/format.h>

#include "bench/problem_variants.hpp"
#include "frontend/map_check.hpp"

namespace omnitraj::study {

ProblemSpec run_spec(const StudySpec& study, const BuiltProblem& problem, const StudyVariant& variant) {
  std::vector<bench::Setting> all = study.settings;
  all.insert(all.end(), variant.settings.begin(), variant.settings.end());
  ProblemSpec spec = bench::with_settings(problem.spec, all, study.file,
                                          fmt::format("variants ({})", variant.name));
  if (!variant.solver.empty()) spec.settings.solver = variant.solver;
  if (!variant.attitude_map.empty()) spec.settings.attitude_map = variant.attitude_map;
  spec.settings.time_limit = study.time_limit;
  if (study.max_iterations > 0) spec.settings.max_iterations = study.max_iterations;
  return spec;
}

nlohmann::json execute_run(const ProblemSpec& spec, const std::string& problem_name,
                           const StudyVariant& variant, const ObstacleMap* map) {
  bench::Case c{problem_name, spec.settings.solver, spec.settings.attitude_map, variant.settings, spec};
  MapCheckReport collisions;
  const bench::Verifier verify = [&](const PlanResult& result, const ProblemModel& model) {
    bench::Verification v = bench::independent_verification(result, model);
    if (map) {
      collisions = MapChecker(*map, spec.vehicle.shape, MapCheckOptions{}).check(result.trajectory);
      if (!collisions.collision_free) {
        v.ok = false;
        v.failures.push_back("map: " + collisions.describe());
      }
    }
    return v;
  };
  const bench::Row row = bench::run_cases({c}, 1, verify).front();
  nlohmann::json j = bench::to_json(row);
  j["outcome"] = row.status == "error" ? "error" : row.verified ? "verified" : "not_verified";
  nlohmann::json trace = nlohmann::json::array();
  if (!row.traces.empty())
    for (const auto& [ms, cost] : row.traces.front()) trace.push_back({ms, cost});
  j["trace"] = std::move(trace);
  if (map && row.status != "error") {
    j["collision_free"] = collisions.collision_free;
    j["min_clearance_m"] = collisions.min_clearance;
  }
  return j;
}

}  // namespace omnitraj::study
