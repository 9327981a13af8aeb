// The rotors of an OMAV and the allocation of a body wrench [f_b; tau_b] (penalties/body_wrench)
// to rotor thrusts and, for a tilt-rotor, tilt angles, with the vector-Jacobian products the
// terms that limit them need.
//
// Body frame x forward, y left, z up; SI units. Rotor i at p_i with unit thrust direction d_i
// and thrust T_i >= 0 gives the force T_i d_i and the torque
//   p_i x (T_i d_i) - spin_i c_i T_i d_i,
// the second part being the reaction to the propeller's drag: a rotor spinning counter-clockwise
// seen from above d (spin +1) has its angular momentum along +d, so it turns the body about -d.
#pragma once

#include <string>
#include <vector>

#include "core/types.hpp"

namespace omnitraj {

struct Rotor {
  Vec3 position = Vec3::Zero();   // of the hub relative to the centre of mass, m
  Vec3 direction = Vec3::UnitZ(); // unit thrust direction at zero tilt
  bool tilting = false;           // tilt-rotor: the thrust direction turns about tilt_axis
  Vec3 tilt_axis = Vec3::UnitX(); // unit, perpendicular to direction (tilting only)
  double tilt_min = 0, tilt_max = 0;  // rad, in [-pi, pi] (tilting only)
  double f_min = 0, f_max = 0;        // N, the thrust range, 0 <= f_min < f_max
  double thrust_coefficient = 1e-5;   // N / (rad/s)^2: thrust = k w^2 (for reporting speeds)
  double drag_ratio = 0.016;          // m: reaction torque = drag_ratio * thrust about d
  int spin = 1;                       // +1 counter-clockwise seen from above d, -1 clockwise
};

struct Actuators {
  std::vector<Rotor> rotors;
  double tilt_rate_limit = 0;          // rad/s, tilting rotors (0: none)
  double motor_time_constant = 0.03;   // s (first-order motor, for the simulation)
  std::string preset;                  // the name it was made from, or ""
};

// Both presets: 6 arms of 0.3 m in the body x-y plane at psi_i = 60 i deg (rotor 0 on +x, counting
// counter-clockwise seen from above), p_i = 0.3 (cos psi_i, sin psi_i, 0); thrust 0..15 N,
// thrust_coefficient 1e-5 N/(rad/s)^2 (15 N at ~1225 rad/s), drag_ratio 0.016 m,
// motor_time_constant 0.03 s. e_i = (cos psi_i, sin psi_i, 0) is arm i's outward axis.
//
// Fixed-tilt: rotor i is turned about e_i by beta_i = +30 deg for even i, -30 deg for odd i
// (right-hand rule), d_i = cos beta_i z + sin beta_i (e_i x z), and spins with
// spin_i = sign(beta_i), so that the yaw torque of the tilt (-0.3 sin beta_i per N) and the drag
// torque (-spin_i 0.016 cos beta_i per N) add. Level hover of the default 2 kg vehicle needs
// 2 * 9.81 / (6 cos 30 deg) = 3.78 N per rotor, a quarter of f_max. Tilted away from level it
// needs unequal thrusts, some falling to 0: it hovers within 0..15 N up to ~16 deg of tilt in
// every direction (measured), so it is meant to fly near level.
Actuators fixed_tilt_hexarotor();
// Tilt-rotor (like the paper's OmniHex, or Voliro): every rotor points along z at zero tilt and
// turns about its arm axis e_i, so d_i(alpha) = cos alpha z + sin alpha (e_i x z); spin
// alternating (+1 for even i). Tilt range [-pi, pi], a full turn, not +-90 deg: with thrust >= 0
// and |alpha| <= 90 deg every rotor pushes along +z, so the vehicle could not hover upside down.
// The minimum-norm allocation of a pure force f (no torque) is u_i = f_z / 6,
// v_i = (f . (e_i x z)) / 3, so T_i <= |f| / 3: hovering at any attitude takes at most
// 2 * 9.81 / 3 = 6.54 N per rotor, under half of f_max. Tilt rate limit 4 rad/s (assumed: a
// servo turning 90 deg in 0.4 s): rolling while hovering at 0.8 rad/s (the paper's omega_max)
// turns the minimum-norm tilts at up to 2 * 0.8 rad/s, but a tilt turns ever faster as its
// rotor's thrust nears zero (see Allocation).
Actuators tilt_rotor_hexarotor();
// "fixed_tilt_hexarotor" or "tilt_rotor_hexarotor"; std::invalid_argument listing them otherwise.
Actuators actuator_preset(const std::string& name);
std::vector<std::string> actuator_preset_names();

struct RotorCommands {
  std::vector<double> thrust, tilt;  // tilt is empty for a fixed-tilt vehicle
};

// Minimum-norm allocation. Fixed-tilt: w = A t, A (6 x n) with columns [d_i; p_i x d_i - s_i c_i
// d_i], t = A^+ w. Tilt-rotor: each force is u_i n_i + v_i m_i (n_i = direction, m_i = a_i x n_i,
// u = T cos alpha, v = T sin alpha), linear in x = [u_1, v_1, ..., u_n, v_n] (the drag torque too,
// being along the force): w = M x, x = M^+ w, T_i = |(u_i, v_i)|, alpha_i = atan2(v_i, u_i).
// Neither thrust bounds nor tilt limits are enforced here: the planner's terms penalise them.
//
// At T_i <= kZeroThrust (the tilt is then set by rounding, its gradient ~1/T meaningless) the
// gradients of T_i and alpha_i and the tilt rate are taken as 0. The minimum-norm tilt jumps
// by pi where a rotor's thrust passes through zero (as rotors 0 and 3 of the tilt-rotor preset do
// when f_b turns through +-x).
class Allocation {
 public:
  static constexpr double kZeroThrust = 1e-9;  // N
  // The relative singular-value threshold of the rank test: a layout with
  // sigma_min / sigma_max <= kRankTolerance cannot produce every wrench.
  static constexpr double kRankTolerance = 1e-6;

