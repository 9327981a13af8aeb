// omnitraj replan TRAJ.json PROBLEM.json --at T0 -o OUT.json: a new plan for PROBLEM.json (its
// corridor, goal, terms and settings; its start is replaced) that starts on TRAJ.json at T0,
// warm-started from TRAJ.json's remainder, within a wall-time budget (planner/replan.hpp).
// Exit 0: verified; 1: no verified plan within the budget (the best is still written); 2: bad
// input, nothing written.
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "app/summary.hpp"
#include "core/error.hpp"
#include "io/problem_reader.hpp"
#include "io/trajectory_reader.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/replan.hpp"

namespace omnitraj::cli {

Run add_replan_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "replan", "Replan from a time on a trajectory toward a new corridor or goal, warm-started");
  struct Args {
    std::string trajectory, problem, output, measured;
    double at = 0.0;
    double budget = 1.0;
    double sample_dt = 0.01;
    bool cold = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("trajectory", a->trajectory, "the current plan (omnitraj-trajectory/1)")->required();
  cmd->add_option("problem", a->problem,
                  "the problem to replan (omnitraj-problem/1): its corridor, goal, terms and "
                  "settings; its start is replaced by the plan's state at --at")
      ->required();
  cmd->add_option("--at", a->at, "s on the current plan where the new one starts")->required();
  cmd->add_option("-o,--output", a->output, "trajectory file to write")->required();
  cmd->add_option("--budget", a->budget, "s of wall time (anytime: the best plan so far is returned)")
      ->capture_default_str();
  cmd->add_flag("--cold", a->cold, "start from the problem's own initial guess, not the plan");
  cmd->add_option("--measured", a->measured,
                  "a problem file whose start is the measured state to start from instead of "
                  "the plan's (a jump in the reference is then yours)");
  cmd->add_option("--sample-dt", a->sample_dt, "spacing of the samples in the file, s")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors");

  return [a]() {
    check_sample_dt(a->sample_dt, "--sample-dt");
    check_output_path(a->output);
    ProblemSpec problem = read_problem_file(a->problem);
    load_problem_plugins(problem);
    const TrajectoryFile file = read_trajectory_file(a->trajectory);
    const Trajectory previous = make_trajectory(file, problem.vehicle, problem.gravity);
    ReplanOptions options;
    options.t0 = a->at;
    options.budget = a->budget;
    options.warm = !a->cold;
    if (!a->measured.empty()) options.measured = read_problem_file(a->measured).start;
    ReplanResult r;
    try {
      r = replan(previous, std::move(problem), options);
    } catch (const InputError& e) {
      if (e.file().empty() && (e.field() == "t0" || e.field() == "budget"))
        throw InputError("", e.field() == "t0" ? "--at" : "--budget", e.problem());
      throw;
    }
    write_trajectory(a->output, r.plan, r.planner->model(), a->sample_dt);
    if (!a->quiet) {
      std::cout << fmt::format(
          "omnitraj replan: {} at t = {:g} s -> {} ({} start, {} of {} joints from the plan), "
          "{:.1f} ms\n",
          a->trajectory, a->at, a->problem, options.warm ? "warm" : "cold", r.warm_joints,
          r.joints, r.latency_ms);
      print_summary(std::cout, r.plan, r.planner->model(), r.planner->check_dt);
      std::cout << "  wrote " << a->output << "\n";
    }
    return r.plan.usable() ? 0 : 1;
  };
}

OMNITRAJ_COMMAND(15, add_replan_command);

}  // namespace omnitraj::cli
