// Safe flight corridor from a path, in the spirit of RILS (Liu et al. 2017): one convex
// polytope per path segment, grown until obstacles stop it.
//
// For segment p-q: start from a box around the segment (aligned with it: `end_margin` beyond
// its ends, `box_margin` to the sides; clipped to the map's bounds less `clearance`); take the convex obstacles near it in order of their distance
// to the segment; for each one not yet beyond some plane, add the plane tangent to it at its
// point b nearest to the segment (normal n from the segment to b), moved back by `clearance`:
// n . x <= n . b - clearance. A convex solid lies entirely on the far side of its tangent
// plane, and the segment (distance > clearance) on the near side, so the polytope contains the
// segment and keeps `clearance` from every obstacle. Every plane is at least (segment's
// clearance - clearance) from the segment, so consecutive polytopes share a ball of that radius
// around their common path vertex; the overlap is still checked with the body itself.
#pragma once

#include <stdexcept>
#include <vector>

#include "math/polytope.hpp"
#include "frontend/body_fit.hpp"
#include "frontend/obstacle_map.hpp"

namespace omnitraj {

class CorridorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CorridorOptions {
  double clearance = 0.05;    // m kept between every polytope and every obstacle (and bounds)
  double box_margin = 3.0;    // m the local box extends across the segment, to each side
  double end_margin = 1.0;    // m the local box extends beyond the segment's ends
  int ring_segments = 24;     // capsules per torus
  // The body must fit in each overlap (and at start and goal) with this much to spare; at
  // least the planner's safety margin (settings.safety_margin, 0.03 m).
  double joint_margin = 0.07;
};

struct Corridor {
  std::vector<ConvexPolytope> polytopes;  // one per path segment, in order
  std::vector<Vec3> path;                 // the polyline the polytopes were grown from
  std::vector<Vec4> attitudes;            // the body's at each path point (SE(3) paths only)
  std::vector<BodyFit> joints;            // where and how the body fits in each overlap
  int obstacles_considered = 0;           // convex solids tested (sum over polytopes)
};

// `path`: at least two points; `shape`: the body's vertices (body frame). The body must fit at
// the start (path.front(), start attitude) in the first polytope and at the goal in the last,
// and in every overlap at some attitude; otherwise CorridorError says where.
Corridor generate_corridor(const ObstacleMap& map, const std::vector<Vec3>& path,
                           const std::vector<Vec3>& shape, const CorridorOptions& options,
                           const Vec4& start_attitude = Vec4(1, 0, 0, 0),
                           const Vec4& goal_attitude = Vec4(1, 0, 0, 0));

}  // namespace omnitraj
