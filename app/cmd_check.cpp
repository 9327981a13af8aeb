// omnitraj check PROBLEM.json: finite-difference checks of every term of a problem (built in
// and from plugins) with its attitude map, on states along the initial guess and on random
// states near them (verify/gradient_checker.hpp does the work). Exit status 1 when a
// term's gradient (or the rest of its contract) is wrong.
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "planner/planner.hpp"
#include "io/problem_reader.hpp"
#include "verify/gradient_checker.hpp"

namespace omnitraj::cli {

namespace {

nlohmann::json to_json(const testing::ProblemCheck& report, const ProblemModel& model,
                       const std::string& problem) {
  nlohmann::json terms = nlohmann::json::array();
  for (std::size_t i = 0; i < report.terms.size(); ++i) {
    const auto& t = report.terms[i];
    terms.push_back({{"type", t.term},
                     {"enabled", model.terms[i].enabled},
                     {"ok", t.ok()},
                     {"exercised", t.exercised()},
                     {"worst_relative_error", t.worst_error},
                     {"where", t.worst_where},
                     {"analytic", t.worst_analytic},
                     {"numeric", t.worst_numeric},
                     {"states", t.points},
                     {"active", t.active},
                     {"compared", t.compared},
                     {"skipped", t.skipped},
                     {"faults", t.faults}});
  }
  return {{"problem", problem},
          {"attitude_map", report.attitude_map},
          {"states_along_guess", report.along},
          {"random_states", report.random},
          {"ok", report.ok()},
          {"terms", terms}};
}

void print(std::ostream& out, const testing::ProblemCheck& report, const ProblemModel& model,
           const std::string& problem, double tolerance) {
  out << "omnitraj check: " << problem << "\n";
  out << fmt::format("  attitude map {}; {} states along the initial guess, {} random states; "
                     "tolerance {:.0e}\n",
                     report.attitude_map, report.along, report.random, tolerance);
  int wrong = 0;
  for (std::size_t i = 0; i < report.terms.size(); ++i) {
    const auto& t = report.terms[i];
    const std::string name = t.term + (model.terms[i].enabled ? "" : " (disabled)");
    const std::string verdict = !t.ok() ? "WRONG" : t.exercised() ? "ok" : "ok?";
    out << fmt::format("  {:<24} {:<6} worst {:.2e}  active {}/{}", name, verdict,
                       t.worst_error, t.active, t.points);
    if (!t.worst_where.empty()) out << "  at " << t.worst_where;
    out << "\n";
    if (t.worst_error > t.tolerance)
      out << fmt::format("      analytic {:.9g}, finite differences {:.9g}\n", t.worst_analytic,
                         t.worst_numeric);
    for (const auto& f : t.faults) out << "      " << f << "\n";
    if (!t.exercised())
      out << "      never active on these states and no residuals: its gradient was not "
             "exercised (try --random with more states or another --seed)\n";
    if (!t.ok()) ++wrong;
  }
  if (wrong == 0)
    out << fmt::format("  all {} terms pass\n", report.terms.size());
  else
    out << fmt::format("  {} of {} terms have a wrong gradient or break the term contract "
                       "(docs/plugins.md)\n", wrong, report.terms.size());
}

}  // namespace

Run add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check", "Check every term's gradient of a problem against finite differences");
  struct Args {
    std::string problem, attitude_map;
    int along = 48, random = 48;
    unsigned seed = 1;
    double tolerance = 1e-5;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("problem", args->problem, "omnitraj-problem/1 JSON file")->required();
  cmd->add_option("--attitude-map", args->attitude_map,
                  "attitude map (overrides settings.attitude_map)");
  cmd->add_option("--along", args->along, "states sampled along the initial guess")
      ->capture_default_str();
  cmd->add_option("--random", args->random, "random states near them")->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the random states")->capture_default_str();
  cmd->add_option("--tolerance", args->tolerance, "largest relative error accepted")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "print the report as JSON");
  return [args]() {
    if (args->along < 1 || args->along > 100000)
      throw InputError("", "--along", fmt::format("must be in [1, 100000] (got {})", args->along));
    if (args->random < 0 || args->random > 100000)
      throw InputError("", "--random",
                       fmt::format("must be in [0, 100000] (got {})", args->random));
    if (!(args->tolerance > 0.0 && args->tolerance < 1.0))
      throw InputError("", "--tolerance",
                       fmt::format("must be in (0, 1) (got {})", args->tolerance));
    ProblemSpec spec = read_problem_file(args->problem);
    load_problem_plugins(spec);  // the problem's "plugins", loaded explicitly
    if (!args->attitude_map.empty()) {
      if (!attitude_maps().contains(args->attitude_map))
        throw InputError("", "--attitude-map",
                         fmt::format("unknown attitude map '{}' (known: {})", args->attitude_map,
                                     attitude_maps().known()));
      spec.settings.attitude_map = args->attitude_map;
    }
    Planner planner(std::move(spec));
    testing::ProblemCheckOptions options;
    options.along = args->along;
    options.random = args->random;
    options.seed = args->seed;
    options.tolerance = args->tolerance;
    const testing::ProblemCheck report = testing::check_problem(planner, options);
    if (args->json)
      std::cout << to_json(report, planner.model(), args->problem).dump(2) << "\n";
    else
      print(std::cout, report, planner.model(), args->problem, args->tolerance);
    return report.ok() ? 0 : 1;
  };
}

OMNITRAJ_COMMAND(60, add_check_command);

}  // namespace omnitraj::cli