  // Validates every field the model uses (std::invalid_argument starting with the field path,
  // e.g. "rotors[2].position: ") and precomputes the pseudo-inverse. Directions and tilt axes must be unit within 1e-6 (they
  // are not normalised: a wrong one is more likely a mistake than rounding). Every rotor tilts,
  // or none does.
  explicit Allocation(const Actuators& a);

  bool tilting() const { return tilting_; }
  int rotors() const { return n_; }

  RotorCommands allocate(const Vec3& force_b, const Vec3& torque_b) const;
  void wrench(const RotorCommands& c, Vec3& force_b, Vec3& torque_b) const;  // the forward map

  // x = P [f; tau] with P = A^+ (n x 6) or M^+ (2n x 6), and the forward map A or M (6 x n, 6 x 2n).
  const Eigen::MatrixXd& pinv() const { return pinv_; }
  const Eigen::MatrixXd& matrix() const { return map_; }

  // Given dC/dthrust_i (dC/dtilt_i), ADD dC/df_b and dC/dtau_b. dtilt is empty for fixed-tilt.
  void thrust_vjp(const Vec3& f, const Vec3& tau, const std::vector<double>& dthrust, Vec3& df,
                  Vec3& dtau) const;
  void tilt_vjp(const Vec3& f, const Vec3& tau, const std::vector<double>& dtilt, Vec3& df,
                Vec3& dtau) const;

  // d alpha_i / dt = (u_i v_i' - v_i u_i') / T_i^2 with (u', v') = P [f'; tau'] (empty for
  // fixed-tilt), and its VJP: given dC/drate_i, ADD dC/d(f, tau, f', tau').
  std::vector<double> tilt_rates(const Vec3& f, const Vec3& tau, const Vec3& df_dt,
                                 const Vec3& dtau_dt) const;
  void tilt_rate_vjp(const Vec3& f, const Vec3& tau, const Vec3& df_dt, const Vec3& dtau_dt,
                     const std::vector<double>& drate, Vec3& df, Vec3& dtau, Vec3& ddf_dt,
                     Vec3& ddtau_dt) const;

 private:
  VecX solve(const Vec3& f, const Vec3& tau) const;  // x = P [f; tau]
  // Adds P^T g to (df, dtau).
  void add_back(const VecX& g, Vec3& df, Vec3& dtau) const;
  void check_size(const char* what, std::size_t size, std::size_t expected) const;

  bool tilting_ = false;
  int n_ = 0;
  Eigen::MatrixXd map_, pinv_;
};

}  // namespace omnitraj
