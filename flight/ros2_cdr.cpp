#include "flight/ros2_cdr.hpp"

#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

namespace omnitraj::ros2 {

namespace {

using eprosima::fastcdr::Cdr;

// ---- CDR ----------------------------------------------------------------------------------
// Classic CDR as fastcdr writes it: every primitive aligned to its size counted from the end
// of the encapsulation header, strings as uint32 length (with the NUL) + bytes + NUL,
// sequences as uint32 count + elements.

void length(Cdr& cdr, std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("a ROS 2 sequence or string holds at most 2^32 - 1 elements");
  cdr.serialize(static_cast<std::uint32_t>(n));
}

void put(Cdr& cdr, const Time& t) {
  cdr.serialize(t.sec);
  cdr.serialize(t.nanosec);
}

void put(Cdr& cdr, const std::string& s) {
  if (s.size() >= std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("a ROS 2 string holds at most 2^32 - 2 bytes");
  cdr.serialize(s);
}

void put(Cdr& cdr, const Header& h) {
  put(cdr, h.stamp);
  put(cdr, h.frame_id);
}

void put(Cdr& cdr, const Vector3& v) {
  cdr.serialize(v.x);
  cdr.serialize(v.y);
  cdr.serialize(v.z);
}

void put(Cdr& cdr, const Quaternion& q) {
  cdr.serialize(q.x);
  cdr.serialize(q.y);
  cdr.serialize(q.z);
  cdr.serialize(q.w);
}

void put(Cdr& cdr, const Transform& t) {
  put(cdr, t.translation);
  put(cdr, t.rotation);
}

void put(Cdr& cdr, const Twist& t) {
  put(cdr, t.linear);
  put(cdr, t.angular);
}

void put(Cdr& cdr, const Pose& p) {
  put(cdr, p.position);
  put(cdr, p.orientation);
}

void put(Cdr& cdr, const PoseStamped& p) {
  put(cdr, p.header);
  put(cdr, p.pose);
}

void put(Cdr& cdr, double d) { cdr.serialize(d); }
void put(Cdr& cdr, const MultiDOFJointTrajectoryPoint& p);
void put(Cdr& cdr, const JointTrajectoryPoint& p);

template <class T>
void put(Cdr& cdr, const std::vector<T>& sequence) {
  length(cdr, sequence.size());
  for (const T& element : sequence) put(cdr, element);
}

void put(Cdr& cdr, const MultiDOFJointTrajectoryPoint& p) {
  put(cdr, p.transforms);
  put(cdr, p.velocities);
  put(cdr, p.accelerations);
  put(cdr, p.time_from_start);
}

void put(Cdr& cdr, const JointTrajectoryPoint& p) {
  put(cdr, p.positions);
  put(cdr, p.velocities);
  put(cdr, p.accelerations);
  put(cdr, p.effort);
  put(cdr, p.time_from_start);
}

// fastcdr skips the alignment padding without writing it, and a buffer it grows is not
// cleared: a first pass into such a buffer gives the size, the second writes into zeroed bytes
// of exactly that size, so that no stale memory reaches the file and the bytes are reproducible.
template <class M, class Body>
std::string encode(const M& message, Body body) {
  std::size_t size = 0;
  {
    eprosima::fastcdr::FastBuffer sizing;  // grows as needed
    Cdr cdr(sizing, Cdr::LITTLE_ENDIANNESS, Cdr::DDS_CDR);
    cdr.serialize_encapsulation();  // 00 01 00 00; alignment counts from its end
    body(cdr, message);
    size = cdr.getSerializedDataLength();
  }
  std::string bytes(size, '\0');
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  Cdr cdr(buffer, Cdr::LITTLE_ENDIANNESS, Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  body(cdr, message);
  if (cdr.getSerializedDataLength() != size) throw std::logic_error("CDR: the size changed");
  return bytes;
}

// ---- definitions --------------------------------------------------------------------------
// The fields of each .msg, as in ROS 2 (geometry_msgs/Quaternion's defaults included). Every
// type named in full (pkg/Type) so that no reader has to resolve a name within its package.

struct Definition {
  const char* fields;
  std::vector<std::string> uses;  // the complex types among the fields, in order
};

const std::map<std::string, Definition>& definitions() {
  static const std::map<std::string, Definition> table = {
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"builtin_interfaces/Duration", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/Header",
       {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/Twist",
       {"geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
        {"geometry_msgs/Vector3"}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/PoseStamped",
       {"std_msgs/Header header\ngeometry_msgs/Pose pose\n",
        {"std_msgs/Header", "geometry_msgs/Pose"}}},
      {"nav_msgs/Path",
       {"std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
        {"std_msgs/Header", "geometry_msgs/PoseStamped"}}},
      {"trajectory_msgs/MultiDOFJointTrajectoryPoint",
       {"geometry_msgs/Transform[] transforms\ngeometry_msgs/Twist[] velocities\n"
        "geometry_msgs/Twist[] accelerations\nbuiltin_interfaces/Duration time_from_start\n",
        {"geometry_msgs/Transform", "geometry_msgs/Twist", "builtin_interfaces/Duration"}}},
      {"trajectory_msgs/MultiDOFJointTrajectory",
       {"std_msgs/Header header\nstring[] joint_names\n"
        "trajectory_msgs/MultiDOFJointTrajectoryPoint[] points\n",
        {"std_msgs/Header", "trajectory_msgs/MultiDOFJointTrajectoryPoint"}}},
      {"trajectory_msgs/JointTrajectoryPoint",
       {"float64[] positions\nfloat64[] velocities\nfloat64[] accelerations\nfloat64[] effort\n"
        "builtin_interfaces/Duration time_from_start\n",
        {"builtin_interfaces/Duration"}}},
      {"trajectory_msgs/JointTrajectory",
       {"std_msgs/Header header\nstring[] joint_names\n"
        "trajectory_msgs/JointTrajectoryPoint[] points\n",
        {"std_msgs/Header", "trajectory_msgs/JointTrajectoryPoint"}}},
  };
  return table;
}

// Depth first: each used type once, after the first type that uses it.
void append_dependencies(const std::string& type, std::set<std::string>& seen,
                         std::string& text) {
  for (const std::string& used : definitions().at(type).uses) {
    if (!seen.insert(used).second) continue;
    text += std::string(80, '=') + "\nMSG: " + used + "\n" + definitions().at(used).fields;
    append_dependencies(used, seen, text);
  }
}

MessageType full_type(const std::string& type) {
  const std::size_t slash = type.find('/');
  std::string text = definitions().at(type).fields;
  std::set<std::string> seen{type};
  append_dependencies(type, seen, text);
  return {type.substr(0, slash) + "/msg" + type.substr(slash), text};
}

}  // namespace

std::string serialize(const MultiDOFJointTrajectory& message) {
  return encode(message, [](Cdr& cdr, const MultiDOFJointTrajectory& m) {
    put(cdr, m.header);
    put(cdr, m.joint_names);
    put(cdr, m.points);
  });
}

std::string serialize(const Path& message) {
  return encode(message, [](Cdr& cdr, const Path& m) {
    put(cdr, m.header);
    put(cdr, m.poses);
  });
}

std::string serialize(const JointTrajectory& message) {
  return encode(message, [](Cdr& cdr, const JointTrajectory& m) {
    put(cdr, m.header);
    put(cdr, m.joint_names);
    put(cdr, m.points);
  });
}

MessageType message_type(const MultiDOFJointTrajectory&) {
  return full_type("trajectory_msgs/MultiDOFJointTrajectory");
}
MessageType message_type(const Path&) { return full_type("nav_msgs/Path"); }
MessageType message_type(const JointTrajectory&) {
  return full_type("trajectory_msgs/JointTrajectory");
}

}  // namespace omnitraj::ros2
