#include "bench/bench_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "problem/constraint_problem.hpp"

namespace omnitraj::bench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One plan of one case. Only the first repeat is verified: a plan is deterministic, the
// repeats are there for the time.
Row run_once(const Case& c, bool verify_it, const Verifier& verify) {
  Row r;
  r.problem = c.problem;
  r.solver = c.solver;
  r.attitude_map = c.attitude_map;
  r.settings = c.settings;
  r.form = "penalty";
  try {
    Planner planner(c.spec);
    const ProblemModel& model = planner.model();
    if (solvers().create(c.spec.settings.solver)->as_constrained()) {
      r.form = "constrained";
      r.constraints = ConstraintProblem(model).constraint_count();
    }
    std::vector<std::pair<double, double>> trace;
    trace.reserve(static_cast<size_t>(std::min(c.spec.settings.max_iterations, 4096)) + 2);
    // Times since plan() began, not the solver's own clock: the feasibility loop's rounds
    // restart that one (and check between rounds, which the caller waits for too).
    const auto start = std::chrono::steady_clock::now();
    const auto ms_since_start = [&start] {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    };
    const PlanResult result = planner.plan([&](const IterationInfo& i) {
      trace.emplace_back(ms_since_start(), i.cost);
      return true;
    });
    trace.insert(trace.begin(), {0.0, result.summary.initial_cost});
    // A later round's iterations are costed under raised weights (never below the problem's
    // own cost); the result, at the problem's weights, is there when plan() returns.
    if (result.summary.usable()) trace.emplace_back(ms_since_start(), result.cost.total);
    r.traces = {std::move(trace)};
    r.status = to_string(result.summary.status);
    r.message = result.summary.message;
    r.iterations = result.summary.iterations;
    r.evaluations = result.summary.evaluations;
    r.solve_time_ms = result.summary.time_ms;
    r.solve_times_ms = {result.summary.time_ms};
    r.pieces = result.trajectory.pieces();
    r.cost = result.cost.total;
    r.parts = result.cost;
    r.duration = result.trajectory.duration();
    r.planner_check = result.check.ok;
    for (size_t k = 0; k < model.terms.size(); ++k) {
      r.term_names.push_back(model.terms[k].type);
      r.violation_units.push_back(model.terms[k].penalty->unit());
      r.max_violation.push_back(k < result.check.terms.size() ? result.check.terms[k].max_violation
                                                              : kNaN);
    }
    if (verify_it) {
      const Verification v = verify(result, model);
      r.check_failures = v.failures;
      r.verified = result.summary.usable() && result.check.ok && v.ok;
      r.certified = r.verified && result.certified() && v.certified;
      if (r.verified && !r.certified)
        r.not_certified = !result.certified() ? result.certificate.reason : v.not_certified;
      if (r.certified) r.certified_clearance = result.certificate.corridor_clearance();
    }
  } catch (const std::exception& e) {
    r.status = "error";
    r.message = e.what();
    r.verified = false;
  }
  return r;
}

std::string json_text(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  return fmt::format("{:.9g}", v);
}

