// Seeded random maps like the paper's experiment: vertical cylinders and rings (tori) spread
// evenly over the ground (one per cell of a jittered grid, cells visited in random order), with
// the start and goal corners kept free. The same options and seed give the same map on every
// platform (std::mt19937_64 is specified exactly; the conversion to doubles is our own).
#pragma once

#include <cstdint>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

struct RandomMapOptions {
  Vec3 size = Vec3(50.0, 50.0, 6.0);  // bounds are [0, size]
  int cylinders = 300;
  int rings = 30;
  std::uint64_t seed = 1;
  double cylinder_radius_min = 0.1, cylinder_radius_max = 0.3;  // m (the paper gives none)
  double ring_radius_min = 0.7, ring_radius_max = 1.2;          // major radius, m
  double ring_thickness_min = 0.06, ring_thickness_max = 0.12;  // minor radius, m
  double ring_max_tilt = 0.5236;  // rad: ring axes lie within 30 degrees of horizontal
  double corner_margin = 1.5;     // start/goal this far from the walls (x, y) ...
  double start_height = 1.5;      // ... and at this height
  double free_radius = 3.0;       // no obstacle within this distance of start or goal
};

// Throws std::invalid_argument for options that cannot make a map (negative counts, empty
// ranges, a size that leaves no room for the corners).
ObstacleMap random_map(const RandomMapOptions& options);

// The paper's default map for a seed (50 x 50 x 6 m, 300 cylinders, 30 rings).
inline ObstacleMap paper_map(std::uint64_t seed) {
  RandomMapOptions o;
  o.seed = seed;
  return random_map(o);
}

}  // namespace omnitraj
