// The exponential map: sigma = phi is a rotation vector (axis times angle),
//   q(phi) = [ cos(theta / 2), sin(theta / 2) / theta * phi ],  theta = |phi|.
// Both scalars are entire functions of n = phi . phi, evaluated by series near n = 0 so the map
// and all its derivatives are exact at and near phi = 0. Every attitude has infinitely many
// preimages axis * (theta + 2 pi k) on the line of its axis.
#pragma once

#include "attitude/attitude_map.hpp"
#include "attitude/quaternion_jet.hpp"
#include "attitude/quaternion_jet3.hpp"

namespace omnitraj {

class LieAlgebraMap final : public AttitudeMap {
 public:
  std::string name() const override { return "lie_algebra"; }
  std::string description() const override;
  void forward(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
               AttitudeCache* cache) const override;
  void backward(const SigmaJet& jet, AttitudeOrder order, const AttitudeAdjoint& adjoint,
                const AttitudeCache* cache, SigmaJet& out) const override;
  AttitudeOrder highest_order() const override { return AttitudeOrder::third; }
  // |sigma'|: the exponential map moves q at most half as fast as phi.
  double angular_speed_bound(const Vec3& s, const Vec3& ds) const override;
  double angular_speed_bound_over(const Vec3& s_centre, double s_radius,
                                  const Vec3& rate_max) const override;
  // J = I + a(theta) [s]x + b(theta) [s]x^2, a = (1 - cos)/theta^2, b = (theta - sin)/theta^3:
  // ||J|| <= 1, and along a unit direction ||dJ|| <= |a'| theta + a + |b'| theta^2 + 2 b theta,
  // at most 1.595 (at theta = 3.61; 1/2 at 0, -> 0 as theta grows; tests/certificate_test.cpp
  // evaluates it): 2 with room.
  double jacobian_norm_bound() const override { return 1.0; }
  double jacobian_lipschitz() const override { return 2.0; }
  Vec3 from_quaternion(const Vec4& q, const Vec3& near) const override;

  // cos(sqrt(n) / 2) and sin(sqrt(n) / 2) / sqrt(n) with their first three derivatives in n.
  // Public so the tests can check them against finite differences on both sides of the
  // switch from series to closed form.
  static void scalars(double n, jet::Taylor3& c, jet::Taylor3& s);
  // The same with the fourth derivatives, for the angular jerk.
  static void scalars4(double n, jet3::Taylor4& c, jet3::Taylor4& s);
};

}  // namespace omnitraj
