#include "frontend/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <fmt/format.h>

namespace omnitraj {

// Marks the cells whose centre is within `reach` of a solid, the same cells as testing every
// one with distance(solid, centre) <= reach. Cylinders and boxes are convex, so the blocked
// cells of one column (i, j) are one run in k: it is estimated from the distance across the
// column, then its two ends are settled by that exact test. A cylinder that spans every layer
// is a prism, settled row by row in one layer. Rings (tori) are visited cell by cell inside
// their bounding box, and only the cells near their surface ask the exact test.
class GridRasteriser {
 public:
  GridRasteriser(OccupancyGrid& g, double reach) : g_(g), reach_(reach) {}

  void bounds(const ObstacleMap& map) {
    std::array<int, 3> first{}, last{};
    for (int a = 0; a < 3; ++a) {
      // Free along axis a: centre at least `reach` inside both faces.
      auto inner = [&](int i) {
        const double c = g_.origin_[a] + g_.h_ * (i + 0.5);
        return std::min(c - map.lo[a], map.hi[a] - c) >= reach_;
      };
      const int n = g_.dims_[a];
      int lo = std::clamp(static_cast<int>(std::ceil(reach_ / g_.h_ - 0.5)), 0, n);
      int hi = std::clamp(static_cast<int>(std::floor((map.hi[a] - map.lo[a] - reach_) / g_.h_ - 0.5)), -1, n - 1);
      while (lo < n && !inner(lo)) ++lo;
      while (lo > 0 && inner(lo - 1)) --lo;
      while (hi >= 0 && !inner(hi)) --hi;
      while (hi + 1 < n && inner(hi + 1)) ++hi;
      first[a] = lo, last[a] = hi;
    }
    free_first_ = first, free_last_ = last;
    // Everything (the border included) starts blocked (the constructor); clear the inner box.
    if (first[0] > last[0]) return;
    for (int k = first[2]; k <= last[2]; ++k)
      for (int j = first[1]; j <= last[1]; ++j)
        std::memset(&g_.cells_[g_.index(first[0], j, k)], 0,
                    static_cast<std::size_t>(last[0] - first[0] + 1));
  }

  void cylinder(const Cylinder& c) {
    const int nk = g_.dims_[2];
    if (c.z0 <= g_.center(0, 0, 0).z() && c.z1 >= g_.center(0, 0, nk - 1).z()) return prism(c);
    columns(Vec3(c.center.x() - c.radius, c.center.y() - c.radius, c.z0),
            Vec3(c.center.x() + c.radius, c.center.y() + c.radius, c.z1), [&](int i, int j) {
              // x and y are fixed along a column: the radial part of distance(c, centre) once,
              // then per cell its axial part (the same operations as distance()).
              const double radial = cylinder_radial(c, g_.center(i, j, 0));
              const auto in = [this, &c, radial, i, j](int k) {
                return cylinder_distance(radial, cylinder_axial(c, g_.center(i, j, k).z())) <=
                       reach_;
              };
              return std::make_pair(radial, in);
            });
  }

