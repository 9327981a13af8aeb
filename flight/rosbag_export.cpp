// The ROS 1 bag: three latched topics, one message each, built with the generated C++ message
// types and written by librosbag into a temporary file whose bytes then replace the target
// atomically (librosbag opens and writes its file itself, so it cannot write the target
// directly without leaving a half-written bag behind on failure).
//
// Conventions (docs/flying.md):
//  - /omnitraj/trajectory, trajectory_msgs/MultiDOFJointTrajectory: joint_names =
//    [body_frame_id], header.frame_id = world_frame_id, one point per setpoint. transforms[0]
//    is the pose (body -> world), velocities[0] / accelerations[0] are twists whose linear AND
//    angular parts are both in the WORLD frame (angular = R * omega_body), as mav_msgs and
//    rotors_simulator read MultiDOFJointTrajectory. time_from_start = t.
//  - /omnitraj/path, nav_msgs/Path: a PoseStamped per setpoint, stamped start_time + t.
//  - /omnitraj/rotors (with rotors only), trajectory_msgs/JointTrajectory: joints
//    rotor_<i>_thrust (N) then, for a tilt-rotor, rotor_<i>_tilt (rad), header.frame_id =
//    body_frame_id, positions = thrusts then tilts.
//  - The values are in the stream's frames (ENU/FLU or NED/FRD), nothing in the bag says which.
//  - header.stamp = start_time. The bag's record time is start_time too, except that librosbag
//    refuses a time before ros::TIME_MIN (0 s + 1 ns): with start_time = 0 (relative stamps) the
//    records are at ros::TIME_MIN.
#include "flight/rosbag_export.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>

#include <boost/make_shared.hpp>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include "core/error.hpp"
#include "io/json_file.hpp"

