// A ROS 1 bag of the setpoints, written through Debian's librosbag and the generated C++ message
// types (trajectory_msgs, nav_msgs, geometry_msgs): the format rosbag, rqt and rviz read.
#pragma once

#include <string>

#include "flight/export.hpp"

namespace omnitraj {

void write_rosbag(const SetpointStream& stream, const ExportOptions& options,
                  const std::string& path);

}  // namespace omnitraj
