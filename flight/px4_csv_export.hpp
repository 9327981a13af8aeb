// The PX4 offboard stream as CSV: one row per setpoint with the fields of PX4's uORB
// TrajectorySetpoint, VehicleAttitudeSetpoint (normalised thrust_body) and VehicleRatesSetpoint,
// NED/FRD unless asked, and the same in SI units with the rotor commands (docs/flying.md).
#pragma once

#include <string>

#include "flight/export.hpp"

namespace omnitraj {

void write_px4_csv(const SetpointStream& stream, const ExportOptions& options,
                   const std::string& path);

}  // namespace omnitraj
