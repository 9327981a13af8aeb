// OMPL as its own users run it on a rigid-body problem (OMPL.app's setup): RRT-Connect in
// SE(3) bounded by the map, uniform samples, the body's hull against the world by FCL with no
// margin, OMPL's default motion-check resolution (1 % of the space's extent), solved to the
// first path, then SimpleSetup's simplifySolution(). `bench worlds` times it beside omnitraj's
// front end on the same problems, in the same process, to compare the time to a geometric
// path with the time to a verified trajectory.
#pragma once

#include <vector>

#include "frontend/obstacle_map.hpp"

namespace omnitraj::bench {

struct OmplReference {
  bool solved = false;
  double t_solve_ms = 0.0, t_simplify_ms = 0.0;
  double length = 0.0;  // m, positions of the simplified path
  int states = 0;       // of the simplified path
  double total_ms() const { return t_solve_ms + t_simplify_ms; }
};

OmplReference ompl_rrt_connect_reference(const ObstacleMap& map, const std::vector<Vec3>& shape,
                                         const Vec3& start, const Vec4& start_attitude,
                                         const Vec3& goal, const Vec4& goal_attitude,
                                         double time_budget);

}  // namespace omnitraj::bench
