// Maps from OctoMap files (liboctomap's .bt binary and .ot full formats): every occupied leaf
// becomes one box of the map at its own depth, so a pruned leaf (8^k cells of one value) stays
// one box. The file is checked (frontend/octomap_stream.hpp) before liboctomap reads it.
#pragma once

#include <string>

#include "frontend/obstacle_map.hpp"
#include "frontend/point_cloud.hpp"

namespace omnitraj {

// Whether the name ends in .bt or .ot (any case).
bool is_octomap_file(const std::string& path);

// Reads an OcTree from a .bt file, or an OcTree, ColorOcTree or OcTreeStamped from an .ot file
// (by extension). Bounds: options.lo / options.hi when given (boxes wholly outside them are
// dropped), else the occupied leaves' bounding box grown by options.padding; options.voxel is
// not used (the tree's leaves are the voxels). map.generator = {"kind": "octomap", "file",
// "resolution", "leaves" (the file's occupied leaves)}. InputError(path, where, problem) on an
// unreadable, malformed or hostile file (octomap_stream.hpp), more than kMaxOctreeLeaves
// occupied leaves, or none.
ObstacleMap map_from_octomap(const std::string& path, const CloudMapOptions& options);

}  // namespace omnitraj
