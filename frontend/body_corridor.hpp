// A corridor around the body swept along a path in SE(3) (frontend/se3_search.hpp): one convex
// polytope per segment of the path, each holding the body at every pose sampled along its
// segment (positions straight, attitudes by slerp, steps of at most `sweep_step` of any body
// point), so that consecutive polytopes share the body at the path's joint pose.
//
// For a segment, S is the set of the body's vertices at those poses. Each convex obstacle near
// it is separated from the hull of S by the plane n . x <= min over the obstacle of n . x -
// clearance, with n the direction from S to the obstacle that GJK finds; the local box (S's
// bounding box, `box_margin` to each side, within the bounds less the clearance) closes the
// polytope. Every plane must leave S `segment_margin` inside it and the body at the segment's
// two end poses (the joints) `joint_margin`, checked on the vertices themselves; where an
// obstacle comes closer, the segment is split at its middle pose and both halves are grown
// again, up to `max_splits` times. What holds the body between two sampled poses is the
// optimiser's corridor term and the dense check, not this construction.
#pragma once

#include <vector>

#include "frontend/corridor_generator.hpp"

namespace omnitraj {

struct BodyCorridorOptions {
  CorridorOptions corridor;  // clearance, box_margin, ring_segments, joint_margin
  // m the swept body keeps inside every plane: at least the planner's safety margin.
  double segment_margin = 0.06;
  double sweep_step = 0.1;   // m: the most any body vertex moves between two sampled poses
  int max_splits = 6;        // halvings of one segment before giving up
};

// `positions` and `attitudes` ([w, x, y, z]): the path, at least two poses. The result's path
// and attitudes are the poses after the splits; joints[k] is the pose between polytopes k and
// k + 1 with the body's slack there. Throws CorridorError naming the segment and the obstacle.
Corridor generate_body_corridor(const ObstacleMap& map, const std::vector<Vec3>& positions,
                                const std::vector<Vec4>& attitudes, const std::vector<Vec3>& shape,
                                const BodyCorridorOptions& options);

}  // namespace omnitraj
