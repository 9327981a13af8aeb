#include "study/export.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "study/analysis.hpp"

namespace omnitraj::study {

namespace {

using nlohmann::json;

struct Exported {
  std::vector<RunRecord> runs;
  std::vector<double> ttt;
  std::map<std::string, std::string> family;
};

Exported gather(ResultsDb& db) {
  Exported e;
  e.runs = db.runs(true);
  e.ttt = times_to_target(e.runs, db.variant_settings(), db.info().target_gap);
  for (const auto& [name, family] : db.problems()) e.family[name] = family;
  return e;
}

json row(const Exported& e, std::size_t i, bool with_trace) {
  const RunRecord& r = e.runs[i];
  json j = {{"key", r.key}, {"run_index", r.index}, {"problem", r.problem},
            {"family", e.family.count(r.problem) ? e.family.at(r.problem) : ""},
            {"variant", r.variant}, {"repeat", r.repeat}, {"outcome", r.outcome}};
  for (const auto& [k, v] : r.result.items()) j[k] = v;
  j["verified"] = r.verified();
  j["time_to_target_ms"] = std::isnan(e.ttt[i]) ? json(nullptr) : json(e.ttt[i]);
  j["wall_ms"] = r.wall_ms;
  j["shard"] = r.shard;
  j["host"] = r.host;
  j["finished_at"] = r.finished_at;
  if (with_trace) {
    json t = json::array();
    for (const auto& [ms, cost] : r.trace) t.push_back({ms, cost});
    j["trace"] = std::move(t);
  }
  return j;
}

std::string csv_field(const json& v) {
  std::string s = v.is_null() ? "" : v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string export_jsonl(ResultsDb& db) {
  const Exported e = gather(db);
  std::string out;
  for (std::size_t i = 0; i < e.runs.size(); ++i) out += row(e, i, true).dump() + "\n";
  return out;
}

std::string export_csv(ResultsDb& db) {
  const Exported e = gather(db);
  static const std::vector<std::string> columns = {
      "key", "run_index", "problem", "family", "variant", "repeat", "outcome", "solver",
      "attitude_map", "form", "status", "verified", "planner_check", "collision_free",
      "min_clearance_m", "iterations", "evaluations", "pieces", "duration", "cost",
      "solve_time_ms", "time_to_target_ms", "wall_ms", "shard", "host", "finished_at",
      "check_failures", "message", "error", "certified", "not_certified",
      "certified_clearance_m"};
  std::ostringstream out;
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << "\n";
  for (std::size_t i = 0; i < e.runs.size(); ++i) {
    const json j = row(e, i, false);
    for (std::size_t c = 0; c < columns.size(); ++c)
      out << (c ? "," : "") << csv_field(j.contains(columns[c]) ? j[columns[c]] : json(nullptr));
    out << "\n";
  }
  return out.str();
}

}  // namespace omnitraj::study
