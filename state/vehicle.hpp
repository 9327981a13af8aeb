// The vehicle as the physics sees it: mass, inertia, the convex body shape and its rotors.
// Shared by the problem statement, the terms (through PenaltyContext), the trajectory's wrench
// and the simulator.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "state/actuators.hpp"

namespace omnitraj {

struct Vehicle {
  double mass = 2.0;                                      // kg
  Mat3 inertia = Vec3(0.06, 0.06, 0.1).asDiagonal();      // body frame, kg m^2
  std::vector<Vec3> shape;                                // body-frame vertices, m
  // When the shape came from a mesh file (problem file: "shape": "body.obj" or {"mesh": ...}):
  // the file as resolved, its scale and up axis. `shape` is then the vertices of the mesh's
  // convex hull; the mesh itself is kept for figures and the swept-body mesh.
  struct ShapeMesh {
    std::string file;
    double scale = 1.0;
    std::string up_axis = "auto";
  };
  std::optional<ShapeMesh> shape_mesh;
  // The rotors (problem file: vehicle.actuators); none = the body wrench is not allocated and
  // the actuator terms (rotor_thrust, tilt_angle) refuse the problem.
  Actuators actuators;
  bool has_actuators() const { return !actuators.rotors.empty(); }
};

}  // namespace omnitraj
