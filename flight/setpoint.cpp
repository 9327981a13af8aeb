#include "flight/setpoint.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

namespace omnitraj {

namespace {

Setpoint sample(const Trajectory& trajectory, double t, const Allocation* allocation) {
  const FlatState f = trajectory.state(t);
  Setpoint s;
  s.t = f.t;
  s.position = f.position;
  s.velocity = f.velocity;
  s.acceleration = f.acceleration;
  s.jerk = f.jerk;
  s.attitude = f.attitude;
  // d(R^T w)/dt = R^T w' + (R [w_b]x)^T w = R^T w' - w_b x w_b = R^T w'.
  s.angular_velocity = f.R.transpose() * f.angular_velocity;
  s.angular_acceleration = f.R.transpose() * f.angular_acceleration;
  s.thrust_body = f.force;
  s.torque_body = f.torque;
  if (allocation) {
    RotorCommands c = allocation->allocate(f.force, f.torque);
    s.rotor_thrust = std::move(c.thrust);
    s.rotor_tilt = std::move(c.tilt);
  }
  return s;
}

std::optional<Allocation> allocation_of(const Vehicle& vehicle) {
  if (!vehicle.has_actuators()) return std::nullopt;
  return Allocation(vehicle.actuators);
}

}  // namespace

Setpoint setpoint_at(const Trajectory& trajectory, double t) {
  const std::optional<Allocation> allocation = allocation_of(trajectory.vehicle());
  return sample(trajectory, t, allocation ? &*allocation : nullptr);
}

Setpoint convert(const Setpoint& s, Frame from, Frame to) {
  if (from == to) return s;
  Setpoint r = s;
  r.position = enu_ned(s.position);
  r.velocity = enu_ned(s.velocity);
  r.acceleration = enu_ned(s.acceleration);
  r.jerk = enu_ned(s.jerk);
  r.attitude = enu_flu_ned_frd(s.attitude);
  r.angular_velocity = flu_frd(s.angular_velocity);
  r.angular_acceleration = flu_frd(s.angular_acceleration);
  r.thrust_body = flu_frd(s.thrust_body);
  r.torque_body = flu_frd(s.torque_body);
  return r;
}

SetpointStream sample_setpoints(const Trajectory& trajectory, double rate, Frame frame) {
  if (!(rate > 0.0) || !(rate <= 10000.0))
    throw std::invalid_argument(fmt::format("the rate must be in (0, 10000] Hz (got {})", rate));
  const double duration = trajectory.duration();
  const double steps = std::ceil(duration * rate);  // t_k < duration for k < steps
  if (!(steps + 1.0 <= static_cast<double>(kMaxSetpoints)))
    throw std::invalid_argument(fmt::format(
        "{} s at {} Hz is {:.0f} setpoints, more than the {} a stream may hold", duration, rate,
        steps + 1.0, kMaxSetpoints));
  SetpointStream stream;
  stream.frame = frame;
  stream.rate = rate;
  const Vehicle& vehicle = trajectory.vehicle();
  if (vehicle.has_actuators()) {
    stream.rotors = static_cast<int>(vehicle.actuators.rotors.size());
    stream.tilting = vehicle.actuators.rotors.front().tilting;
  }
  const std::optional<Allocation> allocation = allocation_of(vehicle);
  const Allocation* a = allocation ? &*allocation : nullptr;
  const auto n = static_cast<std::size_t>(steps);
  stream.setpoints.reserve(n + 1);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate;
    if (t >= duration) break;
    stream.setpoints.push_back(convert(sample(trajectory, t, a), Frame::kEnuFlu, frame));
  }
  stream.setpoints.push_back(convert(sample(trajectory, duration, a), Frame::kEnuFlu, frame));
  return stream;
}

void check_setpoints(const SetpointStream& stream) {
  if (stream.setpoints.empty()) throw std::invalid_argument("the stream has no setpoints");
  const std::size_t n = static_cast<std::size_t>(std::max(stream.rotors, 0));
  for (std::size_t k = 0; k < stream.setpoints.size(); ++k) {
    const Setpoint& s = stream.setpoints[k];
    if (!(s.t >= 0.0) || (k > 0 && !(s.t >= stream.setpoints[k - 1].t)))
      throw std::invalid_argument("setpoint times must be non-negative and increasing");
    if (s.rotor_thrust.size() != n || s.rotor_tilt.size() != (stream.tilting ? n : 0))
      throw std::invalid_argument("setpoint " + std::to_string(k) +
                                  " has rotor commands that do not match the stream's rotors");
  }
}

std::vector<std::string> rotor_joint_names(const SetpointStream& stream) {
  std::vector<std::string> names;
  for (int i = 0; i < stream.rotors; ++i) names.push_back("rotor_" + std::to_string(i) + "_thrust");
  if (stream.tilting)
    for (int i = 0; i < stream.rotors; ++i) names.push_back("rotor_" + std::to_string(i) + "_tilt");
  return names;
}

std::vector<double> rotor_joint_values(const Setpoint& s) {
  std::vector<double> values = s.rotor_thrust;
  values.insert(values.end(), s.rotor_tilt.begin(), s.rotor_tilt.end());
  return values;
}

std::uint64_t microseconds(double t) {
  return static_cast<std::uint64_t>(std::llround(std::max(0.0, t) * 1e6));
}

}  // namespace omnitraj
