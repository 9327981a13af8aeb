// The setpoints as MAVLink 2 messages (SET_POSITION_TARGET_LOCAL_NED and SET_ATTITUDE_TARGET
// with the 3-D thrust_body), each record a big-endian microsecond stamp followed by the frame:
// the .tlog layout ground stations write and replay.
#pragma once

#include <string>

#include "flight/export.hpp"

namespace omnitraj {

void write_mavlink_tlog(const SetpointStream& stream, const ExportOptions& options,
                        const std::string& path);

}  // namespace omnitraj
