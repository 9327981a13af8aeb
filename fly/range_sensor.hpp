// A simulated range sensor (a spinning lidar or a depth camera): rays from the body's centre
// over a field of view in the body frame, each ending at the first obstacle of the hidden world
// within the range, its length disturbed by seeded Gaussian noise. The world's bounds (floor,
// ceiling, walls) are known to the planner anyway and give no returns.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "frontend/obstacle_map.hpp"

namespace omnitraj {

struct RangeSensorOptions {
  double range = 8.0;                  // m
  double horizontal_fov = 2.0 * M_PI;  // rad, about the body's z axis, centred on +x
  double vertical_fov = M_PI / 3.0;    // rad, centred on the body's x-y plane
  int horizontal_rays = 360;  // 1 degree: a 0.2 m cylinder is seen from 11 m
  int vertical_rays = 31;     // 2 degrees
  double noise = 0.01;                 // m, standard deviation of each return's length
  std::uint64_t seed = 1;
  // Empty when valid, else the first problem ("range must be > 0 (got -1)").
  std::string validate() const;
};

struct RangeScan {
  std::vector<Vec3> hits;  // world frame
  int rays = 0;
};

class RangeSensor {
 public:
  // `world` must outlive the sensor.
  RangeSensor(const ObstacleMap& world, const RangeSensorOptions& options);

  // A scan from the body at (p, R); each call draws new noise (the same seed, the same scans).
  RangeScan scan(const Vec3& p, const Mat3& R);

  // The length of the ray from p along unit u to the first obstacle (sphere tracing on the
  // exact distances of the obstacles near p), or +inf beyond `range`. No noise.
  double cast(const Vec3& p, const Vec3& u) const;

  const RangeSensorOptions& options() const { return options_; }

 private:
  struct Bound {  // a sphere around one obstacle, for culling
    Vec3 centre;
    double radius;
    int index;
  };
  double distance_near(const Vec3& x) const;  // to the obstacles kept by the last cull
  double trace(const Vec3& p, const Vec3& u) const;  // cast() on the last cull
  void cull(const Vec3& p) const;

  const ObstacleMap& world_;
  RangeSensorOptions options_;
  std::vector<Vec3> directions_;  // body frame, unit
  std::vector<Bound> bounds_;
  mutable std::vector<int> near_;
  std::mt19937_64 rng_;
};

}  // namespace omnitraj
