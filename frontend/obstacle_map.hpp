// The obstacle map: an axis-aligned bounding box of the world and the obstacles in it (vertical
// cylinders, tori and boxes as solids; a mesh's triangles as the surfaces they are), as read from
// and written to omnitraj-map/1 files. Everything outside `bounds` counts as occupied too
// (floor, ceiling and walls).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.hpp"
#include "math/triangle_mesh.hpp"

namespace omnitraj {

inline constexpr const char* kMapFormat = "omnitraj-map/1";

// A solid vertical cylinder: |(x, y) - center| <= radius, z0 <= z <= z1.
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double z0 = 0.0, z1 = 0.0;
};

// A solid torus: points within `thickness` (minor radius) of the circle of `radius` (major
// radius) about `center` in the plane orthogonal to `axis` (unit).
struct Ring {
  Vec3 center = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double radius = 0.0;
  double thickness = 0.0;
};

struct Box {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
};

struct ObstacleMap {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // bounds
  std::vector<Cylinder> cylinders;
  std::vector<Ring> rings;
  std::vector<Box> boxes;
  TriangleMesh mesh;
  // Optional suggestions stored with generated maps (used when --start/--goal are not given).
  std::optional<Vec3> start, goal;
  nlohmann::json generator;  // how the map was made (null when unknown)

  int obstacle_count() const {
    return static_cast<int>(cylinders.size() + rings.size() + boxes.size() + mesh.faces.size());
  }
  // "cylinders[12]", "rings[3]", "boxes[0]", "mesh.faces[7]" for obstacle i in that order.
  std::string obstacle_name(int i) const;
};

// Euclidean distance from p to each solid (0 inside).
double distance(const Cylinder& c, const Vec3& p);
// distance(c, p) in its two parts, for a caller that holds one fixed (the grid's columns hold
// x and y): cylinder_distance(cylinder_radial(c, p), cylinder_axial(c, p.z())) is
// distance(c, p), the same operations.
inline double cylinder_radial(const Cylinder& c, const Vec3& p) {  // to the shadow in x, y
  return std::max(0.0, (p.head<2>() - c.center).norm() - c.radius);
}
inline double cylinder_axial(const Cylinder& c, double z) {  // to the z range
  return std::max({0.0, c.z0 - z, z - c.z1});
}
inline double cylinder_distance(double radial, double axial) {
  // Map coordinates cannot overflow a square; std::hypot's care costs a third of the grid.
  return std::sqrt(radial * radial + axial * axial);
}
double distance(const Ring& r, const Vec3& p);
double distance(const Box& b, const Vec3& p);
// The point of triangle (a, b, c) nearest to p (Voronoi regions of its vertices, edges, face).
Vec3 closest_on_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);
double distance_to_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);
// Distance from p to the nearest obstacle of the map (not the bounds); +inf when there is none.
double distance_to_obstacles(const ObstacleMap& map, const Vec3& p);

// omnitraj-map/1 as JSON, and back. Reading checks structure, types, finite numbers and
// ranges and throws InputError(source, field, problem); unknown keys are errors.
nlohmann::json map_to_json(const ObstacleMap& map);
ObstacleMap map_from_json(const nlohmann::json& document, const std::string& source);

ObstacleMap read_map_file(const std::string& path);
void write_map_file(const std::string& path, const ObstacleMap& map);  // atomic

}  // namespace omnitraj
