// Any world file into a map, chosen by its extension (any case):
//   .json               an omnitraj-map/1 file (frontend/obstacle_map.hpp)
//   .bt, .ot            an OctoMap: its occupied leaves as boxes (frontend/octomap_reader.hpp)
//   .ply                a mesh when it has faces, else a point cloud
//   anything else assimp reads (.dae, .obj, .stl, .gltf, .glb, .fbx, .3ds, ...)   a mesh
//   .pcd, and any other name   a point cloud, voxelised (frontend/point_cloud.hpp; text
//                       "x y z" lines unless the extension says otherwise)
// A mesh's map keeps its triangles exactly; its bounds are `options.lo, hi`, or the mesh's box
// grown by `options.padding`, and the triangles wholly outside them are dropped.
#pragma once

#include <string>

#include "frontend/point_cloud.hpp"

namespace omnitraj {

ObstacleMap load_world(const std::string& path, const CloudMapOptions& options);

// What load_world() takes `path` for: "map", "octomap", "cloud" or "mesh" (by extension, and
// for PLY by its header).
std::string world_kind(const std::string& path);

// The map of a mesh: bounds as load_world() sets them, generator {"kind": "mesh", ...}.
ObstacleMap map_from_mesh(TriangleMesh mesh, const CloudMapOptions& options,
                          const std::string& source = "");

}  // namespace omnitraj