  // A cylinder that spans every layer's centre (the paper's, as tall as the map):
  // cylinder_axial() is 0 at every cell, so a column is within reach at every layer or at
  // none. In each row the columns within reach are one run (the test grows with |x - cx|):
  // estimated from the disc of radius radius + reach, settled in the bottom layer like a
  // column's run, and written layer by layer as a run of bytes.
  void prism(const Cylinder& c) {
    const double ro = c.radius + reach_;
    const auto a = clamped(g_.cell_of(Vec3(c.center.x() - ro, c.center.y() - ro, 0.0)));
    const auto b = clamped(g_.cell_of(Vec3(c.center.x() + ro, c.center.y() + ro, 0.0)));
    const int nk = g_.dims_[2];
    const std::ptrdiff_t layer = g_.offset(0, 0, 1);
    const double inv_h = 1.0 / g_.h_;
    const std::uint8_t* end = g_.cells_.data() + g_.cells_.size();
    for (int j = a[1]; j <= b[1]; ++j) {
      const double dy = g_.center(0, j, 0).y() - c.center.y();
      // The radial distance is at least |dy| - radius, so no column of the row is within
      // reach (the margin covers rounding at the map's coordinates, even far from 0).
      if (std::abs(dy) - ro > 1e-9 * (1.0 + std::abs(c.center.y()))) continue;
      const double w = std::sqrt(std::max(0.0, ro * ro - dy * dy));
      int i0 = static_cast<int>(std::ceil((c.center.x() - w - g_.origin_.x()) * inv_h - 0.5)) - 1;
      int i1 = static_cast<int>(std::floor((c.center.x() + w - g_.origin_.x()) * inv_h - 0.5)) + 1;
      i0 = std::max(i0, a[0]), i1 = std::min(i1, b[0]);
      const auto in = [&](int i) { return distance(c, g_.center(i, j, 0)) <= reach_; };
      if (!settle_run(i0, i1, a[0], b[0], in)) continue;
      std::uint8_t* p = &g_.cells_[g_.index(i0, j, 0)];
      const auto n = static_cast<std::size_t>(i1 - i0 + 1);
      for (int k = 0; k < nk; ++k, p += layer) block_bytes(p, n, end);
    }
  }

  // Sets the n bytes at p to 1 (blocked). A cylinder's rows are short (about 11 cells in the
  // paper's maps, 30 layers each), where a call to memset costs more than the writing: up to
  // 16 bytes are set by OR-ing a mask into one 16-byte load and store, which writes back the
  // bytes past the run unchanged (when they lie inside the storage, before `end`).
  static void block_bytes(std::uint8_t* p, std::size_t n, const std::uint8_t* end) {
#if defined(__SSE2__)
    alignas(16) static constexpr std::uint8_t kOnes[32] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
                                                           1, 1, 1, 1, 1};  // then 16 zeros
    if (n <= 16 && end - p >= 16) {
      const __m128i mask =
          _mm_loadu_si128(reinterpret_cast<const __m128i*>(kOnes + 16 - n));  // n ones first
      __m128i* q = reinterpret_cast<__m128i*>(p);
      _mm_storeu_si128(q, _mm_or_si128(_mm_loadu_si128(q), mask));
      return;
    }
#endif
    std::memset(p, 1, n);
  }

  void box(const Box& b) {
    columns(b.min, b.max, [&](int i, int j) {
      const Vec3 c = g_.center(i, j, 0);
      const double dx = std::max({0.0, b.min.x() - c.x(), c.x() - b.max.x()});
      const double dy = std::max({0.0, b.min.y() - c.y(), c.y() - b.max.y()});
      const auto in = [this, &b, i, j](int k) { return distance(b, g_.center(i, j, k)) <= reach_; };
      return std::make_pair(std::sqrt(dx * dx + dy * dy), in);
    });
  }

