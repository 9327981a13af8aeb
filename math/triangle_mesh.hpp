// A triangle soup as read from a mesh file (io/mesh_reader.hpp): each face is the closed
// triangle of its three vertices. In a map (frontend/obstacle_map.hpp) a mesh is a surface,
// not a solid: the inside of a closed mesh is not an obstacle, and a path cannot reach it from
// outside without crossing the surface.
#pragma once

#include <array>
#include <vector>

#include "core/types.hpp"

namespace omnitraj {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;  // indices into vertices
  bool empty() const { return faces.empty(); }
};

}  // namespace omnitraj
