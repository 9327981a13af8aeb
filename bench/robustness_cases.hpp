// The random problems of `omnitraj bench robustness` (docs/reliability.md). Two families:
//  - "map": a small random map of cylinders and rings (frontend/random_map), a random start
//    and goal in free space, the front end's corridor, random start and goal attitudes;
//  - "slot": a wall with one slot of random width, angle and depth, a random box vehicle,
//    random limits (angular speed down to 0.05 rad/s) and attitudes. Some slots are narrower
//    than the body in every attitude: those problems are infeasible and must be reported so.
// A case depends only on (family, seed): the same seed gives the same problem everywhere.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "problem/problem_spec.hpp"
#include "frontend/obstacle_map.hpp"

namespace omnitraj::cli {

struct RobustnessCase {
  std::string family;        // "map" or "slot"
  std::uint64_t seed = 0;
  std::string description;   // one line: what was drawn
  ProblemSpec problem;       // valid only when error is empty
  std::optional<ObstacleMap> map;  // "map" cases: for the obstacle check
  std::string error;         // the front end found no path or no corridor
};

// `settings` go into the problem (solver, time limit, ...); the attitude map is set per run.
RobustnessCase make_robustness_case(const std::string& family, std::uint64_t seed,
                                    const Settings& settings);

}  // namespace omnitraj::cli
