#include "frontend/random_map.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

namespace omnitraj {
namespace {

// Doubles from the 53 high bits of mt19937_64 (std::uniform_real_distribution is not the
// same on every standard library).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  std::size_t index(std::size_t n) {  // in [0, n), n >= 1
    return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n)));
  }

 private:
  std::mt19937_64 engine_;
};

// Places `count` items evenly: a gx x gy grid over [lo, hi], cells in random order, one item
// at a random point of each cell that `accept` allows (30 tries per cell). When the cells run
// out (cells near the free corners take none) the grid is refined and the pass repeats.
template <class Place>
void place_evenly(int count, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Random& rng,
                  const std::function<bool(double, double)>& accept, Place place) {
  if (count <= 0) return;
  const Eigen::Vector2d size = hi - lo;
  int gx = std::max(1, static_cast<int>(std::lround(std::sqrt(count * size.x() / size.y()))));
  int gy = std::max(1, (count + gx - 1) / gx);
  int placed = 0;
  for (int pass = 0; pass < 8 && placed < count; ++pass) {
    std::vector<int> cells(static_cast<std::size_t>(gx) * gy);
    for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = static_cast<int>(i);
    for (std::size_t i = cells.size(); i > 1; --i) std::swap(cells[i - 1], cells[rng.index(i)]);
    const double wx = size.x() / gx, wy = size.y() / gy;
    for (int cell : cells) {
      if (placed == count) break;
      const int cx = cell % gx, cy = cell / gx;
      for (int attempt = 0; attempt < 30; ++attempt) {
        const double x = lo.x() + (cx + rng.uniform()) * wx;
        const double y = lo.y() + (cy + rng.uniform()) * wy;
        if (accept(x, y)) {
          place(x, y);
          ++placed;
          break;
        }
      }
    }
    gx += 1, gy += 1;
  }
  if (placed < count)
    throw std::invalid_argument(fmt::format(
        "random map: could place only {} of {} obstacles (the map is too small for them "
        "with the corners kept free)", placed, count));
}

}  // namespace

ObstacleMap random_map(const RandomMapOptions& o) {
  if (o.cylinders < 0 || o.rings < 0)
    throw std::invalid_argument("random map: obstacle counts must be >= 0");
  if (!(o.size.minCoeff() > 0.0)) throw std::invalid_argument("random map: size must be > 0");
  if (!(0.0 < o.cylinder_radius_min && o.cylinder_radius_min <= o.cylinder_radius_max))
    throw std::invalid_argument("random map: need 0 < cylinder radius min <= max");
  if (!(0.0 < o.ring_radius_min && o.ring_radius_min <= o.ring_radius_max))
    throw std::invalid_argument("random map: need 0 < ring radius min <= max");
  if (!(0.0 < o.ring_thickness_min && o.ring_thickness_min <= o.ring_thickness_max))
    throw std::invalid_argument("random map: need 0 < ring thickness min <= max");
  if (!(2.0 * o.corner_margin < std::min(o.size.x(), o.size.y()) &&
        o.start_height > 0.0 && o.start_height < o.size.z()))
    throw std::invalid_argument("random map: the start and goal corners do not fit in the size");

  ObstacleMap map;
  map.lo = Vec3::Zero();
  map.hi = o.size;
  const Vec3 start(o.corner_margin, o.corner_margin, o.start_height);
  const Vec3 goal(o.size.x() - o.corner_margin, o.size.y() - o.corner_margin, o.start_height);
  map.start = start;
  map.goal = goal;
  map.generator = {{"kind", "random"},
                   {"seed", o.seed},
                   {"size", {o.size.x(), o.size.y(), o.size.z()}},
                   {"cylinders", o.cylinders},
                   {"rings", o.rings},
                   {"cylinder_radius", {o.cylinder_radius_min, o.cylinder_radius_max}},
                   {"ring_radius", {o.ring_radius_min, o.ring_radius_max}},
                   {"ring_thickness", {o.ring_thickness_min, o.ring_thickness_max}},
                   {"free_radius", o.free_radius}};

  Random rng(o.seed);
  const Eigen::Vector2d lo(0.0, 0.0), hi(o.size.x(), o.size.y());

  // Cylinders from floor to ceiling. The radius is drawn before the position so that the
  // free-corner test can use it.
  double radius = rng.uniform(o.cylinder_radius_min, o.cylinder_radius_max);
  auto cylinder_ok = [&](double x, double y) {
    const Eigen::Vector2d c(x, y);
    return x >= radius && y >= radius && x <= o.size.x() - radius &&
           y <= o.size.y() - radius &&
           (c - start.head<2>()).norm() >= o.free_radius + radius &&
           (c - goal.head<2>()).norm() >= o.free_radius + radius;
  };
  place_evenly(o.cylinders, lo, hi, rng, cylinder_ok, [&](double x, double y) {
    Cylinder c;
    c.center = Eigen::Vector2d(x, y);
    c.radius = radius;
    c.z0 = 0.0, c.z1 = o.size.z();
    map.cylinders.push_back(c);
    radius = rng.uniform(o.cylinder_radius_min, o.cylinder_radius_max);
  });

  // Rings standing up (axis within ring_max_tilt of horizontal), centred between 1 m above
  // the floor and 1 m below the ceiling (or mid-height in a low map).
  auto draw_ring = [&](double x, double y) {
    Ring g;
    const double zlo = std::min(1.0, 0.5 * o.size.z()), zhi = std::max(o.size.z() - 1.0, zlo);
    g.center = Vec3(x, y, rng.uniform(zlo, zhi));
    const double heading = rng.uniform(0.0, 2.0 * M_PI);
    const double tilt = rng.uniform(-o.ring_max_tilt, o.ring_max_tilt);
    g.axis = Vec3(std::cos(heading) * std::cos(tilt), std::sin(heading) * std::cos(tilt),
                  std::sin(tilt));
    g.radius = rng.uniform(o.ring_radius_min, o.ring_radius_max);
    g.thickness = rng.uniform(o.ring_thickness_min, o.ring_thickness_max);
    return g;
  };
  Ring next = draw_ring(0.0, 0.0);
  auto ring_ok = [&](double x, double y) {
    Ring g = next;
    g.center.x() = x, g.center.y() = y;
    return distance(g, start) >= o.free_radius && distance(g, goal) >= o.free_radius;
  };
  place_evenly(o.rings, lo, hi, rng, ring_ok, [&](double x, double y) {
    next.center.x() = x, next.center.y() = y;
    map.rings.push_back(next);
    next = draw_ring(0.0, 0.0);
  });
  return map;
}

}  // namespace omnitraj
