// The map's obstacles as convex solids, for the corridor generator and the obstacle check:
// cylinders, boxes and a mesh's triangles as they are, each torus covered by capsules (one per
// chord of its centre circle, radius thickness + sagitta, so that their union contains the whole
// torus).
#pragma once

#include <vector>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

struct ConvexObstacle {
  enum class Kind { cylinder, capsule, box, triangle };
  Kind kind = Kind::box;
  // cylinder: axis from a to b (vertical), radius; capsule: segment a-b, radius;
  // box: a = min, b = max; triangle: a, b, c.
  Vec3 a = Vec3::Zero(), b = Vec3::Zero(), c = Vec3::Zero();
  double radius = 0.0;
  int source = -1;          // index of the map obstacle it covers (ObstacleMap::obstacle_name)
  Vec3 lo, hi;              // axis-aligned bounding box

  // The point of the solid nearest to p (p itself when inside).
  Vec3 project(const Vec3& p) const;
  // argmax over the solid of d . x (any maximiser).
  Vec3 support(const Vec3& d) const;
  // min over the solid of n . x.
  double min_along(const Vec3& n) const { return n.dot(support(-n)); }
};

// `ring_segments` chords per torus (>= 8).
std::vector<ConvexObstacle> convex_cover(const ObstacleMap& map, int ring_segments);

// The sagitta R (1 - cos(pi / segments)) by which convex_cover widens the capsules of a torus
// of major radius R; the capsules stick out of the torus by at most twice that (inside a
// chord's middle).
double ring_cover_excess(double R, int segments);

// Closest points of the segment p-q and the solid: returns the distance, sets the points.
// Exact for a triangle (the segment against its face, its ends and its edges); for the other
// solids closest_points_search().
double closest_points(const ConvexObstacle& o, const Vec3& p, const Vec3& q, Vec3& on_segment,
                      Vec3& on_solid);
// The same by golden-section search over the segment parameter on the convex squared distance
// (any solid; to about 1e-12 of the segment).
double closest_points_search(const ConvexObstacle& o, const Vec3& p, const Vec3& q,
                             Vec3& on_segment, Vec3& on_solid);

}  // namespace omnitraj
