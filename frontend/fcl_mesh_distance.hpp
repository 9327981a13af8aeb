// The body's convex hull against a mesh's triangles through FCL (libfcl-dev): the mesh in a
// bounding volume hierarchy (OBB + RSS), the body as the convex polyhedron of its hull
// (Qhull), distances by FCL's GJK, and in contact the penetration depth by its EPA. FCL stays
// inside this file's implementation (its headers are heavy).
#pragma once

#include <memory>
#include <vector>

#include "frontend/convex_obstacles.hpp"
#include "frontend/obstacle_map.hpp"

namespace omnitraj {

class FclMeshDistance {
 public:
  // `shape`: the body's vertices (body frame), at least four not in one plane.
  FclMeshDistance(const TriangleMesh& mesh, const std::vector<Vec3>& shape);
  ~FclMeshDistance();
  FclMeshDistance(FclMeshDistance&&) noexcept;
  FclMeshDistance& operator=(FclMeshDistance&&) noexcept;

  // The hull at (p, R) against the mesh: the least distance when apart (a lower bound: FCL's
  // GJK tolerance is taken off), else minus the penetration depth FCL's EPA reports (<= 0).
  // `face`: the nearest (or a touching) triangle, -1 when FCL names none.
  double signed_distance(const Vec3& p, const Mat3& R, int* face = nullptr) const;

  // The tolerance taken off FCL's distances (m).
  static constexpr double kTolerance = 1e-6;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// How deep the body's hull at (p, R) reaches into one convex solid that it touches (FCL's EPA
// on FCL's primitive of the solid): the check's hand-written GJK gives the clearance, and in
// contact this gives the depth (0 when they do not overlap).
class FclPenetration {
 public:
  explicit FclPenetration(const std::vector<Vec3>& shape);
  ~FclPenetration();
  double depth(const ConvexObstacle& solid, const Vec3& p, const Mat3& R) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omnitraj
