#include "fly/range_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace omnitraj {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A ray has hit when the nearest surface is this close; it gives up after kMaxSteps steps (a
// ray grazing a surface, counted as a miss).
constexpr double kHit = 1e-3;  // m
constexpr int kMaxSteps = 200;

}  // namespace

std::string RangeSensorOptions::validate() const {
  if (!(range > 0.0 && range <= 1000.0))
    return fmt::format("range must be in (0, 1000] m (got {})", range);
  if (!(horizontal_fov > 0.0 && horizontal_fov <= 2.0 * M_PI + 1e-12))
    return fmt::format("horizontal field of view must be in (0, 360] degrees (got {:g})",
                       horizontal_fov * 180.0 / M_PI);
  if (!(vertical_fov >= 0.0 && vertical_fov <= M_PI))
    return fmt::format("vertical field of view must be in [0, 180] degrees (got {:g})",
                       vertical_fov * 180.0 / M_PI);
  if (horizontal_rays < 1 || vertical_rays < 1 ||
      static_cast<long>(horizontal_rays) * vertical_rays > 1'000'000)
    return fmt::format("rays must be >= 1 each and at most 1e6 in all (got {} x {})",
                       horizontal_rays, vertical_rays);
  if (!(noise >= 0.0 && noise <= 1.0)) return fmt::format("noise must be in [0, 1] m (got {})", noise);
  return "";
}

RangeSensor::RangeSensor(const ObstacleMap& world, const RangeSensorOptions& options)
    : world_(world), options_(options), rng_(options.seed) {
  // Rays evenly over the field of view; a full turn does not repeat its first azimuth.
  const bool full_turn = options.horizontal_fov >= 2.0 * M_PI - 1e-9;
  const int nh = options.horizontal_rays, nv = options.vertical_rays;
  for (int i = 0; i < nv; ++i) {
    const double el = nv == 1 ? 0.0 : options.vertical_fov * (double(i) / (nv - 1) - 0.5);
    for (int k = 0; k < nh; ++k) {
      const double u = full_turn ? double(k) / nh : (nh == 1 ? 0.5 : double(k) / (nh - 1));
      const double az = options.horizontal_fov * (u - 0.5);
      directions_.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                               std::sin(el));
    }
  }
  int index = 0;
  for (const Cylinder& c : world.cylinders) {
    const double h = 0.5 * (c.z1 - c.z0);
    bounds_.push_back({Vec3(c.center.x(), c.center.y(), 0.5 * (c.z0 + c.z1)),
                       std::hypot(c.radius, h), index++});
  }
  for (const Ring& r : world.rings) bounds_.push_back({r.center, r.radius + r.thickness, index++});
  for (const Box& b : world.boxes)
    bounds_.push_back({0.5 * (b.min + b.max), 0.5 * (b.max - b.min).norm(), index++});
  for (const auto& f : world.mesh.faces) {
    const Vec3 a = world.mesh.vertices[f[0]], b = world.mesh.vertices[f[1]],
               c = world.mesh.vertices[f[2]];
    const Vec3 m = (a + b + c) / 3.0;
    bounds_.push_back({m, std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()}), index++});
  }
}

void RangeSensor::cull(const Vec3& p) const {
  near_.clear();
  for (const Bound& b : bounds_)
    if ((b.centre - p).norm() - b.radius <= options_.range) near_.push_back(b.index);
}

double RangeSensor::distance_near(const Vec3& x) const {
  const int nc = static_cast<int>(world_.cylinders.size());
  const int nr = static_cast<int>(world_.rings.size());
  const int nb = static_cast<int>(world_.boxes.size());
  double d = kInf;
  for (int i : near_) {
    if (i < nc) {
      d = std::min(d, distance(world_.cylinders[i], x));
    } else if (i < nc + nr) {
      d = std::min(d, distance(world_.rings[i - nc], x));
    } else if (i < nc + nr + nb) {
      d = std::min(d, distance(world_.boxes[i - nc - nr], x));
    } else {
      const auto& f = world_.mesh.faces[i - nc - nr - nb];
      d = std::min(d, distance_to_triangle(world_.mesh.vertices[f[0]], world_.mesh.vertices[f[1]],
                                           world_.mesh.vertices[f[2]], x));
    }
  }
  return d;
}

double RangeSensor::cast(const Vec3& p, const Vec3& u) const {
  cull(p);
  return trace(p, u);
}

double RangeSensor::trace(const Vec3& p, const Vec3& u) const {
  double s = 0.0;
  for (int step = 0; step < kMaxSteps && s <= options_.range; ++step) {
    const Vec3 x = p + s * u;
    if ((x.array() < world_.lo.array()).any() || (x.array() > world_.hi.array()).any()) break;
    const double d = distance_near(x);
    if (d <= kHit) return s;
    s += d;
  }
  return kInf;
}

RangeScan RangeSensor::scan(const Vec3& p, const Mat3& R) {
  cull(p);
  RangeScan out;
  out.rays = static_cast<int>(directions_.size());
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const Vec3& d : directions_) {
    const Vec3 u = R * d;
    const double s = trace(p, u);
    // One draw per ray, hit or not, so that a scan's noise does not depend on what it hits.
    const double e = options_.noise * noise(rng_);
    if (std::isfinite(s)) out.hits.push_back(p + std::max(0.0, s + e) * u);
  }
  return out;
}

}  // namespace omnitraj
