// Is the body clear of the world at a pose? FCL's collision test (libfcl-dev) of the body's
// convex hull, grown by a margin, against every obstacle of the map: the solids (boxes,
// cylinders, the capsules that cover a torus) in FCL's dynamic AABB tree, a mesh's triangles in
// one bounding volume hierarchy; and the grown body's vertices against the map's bounds. The
// SE(3) path search asks this for every state and every step of a motion, so it is a yes/no
// test (FCL stops at the first contact), not a distance.
//
// The margin: the hull of the body's vertices each moved to the 8 corners of a cube of
// half-side `margin` (in the body frame). That set holds every point within `margin` of the
// body (the cube holds the ball), so a free pose keeps at least `margin` from every obstacle;
// along a cube's diagonal it keeps up to sqrt(3) times that.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

class FclBodyWorld {
 public:
  // `shape`: the body's vertices (body frame), at least four not in one plane; margin >= 0.
  FclBodyWorld(const ObstacleMap& map, const std::vector<Vec3>& shape, double margin,
               int ring_segments = 64);
  ~FclBodyWorld();
  FclBodyWorld(FclBodyWorld&&) noexcept;
  FclBodyWorld& operator=(FclBodyWorld&&) noexcept;

  // True when the grown body at (p, R) touches no obstacle and stays inside the bounds.
  bool free(const Vec3& p, const Mat3& R) const;
  std::size_t queries() const { return queries_; }
  double margin() const { return margin_; }
  // Radius of the grown body about its origin: how far a vertex moves per radian of turn.
  double radius() const { return radius_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double margin_ = 0.0, radius_ = 0.0;
  mutable std::size_t queries_ = 0;
};

}  // namespace omnitraj
