// The body swept along a trajectory as a mesh: the convex hull of the body's vertices placed at
// evenly spaced times, one closed polyhedron per instant, written as Wavefront OBJ (polygon
// faces, outward normals). Dense enough instances (dt of a few cm of motion) show the volume the
// body sweeps, as the paper's figure does.
#pragma once

#include <string>
#include <vector>

#include "math/triangle_mesh.hpp"
#include "problem/trajectory.hpp"

namespace omnitraj {

// Faces of the convex hull of `points` (at least 4, not coplanar) as polygons of point indices,
// counter-clockwise seen from outside.
std::vector<std::vector<int>> hull_faces(const std::vector<Vec3>& points);

struct SweptMeshInfo {
  int instances = 0, vertices = 0, faces = 0;
};

// Written atomically. `dt` > 0 between instances; both end points included.
SweptMeshInfo write_swept_body_obj(const std::string& path, const Trajectory& trajectory,
                                   const std::vector<Vec3>& shape, double dt);
// The same with the body's own mesh (a vehicle whose shape came from a mesh file) placed at
// each instance instead of its hull.
SweptMeshInfo write_swept_body_obj(const std::string& path, const Trajectory& trajectory,
                                   const TriangleMesh& body, double dt);

}  // namespace omnitraj
