// Meshes through assimp (COLLADA, OBJ, STL, PLY, glTF and every other format it reads): the
// triangles of every node, each in the world by its node's transform chain, in metres, with z
// up. Units: assimp applies COLLADA's <unit meter> itself, and glTF is in metres by its
// specification; OBJ, STL and PLY carry none, so `scale` (applied after) says what they are
// in. The up axis: assimp turns COLLADA (whatever its <up_axis>) and glTF to y up, which
// "auto" turns to z up; the other formats are taken as z up unless `up_axis` says otherwise.
#pragma once

#include <string>

#include "math/triangle_mesh.hpp"

namespace omnitraj {

struct MeshReadOptions {
  double scale = 1.0;        // multiplies every coordinate (after the file's own units)
  std::string up_axis = "auto";  // auto | x | y | z: the file's up axis, turned to z
};

// The element counts a PLY file's header declares (up to its end or kMaxPlyHeaderBytes): a
// PLY with faces is a mesh, one without a cloud.
struct PlyCounts {
  unsigned long long vertices = 0, faces = 0;
  bool negative = false;  // some element's count is negative
};
PlyCounts ply_declared_counts(const std::string& path);

// Whether assimp reads files with this name's extension (any case).
bool is_mesh_file(const std::string& path);

// InputError(path, field, problem) on an unreadable file, a format assimp does not read, no
// triangles, a non-finite vertex, or more than kMaxMeshFaces triangles. Points and lines in
// the file are skipped (they bound nothing); degenerate triangles are kept (they are segments).
TriangleMesh read_mesh_file(const std::string& path, const MeshReadOptions& options = {});

// The up-axis rotation read_mesh_file applies for `up_axis` and the file's extension.
Mat3 mesh_up_rotation(const std::string& path, const std::string& up_axis);

}  // namespace omnitraj
