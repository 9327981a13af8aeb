// The project's solids and body as FCL's objects (libfcl-dev): the one conversion that the
// obstacle check (frontend/fcl_mesh_distance.cpp), its agreement test and its benchmark use.
// Includes FCL's headers: only for the code that talks to FCL itself.
#pragma once

#include <memory>
#include <vector>

#include <fcl/fcl.h>

#include "frontend/convex_obstacles.hpp"

namespace omnitraj {

// The convex polyhedron of the hull of `shape` (faces from Qhull, outward).
std::shared_ptr<fcl::Convexd> fcl_hull(const std::vector<Vec3>& shape);

// A solid as FCL's primitive (a box, a cylinder or a capsule about its own centre, a triangle
// as a one-triangle BVH), placed by `T`.
std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry(const ConvexObstacle& solid,
                                                      fcl::Transform3d& T);

// A mesh's triangles in one bounding volume hierarchy (OBB + RSS).
std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> fcl_mesh(const TriangleMesh& mesh);

inline fcl::Transform3d fcl_pose(const Vec3& p, const Mat3& R) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

}  // namespace omnitraj
