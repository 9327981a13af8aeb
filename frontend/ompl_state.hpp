// Our poses as OMPL's SE(3) states and back (the quaternion [w, x, y, z] is OMPL's x, y, z, w).
// For the code that talks to OMPL itself (libompl-dev).
#pragma once

#include <ompl/base/spaces/SE3StateSpace.h>

#include "core/types.hpp"

namespace omnitraj::ompl_state {

inline void set(ompl::base::State* s, const Vec3& p, const Vec4& q) {
  auto* se3 = s->as<ompl::base::SE3StateSpace::StateType>();
  se3->setXYZ(p.x(), p.y(), p.z());
  const Vec4 u = q.normalized();
  auto& r = se3->rotation();
  r.w = u[0], r.x = u[1], r.y = u[2], r.z = u[3];
}

inline Vec3 position(const ompl::base::State* s) {
  const auto* se3 = s->as<ompl::base::SE3StateSpace::StateType>();
  return Vec3(se3->getX(), se3->getY(), se3->getZ());
}

inline Vec4 attitude(const ompl::base::State* s) {
  const auto& r = s->as<ompl::base::SE3StateSpace::StateType>()->rotation();
  return Vec4(r.w, r.x, r.y, r.z);
}

}  // namespace omnitraj::ompl_state