// The cases whose rows compare directly: one problem, attitude map and setting combination.
std::string case_key(const Row& r) {
  return r.problem + "\n" + r.attitude_map + "\n" + settings_label(r.settings);
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string settings_label(const std::vector<Setting>& settings) {
  if (settings.empty()) return "-";
  std::string s;
  for (const Setting& k : settings) s += (s.empty() ? "" : " ") + k.key + "=" + json_text(k.value);
  return s;
}

std::vector<Row> run_cases(const std::vector<Case>& cases, int repeats, const Verifier& verify,
                           const Progress& progress, double target_gap) {
  repeats = std::max(1, repeats);
  std::vector<Row> rows(cases.size());
  const int total = static_cast<int>(cases.size()) * repeats;
  int done = 0;
  for (int rep = 0; rep < repeats; ++rep)
    for (size_t i = 0; i < cases.size(); ++i) {
      Row run = run_once(cases[i], rep == 0, verify);
      ++done;
      if (progress) progress(done, total, cases[i], rep, run);
      if (rep == 0) {
        rows[i] = std::move(run);
        continue;
      }
      Row& row = rows[i];
      row.solve_times_ms.push_back(run.solve_time_ms);
      for (auto& t : run.traces) row.traces.push_back(std::move(t));
      row.repeats_agree = row.repeats_agree && run.status == row.status &&
                          run.iterations == row.iterations;
    }
  for (Row& row : rows)
    if (row.status != "error") row.solve_time_ms = median(row.solve_times_ms);
  set_time_to_target(rows, target_gap);
  return rows;
}

void set_time_to_target(std::vector<Row>& rows, double gap) {
  auto counts = [](const Row& r) { return r.verified && r.form == "penalty"; };
  std::map<std::string, double> best;  // per case_key
  for (const Row& r : rows) {
    if (!counts(r) || !std::isfinite(r.cost)) continue;
    auto [it, fresh] = best.emplace(case_key(r), r.cost);
    if (!fresh) it->second = std::min(it->second, r.cost);
  }
  for (Row& r : rows) {
    r.target_cost = r.time_to_target_ms = kNaN;
    const auto it = best.find(case_key(r));
    if (!counts(r) || it == best.end()) continue;
    r.target_cost = it->second + gap * std::max(1.0, std::abs(it->second));
    std::vector<double> times;
    for (const auto& trace : r.traces) {
      const auto hit = std::find_if(trace.begin(), trace.end(),
                                    [&](const auto& p) { return p.second <= r.target_cost; });
      // A repeat that never got there makes the median undefined rather than optimistic.
      if (hit == trace.end()) {
        times.clear();
        break;
      }
      times.push_back(hit->first);
    }
    if (!times.empty()) r.time_to_target_ms = median(times);
  }
}

nlohmann::json to_json(const Row& r) {
  nlohmann::json j;
  j["problem"] = r.problem;
  j["solver"] = r.solver;
  j["attitude_map"] = r.attitude_map;
  nlohmann::json settings = nlohmann::json::object();
  for (const Setting& s : r.settings) settings[s.key] = s.value;
  j["settings"] = settings;
  j["form"] = r.form;
  j["constraints"] = r.constraints;
  j["status"] = r.status;
  j["message"] = r.message;
  j["verified"] = r.verified;
  j["planner_check"] = r.planner_check;
  j["certified"] = r.certified;
  j["certified_clearance_m"] = finite_or_null(r.certified_clearance);
  if (!r.not_certified.empty()) j["not_certified"] = r.not_certified;
  j["check_failures"] = r.check_failures;
  j["iterations"] = r.iterations;
  j["evaluations"] = r.evaluations;
  j["solve_time_ms"] = finite_or_null(r.solve_time_ms);
  j["solve_times_ms"] = r.solve_times_ms;
  j["repeats"] = r.solve_times_ms.size();
  j["repeats_agree"] = r.repeats_agree;
  j["pieces"] = r.pieces;
  j["time_per_piece_ms"] = finite_or_null(r.time_per_piece_ms());
  j["cost"] = finite_or_null(r.cost);
  j["target_cost"] = finite_or_null(r.target_cost);
  j["time_to_target_ms"] = finite_or_null(r.time_to_target_ms);
  nlohmann::json parts{{"energy", finite_or_null(r.parts.energy)},
                       {"time", finite_or_null(r.parts.time)},
                       {"regulariser", finite_or_null(r.parts.regulariser)}};
  nlohmann::json viol = nlohmann::json::object(), units = nlohmann::json::object();
  for (size_t k = 0; k < r.term_names.size(); ++k) {
    // Two terms of one type (rare) keep both: the second is "type#2".
    std::string name = r.term_names[k];
    for (int n = 2; viol.contains(name); ++n) name = r.term_names[k] + "#" + std::to_string(n);
    if (k < r.parts.terms.size()) parts[name] = finite_or_null(r.parts.terms[k]);
    viol[name] = finite_or_null(r.max_violation[k]);
    units[name] = r.violation_units[k];
  }
  j["cost_parts"] = parts;
  j["duration"] = finite_or_null(r.duration);
  j["max_violation"] = viol;
  j["violation_units"] = units;
  return j;
}

std::string to_csv(const std::vector<Row>& rows) {
  std::vector<std::string> keys, terms;
  auto note = [](std::vector<std::string>& list, const std::string& s) {
    if (std::find(list.begin(), list.end(), s) == list.end()) list.push_back(s);
  };
  std::vector<nlohmann::json> js;
  for (const Row& r : rows) {
    js.push_back(to_json(r));
    for (const Setting& s : r.settings) note(keys, s.key);
    for (const auto& [name, v] : js.back()["max_violation"].items()) note(terms, name);
  }
  std::ostringstream out;
  std::vector<std::string> header = {"problem", "solver", "attitude_map"};
  for (const auto& k : keys) header.push_back("set:" + k);
  for (const char* h : {"form", "constraints", "status", "verified", "planner_check",
                        "iterations", "evaluations", "solve_time_ms", "time_per_piece_ms",
                        "repeats", "pieces", "cost", "target_cost", "time_to_target_ms",
                        "cost_energy", "cost_time", "cost_regulariser"})
    header.push_back(h);
  for (const auto& t : terms) header.push_back("cost_" + t);
  header.push_back("duration");
  for (const auto& t : terms) header.push_back("max_violation_" + t);
  header.push_back("message");
  for (size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << csv_field(header[i]);
  out << "\n";

  auto num = [](const nlohmann::json& v) {
    return v.is_number() ? number(v.get<double>()) : std::string();
  };
  for (const nlohmann::json& j : js) {
    std::vector<std::string> f = {j["problem"], j["solver"], j["attitude_map"]};
    for (const auto& k : keys) f.push_back(j["settings"].contains(k) ? json_text(j["settings"][k]) : "");
    f.push_back(j["form"]);
    f.push_back(std::to_string(j["constraints"].get<int>()));
    f.push_back(j["status"]);
    f.push_back(j["verified"].get<bool>() ? "yes" : "no");
    f.push_back(j["planner_check"].get<bool>() ? "yes" : "no");
    f.push_back(std::to_string(j["iterations"].get<int>()));
    f.push_back(std::to_string(j["evaluations"].get<int>()));
    f.push_back(num(j["solve_time_ms"]));
    f.push_back(num(j["time_per_piece_ms"]));
    f.push_back(std::to_string(j["repeats"].get<size_t>()));
    f.push_back(std::to_string(j["pieces"].get<int>()));
    f.push_back(num(j["cost"]));
    f.push_back(num(j["target_cost"]));
    f.push_back(num(j["time_to_target_ms"]));
    for (const char* p : {"energy", "time", "regulariser"}) f.push_back(num(j["cost_parts"][p]));
    for (const auto& t : terms)
      f.push_back(j["cost_parts"].contains(t) ? num(j["cost_parts"][t]) : "");
    f.push_back(num(j["duration"]));
    for (const auto& t : terms)
      f.push_back(j["max_violation"].contains(t) ? num(j["max_violation"][t]) : "");
    f.push_back(j["message"]);
    for (size_t i = 0; i < f.size(); ++i) out << (i ? "," : "") << csv_field(f[i]);
    out << "\n";
  }
  return out.str();
}

std::string format_table(const std::vector<Row>& rows, const std::string& reference) {
  struct Group {
    std::string solver, map, settings;
    std::vector<const Row*> rows;
  };
  std::vector<Group> groups;
  for (const Row& r : rows) {
    const std::string label = settings_label(r.settings);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      return g.solver == r.solver && g.map == r.attitude_map && g.settings == label;
    });
    if (it == groups.end()) {
      groups.push_back({r.solver, r.attitude_map, label, {}});
      it = groups.end() - 1;
    }
    it->rows.push_back(&r);
  }
  // The reference's verified time per (problem, map, settings).
  std::map<std::string, double> ref_time;
  std::map<std::string, double> ref_target;
  for (const Row& r : rows) {
    if (r.solver != reference) continue;
    if (r.verified) ref_time[case_key(r)] = r.solve_time_ms;
    if (std::isfinite(r.time_to_target_ms)) ref_target[case_key(r)] = r.time_to_target_ms;
  }

  size_t wsolver = 6, wmap = 12, wset = 8;
  for (const Group& g : groups) {
    wsolver = std::max(wsolver, g.solver.size());
    wmap = std::max(wmap, g.map.size());
    wset = std::max(wset, g.settings.size());
  }
  std::ostringstream out;
  const std::string ratio_head = "x " + reference;
  const size_t wratio = std::max<size_t>(10, ratio_head.size());
  constexpr const char* kLine =
      "{:<{}}  {:<{}}  {:<{}}  {:>4}  {:>12}  {:>10}  {:>10}  {:>12}  {:>{}}  {:>7}  {:>9}  {:>{}}\n";
  out << fmt::format(kLine, "solver", wsolver, "attitude map", wmap, "settings", wset, "runs",
                     "verified", "median ms", "ms/piece", "median cost", ratio_head, wratio,
                     "reached", "ms to tgt", "tgt " + ratio_head, wratio + 4);
  for (const Group& g : groups) {
    int verified = 0, reached = 0;
    std::vector<double> times, per_piece, costs, ratios, to_target, target_ratios;
    for (const Row* r : g.rows) {
      if (std::isfinite(r->time_to_target_ms)) {
        ++reached;
        to_target.push_back(r->time_to_target_ms);
        auto ref = ref_target.find(case_key(*r));
        if (ref != ref_target.end() && ref->second > 0.0)
          target_ratios.push_back(r->time_to_target_ms / ref->second);
      }
      if (r->status != "error") {
        times.push_back(r->solve_time_ms);
        per_piece.push_back(r->time_per_piece_ms());
      }
      if (!r->verified) continue;
      ++verified;
      costs.push_back(r->cost);
      auto ref = ref_time.find(case_key(*r));
      if (ref != ref_time.end() && ref->second > 0.0) ratios.push_back(r->solve_time_ms / ref->second);
    }
    const int n = static_cast<int>(g.rows.size());
    const std::string share =
        fmt::format("{}/{} {:>3.0f}%", verified, n, n ? 100.0 * verified / n : 0.0);
    auto cell = [](double v, const char* fmtstr) {
      return std::isfinite(v) ? fmt::format(fmt::runtime(fmtstr), v) : std::string("-");
    };
    out << fmt::format(kLine, g.solver, wsolver, g.map, wmap, g.settings, wset, n, share,
                       cell(median(times), "{:.2f}"), cell(median(per_piece), "{:.4f}"),
                       cell(median(costs), "{:.6g}"), cell(median(ratios), "{:.2f}"), wratio,
                       fmt::format("{}/{}", reached, n), cell(median(to_target), "{:.2f}"),
                       cell(median(target_ratios), "{:.2f}"), wratio + 4);
  }
  return out.str();
}

}  // namespace omnitraj::bench
