#include "flight/export.hpp"

#include <stdexcept>

#include "flight/mavlink_export.hpp"
#include "flight/mcap_export.hpp"
#include "flight/px4_csv_export.hpp"
#include "flight/rosbag_export.hpp"

namespace omnitraj {

const std::vector<ExportFormat>& export_formats() {
  static const std::vector<ExportFormat> formats = {
      {"rosbag", ".bag",
       "ROS 1 bag: trajectory_msgs/MultiDOFJointTrajectory, nav_msgs/Path and the rotors as "
       "trajectory_msgs/JointTrajectory (librosbag)",
       write_rosbag},
      {"mcap", ".mcap",
       "ROS 2 / Foxglove MCAP: the same messages CDR-encoded (libfastcdr), schemas ros2msg",
       write_mcap},
      {"px4-csv", ".csv",
       "PX4 offboard stream as CSV: TrajectorySetpoint, VehicleAttitudeSetpoint (thrust_body) "
       "and VehicleRatesSetpoint fields at the rate, and the rotor commands",
       write_px4_csv},
      {"mavlink", ".tlog",
       "MAVLink 2 SET_POSITION_TARGET_LOCAL_NED + SET_ATTITUDE_TARGET (thrust_body) records, "
       "timestamped as a .tlog",
       write_mavlink_tlog},
  };
  return formats;
}

const ExportFormat& export_format(const std::string& name) {
  std::string names;
  for (const ExportFormat& f : export_formats()) {
    if (f.name == name) return f;
    names += (names.empty() ? "" : ", ") + f.name;
  }
  throw std::invalid_argument("unknown format '" + name + "' (choose " + names + ")");
}

}  // namespace omnitraj
