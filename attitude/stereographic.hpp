// The paper's attitude map: inverse stereographic projection of R^3 onto the unit-quaternion
// sphere from the pole (1, 0, 0, 0),
//   q(sigma) = [ (n - 1) / (n + 1), 2 sigma / (n + 1) ],  n = sigma . sigma.
// The identity attitude is sigma = 0 (as q = -1); every other attitude has exactly two
// preimages, sigma and its "shadow point" -sigma / |sigma|^2 (one from q, one from -q). The
// pole itself (the identity reached as +1) lies at infinity, so there is no singularity at
// finite sigma.
#pragma once

#include "attitude/attitude_map.hpp"

namespace omnitraj {

class StereographicMap final : public AttitudeMap {
 public:
  std::string name() const override { return "stereographic"; }
  std::string description() const override;
  void forward(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
               AttitudeCache* cache) const override;
  void backward(const SigmaJet& jet, AttitudeOrder order, const AttitudeAdjoint& adjoint,
                const AttitudeCache* cache, SigmaJet& out) const override;
  AttitudeOrder highest_order() const override { return AttitudeOrder::third; }
  // Exact: the map is conformal, |q'| = 2 |sigma'| / (1 + n), and |omega| = 2 |q'|.
  double angular_speed_bound(const Vec3& s, const Vec3& ds) const override;
  double angular_speed_bound_over(const Vec3& s_centre, double s_radius,
                                  const Vec3& rate_max) const override;
  Vec3 from_quaternion(const Vec4& q, const Vec3& near) const override;
};

}  // namespace omnitraj
