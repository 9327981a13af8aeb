// omnitraj plan PROBLEM.json -o TRAJ.json
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "app/interrupt.hpp"
#include "app/summary.hpp"
#include "problem/constraint_problem.hpp"
#include "core/error.hpp"
#include "planner/planner.hpp"
#include "io/problem_reader.hpp"
#include "io/trajectory_writer.hpp"

namespace omnitraj::cli {


Run add_plan_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("plan", "Plan a trajectory for a problem file and write it");
  struct Args {
    std::string problem, output, solver, attitude_map;
    double sample_dt = 0.01;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("problem", args->problem, "omnitraj-problem/1 JSON file")->required();
  cmd->add_option("-o,--output", args->output, "trajectory file to write (omnitraj-trajectory/1)")
      ->required();
  cmd->add_option("--solver", args->solver, "solver backend (overrides settings.solver)");
  cmd->add_option("--attitude-map", args->attitude_map,
                  "attitude map (overrides settings.attitude_map)");
  cmd->add_option("--sample-dt", args->sample_dt, "spacing of the samples in the file, s")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing but errors");
  return [args]() {
    check_sample_dt(args->sample_dt, "--sample-dt");  // before any work
    check_output_path(args->output);
    // Read first: the problem's own plugins may register the names given on the command line.
    ProblemSpec spec = read_problem_file(args->problem);
    load_problem_plugins(spec);  // the problem's "plugins", loaded explicitly
    override_solver_and_map(spec, args->solver, args->attitude_map, "--solver",
                            "--attitude-map");
    Planner planner(std::move(spec));
    if (!args->quiet) std::cout << "omnitraj plan: " << args->problem << "\n";
    // Ctrl-C stops after the current iteration; the best trajectory so far is still written.
    install_interrupt_handler();
    // A solver that takes constraints gets the hard-constrained form (docs/solvers.md).
    PlanResult result =
        planner.plan(stop_on_interrupt(progress_printer(!args->quiet)));
    write_trajectory(args->output, result, planner.model(), args->sample_dt);
    if (!args->quiet) {
      print_summary(std::cout, result, planner.model(), planner.check_dt);
      std::cout << "  wrote " << args->output << "\n";
    }
    if (interrupted())
      std::cerr << "omnitraj plan: interrupted; wrote the best trajectory so far to "
                << args->output << "\n";
    return result.usable() ? 0 : 1;
  };
}

OMNITRAJ_COMMAND(10, add_plan_command);

}  // namespace omnitraj::cli
