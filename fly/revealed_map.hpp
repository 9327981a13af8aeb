// What the range sensor has revealed of the world: the voxels its returns fell in, and from
// them the map the front end plans in around the vehicle. Space no return fell in counts as
// free (the planner is optimistic about what it has not seen; the next scans correct it).
#pragma once

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

class RevealedMap {
 public:
  // The world's bounds (known: floor, ceiling, walls) and the voxel edge, m.
  RevealedMap(const Vec3& lo, const Vec3& hi, double voxel);

  void add(const std::vector<Vec3>& points);  // points outside the bounds are dropped
  int voxels() const { return static_cast<int>(cells_.size()); }

  // The revealed voxels within [lo, hi] (clipped to the world's bounds) as boxes, that box
  // being the map's bounds: the local map of a replan.
  ObstacleMap local(const Vec3& lo, const Vec3& hi) const;
  // Every revealed voxel, in the world's bounds.
  ObstacleMap all() const { return local(lo_, hi_); }

 private:
  std::uint64_t key(const Eigen::Vector3i& c) const;
  Eigen::Vector3i cell_of(std::uint64_t key) const;

  Vec3 lo_, hi_;
  double voxel_;
  std::unordered_set<std::uint64_t> cells_;
};

}  // namespace omnitraj
