// omnitraj bench PROBLEMS... [--solvers a,b] [--attitude-maps x,y] [--set key=v1,v2]...
//                            [--repeat N] [--target-gap G] [--jsonl FILE] [--csv FILE]
// Solver comparisons and ablations: every combination of solver, attitude map and swept
// settings planned on the same problems in one process, each result checked independently on
// dense samples (the check the tests use), a progress line per run, a table at the end, and
// every row as JSON lines and CSV. Subcommands (bench paper, bench robustness, ...) attach
// here and run instead when one is given.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/name_list.hpp"
#include "app/output_path.hpp"
#include "attitude/attitude_map.hpp"
#include "bench/bench_runner.hpp"
#include "bench/problem_variants.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/problem_reader.hpp"
#include "solvers/solver.hpp"

namespace omnitraj::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Sweep {
  std::string key;
  std::vector<json> values;
};

// "key=v1,v2": each value as JSON when it parses (numbers, true/false), else as a string.
Sweep parse_sweep(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw InputError("", "--set", fmt::format("'{}' is not key=value[,value...]", arg));
  Sweep s{arg.substr(0, eq), {}};
  for (const std::string& v : split(arg.substr(eq + 1), ',')) {
    if (v.empty()) throw InputError("", "--set", fmt::format("'{}' has an empty value", arg));
    json parsed = json::parse(v, nullptr, /*allow_exceptions=*/false);
    s.values.push_back(parsed.is_discarded() ? json(v) : parsed);
  }
  return s;
}

struct Args {
  std::vector<std::string> problems, solvers, maps, sets;
  int repeat = 1;
  double target_gap = bench::kDefaultTargetGap;
  std::string jsonl, csv, reference = "lbfgs";
  bool quiet = false;
};

int run_bench(const Args& a) {
  if (a.problems.empty())
    throw InputError("", "problems", "name at least one problem file or folder");
  if (a.repeat < 1 || a.repeat > 1000)
    throw InputError("", "--repeat", fmt::format("must be in [1, 1000] (got {})", a.repeat));
  if (!(a.target_gap >= 0.0 && a.target_gap <= 1.0))
    throw InputError("", "--target-gap",
                     fmt::format("must be in [0, 1], a fraction of the best cost (got {})",
                                 a.target_gap));
  if (!a.jsonl.empty()) check_output_path(a.jsonl, "--jsonl");
  if (!a.csv.empty()) check_output_path(a.csv, "--csv");
  const std::vector<std::string> solver_names = names_from(a.solvers, solvers(), "--solvers");
  const std::vector<std::string> map_names =
      names_from(a.maps, attitude_maps(), "--attitude-maps");
  std::vector<Sweep> sweeps;
  for (const std::string& s : a.sets) sweeps.push_back(parse_sweep(s));

  // Every combination of the swept values (the first sweep varies slowest).
  std::vector<std::vector<bench::Setting>> combos(1);
  for (const Sweep& s : sweeps) {
    std::vector<std::vector<bench::Setting>> next;
    for (const auto& c : combos)
      for (const json& v : s.values) {
        auto d = c;
        d.push_back({s.key, v});
        next.push_back(d);
      }
    combos = next;
  }

  // All cases are built (and every swept value validated) before the first plan.
  std::vector<bench::Case> cases;
  for (const std::string& file : bench::problem_files(a.problems, "problems")) {
    const ProblemSpec base = read_problem_file(file);
    load_problem_plugins(base);  // the problem's "plugins", loaded explicitly
    const std::string name = fs::path(file).stem().string();
    for (const auto& combo : combos) {
      const ProblemSpec spec = bench::with_settings(base, combo, file, "--set");
      const std::vector<std::string> ss = solver_names.empty() ? std::vector<std::string>{spec.settings.solver} : solver_names;
      const std::vector<std::string> ms = map_names.empty() ? std::vector<std::string>{spec.settings.attitude_map} : map_names;
      for (const std::string& solver : ss)
        for (const std::string& map : ms) {
          bench::Case c{name, solver, map, combo, spec};
          c.spec.settings.solver = solver;
          c.spec.settings.attitude_map = map;
          cases.push_back(std::move(c));
        }
    }
  }

  if (!a.quiet)
    std::cerr << fmt::format("omnitraj bench: {} cases x {} repeat(s)\n", cases.size(), a.repeat);
  auto progress = [&a](int done, int total, const bench::Case& c, int rep, const bench::Row& r) {
    if (a.quiet) return;
    const std::string verdict = rep > 0 ? "" : r.verified ? ", verified" : ", NOT verified";
    std::cerr << fmt::format("[{:>{}}/{}] {} {} {} {} #{}: {}{}, {:.2f} ms\n", done,
                             std::to_string(total).size(), total, c.problem, c.solver,
                             c.attitude_map, bench::settings_label(c.settings), rep + 1, r.status,
                             verdict, r.solve_time_ms);
  };
  const std::vector<bench::Row> rows =
      bench::run_cases(cases, a.repeat, bench::independent_verification, progress, a.target_gap);

  std::cout << bench::format_table(rows, a.reference);
  std::cout << fmt::format(
      "ms to tgt: time until the cost came within {:g} % of the best verified cost of the same "
      "problem, map and settings (--target-gap); penalty form only\n",
      100.0 * a.target_gap);
  if (!a.jsonl.empty()) {
    std::string text;
    for (const auto& r : rows) text += bench::to_json(r).dump() + "\n";
    write_file_atomically(a.jsonl, text);
    if (!a.quiet) std::cerr << "wrote " << a.jsonl << "\n";
  }
  if (!a.csv.empty()) {
    write_file_atomically(a.csv, bench::to_csv(rows));
    if (!a.quiet) std::cerr << "wrote " << a.csv << "\n";
  }
  return 0;
}

}  // namespace

Run add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench", "Compare solvers, attitude maps and settings on problem files (see docs/solvers.md)");
  auto args = std::make_shared<Args>();
  cmd->add_option("problems", args->problems, "problem files or folders of them");
  cmd->add_option("--solvers", args->solvers, "solvers, comma-separated, or 'all' (default: each problem's own)")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd->add_option("--attitude-maps", args->maps,
                  "attitude maps, comma-separated, or 'all' (default: each problem's own)")
      ->delimiter(',')
      ->allow_extra_args(false);
  cmd->add_option("--set", args->sets,
                  "sweep a setting: key=v1,v2,... (repeatable; a settings field, "
                  "<penalty type>.<parameter>, or a field path such as vehicle.mass)")
      ->allow_extra_args(false);
  cmd->add_option("--repeat", args->repeat, "runs of every case; times are the median")
      ->capture_default_str();
  cmd->add_option("--target-gap", args->target_gap,
                  "time to target: within this fraction of the best verified cost")
      ->capture_default_str();
  cmd->add_option("--jsonl", args->jsonl, "write every row as JSON lines to this file");
  cmd->add_option("--csv", args->csv, "write every row as CSV to this file");
  cmd->add_option("--reference", args->reference,
                  "solver the table's time ratios are taken against")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  auto subs = std::make_shared<std::vector<std::pair<CLI::App*, Run>>>(
      add_subcommands_of("bench", *cmd));
  return [args, subs]() {
    for (auto& [sub, run] : *subs)
      if (sub->parsed()) return run();
    return run_bench(*args);
  };
}

OMNITRAJ_COMMAND(40, add_bench_command);

}  // namespace omnitraj::cli
