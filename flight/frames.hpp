// The frames a controller takes a setpoint in. omnitraj plans in a world frame with z up and a
// body frame x forward, y left, z up: ROS's ENU and FLU (REP 103). PX4 and MAVLink use NED
// for the world and FRD for the body. The change between the two is a proper rotation on each
// side, an involution:
//   world: ENU -> NED  (x, y, z) -> (y, x, -z)   (a half turn about (1, 1, 0) / sqrt 2)
//   body:  FLU -> FRD  (x, y, z) -> (x, -y, -z)  (a half turn about x)
// so the attitude R (body -> world) becomes C_w R C_b, and the quaternion q_w (x) q (x) q_b.
#pragma once

#include <string>

#include "core/types.hpp"

namespace omnitraj {

enum class Frame {
  kEnuFlu,  // ROS: world ENU, body FLU (omnitraj's own frames)
  kNedFrd,  // PX4 / MAVLink: world NED, body FRD
};

// "enu" or "ned"; std::invalid_argument naming the choices otherwise.
Frame parse_frame(const std::string& name);
const char* frame_name(Frame frame);  // "enu" / "ned"

// Each maps a quantity given in ENU/FLU into NED/FRD; being involutions they also map back.
Vec3 enu_ned(const Vec3& world);      // a world-frame vector
Vec3 flu_frd(const Vec3& body);       // a body-frame vector
Vec4 enu_flu_ned_frd(const Vec4& q);  // an attitude [w, x, y, z], body -> world
Mat3 enu_flu_ned_frd(const Mat3& R);

}  // namespace omnitraj
