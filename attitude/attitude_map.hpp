// AttitudeMap: a smooth surjection R(sigma): R^3 -> SO(3) together with every derivative the
// planner needs. It is the only place that knows how sigma becomes an attitude; the core only
// moves sigma, sigma' and sigma'' in and their adjoints out.
#pragma once

#include <limits>
#include <string>

#include "core/registry.hpp"
#include "core/types.hpp"

namespace omnitraj {

// Attitude quantities at one instant.
struct AttitudeState {
  Vec4 q;          // unit quaternion [w, x, y, z], body -> world
  Mat3 R;          // rotation matrix of q
  Vec3 omega;      // angular velocity, world frame
  Vec3 omega_dot;  // angular acceleration, world frame
};

class AttitudeMap {
 public:
  virtual ~AttitudeMap() = default;

  virtual std::string name() const = 0;
  virtual std::string description() const = 0;

  // (sigma, sigma', sigma'') -> q, R, omega, omega_dot.
  virtual void forward(const Vec3& s, const Vec3& ds, const Vec3& dds,
                       AttitudeState& out) const = 0;

  // Vector-Jacobian product of forward: given dL/dR, dL/domega and dL/domega_dot at
  // (s, ds, dds), ADDS dL/ds, dL/dds and dL/ddds to g_s, g_ds, g_dds. Stateless, so it
  // recomputes what it needs (the core calls it only at samples where a term is active).
  virtual void backward(const Vec3& s, const Vec3& ds, const Vec3& dds, const Mat3& gR,
                        const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds,
                        Vec3& g_dds) const = 0;

  // A sigma whose attitude is q (either sign of q), chosen among the equivalent values as the
  // one nearest `near`, so boundary values never jump between branches.
  virtual Vec3 from_quaternion(const Vec4& q, const Vec3& near) const = 0;

  // How far sigma is from the map's singular set, in the unit named by singularity_note()
  // (infinity for maps without one). Used to warn, truthfully, when a plan is near it.
  virtual double singularity_margin(const Vec3& /*s*/) const {
    return std::numeric_limits<double>::infinity();
  }
  // The margin below which the map is considered unreliable, and what it means.
  virtual double singularity_threshold() const { return 0.0; }
  virtual std::string singularity_note() const { return ""; }
};

using AttitudeMapRegistry = Registry<AttitudeMap>;

// The process-wide registry (built-ins are added by register_builtins(), see plugins/builtins.hpp).
AttitudeMapRegistry& attitude_maps();

// Adds stereographic, euler_zyx and lie_algebra.
void register_builtin_attitude_maps(AttitudeMapRegistry& registry);

}  // namespace omnitraj