  // A mesh's triangle blocks the cells it overlaps when each cell is grown by the clearance on
  // every side. That box holds every point within `clearance` of the cell, so a free cell keeps
  // the clearance as the other solids' cells do, with fewer cells blocked than the centre's
  // reach would block. Exact, column by column: the triangle clipped to a column's (grown)
  // x-y square is a convex polygon, and a cell of the column meets the triangle exactly when
  // its z-range meets the polygon's; the clip to a row's y-slab is shared by its columns.
  // (triangle_box_overlap, the separating-axis test, decides the same question one box at a
  // time; the tests hold the two to each other.)
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const double half = 0.5 * g_.h_ + g_.clearance_;
    const Vec3 lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    // Only the cells the bounds left free can change: a triangle in the bounds' blocked
    // margin (a floor or a ceiling at the bounds) adds nothing.
    auto p = g_.cell_of(lo - Vec3::Constant(g_.clearance_));
    auto q = g_.cell_of(hi + Vec3::Constant(g_.clearance_));
    for (int k = 0; k < 3; ++k) {
      p[k] = std::max(p[k], free_first_[k]), q[k] = std::min(q[k], free_last_[k]);
      if (p[k] > q[k]) return;
    }
    const int k_first = free_first_[2], k_last = free_last_[2];
    const double inv_h = 1.0 / g_.h_, oz = g_.origin_.z();
    const std::ptrdiff_t step = g_.offset(0, 0, 1);
    // Horizontal (the floors and ceilings of most meshes): the same cells in every column it
    // meets.
    const bool flat = a.z() == b.z() && b.z() == c.z();
    const int flat_k0 = std::max(k_first, static_cast<int>(std::ceil((a.z() - half - oz) * inv_h - 0.5)));
    const int flat_k1 = std::min(k_last, static_cast<int>(std::floor((a.z() + half - oz) * inv_h - 0.5)));
    // Slabs across the thinner horizontal axis A first, columns along the other (B) within
    // them. A slab that holds the whole triangle (a wall's face: most of its slabs do) clips
    // nothing, so its columns' runs are the same in each such slab: found once, then copied.
    const int A = hi.x() - lo.x() < hi.y() - lo.y() ? 0 : 1, B = 1 - A;
    const double oa = g_.origin_[A], ob = g_.origin_[B];
    const auto cell = [&](int ia, int ib, int k) {
      return A == 0 ? g_.index(ia, ib, k) : g_.index(ib, ia, k);
    };
    Polygon tri, low, slab, left, col;
    tri.n = 3, tri.v[0] = a, tri.v[1] = b, tri.v[2] = c;
    std::vector<std::array<int, 2>>& whole = whole_runs_;  // runs of a whole-triangle slab
    bool whole_ready = false;
    int whole_b0 = 0;
    for (int ia = p[A]; ia <= q[A]; ++ia) {
      const double ca = oa + g_.h_ * (ia + 0.5);
      const bool holds_all = lo[A] >= ca - half && hi[A] <= ca + half;
      if (!holds_all) {
        clip(tri, A, ca - half, +1, low);
        clip(low, A, ca + half, -1, slab);
        if (slab.n == 0) continue;
      }
      const Polygon& in = holds_all ? tri : slab;
      // Only the columns whose grown square meets the slab's extent along B can meet it.
      double b0 = in.v[0][B], b1 = b0;
      for (int k = 1; k < in.n; ++k) b0 = std::min(b0, in.v[k][B]), b1 = std::max(b1, in.v[k][B]);
      const int i0 = std::max(p[B], static_cast<int>(std::ceil((b0 - half - ob) * inv_h - 0.5)));
      const int i1 = std::min(q[B], static_cast<int>(std::floor((b1 + half - ob) * inv_h - 0.5)));
      if (i0 > i1) continue;
      if (flat) {
        // A horizontal triangle: the slab's polygon is convex, so every column of [i0, i1]
        // meets it, at the triangle's one height.
        for (int ib = i0; ib <= i1; ++ib) {
          std::uint8_t* p8 = &g_.cells_[cell(ia, ib, flat_k0)];
          for (int k = flat_k0; k <= flat_k1; ++k, p8 += step) *p8 = 1;
        }
        continue;
      }
      const auto run = [&](int ib) -> std::array<int, 2> {
        const double cb = ob + g_.h_ * (ib + 0.5);
        clip(in, B, cb - half, +1, left);
        clip(left, B, cb + half, -1, col);
        if (col.n == 0) return {1, 0};
        double z0 = col.v[0].z(), z1 = z0;
        for (int k = 1; k < col.n; ++k) z0 = std::min(z0, col.v[k].z()), z1 = std::max(z1, col.v[k].z());
        // Cells k with centre + half >= z0 and centre - half <= z1.
        return {std::max(k_first, static_cast<int>(std::ceil((z0 - half - oz) * inv_h - 0.5))),
                std::min(k_last, static_cast<int>(std::floor((z1 + half - oz) * inv_h - 0.5)))};
      };
      if (holds_all && !whole_ready) {
        whole.clear();
        for (int ib = i0; ib <= i1; ++ib) whole.push_back(run(ib));
        whole_ready = true, whole_b0 = i0;
      }
      for (int ib = i0; ib <= i1; ++ib) {
        const std::array<int, 2> r = holds_all ? whole[static_cast<std::size_t>(ib - whole_b0)] : run(ib);
        if (r[0] > r[1]) continue;
        std::uint8_t* p8 = &g_.cells_[cell(ia, ib, r[0])];
        for (int k = r[0]; k <= r[1]; ++k, p8 += step) *p8 = 1;
      }
    }
  }

  void ring(const Ring& r) {
    // Extent of the torus along each world axis: radius * sqrt(1 - axis_a^2) + thickness.
    Vec3 ext;
    for (int a = 0; a < 3; ++a)
      ext[a] = r.radius * std::sqrt(std::max(0.0, 1.0 - r.axis[a] * r.axis[a])) + r.thickness;
    const auto lo = clamped(g_.cell_of(r.center - ext - Vec3::Constant(reach_)));
    const auto hi = clamped(g_.cell_of(r.center + ext + Vec3::Constant(reach_)));
    // distance(r, p) = max(0, sqrt(off^2 + h^2) - thickness), h along the axis and off =
    // radial - radius across it. A cell is settled here from h and radial^2 = |u|^2 - h^2
    // (one square root, not distance()'s two and a norm) when (off^2 + h^2) is beyond
    // (thickness + reach)^2 on either side by more than rounding could move it; the margins
    // (1e-6, relative and in m^2) send the cells near the surface to distance() itself.
    const double rho = r.thickness + reach_, rho2 = rho * rho;
    const double out2 = rho2 * (1.0 + 1e-6) + 1e-6, in2 = rho2 * (1.0 - 1e-6) - 1e-6;
    const double h_out = std::sqrt(out2);
    // In locals: the cells are bytes, which may alias anything, so the compiler would reload
    // the grid's members after every write. p is centre(i, j, k), the same operations.
    const Vec3 origin = g_.origin_, cen = r.center, axis = r.axis;
    const double h_cell = g_.h_, radius = r.radius, reach = reach_;
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j) {
        std::uint8_t* row = &g_.cells_[g_.index(0, j, k)];
        for (int i = lo[0]; i <= hi[0]; ++i) {
          if (row[i]) continue;
          const Vec3 p = origin + h_cell * Vec3(i + 0.5, j + 0.5, k + 0.5), u = p - cen;
          const double h = u.dot(axis);
          if (std::abs(h) > h_out) continue;
          const double off = std::sqrt(std::max(0.0, u.squaredNorm() - h * h)) - radius;
          const double d2 = off * off + h * h;
          if (d2 > out2) continue;
          if (d2 < in2 || distance(r, p) <= reach) row[i] = 1;
        }
      }
  }

 private:
  // A convex polygon of at most 7 vertices: a triangle clipped by up to four planes.
  struct Polygon {
    Vec3 v[8];
    int n = 0;
  };
  // The part of `in` with sign * (x[axis] - at) >= 0 (Sutherland-Hodgman against one plane),
  // into `out` (not `in`).
  static void clip(const Polygon& in, int axis, double at, double sign, Polygon& out) {
    out.n = 0;
    for (int k = 0; k < in.n; ++k) {
      const Vec3& u = in.v[k];
      const Vec3& w = in.v[k + 1 < in.n ? k + 1 : 0];
      const double du = sign * (u[axis] - at), dw = sign * (w[axis] - at);
      if (du >= 0.0) out.v[out.n++] = u;
      if ((du >= 0.0) != (dw >= 0.0)) {
        Vec3 x = u + (w - u) * (du / (du - dw));
        x[axis] = at;  // on the plane exactly, whatever the rounding
        out.v[out.n++] = x;
      }
    }
  }

  std::array<int, 3> clamped(std::array<int, 3> c) const {
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(c[a], 0, g_.dims_[a] - 1);
    return c;
  }

  // The run of cells t in [first, last] with in(t), when in() holds on one run: from an
  // estimate [t0, t1] (within [first, last]) that overlaps the run or borders it, t0 goes up
  // to the run's first cell, or down while the cells below are in, and t1 likewise; in() is
  // asked at no cell twice (it is the costly part). False when the run is empty.
  template <class In>
  static bool settle_run(int& t0, int& t1, int first, int last, In&& in) {
    if (t0 > t1) return false;
    if (in(t0)) {
      while (t0 > first && in(t0 - 1)) --t0;
    } else {
      do ++t0;
      while (t0 <= t1 && !in(t0));
      if (t0 > t1) return false;
    }
    if (t1 == t0 || in(t1)) {  // in(t0) holds
      while (t1 < last && in(t1 + 1)) ++t1;
    } else {
      do --t1;
      while (!in(t1));  // stops at t0 at the latest
    }
    return true;
  }

  // For a convex solid with bounding box [lo, hi]: column(i, j) gives the horizontal distance
  // from the column to the solid's shadow (across) and the exact test of the column's cells,
  // in(k) = distance(solid, centre(i, j, k)) <= reach. The centres within reach are those with
  // |dz| <= sqrt(reach^2 - across^2) of [lo.z, hi.z]: an estimate, settled by settle_run.
  template <class Column>
  void columns(const Vec3& lo, const Vec3& hi, Column column) {
    const auto a = clamped(g_.cell_of(lo - Vec3::Constant(reach_)));
    const auto b = clamped(g_.cell_of(hi + Vec3::Constant(reach_)));
    const int nk = g_.dims_[2];
    const double inv_h = 1.0 / g_.h_;
    auto z_cell = [&](double z) { return (z - g_.origin_.z()) * inv_h - 0.5; };
    // When the solid's reach spans every layer's centre, the run is settled from the bottom
    // and top layers without an estimate (cylinders that span the layers themselves are
    // prisms and do not come here).
    const bool full_height = z_cell(lo.z() - reach_) <= 0.0 && z_cell(hi.z() + reach_) >= nk - 1;
    for (int j = a[1]; j <= b[1]; ++j)
      for (int i = a[0]; i <= b[0]; ++i) {
        const auto [d, in] = column(i, j);
        // The run's ends are settled exactly below; the estimate only has to be close.
        if (d > reach_ + 1e-9) continue;
        int k0 = 0, k1 = nk - 1;
        if (!full_height) {
          const double dz = std::sqrt(std::max(0.0, reach_ * reach_ - d * d));
          k0 = static_cast<int>(std::ceil(std::clamp(z_cell(lo.z() - dz), -1.0, nk + 1.0)));
          k1 = static_cast<int>(std::floor(std::clamp(z_cell(hi.z() + dz), -2.0, double(nk))));
          // One cell wider than the estimate, so that its rounding cannot lose an end.
          k0 = std::max(k0 - 1, 0), k1 = std::min(k1 + 1, nk - 1);
        }
        // The solid is convex, so the cells within reach are one run.
        if (!settle_run(k0, k1, 0, nk - 1, in)) continue;
        const std::ptrdiff_t step = g_.offset(0, 0, 1);
        std::uint8_t* p = &g_.cells_[g_.index(i, j, k0)];
        for (int k = k0; k <= k1; ++k, p += step) *p = 1;
      }
  }

  OccupancyGrid& g_;
  double reach_;
  std::vector<std::array<int, 2>> whole_runs_;  // triangle(): scratch
  // The cells bounds() left free: [first, last] along each axis (empty when first > last).
  std::array<int, 3> free_first_{0, 0, 0}, free_last_{-1, -1, -1};
};

