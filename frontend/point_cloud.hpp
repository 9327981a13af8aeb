// Maps from point clouds, so that a real scan can be planned in: points from a text file
// ("x y z" per line; '#' comments, commas allowed, further columns ignored) or a PLY file
// (ascii, binary_little_endian or binary_big_endian; the vertex element's x, y, z) or a PCD
// file (PCL's format, frontend/pcd_reader.hpp: ascii, binary or binary_compressed; x, y, z,
// NaN points dropped), turned into occupied voxels, merged greedily into few boxes. Each point
// lies in some box, so a corridor free of the boxes is free of the points.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

// By extension: ".ply" (any case) is PLY, ".pcd" (any case) PCD, anything else text.
// InputError(path, where, problem) on unreadable or malformed input (and on an empty cloud).
std::vector<Vec3> read_point_cloud(const std::string& path);
// The same, but a cloud of more than kMaxCloudPoints points is reduced to the corners of the
// cells of `reduce_voxel` (> 0) that its points fill, which voxelise at that voxel to every
// voxel the cloud's points lie in (frontend/cloud_sink.hpp), instead of refused.
std::vector<Vec3> read_point_cloud(const std::string& path, double reduce_voxel);

// How a file becomes a map (clouds, and meshes and OctoMaps through load_world()).
struct CloudMapOptions {
  double voxel = 0.1;         // m
  std::optional<Vec3> lo, hi; // bounds; default: the points' bounding box grown by `padding`
  double padding = 1.0;       // m
  double scale = 1.0;             // meshes: multiplies every coordinate (io/mesh_reader.hpp)
  std::string up_axis = "auto";   // meshes: the file's up axis, turned to z
};

// Points outside explicit bounds are dropped.
ObstacleMap map_from_points(const std::vector<Vec3>& points, const CloudMapOptions& options);

}  // namespace omnitraj

namespace omnitraj {

// The same as load_world() (frontend/world_reader.hpp), which it forwards to; kept for the
// callers written when only maps and clouds were read.
ObstacleMap load_map_or_cloud(const std::string& path, const CloudMapOptions& options);

}  // namespace omnitraj
