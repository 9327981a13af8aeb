#include <iostream>

#include "io/problem_reader.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/planner.hpp"

int main(int argc, char** argv) {
  using namespace omnitraj;
  ProblemSpec spec = read_problem_file(argc > 1 ? argv[1] : "examples/slot.json");
  load_problem_plugins(spec);                        // the file's "plugins", if it lists any
  spec.settings.attitude_map = "lie_algebra";        // an ablation is one line
  spec.settings.solver = "ipopt_constrained";        // limits and corridor as c(x) <= 0
  spec.set_enabled("acceleration", false);           // terms go by name
  Planner planner(spec);                             // validates: InputError if bad
  PlanResult result = planner.plan();                // on the form its solver takes
  FlatState s = result.trajectory.state(2.5);        // any time: p, q, v, a, j, omega, f, tau
  std::cout << s.position.transpose() << " | " << s.force.transpose() << "\n";
  std::cout << result.solver << ": " << to_string(result.summary.status) << ", verified "
            << result.check.ok << "\n";
  write_trajectory(argc > 2 ? argv[2] : "slot.traj.json", result, planner.model(), 0.01);
  return result.usable() ? 0 : 1;
}
