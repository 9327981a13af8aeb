// Intrinsic Z-Y-X (yaw, pitch, roll) Euler angles, sigma = (roll, pitch, yaw):
//   R = Rz(yaw) Ry(pitch) Rx(roll),  q = qz(yaw) (x) qy(pitch) (x) qx(roll).
// Singular (gimbal lock) where cos(pitch) = 0: there roll and yaw act about the same axis.
#pragma once

#include "attitude/attitude_map.hpp"

namespace omnitraj {

class EulerZyxMap final : public AttitudeMap {
 public:
  std::string name() const override { return "euler_zyx"; }
  std::string description() const override;
  void forward(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
               AttitudeCache* cache) const override;
  void backward(const SigmaJet& jet, AttitudeOrder order, const AttitudeAdjoint& adjoint,
                const AttitudeCache* cache, SigmaJet& out) const override;
  AttitudeOrder highest_order() const override { return AttitudeOrder::third; }
  // |roll'| + |pitch'| + |yaw'|: omega is a sum of the three rates on unit axes.
  double angular_speed_bound(const Vec3& s, const Vec3& ds) const override;
  double angular_speed_bound_over(const Vec3& s_centre, double s_radius,
                                  const Vec3& rate_max) const override;
  // omega = sum_k sigma'_k u_k(sigma), u_k unit vectors that the angles turn at unit rate:
  // ||J|| <= sqrt(3), and |(J(a) - J(b)) v| <= |v|_1 |a - b|_1 <= 3 |v| |a - b|.
  double jacobian_norm_bound() const override { return 1.7320508075688774; }
  double jacobian_lipschitz() const override { return 3.0; }
  Vec3 from_quaternion(const Vec4& q, const Vec3& near) const override;

  // |cos(pitch)|; unreliable below cos(80 deg).
  double singularity_margin(const Vec3& s) const override;
  double singularity_threshold() const override;
  std::string singularity_note() const override;
};

}  // namespace omnitraj
