// The MCAP file (profile ros2): the three topics of the ROS 1 bag (flight/rosbag_export.cpp)
// with their ROS 2 types, one CDR message each, built in memory (flight/ros2_cdr.hpp,
// flight/mcap_writer.hpp) and written atomically.
//
// Conventions (docs/flying.md), as in the bag:
//  - /omnitraj/trajectory, trajectory_msgs/msg/MultiDOFJointTrajectory: joint_names =
//    [body_frame_id], header.frame_id = world_frame_id; per setpoint transforms[0] = pose
//    (body -> world), velocities[0] / accelerations[0] with linear AND angular parts in the
//    WORLD frame (angular = R * omega_body: the mav_msgs / rotors_simulator convention),
//    time_from_start = t.
//  - /omnitraj/path, nav_msgs/msg/Path: a PoseStamped per setpoint, stamped start_time + t.
//  - /omnitraj/rotors (with rotors only), trajectory_msgs/msg/JointTrajectory: joints
//    rotor_<i>_thrust (N) then, for a tilt-rotor, rotor_<i>_tilt (rad); header.frame_id =
//    body_frame_id; positions = thrusts then tilts.
//  - Values in the stream's frames (ENU/FLU or NED/FRD). header.stamp = start_time; each
//    message's log and publish time = start_time in ns (0 with relative stamps: MCAP allows it).
//  - Each channel offers a reliable, transient-local QoS of depth 1 (offered_qos_profiles, as
//    rosbag2 records it), so `ros2 bag play` latches the single message of each topic.
#include "flight/mcap_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "flight/mcap_writer.hpp"
#include "flight/ros2_cdr.hpp"
#include "io/json_file.hpp"

