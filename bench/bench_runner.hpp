// The library side of `omnitraj bench`: plans every case (a problem with one solver, one
// attitude map and one combination of swept settings) a number of times, round robin so that
// slow drifts of the machine hit every variant alike, and turns the outcomes into rows
// (JSON lines, CSV) and a summary table. Reading files, applying the swept settings and the
// independent check of a result are the caller's (app/cmd_bench.cpp), so this file knows
// nothing of file formats.
//
// Time to target: stopping rules differ between backends (and a looser rule looks faster while
// stopping at a higher cost), so the runner also records every run's cost after each iteration
// and reports, per case, how long the solver took to come within `target_gap` of the best cost
// any verified run of the same problem, attitude map and settings reached. That is the ratio to
// compare solvers by; it is defined for the penalty form only (the constrained backends'
// iterations see a different objective).
//
// A case never throws out of the runner: an exception from the planner or a backend becomes a
// row with status "error" and its message.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/planner.hpp"
#include "problem/problem_spec.hpp"

namespace omnitraj::bench {

// One swept setting of a case: the key as the user wrote it and the value it has here.
struct Setting {
  std::string key;
  nlohmann::json value;
};

struct Case {
  std::string problem;            // a short name (the file's stem)
  std::string solver, attitude_map;
  std::vector<Setting> settings;  // this combination of the swept values
  ProblemSpec spec;               // with solver, map and settings applied
};

// The caller's judgement of a plan: the independent dense-sample check.
struct Verification {
  bool ok = false;
  std::vector<std::string> failures;
  // The verifier's own certificate between samples (e.g. against a map), beside the
  // planner's; true when it has none.
  bool certified = true;
  std::string not_certified;  // why not, when not
};
using Verifier = std::function<Verification(const PlanResult&, const ProblemModel&)>;

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct Row {
  std::string problem, solver, attitude_map;
  std::vector<Setting> settings;
  std::string form;      // "penalty" or "constrained"
  int constraints = 0;   // rows of the constrained form (0 for the penalty form)
  std::string status;    // a SolverStatus name, or "error"
  std::string message;
  bool verified = false;       // usable result, independent check and planner check passed
  bool planner_check = false;  // the planner's own dense check (every term within tolerance)
  // Verified, and certified between samples (the planner's certificate and the verifier's).
  bool certified = false;
  std::string not_certified;   // why not, when verified and not certified
  // m: the certified least depth of the body inside the corridor, when certified (NaN else)
  double certified_clearance = kNoValue;
  std::vector<std::string> check_failures;  // the independent check's
  int iterations = 0, evaluations = 0;
  double solve_time_ms = 0.0;         // median over the repeats
  std::vector<double> solve_times_ms; // every repeat
  bool repeats_agree = true;          // same status and iteration count every time
  int pieces = 0;
  double cost = 0.0;                  // the penalty objective at the result
  CostParts parts;
  std::vector<std::string> term_names;  // for parts.terms and max_violation
  std::vector<double> max_violation;    // per term, physical units, <= 0 satisfied
  std::vector<std::string> violation_units;
  double duration = 0.0;
  // Per repeat: (ms since plan() began, cost) at the start, after every iteration (in a
  // feasibility round under its raised weights) and, for a usable result, at the end with the
  // result's cost.
  std::vector<std::vector<std::pair<double, double>>> traces;
  double target_cost = kNoValue;        // best verified cost of the case's group, plus the gap
  double time_to_target_ms = kNoValue;  // median over the repeats; NaN when not reached
  double time_per_piece_ms() const { return pieces > 0 ? solve_time_ms / pieces : 0.0; }
};

// Called after each run: (runs done, runs in all, the case, repeat index from 0, that run's
// own row: status, time, and for repeat 0 the verification).
using Progress = std::function<void(int, int, const Case&, int, const Row&)>;

// Default of `omnitraj bench --target-gap`: within 1 % of the best cost found.
inline constexpr double kDefaultTargetGap = 1e-2;

// Runs every case `repeats` times (round robin) and returns one row per case, in order, with
// the times to target for `target_gap` (set_time_to_target).
std::vector<Row> run_cases(const std::vector<Case>& cases, int repeats, const Verifier& verify,
                           const Progress& progress = {},
                           double target_gap = kDefaultTargetGap);

// For every verified penalty-form row: target_cost = f* + gap * max(1, |f*|), f* the lowest
// cost of the verified penalty-form rows of the same problem, attitude map and settings; and
// time_to_target_ms, the median over the repeats of the first traced time with cost <= target
// (NaN when a repeat never got there). Other rows get NaN for both.
void set_time_to_target(std::vector<Row>& rows, double gap);

nlohmann::json to_json(const Row& row);
// Every row as CSV with a header; columns for every swept key and term seen in any row.
std::string to_csv(const std::vector<Row>& rows);

// The summary table, grouped by solver / attitude map / settings: runs, verified share,
// median solve time, median time per piece, median cost (of verified runs), the median ratio
// of solve time to `reference` (default lbfgs) on the cases both verified, the cases that
// reached the target, their median time to target and its median ratio to the reference's.
std::string format_table(const std::vector<Row>& rows, const std::string& reference = "lbfgs");

std::string settings_label(const std::vector<Setting>& settings);  // "k=v k2=v2", or "-"
double median(std::vector<double> values);                          // NaN when empty

}  // namespace omnitraj::bench
