#include "flight/px4_csv_export.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/json_file.hpp"

namespace omnitraj {

namespace {

// The header: PX4's uORB topic.field names for what PX4 takes (TrajectorySetpoint,
// VehicleAttitudeSetpoint, VehicleRatesSetpoint), then omnitraj's own columns in SI units.
// The frame is the stream's (--frame); no column or comment says it, as CSV readers take
// neither well.
std::vector<std::string> column_names(const SetpointStream& stream) {
  std::vector<std::string> names = {"timestamp"};
  const auto vector = [&](const std::string& name, int n) {
    for (int i = 0; i < n; ++i) names.push_back(fmt::format("{}[{}]", name, i));
  };
  vector("trajectory_setpoint.position", 3);
  vector("trajectory_setpoint.velocity", 3);
  vector("trajectory_setpoint.acceleration", 3);
  vector("trajectory_setpoint.jerk", 3);
  names.push_back("trajectory_setpoint.yaw");
  names.push_back("trajectory_setpoint.yawspeed");
  vector("vehicle_attitude_setpoint.q_d", 4);
  vector("vehicle_attitude_setpoint.thrust_body", 3);
  names.push_back("vehicle_rates_setpoint.roll");
  names.push_back("vehicle_rates_setpoint.pitch");
  names.push_back("vehicle_rates_setpoint.yaw");
  vector("thrust_body_n", 3);
  vector("torque_body_nm", 3);
  vector("angular_acceleration", 3);
  if (stream.rotors > 0) {
    vector("rotor_thrust_n", stream.rotors);
    if (stream.tilting) vector("rotor_tilt_rad", stream.rotors);
  }
  return names;
}

}  // namespace

void write_px4_csv(const SetpointStream& stream, const ExportOptions& options,
                   const std::string& path) {
  const double max_thrust = options.max_thrust;
  if (max_thrust == 0.0)
    throw std::invalid_argument(
        "px4-csv needs the maximum thrust (--max-thrust N, or a problem whose vehicle has "
        "rotors)");
  if (!(max_thrust > 0.0) || !std::isfinite(max_thrust))
    throw std::invalid_argument(fmt::format(
        "px4-csv: the maximum thrust must be a positive number of newtons (got {})",
        max_thrust));
  const auto rotors = static_cast<std::size_t>(std::max(stream.rotors, 0));

  std::string out;
  const std::vector<std::string> names = column_names(stream);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += names[i];
  }
  out.push_back('\n');

  const auto put = [&](double v) { fmt::format_to(std::back_inserter(out), ",{:.17g}", v); };
  const auto put3 = [&](const Vec3& v) {
    for (int i = 0; i < 3; ++i) put(v[i]);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Setpoint& s : stream.setpoints) {
    // PX4's thrust_body is normalised to [-1, 1]; a thrust beyond the maximum is refused rather
    // than clamped into a different command.
    const double thrust = s.thrust_body.norm();
    if (!(thrust <= max_thrust))
      throw std::invalid_argument(fmt::format(
          "px4-csv: the thrust at t = {} s is {} N, more than the maximum thrust {} N "
          "(--max-thrust): PX4's normalised thrust_body would leave [-1, 1]",
          s.t, thrust, max_thrust));
    if (s.rotor_thrust.size() != rotors || (stream.tilting && s.rotor_tilt.size() != rotors))
      throw std::invalid_argument(fmt::format(
          "px4-csv: the setpoint at t = {} s has {} rotor thrusts and {} tilts, the stream has "
          "{} rotors{}",
          s.t, s.rotor_thrust.size(), s.rotor_tilt.size(), rotors,
          stream.tilting ? " (tilting)" : ""));
    fmt::format_to(std::back_inserter(out), "{}", microseconds(s.t));
    put3(s.position);
    put3(s.velocity);
    put3(s.acceleration);
    put3(s.jerk);
    put(nan);  // yaw, yawspeed: not controlled, the full attitude is in q_d
    put(nan);
    for (int i = 0; i < 4; ++i) put(s.attitude[i]);
    put3(s.thrust_body / max_thrust);
    put3(s.angular_velocity);
    put3(s.thrust_body);
    put3(s.torque_body);
    put3(s.angular_acceleration);
    for (std::size_t i = 0; i < rotors; ++i) put(s.rotor_thrust[i]);
    if (stream.tilting)
      for (std::size_t i = 0; i < rotors; ++i) put(s.rotor_tilt[i]);
    out.push_back('\n');
  }
  write_file_atomically(path, out);
}

}  // namespace omnitraj
