#include "flight/mavlink_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "flight/mavlink_frame.hpp"
#include "io/json_file.hpp"

namespace omnitraj {

namespace {

// From MAVLink's common.xml.
constexpr std::uint32_t kSetAttitudeTarget = 82;
constexpr std::uint8_t kSetAttitudeTargetCrcExtra = 49;
constexpr std::uint32_t kSetPositionTargetLocalNed = 84;
constexpr std::uint8_t kSetPositionTargetLocalNedCrcExtra = 143;
constexpr std::uint8_t kMavFrameLocalNed = 1;
// POSITION_TARGET_TYPEMASK: position, velocity and acceleration are used, yaw (1024) and yaw
// rate (2048) ignored (the attitude comes in SET_ATTITUDE_TARGET); FORCE_SET (512) is clear, so
// afx, afy, afz are accelerations.
constexpr std::uint16_t kPositionTypeMask = 1024 | 2048;
// ATTITUDE_TARGET_TYPEMASK: the attitude and all three body rates are used; THRUST_BODY_SET
// (32): the receiver takes the 3-D thrust_body extension in place of the collective thrust.
constexpr std::uint8_t kAttitudeTypeMask = 32;

void big_endian_u64(std::string& out, std::uint64_t value) {
  for (int shift = 56; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((value >> shift) & 0xFF));
}

std::uint32_t time_boot_ms(double t) {
  const double ms = std::round(std::max(0.0, t) * 1e3);
  if (!(ms <= static_cast<double>(std::numeric_limits<std::uint32_t>::max())))
    throw std::invalid_argument(fmt::format(
        "mavlink: t = {} s does not fit time_boot_ms (a uint32 of milliseconds)", t));
  return static_cast<std::uint32_t>(ms);
}

// The .tlog stamp of t = 0: microseconds since the Unix epoch, or 0 to keep them relative.
std::uint64_t start_microseconds(double start_time) {
  if (!std::isfinite(start_time) || start_time < 0.0 || start_time > 1e12)
    throw std::invalid_argument(fmt::format(
        "mavlink: the start time must be seconds since the Unix epoch, in [0, 1e12] (got {})",
        start_time));
  return static_cast<std::uint64_t>(std::llround(start_time * 1e6));
}

}  // namespace

void write_mavlink_tlog(const SetpointStream& stream, const ExportOptions& options,
                        const std::string& path) {
  if (stream.frame != Frame::kNedFrd)
    throw std::invalid_argument(
        "mavlink needs --frame ned: MAVLink's local frame is NED and its body frame FRD");
  const double max_thrust = options.max_thrust;
  if (max_thrust == 0.0)
    throw std::invalid_argument(
        "mavlink needs the maximum thrust (--max-thrust N, or a problem whose vehicle has "
        "rotors)");
  if (!(max_thrust > 0.0) || !std::isfinite(max_thrust))
    throw std::invalid_argument(fmt::format(
        "mavlink: the maximum thrust must be a positive number of newtons (got {})", max_thrust));
  const std::uint64_t start_us = start_microseconds(options.start_time);
  const MavlinkSender sender{options.system_id, options.component_id};

  std::string out;
  // Two records of 8 + 12 + at most 53 bytes per setpoint.
  out.reserve(stream.setpoints.size() * 2 * 73);
  std::uint8_t sequence = 0;
  for (const Setpoint& s : stream.setpoints) {
    // Normalised thrust: MAVLink's collective thrust is in [0, 1] and thrust_body in [-1, 1]; a
    // thrust beyond the maximum is refused rather than clamped into a different command.
    const double thrust = s.thrust_body.norm();
    if (!(thrust <= max_thrust))
      throw std::invalid_argument(fmt::format(
          "mavlink: the thrust at t = {} s is {} N, more than the maximum thrust {} N "
          "(--max-thrust): MAVLink's normalised thrust would leave [-1, 1]",
          s.t, thrust, max_thrust));
    const std::uint32_t ms = time_boot_ms(s.t);
    const std::uint64_t stamp = start_us + microseconds(s.t);

    MavlinkPayload position;  // SET_POSITION_TARGET_LOCAL_NED in wire order
    position.u32(ms);
    for (const Vec3* v : {&s.position, &s.velocity, &s.acceleration})
      for (int i = 0; i < 3; ++i) position.f32((*v)[i]);
    position.f32(0.0).f32(0.0);  // yaw, yaw_rate: ignored by the type mask
    position.u16(kPositionTypeMask)
        .u8(options.target_system)
        .u8(options.target_component)
        .u8(kMavFrameLocalNed);
    big_endian_u64(out, stamp);
    append_mavlink2_frame(out, sender, sequence++, kSetPositionTargetLocalNed,
                          kSetPositionTargetLocalNedCrcExtra, position);

    MavlinkPayload attitude;  // SET_ATTITUDE_TARGET in wire order, then its extension
    attitude.u32(ms);
    for (int i = 0; i < 4; ++i) attitude.f32(s.attitude[i]);  // w, x, y, z: body FRD -> NED
    for (int i = 0; i < 3; ++i) attitude.f32(s.angular_velocity[i]);  // body roll/pitch/yaw
    attitude.f32(thrust / max_thrust);  // collective, for receivers without thrust_body
    attitude.u8(options.target_system).u8(options.target_component).u8(kAttitudeTypeMask);
    for (int i = 0; i < 3; ++i) attitude.f32(s.thrust_body[i] / max_thrust);
    big_endian_u64(out, stamp);
    append_mavlink2_frame(out, sender, sequence++, kSetAttitudeTarget, kSetAttitudeTargetCrcExtra,
                          attitude);
  }
  write_file_atomically(path, out);
}

}  // namespace omnitraj
