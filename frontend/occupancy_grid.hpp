// A voxel grid over the map's bounds in which a cell is blocked when some point of it may lie
// closer than `clearance` to an obstacle or to the bounds: the cell's centre is within
// clearance + half the cell diagonal. So every point of every free cell (its closure included)
// is at least `clearance` from every obstacle and from the bounds, which is what the path and
// the corridor seeds rely on.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // Rasterises `map` at `resolution` (m, cell edge) with `clearance` (m).
  OccupancyGrid(const ObstacleMap& map, double resolution, double clearance);

  const std::array<int, 3>& dims() const { return dims_; }
  double resolution() const { return h_; }
  double clearance() const { return clearance_; }
  const Vec3& origin() const { return origin_; }
  std::size_t size() const { return cells_.size(); }
  std::size_t blocked_count() const;

  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * dims_[1] + j) * dims_[0] + i;
  }
  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims_[0] && j < dims_[1] && k < dims_[2];
  }
  bool blocked(int i, int j, int k) const { return !inside(i, j, k) || cells_[index(i, j, k)]; }
  bool blocked(std::size_t idx) const { return cells_[idx] != 0; }
  // The cell holding p (may be outside the grid).
  std::array<int, 3> cell_of(const Vec3& p) const;
  Vec3 center(int i, int j, int k) const {
    return origin_ + h_ * Vec3(i + 0.5, j + 0.5, k + 0.5);
  }
  bool point_free(const Vec3& p) const {
    const auto c = cell_of(p);
    return !blocked(c[0], c[1], c[2]);
  }
  // True when every cell the segment a-b passes through is free (3-D DDA).
  bool segment_free(const Vec3& a, const Vec3& b) const;

 private:
  std::array<int, 3> dims_{0, 0, 0};
  Vec3 origin_ = Vec3::Zero();
  double h_ = 0.0;
  double clearance_ = 0.0;
  std::vector<std::uint8_t> cells_;
};

}  // namespace omnitraj
