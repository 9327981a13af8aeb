// A flight simulation of a planned trajectory: the vehicle as a rigid body (mass, inertia,
// body-frame force and torque) integrated by classical RK4, flown by a tracking controller
// made of the flatness feed-forward (the trajectory's own body force and torque, Psi_u) plus a
// PD law on the position and attitude errors, under optional disturbances. With no
// disturbance and the feed-forward alone the simulated flight must reproduce the plan: that
// checks the flatness maps end to end (a wrong force or torque map drifts the body away).
//
// Rigid body (world frame W, body frame B, q rotates B into W, w_b in B):
//   p' = v,   m v' = R f_b + f_wind + m g,   q' = q (x) [0, w_b] / 2,
//   J w_b' = tau_b + tau_noise - w_b x J w_b.
// Controller, with e_p = p_ref - p, e_v = v_ref - v, e_R = vee(R_d^T R - R^T R_d) / 2,
// e_w = w_b - R^T w_ref (the errors of Lee, Leok & McClamroch's geometric controller):
//   f_b   = f_ff   + m R^T (w_p^2 e_p + 2 zeta_p w_p e_v),
//   tau_b = tau_ff - J (w_R^2 e_R + 2 zeta_R w_R e_w),
// i.e. each loop is a second-order system of natural frequency w and damping zeta whatever
// the vehicle's mass and inertia.
// With the vehicle's actuators (problem vehicle.actuators, and options.motors), the commanded
// wrench is allocated to the rotors (minimum norm, state/actuators.hpp), each rotor's command
// saturated to its thrust range (and tilt range), and passed through first-order motors of the
// actuators' motor_time_constant: x' = (x_sat - x) / tau_m, x the rotors' force components
// (thrusts, or (T cos alpha, T sin alpha) per tilting rotor). The body then feels M x.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "problem/problem_spec.hpp"
#include "problem/trajectory.hpp"

namespace omnitraj {

struct SimulationOptions {
  double dt = 0.001;         // s, RK4 step
  double output_dt = 0.01;   // s between reported samples (both end points included)
  double hold = 0.0;         // s flown after the end, the reference held at the final state

  bool feedback = true;                // false: the feed-forward alone
  double position_frequency = 4.0;     // rad/s, w_p
  double position_damping = 1.0;       // zeta_p
  double attitude_frequency = 12.0;    // rad/s, w_R
  double attitude_damping = 1.0;       // zeta_R

  // Disturbances.
  Vec3 wind_force = Vec3::Zero();           // N, world frame, constant
  double torque_noise = 0.0;                // N m, standard deviation of each body component
  double torque_noise_interval = 0.02;      // s each noise value is held for
  Vec3 initial_position_offset = Vec3::Zero();  // m, world frame
  Vec3 initial_attitude_offset = Vec3::Zero();  // rad, rotation vector in the body frame
  Vec3 initial_velocity_offset = Vec3::Zero();  // m/s, world frame
  Vec3 initial_angular_velocity_offset = Vec3::Zero();  // rad/s, body frame
  // s: fly only [from, until] of the trajectory (and no hold past until), starting at the
  // plan's state at `from` (plus the offsets above), for a flight that switches plans
  // (`omnitraj fly`); until < 0 flies to the end (and the hold).
  double from = 0.0;
  double until = -1.0;
  std::uint64_t seed = 1;                   // of the torque noise (same seed, same flight)
  bool motors = true;  // with actuators: allocation, saturation and motor lag (false: ideal wrench)

  // Empty when valid, else the first problem ("dt must be > 0 (got -1)").
  std::string validate() const;
};

struct SimulationSample {
  double t = 0.0;
  Vec3 position, reference_position;
  Vec4 attitude, reference_attitude;  // [w, x, y, z], sign-continuous
  Vec3 velocity, reference_velocity;
  Vec3 angular_velocity;        // body frame, rad/s (a flight continued from here needs it)
  double position_error = 0.0;  // m
  double attitude_error = 0.0;  // rad, angle of R_ref^T R
  Vec3 force, torque;           // commanded, body frame (torque noise not included)
  double penetration = 0.0;     // m the body reaches out of the corridor (<= 0: inside)
  std::vector<double> rotor_thrust;  // with motors: each rotor's thrust, N (what it gives)
};

// Worst value of a quantity over the flight and when it happened.
struct Peak {
  double value = 0.0;
  double time = 0.0;
};

struct SimulationReport {
  bool completed = true;         // false: the state became non-finite or ran away
  std::string message;           // why it stopped early, when it did
  int steps = 0;
  double duration = 0.0;         // s simulated
  std::vector<SimulationSample> samples;
  // Over every integration step, not only the reported samples.
  Peak position_error;           // m
  Peak attitude_error;           // rad
  double rms_position_error = 0.0;
  double rms_attitude_error = 0.0;
  double final_position_error = 0.0;
  double final_attitude_error = 0.0;
  Peak penetration;              // m; the body is inside one polytope when <= 0
  double corridor_tolerance = 0.0;  // m, the problem's check_corridor_tolerance
  bool inside_corridor = true;   // penetration <= tolerance at every step
  // With motors (see above).
  bool motors = false;
  double saturated_time = 0.0;        // s with some rotor's command outside its range
  double max_commanded_thrust = 0.0;  // N, over the steps, before saturation
  double min_commanded_thrust = 0.0;  // N
  double motor_time_constant = 0.0;   // s
};

// Flies `trajectory` with `problem`'s vehicle, gravity and corridor. Allocation happens only
// for the reported samples.
SimulationReport simulate(const Trajectory& trajectory, const ProblemSpec& problem,
                          const SimulationOptions& options);

// How far the convex body at (p, R) reaches out of the corridor: the smallest, over the
// polytopes, of the largest signed distance of a vertex beyond a face (<= 0: the body is
// inside that polytope). `planes` and `offsets` hold unit-normal H-representations.
double corridor_penetration(const std::vector<Planes>& planes, const std::vector<VecX>& offsets,
                            const std::vector<Vec3>& shape, const Vec3& p, const Mat3& R);

}  // namespace omnitraj
