// A voxel grid over the map's bounds in which a cell is blocked when some point of it may lie
// closer than `clearance` to an obstacle or to the bounds: the cell's centre is within
// clearance + half the cell diagonal. So every point of every free cell (its closure included)
// is at least `clearance` from every obstacle and from the bounds, which is what the path and
// the corridor seeds rely on.
//
// A mesh's triangles block the cells they overlap when each cell is grown by `clearance` on
// every side (exact box-triangle overlap), which keeps the same promise.
//
// The cells are stored with a border one cell wide that is always blocked, so that a search
// can step to any of a cell's 26 neighbours by a fixed offset of its storage index without a
// bounds check (offset()).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "frontend/large_buffer.hpp"
#include "frontend/obstacle_map.hpp"

namespace omnitraj {

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // Rasterises `map` at `resolution` (m, cell edge) with `clearance` (m).
  OccupancyGrid(const ObstacleMap& map, double resolution, double clearance);

  const std::array<int, 3>& dims() const { return dims_; }  // without the border
  double resolution() const { return h_; }
  double clearance() const { return clearance_; }
  const Vec3& origin() const { return origin_; }
  std::size_t cell_count() const {  // cells of the map, without the border
    return static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  }
  std::size_t blocked_count() const;  // of the map's cells
  // Size of the storage (the border included): every index() is below it.
  std::size_t storage_size() const { return cells_.size(); }

  // Storage index of cell (i, j, k); valid for -1 <= i <= dims[0] (the border) and so on.
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k + 1) * (dims_[1] + 2) + (j + 1)) * (dims_[0] + 2) +
           (i + 1);
  }
  // index(i + di, j + dj, k + dk) - index(i, j, k).
  std::ptrdiff_t offset(int di, int dj, int dk) const {
    return (static_cast<std::ptrdiff_t>(dk) * (dims_[1] + 2) + dj) * (dims_[0] + 2) + di;
  }
  // The cell of a storage index (the inverse of index()).
  std::array<int, 3> cell_at(std::size_t idx) const;
  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims_[0] && j < dims_[1] && k < dims_[2];
  }
  bool blocked(int i, int j, int k) const { return !inside(i, j, k) || cells_[index(i, j, k)]; }
  bool blocked(std::size_t idx) const { return cells_[idx] != 0; }
  // The storage: 1 = blocked (the border included), 0 = free.
  const std::uint8_t* cells() const { return cells_.data(); }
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
  // Marks cells (i, j, k0..k1) blocked, k clamped to the grid.
  void block_column(int i, int j, int k0, int k1);

  std::array<int, 3> dims_{0, 0, 0};
  Vec3 origin_ = Vec3::Zero();
  double h_ = 0.0;
  double clearance_ = 0.0;
  std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>> cells_;

  friend class GridRasteriser;
};

// Whether the closed triangle (a, b, c) and the closed box centre +- half meet (separating
// axes; exact up to rounding).
bool triangle_box_overlap(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& centre,
                          const Vec3& half);

}  // namespace omnitraj
