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
  void forward(const Vec3& s, const Vec3& ds, const Vec3& dds,
               AttitudeState& out) const override;
  void backward(const Vec3& s, const Vec3& ds, const Vec3& dds, const Mat3& gR,
                const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds,
                Vec3& g_dds) const override;
  void forward_cached(const Vec3& s, const Vec3& ds, const Vec3& dds, AttitudeState& out,
                      AttitudeCache& cache) const override;
  void backward_cached(const AttitudeCache& cache, const Vec3& s, const Vec3& ds,
                       const Vec3& dds, const Mat3& gR, const Vec3& g_omega,
                       const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds,
                       Vec3& g_dds) const override;
  bool has_angular_jerk() const override { return true; }
  void forward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds,
                    AttitudeState& out, Vec3& omega_ddot) const override;
  void backward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds,
                     const Mat3& gR, const Vec3& g_omega, const Vec3& g_omega_dot,
                     const Vec3& g_omega_ddot, Vec3& g_s, Vec3& g_ds, Vec3& g_dds,
                     Vec3& g_ddds) const override;
  // |roll'| + |pitch'| + |yaw'|: omega is a sum of the three rates on unit axes.
  double angular_speed_bound(const Vec3& s, const Vec3& ds) const override;
  Vec3 from_quaternion(const Vec4& q, const Vec3& near) const override;

  // |cos(pitch)|; unreliable below cos(80 deg).
  double singularity_margin(const Vec3& s) const override;
  double singularity_threshold() const override;
  std::string singularity_note() const override;
};

}  // namespace omnitraj