namespace omnitraj {

namespace {

// ROS 1 time is uint32 seconds; a message longer than 4 GiB cannot be serialised.
constexpr double kMaxStamp = 4294967295.0;
constexpr std::uint64_t kMaxMessageBytes = 0xF0000000ull;

// Nanoseconds since the epoch of start_time + t, adding the parts separately so that a
// start_time near 1.7e9 s does not cost t its sub-microsecond digits.
std::int64_t stamp_ns(double start_time, double t) {
  const double whole = std::floor(start_time);
  return static_cast<std::int64_t>(whole) * 1'000'000'000 +
         std::llround((start_time - whole) * 1e9) + std::llround(t * 1e9);
}

ros::Time ros_time(std::int64_t ns) {
  return ros::Time(static_cast<std::uint32_t>(ns / 1'000'000'000),
                   static_cast<std::uint32_t>(ns % 1'000'000'000));
}

ros::Duration ros_duration(double t) {
  const std::int64_t ns = std::llround(t * 1e9);
  return ros::Duration(static_cast<std::int32_t>(ns / 1'000'000'000),
                       static_cast<std::int32_t>(ns % 1'000'000'000));
}

geometry_msgs::Vector3 vector3(const Vec3& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

geometry_msgs::Quaternion quaternion(const Vec4& q) {
  geometry_msgs::Quaternion m;
  m.w = q[0];
  m.x = q[1];
  m.y = q[2];
  m.z = q[3];
  return m;
}

void check_stream(const SetpointStream& stream, const ExportOptions& options) {
  if (stream.setpoints.empty()) throw std::invalid_argument("the stream has no setpoints");
  const double end = options.start_time + stream.setpoints.back().t;
  if (!std::isfinite(options.start_time) || options.start_time < 0.0 || !(end < kMaxStamp))
    throw std::invalid_argument(
        "the start time must be in [0, 4294967295 - duration] s since the epoch (ROS 1 "
        "time is unsigned 32-bit seconds)");
  check_setpoints(stream);
  const std::size_t n = static_cast<std::size_t>(std::max(stream.rotors, 0));
  // The serialised bytes per point of each message (uint32 lengths throughout ROS 1).
  const std::uint64_t multi_dof = 3 * 4 + 7 * 8 + 2 * 6 * 8 + 8;
  const std::uint64_t pose = 4 + 8 + 4 + options.world_frame_id.size() + 7 * 8;
  const std::uint64_t rotor = 4 * 4 + 8 * n * (stream.tilting ? 2 : 1) + 8;
  if (std::max({multi_dof, pose, rotor}) * stream.setpoints.size() > kMaxMessageBytes)
    throw std::invalid_argument("too many setpoints for one ROS 1 message (4 GiB)");
}

trajectory_msgs::MultiDOFJointTrajectory trajectory_message(const SetpointStream& stream,
                                                             const ExportOptions& options,
                                                             const ros::Time& start) {
  trajectory_msgs::MultiDOFJointTrajectory m;
  m.header.stamp = start;
  m.header.frame_id = options.world_frame_id;
  m.joint_names = {options.body_frame_id};
  m.points.reserve(stream.setpoints.size());
  for (const Setpoint& s : stream.setpoints) {
    const Mat3 R = rotation_matrix(s.attitude);
    trajectory_msgs::MultiDOFJointTrajectoryPoint p;
    geometry_msgs::Transform pose;
    pose.translation = vector3(s.position);
    pose.rotation = quaternion(s.attitude);
    geometry_msgs::Twist velocity, acceleration;
    velocity.linear = vector3(s.velocity);
    velocity.angular = vector3(R * s.angular_velocity);
    acceleration.linear = vector3(s.acceleration);
    acceleration.angular = vector3(R * s.angular_acceleration);
    p.transforms.push_back(pose);
    p.velocities.push_back(velocity);
    p.accelerations.push_back(acceleration);
    p.time_from_start = ros_duration(s.t);
    m.points.push_back(std::move(p));
  }
  return m;
}

nav_msgs::Path path_message(const SetpointStream& stream, const ExportOptions& options,
                            const ros::Time& start) {
  nav_msgs::Path m;
  m.header.stamp = start;
  m.header.frame_id = options.world_frame_id;
  m.poses.reserve(stream.setpoints.size());
  for (const Setpoint& s : stream.setpoints) {
    geometry_msgs::PoseStamped p;
    p.header.stamp = ros_time(stamp_ns(options.start_time, s.t));
    p.header.frame_id = options.world_frame_id;
    p.pose.position.x = s.position.x();
    p.pose.position.y = s.position.y();
    p.pose.position.z = s.position.z();
    p.pose.orientation = quaternion(s.attitude);
    m.poses.push_back(std::move(p));
  }
  return m;
}

trajectory_msgs::JointTrajectory rotors_message(const SetpointStream& stream,
                                                const ExportOptions& options,
                                                const ros::Time& start) {
  trajectory_msgs::JointTrajectory m;
  m.header.stamp = start;
  m.header.frame_id = options.body_frame_id;
  m.joint_names = rotor_joint_names(stream);
  m.points.reserve(stream.setpoints.size());
  for (const Setpoint& s : stream.setpoints) {
    trajectory_msgs::JointTrajectoryPoint p;
    p.positions = rotor_joint_values(s);
    p.time_from_start = ros_duration(s.t);
    m.points.push_back(std::move(p));
  }
  return m;
}

// The connection header `rosbag record` would store for a latched publisher, so that
// `rosbag play` latches the single message of each topic (rviz started later still gets it).
template <class M>
boost::shared_ptr<ros::M_string> latched(const M& message) {
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::datatype(message);
  (*header)["md5sum"] = ros::message_traits::md5sum(message);
  (*header)["message_definition"] = ros::message_traits::definition(message);
  (*header)["callerid"] = "/omnitraj";
  (*header)["latching"] = "1";
  return header;
}

// A unique, empty file in the temporary directory, removed when this goes out of scope.
class TemporaryFile {
 public:
  TemporaryFile() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "omnitraj-export-XXXXXX.bag").string();
    const int fd = ::mkstemps(pattern.data(), 4);
    if (fd < 0)
      throw std::runtime_error("cannot create a temporary file " + pattern + ": " +
                               std::strerror(errno));
    ::close(fd);
    path_ = pattern;
  }
  ~TemporaryFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string read_all(const std::string& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  std::string bytes(size > 0 ? static_cast<std::size_t>(size) : 0, '\0');
  if (size < 0 || !in.seekg(0) || !in.read(bytes.data(), size))
    throw std::runtime_error("cannot read back " + file);
  return bytes;
}

}  // namespace

void write_rosbag(const SetpointStream& stream, const ExportOptions& options,
                  const std::string& path) {
  check_stream(stream, options);
  const std::int64_t start_ns = stamp_ns(options.start_time, 0.0);
  const ros::Time start = ros_time(start_ns);
  const ros::Time record_time = start_ns > 0 ? start : ros::TIME_MIN;
  std::string bytes;
  try {
    const TemporaryFile temporary;
    {
      rosbag::Bag bag(temporary.path(), rosbag::bagmode::Write);
      {
        const auto m = trajectory_message(stream, options, start);
        bag.write("/omnitraj/trajectory", record_time, m, latched(m));
      }
      {
        const auto m = path_message(stream, options, start);
        bag.write("/omnitraj/path", record_time, m, latched(m));
      }
      if (stream.rotors > 0) {
        const auto m = rotors_message(stream, options, start);
        bag.write("/omnitraj/rotors", record_time, m, latched(m));
      }
      bag.close();
    }
    bytes = read_all(temporary.path());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("cannot write the bag: ") + e.what());
  }
  write_file_atomically(path, bytes);
}

}  // namespace omnitraj
