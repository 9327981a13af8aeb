#include "frontend/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace omnitraj {
namespace {

// Marks every cell whose centre is within `reach` of the solid, visiting only the cells of
// the solid's bounding box grown by `reach`.
template <class Solid>
void rasterise(const Solid& solid, const Vec3& box_lo, const Vec3& box_hi, double reach,
               const OccupancyGrid& g, std::vector<std::uint8_t>& cells) {
  const auto& d = g.dims();
  const auto lo = g.cell_of(box_lo - Vec3::Constant(reach));
  const auto hi = g.cell_of(box_hi + Vec3::Constant(reach));
  for (int k = std::max(0, lo[2]); k <= std::min(d[2] - 1, hi[2]); ++k)
    for (int j = std::max(0, lo[1]); j <= std::min(d[1] - 1, hi[1]); ++j)
      for (int i = std::max(0, lo[0]); i <= std::min(d[0] - 1, hi[0]); ++i) {
        const std::size_t idx = g.index(i, j, k);
        if (!cells[idx] && distance(solid, g.center(i, j, k)) <= reach) cells[idx] = 1;
      }
}

}  // namespace

OccupancyGrid::OccupancyGrid(const ObstacleMap& map, double resolution, double clearance)
    : origin_(map.lo), h_(resolution), clearance_(clearance) {
  if (!(resolution > 0.0) || !(clearance >= 0.0))
    throw std::invalid_argument("occupancy grid: need resolution > 0 and clearance >= 0");
  const Vec3 size = map.hi - map.lo;
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(1, static_cast<int>(std::ceil(size[a] / h_ - 1e-9)));
    cells *= dims_[a];
  }
  if (cells > 4e8)
    throw std::invalid_argument(fmt::format(
        "occupancy grid: {:.3g} cells at {} m is too many; use a coarser resolution", cells,
        resolution));
  cells_.assign(static_cast<std::size_t>(cells), 0);
  const double reach = clearance + 0.5 * std::sqrt(3.0) * h_;

  // The bounds: a centre closer than `reach` to a face (or beyond it) is blocked.
  for (int k = 0; k < dims_[2]; ++k)
    for (int j = 0; j < dims_[1]; ++j)
      for (int i = 0; i < dims_[0]; ++i) {
        const Vec3 c = center(i, j, k);
        const double inner = std::min((c - map.lo).minCoeff(), (map.hi - c).minCoeff());
        if (inner < reach) cells_[index(i, j, k)] = 1;
      }
  for (const auto& c : map.cylinders)
    rasterise(c, Vec3(c.center.x() - c.radius, c.center.y() - c.radius, c.z0),
              Vec3(c.center.x() + c.radius, c.center.y() + c.radius, c.z1), reach, *this, cells_);
  for (const auto& r : map.rings) {
    // Extent of the torus along each world axis: radius * sqrt(1 - axis_a^2) + thickness.
    Vec3 ext;
    for (int a = 0; a < 3; ++a)
      ext[a] = r.radius * std::sqrt(std::max(0.0, 1.0 - r.axis[a] * r.axis[a])) + r.thickness;
    rasterise(r, r.center - ext, r.center + ext, reach, *this, cells_);
  }
  for (const auto& b : map.boxes) rasterise(b, b.min, b.max, reach, *this, cells_);
}

std::size_t OccupancyGrid::blocked_count() const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), 1));
}

std::array<int, 3> OccupancyGrid::cell_of(const Vec3& p) const {
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a) {
    const double u = std::floor((p[a] - origin_[a]) / h_);
    c[a] = static_cast<int>(std::clamp(u, -1e9, 1e9));
  }
  return c;
}

bool OccupancyGrid::segment_free(const Vec3& a, const Vec3& b) const {
  std::array<int, 3> c = cell_of(a);
  const std::array<int, 3> last = cell_of(b);
  if (blocked(c[0], c[1], c[2])) return false;
  const Vec3 d = b - a;
  std::array<int, 3> step;
  Vec3 t_max, t_delta;
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 0) {
      step[k] = 1;
      t_max[k] = (origin_[k] + (c[k] + 1) * h_ - a[k]) / d[k];
      t_delta[k] = h_ / d[k];
    } else if (d[k] < 0) {
      step[k] = -1;
      t_max[k] = (origin_[k] + c[k] * h_ - a[k]) / d[k];
      t_delta[k] = -h_ / d[k];
    } else {
      step[k] = 0;
      t_max[k] = std::numeric_limits<double>::infinity();
      t_delta[k] = std::numeric_limits<double>::infinity();
    }
  }
  // Walk until the cell of b; the step count bound guards against rounding at the end.
  const int max_steps = std::abs(last[0] - c[0]) + std::abs(last[1] - c[1]) +
                        std::abs(last[2] - c[2]) + 3;
  for (int n = 0; n < max_steps && c != last; ++n) {
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    if (t_max[axis] > 1.0) break;
    c[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    if (blocked(c[0], c[1], c[2])) return false;
  }
  return !blocked(last[0], last[1], last[2]);
}

}  // namespace omnitraj