OccupancyGrid::OccupancyGrid(const ObstacleMap& map, double resolution, double clearance)
    : origin_(map.lo), h_(resolution), clearance_(clearance) {
  if (!(resolution > 0.0) || !(clearance >= 0.0))
    throw std::invalid_argument("occupancy grid: need resolution > 0 and clearance >= 0");
  const Vec3 size = map.hi - map.lo;
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(1, static_cast<int>(std::ceil(size[a] / h_ - 1e-9)));
    cells *= dims_[a] + 2.0;
  }
  if (cells > 4e8)
    throw std::invalid_argument(fmt::format(
        "occupancy grid: {:.3g} cells at {} m is too many; use a coarser resolution", cells,
        resolution));
  cells_.assign(static_cast<std::size_t>(cells), std::uint8_t{1});  // all blocked
  GridRasteriser r(*this, clearance + 0.5 * std::sqrt(3.0) * h_);
  r.bounds(map);
  for (const auto& c : map.cylinders) r.cylinder(c);
  for (const auto& ring : map.rings) r.ring(ring);
  for (const auto& b : map.boxes) r.box(b);
  const auto& v = map.mesh.vertices;
  for (const auto& f : map.mesh.faces) r.triangle(v[f[0]], v[f[1]], v[f[2]]);
}

