// An MCAP file (ROS 2 / Foxglove) of the setpoints: ROS 2 messages CDR-encoded with libfastcdr,
// the container written per the MCAP specification.
#pragma once

#include <string>

#include "flight/export.hpp"

namespace omnitraj {

void write_mcap(const SetpointStream& stream, const ExportOptions& options,
                const std::string& path);

}  // namespace omnitraj
