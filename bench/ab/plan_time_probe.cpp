// Reads "PROBLEM_FILE ATTITUDE_MAP" lines on stdin and prints, per line, the median over 3 of
// Planner construction + plan() wall time in ms, then verified, certified and refined (0/1; the
// last two 0 for a build without the certificate). Built against a build tree's library by
// bench/ab/plan_time_ab.py, which runs two builds' probes alternately on the same problems.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "io/problem_reader.hpp"
#include "planner/planner.hpp"

int main() {
  using namespace omnitraj;
  std::string file, map;
  while (std::cin >> file >> map) {
    std::vector<double> ms;
    bool verified = false, certified = false, refined = false;
    for (int k = 0; k < 3; ++k) {
      ProblemSpec spec = read_problem_file(file);
      spec.settings.attitude_map = map;
      const auto t0 = std::chrono::steady_clock::now();
      Planner planner(spec);
      const PlanResult r = planner.plan();
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      verified = r.usable();
#ifdef OMNITRAJ_PROBE_CERTIFICATE
      certified = r.certified();
      refined = r.feasibility.refined();
#endif
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%s %s %.4f %d %d %d\n", file.c_str(), map.c_str(), ms[1], verified, certified,
                refined);
    std::fflush(stdout);
  }
}
