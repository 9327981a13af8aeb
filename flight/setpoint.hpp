// The setpoints a full-pose controller takes, sampled from a trajectory at a fixed rate: what
// every export format (flight/*_export.hpp) writes, in the frames it asks for.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "flight/frames.hpp"
#include "problem/trajectory.hpp"
#include "state/actuators.hpp"

namespace omnitraj {

struct Setpoint {
  double t = 0.0;                  // s since the trajectory's start
  Vec3 position, velocity, acceleration, jerk;  // world frame
  Vec4 attitude;                   // [w, x, y, z], body -> world
  Vec3 angular_velocity;           // body frame, rad/s
  Vec3 angular_acceleration;       // body frame, rad/s^2
  Vec3 thrust_body;                // N, body frame: m R^T (a - g), what the rotors must give
  Vec3 torque_body;                // N m, body frame
  // With the vehicle's rotors: each one's thrust (N) and, for a tilt-rotor, tilt (rad), from
  // the minimum-norm allocation of [thrust_body; torque_body] (state/actuators.hpp).
  std::vector<double> rotor_thrust, rotor_tilt;
};

struct SetpointStream {
  Frame frame = Frame::kEnuFlu;
  double rate = 0.0;               // Hz
  int rotors = 0;                  // 0 without actuators
  bool tilting = false;
  std::vector<Setpoint> setpoints;
};

// At most this many setpoints per stream (a day at 100 Hz is 8.6e6).
inline constexpr std::size_t kMaxSetpoints = 20'000'000;

// The setpoint at time t (clamped to the trajectory) in omnitraj's frames (ENU/FLU).
Setpoint setpoint_at(const Trajectory& trajectory, double t);

// Samples at t_k = k / rate for k = 0, 1, ... while t_k < duration, then at the duration
// itself (so both ends are always in), converted into `frame`. std::invalid_argument when the
// rate is not in (0, 10000] Hz or the stream would hold more than kMaxSetpoints.
SetpointStream sample_setpoints(const Trajectory& trajectory, double rate, Frame frame);

// A stream the writers can take: not empty, times non-negative and increasing, each
// setpoint's rotor commands as many as the stream's rotors. std::invalid_argument otherwise
// (a stream made in code; sample_setpoints always gives one).
void check_setpoints(const SetpointStream& stream);

// The rotor commands as joints (the ROS formats' JointTrajectory): the names
// rotor_<i>_thrust, then (tilt-rotor) rotor_<i>_tilt, and a setpoint's values in that order.
std::vector<std::string> rotor_joint_names(const SetpointStream& stream);
std::vector<double> rotor_joint_values(const Setpoint& s);

// The same setpoint in the other frames (ENU/FLU <-> NED/FRD; rotor commands are unchanged).
Setpoint convert(const Setpoint& s, Frame from, Frame to);

// Microseconds since the start, rounded: the time stamps of the formats that count in them.
std::uint64_t microseconds(double t);

}  // namespace omnitraj