// The separating axis test (Akenine-Moller's thirteen axes): a triangle and a box overlap
// unless their projections on some axis are disjoint, and for a triangle and a box the axes to
// try are the box's three, the triangle's normal and the nine products of an edge with a box
// axis. Touching counts as overlap.
bool triangle_box_overlap(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& centre,
                          const Vec3& half) {
  const Vec3 v0 = a - centre, v1 = b - centre, v2 = c - centre;
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0[k], v1[k], v2[k]}) > half[k]) return false;
    if (std::max({v0[k], v1[k], v2[k]}) < -half[k]) return false;
  }
  const Vec3 e[3] = {v1 - v0, v2 - v1, v0 - v2};
  const auto separates = [&](const Vec3& axis) {
    const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
    const double r = half.dot(axis.cwiseAbs());
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  for (const Vec3& edge : e)
    for (int k = 0; k < 3; ++k)
      if (separates(edge.cross(Vec3::Unit(k)))) return false;
  return !separates(e[0].cross(e[1]));
}

std::size_t OccupancyGrid::blocked_count() const {
  // Everything in storage is blocked or free; the border (all blocked) is not the map's.
  const std::size_t blocked = static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), 1));
  return blocked - (cells_.size() - cell_count());
}

std::array<int, 3> OccupancyGrid::cell_at(std::size_t idx) const {
  const std::size_t px = dims_[0] + 2, py = dims_[1] + 2;
  return {static_cast<int>(idx % px) - 1, static_cast<int>((idx / px) % py) - 1,
          static_cast<int>(idx / (px * py)) - 1};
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
  // Walk until the cell of b; the step count bound guards against rounding at the end. The
  // walk keeps the storage index: a step leaves the grid only onto its border, which is blocked,
  // so no bounds test is needed.
  const int max_steps = std::abs(last[0] - c[0]) + std::abs(last[1] - c[1]) +
                        std::abs(last[2] - c[2]) + 3;
  const std::array<std::ptrdiff_t, 3> next{offset(step[0], 0, 0), offset(0, step[1], 0),
                                           offset(0, 0, step[2])};
  std::size_t idx = index(c[0], c[1], c[2]);
  // The walk's state in registers, each step's axis chosen without branches (which boundary
  // is nearest changes from step to step in a way no branch predictor follows).
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  int cx = c[0], cy = c[1], cz = c[2];
  for (int n = 0; n < max_steps && (cx != last[0] || cy != last[1] || cz != last[2]); ++n) {
    const bool y_first = ty < tx;
    const double t01 = y_first ? ty : tx;
    const bool on_z = tz < t01, on_y = !on_z && y_first, on_x = !on_z && !y_first;
    if ((on_z ? tz : t01) > 1.0) break;
    cx += on_x ? step[0] : 0;
    cy += on_y ? step[1] : 0;
    cz += on_z ? step[2] : 0;
    idx += on_z ? next[2] : on_y ? next[1] : next[0];
    tx = on_x ? tx + t_delta[0] : tx;
    ty = on_y ? ty + t_delta[1] : ty;
    tz = on_z ? tz + t_delta[2] : tz;
    if (cells_[idx]) return false;
  }
  return !blocked(last[0], last[1], last[2]);
}

}  // namespace omnitraj
