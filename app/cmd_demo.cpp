// omnitraj demo [--out DIR]: plans the built-in narrow-slot problem end to end (the corridor
// front end from maps will replace the built-in corridor) and writes problem and trajectory.
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/summary.hpp"
#include "core/error.hpp"
#include "core/planner.hpp"
#include "core/scenarios.hpp"
#include "io/problem_writer.hpp"
#include "io/trajectory_writer.hpp"

namespace omnitraj::cli {

namespace fs = std::filesystem;

Run add_demo_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo", "Plan a built-in problem (default: the narrow slot) and write its files");
  auto out = std::make_shared<std::string>("omnitraj-demo");
  auto name = std::make_shared<std::string>("slot");
  cmd->add_option("--out", *out, "folder for problem.json and trajectory.json")
      ->capture_default_str();
  cmd->add_option("--scenario", *name, "slot, tilted_slot, open_space or pitch_up")
      ->capture_default_str();
  return [out, name]() {
    ProblemSpec spec;
    try {
      spec = scenario(*name);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "--scenario", e.what());
    }
    std::error_code ec;
    fs::create_directories(*out, ec);
    if (ec) throw InputError(*out, "--out", "cannot create the folder: " + ec.message());
    const std::string problem_path = (fs::path(*out) / "problem.json").string();
    const std::string traj_path = (fs::path(*out) / "trajectory.json").string();
    std::cout << fmt::format("omnitraj demo: built-in '{}' problem\n", *name);
    write_problem(problem_path, spec);
    std::cout << "  [1/3] problem written to " << problem_path << "\n";
    Planner planner(spec);
    std::cout << fmt::format("  [2/3] planning ({} pieces, {} decision variables)\n",
                             planner.model().layout.pieces, planner.model().layout.dimension);
    PlanResult result = planner.plan(progress_printer(true));
    write_trajectory(traj_path, result, planner.model(), 0.01);
    print_summary(std::cout, result, planner.model(), planner.check_dt);
    std::cout << "  [3/3] trajectory written to " << traj_path << "\n";
    return result.usable() ? 0 : 1;
  };
}

OMNITRAJ_COMMAND(5, add_demo_command);

}  // namespace omnitraj::cli
