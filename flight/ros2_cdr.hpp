// The few ROS 2 messages omnitraj exports (trajectory_msgs, nav_msgs and what they contain),
// as plain structs with the fields of their .msg definitions, each serialised the way a ROS 2
// rmw does (XCDR1, little-endian, after the 4-byte encapsulation header 00 01 00 00) through
// libfastcdr, and each type's definition in the concatenated ros2msg form that MCAP schemas
// (encoding "ros2msg") and Foxglove read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace omnitraj::ros2 {

struct Time {  // builtin_interfaces/Time (also Duration: the same two fields)
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
using Duration = Time;

struct Header {  // std_msgs/Header
  Time stamp;
  std::string frame_id;
};

struct Vector3 {  // geometry_msgs/Vector3, also geometry_msgs/Point
  double x = 0.0, y = 0.0, z = 0.0;
};
using Point = Vector3;

struct Quaternion {  // geometry_msgs/Quaternion
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

struct Transform {  // geometry_msgs/Transform
  Vector3 translation;
  Quaternion rotation;
};

struct Twist {  // geometry_msgs/Twist
  Vector3 linear, angular;
};

struct Pose {  // geometry_msgs/Pose
  Point position;
  Quaternion orientation;
};

struct PoseStamped {  // geometry_msgs/PoseStamped
  Header header;
  Pose pose;
};

struct Path {  // nav_msgs/Path
  Header header;
  std::vector<PoseStamped> poses;
};

struct MultiDOFJointTrajectoryPoint {  // trajectory_msgs/MultiDOFJointTrajectoryPoint
  std::vector<Transform> transforms;
  std::vector<Twist> velocities, accelerations;
  Duration time_from_start;
};

struct MultiDOFJointTrajectory {  // trajectory_msgs/MultiDOFJointTrajectory
  Header header;
  std::vector<std::string> joint_names;
  std::vector<MultiDOFJointTrajectoryPoint> points;
};

struct JointTrajectoryPoint {  // trajectory_msgs/JointTrajectoryPoint
  std::vector<double> positions, velocities, accelerations, effort;
  Duration time_from_start;
};

struct JointTrajectory {  // trajectory_msgs/JointTrajectory
  Header header;
  std::vector<std::string> joint_names;
  std::vector<JointTrajectoryPoint> points;
};

// The CDR bytes of a message, encapsulation header included. std::length_error when a
// sequence or string is longer than CDR's 32-bit lengths allow.
std::string serialize(const MultiDOFJointTrajectory& message);
std::string serialize(const Path& message);
std::string serialize(const JointTrajectory& message);

// A message type's ROS 2 name ("trajectory_msgs/msg/MultiDOFJointTrajectory") and its full
// definition: the type's own fields, then every type it uses, each after a line of 80 '=' and
// "MSG: pkg/Type".
struct MessageType {
  std::string name;
  std::string definition;
};
MessageType message_type(const MultiDOFJointTrajectory&);
MessageType message_type(const Path&);
MessageType message_type(const JointTrajectory&);

}  // namespace omnitraj::ros2
