#include "study/study_run.hpp"

#include <fmt/format.h>

#include "bench/problem_variants.hpp"
#include "core/error.hpp"
#include "frontend/map_certificate.hpp"
#include "frontend/map_check.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "planner/planner.hpp"

namespace omnitraj::study {

ProblemSpec run_spec(const StudySpec& study, const BuiltProblem& problem, const StudyVariant& variant) {
  std::vector<bench::Setting> all = study.settings;
  all.insert(all.end(), variant.settings.begin(), variant.settings.end());
  const std::string field = fmt::format("variants ({})", variant.name);
  ProblemSpec spec = bench::with_settings(problem.spec, all, study.file, field);
  if (!variant.terms.empty()) {
    // The added terms go through the reader like a file's own, so they are checked alike.
    nlohmann::json doc = problem_to_json(spec);
    for (const nlohmann::json& t : variant.terms) doc["penalties"].push_back(t);
    const std::vector<std::string> plugins = spec.plugins;
    try {
      spec = parse_problem(doc, spec.source, "");
    } catch (const InputError& e) {
      throw InputError(study.file, e.field() + " (from " + field + ")", e.problem());
    }
    spec.plugins = plugins;
  }
  if (!variant.solver.empty()) spec.settings.solver = variant.solver;
  if (!variant.attitude_map.empty()) spec.settings.attitude_map = variant.attitude_map;
  spec.settings.time_limit = study.time_limit;
  if (study.max_iterations > 0) spec.settings.max_iterations = study.max_iterations;
  // The terms check their parameters when they are made: made here once, so that a wrong one
  // stops the study before its first run instead of failing every run of the variant.
  try {
    const Planner check(spec);
    (void)check;
  } catch (const InputError& e) {
    throw InputError(study.file, e.field() + " (from " + field + ")", e.problem());
  }
  return spec;
}

nlohmann::json execute_run(const ProblemSpec& spec, const std::string& problem_name,
                           const StudyVariant& variant, const ObstacleMap* map) {
  bench::Case c{problem_name, spec.settings.solver, spec.settings.attitude_map, variant.settings, spec};
  MapCheckReport collisions;
  const bench::Verifier verify = [&](const PlanResult& result, const ProblemModel& model) {
    bench::Verification v = bench::independent_verification(result, model);
    if (map) {
      const MapChecker checker(*map, spec.vehicle.shape, MapCheckOptions{});
      collisions = checker.check(result.trajectory);
      if (!collisions.collision_free) {
        v.ok = false;
        v.failures.push_back("map: " + collisions.describe());
      } else if (result.certified()) {  // the map between samples, where the rest holds
        const Certificate c = certify_against_map(checker, model, result.trajectory);
        v.certified = c.certified;
        v.not_certified = c.reason;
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
