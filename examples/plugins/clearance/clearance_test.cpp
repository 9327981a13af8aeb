// The clearance plugin's own test, with omnitraj's gradient checker (no test framework needed):
// the term alone on random states, and every term of the example problem with each attitude
// map. Exit status 0 when every check passes.
#include <iostream>

#include "plugins/plugin_loader.hpp"
#include "io/problem_reader.hpp"
#include "verify/gradient_checker.hpp"

int main() {
  using namespace omnitraj;
  load_plugin(PLUGIN_FILE);
  bool ok = true;

  // The term alone, on random states near its point of interest.
  const testing::TermCheck term = testing::check_penalty(
      "clearance", {{"point", {0.0, 0.0, 1.5}}, {"radius", 1.2}});
  std::cout << term.describe() << "\n";
  ok = ok && term.ok() && term.exercised();

  // The example problem, through each attitude map.
  for (const char* map : {"stereographic", "euler_zyx", "lie_algebra"}) {
    ProblemSpec spec = read_problem_file(PROBLEM_FILE);
    spec.settings.attitude_map = map;
    Planner planner(spec);
    const testing::ProblemCheck report = testing::check_problem(planner);
    std::cout << map << ":\n" << report.describe();
    ok = ok && report.ok();
  }
  std::cout << (ok ? "all checks pass\n" : "SOME CHECKS FAIL\n");
  return ok ? 0 : 1;
}
