// The obstacle check of a trajectory against the map itself (not the corridor): on dense
// samples, the distance between the whole body (the convex hull of its vertices, so edges and
// faces count, not only vertices) and every nearby obstacle, by GJK against cylinders and
// boxes as they are and tori as a fine capsule cover (which contains the torus), by FCL against
// a mesh's triangles (frontend/fcl_mesh_distance.hpp), and the body's vertices against the
// bounds. Distances are lower
// bounds, so "collision-free" never passes a body that touches an obstacle at a sample. A sample
// whose clearance the computed samples around it bound above 0 and above the least clearance is
// counted without its distances (map_check.cpp); the report is the one computing every sample
// would give.
// (The capsules stick out of a torus by at most 2 R (1 - cos(pi / segments)), 1.5e-4 R at 256.)
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "problem/trajectory.hpp"
#include "frontend/convex_obstacles.hpp"
#include "frontend/fcl_mesh_distance.hpp"

namespace omnitraj {

struct MapCheckOptions {
  double dt = 0.01;          // s between samples (and both end points)
  int ring_segments = 256;   // capsules per torus
  double exact_within = 0.5; // m: clearances above this are reported as "at least this"
};

struct MapCheckReport {
  bool collision_free = true;  // no sample touches an obstacle or leaves the bounds
  double min_clearance = 0.0;  // m, over samples, obstacles and bounds (a lower bound);
                               // in contact, minus FCL's penetration depth (or 0)
  double at_time = 0.0;
  std::string nearest;         // "cylinders[3]", "rings[0]", "boxes[1]" or "bounds"
  int samples = 0;
  int colliding_samples = 0;
  double first_collision = -1.0;  // s, -1 when none
  std::string describe() const;
};

class MapChecker {
 public:
  MapChecker(const ObstacleMap& map, std::vector<Vec3> shape, const MapCheckOptions& options);
  // Clearance of the body at (p, R); sets `nearest` to the obstacle index (-1 for the bounds).
  double clearance(const Vec3& p, const Mat3& R, int* nearest = nullptr) const;
  MapCheckReport check(const Trajectory& trajectory) const;
  // Poses given by the caller (times ascending, unit quaternions [w, x, y, z]).
  MapCheckReport check(const std::vector<double>& t, const std::vector<Vec3>& p,
                       const std::vector<Vec4>& q) const;
  const ObstacleMap& map() const { return map_; }

 private:
  std::pair<const int*, const int*> bucket(const Vec3& p) const;  // the solids near p's cell
  void place(const Vec3& p, const Mat3& R, std::vector<Vec3>& world) const;  // the vertices
  const ObstacleMap& map_;
  std::vector<Vec3> shape_;
  MapCheckOptions options_;
  double body_radius_ = 0.0;
  std::vector<ConvexObstacle> solids_;
  double cell_ = 2.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> bucket_start_;   // cell c's solids: bucket_solids_[start[c] .. start[c + 1])
  std::vector<int> bucket_solids_;
  std::optional<FclMeshDistance> mesh_;  // the map's triangles, when it has any
  FclPenetration penetration_;           // the depth into a solid the body touches
  int mesh_first_ = 0;                   // obstacle index of the mesh's face 0
  mutable std::vector<Vec3> world_;  // scratch: the body's vertices in the world
};

}  // namespace omnitraj
