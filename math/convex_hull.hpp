// The convex hull of a point set through Qhull (libqhull-dev): the body's shape for FCL (a
// polyhedron needs its faces) and a mesh file's vehicle shape (its hull's vertices).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace omnitraj {

struct ConvexHull {
  std::vector<Vec3> vertices;                 // the hull's vertices (a subset of the points)
  std::vector<std::array<int, 3>> triangles;  // into vertices, counter-clockwise seen from outside
};

// Needs at least four points not in one plane; otherwise std::invalid_argument saying so
// (`what` names the points in the message, e.g. "vehicle.shape").
ConvexHull convex_hull(const std::vector<Vec3>& points, const std::string& what = "the points");

}  // namespace omnitraj