namespace omnitraj {

namespace {

// ROS 2 time is int32 seconds + uint32 nanoseconds.
constexpr double kMaxStamp = 2147483647.0;

// Nanoseconds since the epoch of start_time + t, the parts added separately so that a
// start_time near 1.7e9 s does not cost t its sub-microsecond digits.
std::int64_t stamp_ns(double start_time, double t) {
  const double whole = std::floor(start_time);
  return static_cast<std::int64_t>(whole) * 1'000'000'000 +
         std::llround((start_time - whole) * 1e9) + std::llround(t * 1e9);
}

ros2::Time ros2_time(std::int64_t ns) {
  return {static_cast<std::int32_t>(ns / 1'000'000'000),
          static_cast<std::uint32_t>(ns % 1'000'000'000)};
}

ros2::Vector3 vector3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

ros2::Quaternion quaternion(const Vec4& q) { return {q[1], q[2], q[3], q[0]}; }

void check_stream(const SetpointStream& stream, const ExportOptions& options) {
  if (stream.setpoints.empty()) throw std::invalid_argument("the stream has no setpoints");
  const double end = options.start_time + stream.setpoints.back().t;
  if (!std::isfinite(options.start_time) || options.start_time < 0.0 || !(end < kMaxStamp))
    throw std::invalid_argument(
        "the start time must be in [0, 2147483647 - duration] s since the epoch (ROS 2 "
        "time is signed 32-bit seconds)");
  check_setpoints(stream);
}

ros2::MultiDOFJointTrajectory trajectory_message(const SetpointStream& stream,
                                                 const ExportOptions& options,
                                                 const ros2::Time& start) {
  ros2::MultiDOFJointTrajectory m;
  m.header = {start, options.world_frame_id};
  m.joint_names = {options.body_frame_id};
  m.points.reserve(stream.setpoints.size());
  for (const Setpoint& s : stream.setpoints) {
    const Mat3 R = rotation_matrix(s.attitude);
    ros2::MultiDOFJointTrajectoryPoint p;
    p.transforms = {{vector3(s.position), quaternion(s.attitude)}};
    p.velocities = {{vector3(s.velocity), vector3(R * s.angular_velocity)}};
    p.accelerations = {{vector3(s.acceleration), vector3(R * s.angular_acceleration)}};
    p.time_from_start = ros2_time(std::llround(s.t * 1e9));
    m.points.push_back(std::move(p));
  }
  return m;
}

ros2::Path path_message(const SetpointStream& stream, const ExportOptions& options,
                        const ros2::Time& start) {
  ros2::Path m;
  m.header = {start, options.world_frame_id};
  m.poses.reserve(stream.setpoints.size());
  for (const Setpoint& s : stream.setpoints) {
    ros2::PoseStamped p;
    p.header = {ros2_time(stamp_ns(options.start_time, s.t)), options.world_frame_id};
    p.pose = {vector3(s.position), quaternion(s.attitude)};
    m.poses.push_back(std::move(p));
  }
  return m;
}

ros2::JointTrajectory rotors_message(const SetpointStream& stream, const ExportOptions& options,
                                     const ros2::Time& start) {
  ros2::JointTrajectory m;
  m.header = {start, options.body_frame_id};
  m.joint_names = rotor_joint_names(stream);
  m.points.reserve(stream.setpoints.size());
  for (const Setpoint& s : stream.setpoints) {
    ros2::JointTrajectoryPoint p;
    p.positions = rotor_joint_values(s);
    p.time_from_start = ros2_time(std::llround(s.t * 1e9));
    m.points.push_back(std::move(p));
  }
  return m;
}

// rosbag2's YAML of one offered QoS profile (rmw enums: history 1 keep last, reliability 1
// reliable, durability 1 transient local, liveliness 1 automatic; durations 0 = default).
const char* kLatchedQos =
    "- history: 1\n"
    "  depth: 1\n"
    "  reliability: 1\n"
    "  durability: 1\n"
    "  deadline:\n    sec: 0\n    nsec: 0\n"
    "  lifespan:\n    sec: 0\n    nsec: 0\n"
    "  liveliness: 1\n"
    "  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n"
    "  avoid_ros_namespace_conventions: false\n";

}  // namespace

void write_mcap(const SetpointStream& stream, const ExportOptions& options,
                const std::string& path) {
  check_stream(stream, options);
  const std::int64_t start_ns = stamp_ns(options.start_time, 0.0);
  const ros2::Time start = ros2_time(start_ns);
  const auto log_time = static_cast<std::uint64_t>(start_ns);
  std::string bytes;
  try {
    mcap::Writer writer("ros2", "omnitraj");
    // Schemas and channels first (the writer puts them ahead of the messages), then one
    // message per channel, serialised one at a time to bound the memory held.
    const ros2::MultiDOFJointTrajectory trajectory_type{};
    const ros2::Path path_type{};
    const ros2::JointTrajectory rotors_type{};
    auto declare = [&](const std::string& topic, const ros2::MessageType& type) {
      const std::uint16_t schema = writer.add_schema(type.name, "ros2msg", type.definition);
      return writer.add_channel(schema, topic, "cdr", {{"offered_qos_profiles", kLatchedQos}});
    };
    const std::uint16_t trajectory_channel =
        declare("/omnitraj/trajectory", ros2::message_type(trajectory_type));
    const std::uint16_t path_channel = declare("/omnitraj/path", ros2::message_type(path_type));
    const std::uint16_t rotors_channel =
        stream.rotors > 0 ? declare("/omnitraj/rotors", ros2::message_type(rotors_type)) : 0;
    writer.add_message(trajectory_channel, 0, log_time, log_time,
                       ros2::serialize(trajectory_message(stream, options, start)));
    writer.add_message(path_channel, 0, log_time, log_time,
                       ros2::serialize(path_message(stream, options, start)));
    if (rotors_channel != 0)
      writer.add_message(rotors_channel, 0, log_time, log_time,
                         ros2::serialize(rotors_message(stream, options, start)));
    bytes = writer.finish();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot write the MCAP file: ") + e.what());
  }
  write_file_atomically(path, bytes);
}

}  // namespace omnitraj
