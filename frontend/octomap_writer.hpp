// OctoMap files from maps, for test worlds and for users who convert a mesh: the cells of an
// octree (leaves at `resolution`) that the map's obstacles touch are set occupied, the tree is
// pruned (8 occupied siblings become their parent) and written by liboctomap.
#pragma once

#include <string>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

// Writes `map`'s obstacles to `path` as .bt (binary) or .ot (full OcTree) by its extension,
// atomically (io/json_file.hpp, write_file_atomically). A cell (edge `resolution`, aligned to
// the octree's origin) is occupied when it touches a mesh triangle (closed sets, exact), when
// it shares volume with a box (a flat box: the cells on one side of its plane), or when its
// centre lies within half its diagonal of a cylinder or ring (the occupancy grid's test).
// The occupied cells hold every point of every obstacle. The bounds are not written (an
// octree has none). InputError on another extension, a resolution that is not finite and > 0,
// a map without obstacles, an obstacle beyond the octree's reach (+-32768 cells from the
// origin) or more than kMaxOctreeNodes cells to visit.
void write_octomap(const std::string& path, const ObstacleMap& map, double resolution);

}  // namespace omnitraj
