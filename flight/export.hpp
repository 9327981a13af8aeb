// `omnitraj export`: a trajectory's setpoints written in the format a controller's ecosystem
// reads, each through the library that ecosystem uses where one exists (flight/*_export.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "flight/setpoint.hpp"

namespace omnitraj {

struct ExportOptions {
  // The ROS frames of the stream (header.frame_id, the joint / child frame).
  std::string world_frame_id = "map";
  std::string body_frame_id = "base_link";
  // Seconds since the Unix epoch of the trajectory's t = 0: the stamps of the ROS messages and
  // of the .tlog records. 0 keeps the stamps relative to the start.
  double start_time = 0.0;
  // N: the thrust that maps to 1 in PX4's and MAVLink's normalised thrust_body. 0: none given;
  // the normalised columns and messages then need one (from the vehicle's rotors, the sum of
  // their f_max, filled in by the command).
  double max_thrust = 0.0;
  // MAVLink: who sends (system, component) and who is addressed.
  std::uint8_t system_id = 255, component_id = 190;  // a ground station's usual ids
  std::uint8_t target_system = 1, target_component = 1;
};

struct ExportFormat {
  std::string name;       // --format
  std::string extension;  // what -o usually ends with
  std::string summary;    // one line for --help and `omnitraj list`
  // Writes the stream to `path` atomically (never half-written); InputError(path, ...) on any
  // failure, std::invalid_argument for options the format cannot take.
  void (*write)(const SetpointStream&, const ExportOptions&, const std::string& path);
};

const std::vector<ExportFormat>& export_formats();
// The format named `name`; std::invalid_argument listing the formats otherwise.
const ExportFormat& export_format(const std::string& name);

}  // namespace omnitraj
