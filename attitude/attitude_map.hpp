// AttitudeMap: a smooth surjection R(sigma): R^3 -> SO(3) together with every derivative the
// planner needs. It is the only place that knows how sigma becomes an attitude; the core only
// moves sigma, sigma' and sigma'' in and their adjoints out.
#pragma once

#include <cstddef>
#include <limits>
#include <new>
#include <string>
#include <type_traits>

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

// Scratch that a map fills in forward_cached() and reads back in backward_cached() at the same
// sample, so that the reverse pass does not recompute the forward one. Opaque to the core: a
// map keeps a copy of its own struct in it (put / get), at most kBytes large. (Compute into a
// local and put() it at the end: writing the cache as you go makes every store a possible
// alias of the inputs, and that cost more than the recomputation it saves.)
struct AttitudeCache {
  static constexpr std::size_t kBytes = 1024;
  template <class T>
  void put(const T& value) {
    static_assert(sizeof(T) <= kBytes && alignof(T) <= 64, "AttitudeCache: type too large");
    static_assert(std::is_trivially_destructible_v<T>, "AttitudeCache: never destroyed");
    ::new (static_cast<void*>(bytes)) T(value);
  }
  template <class T>
  const T& get() const {
    return *std::launder(reinterpret_cast<const T*>(bytes));
  }
  alignas(64) unsigned char bytes[kBytes];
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

  // forward() that also leaves in `cache` what backward_cached() needs at the same (s, ds,
  // dds). The defaults fall back on the stateless pair, so a map may skip both.
  virtual void forward_cached(const Vec3& s, const Vec3& ds, const Vec3& dds, AttitudeState& out,
                              AttitudeCache& /*cache*/) const {
    forward(s, ds, dds, out);
  }
  // backward() after forward_cached(s, ds, dds, ., cache) at the same arguments.
  virtual void backward_cached(const AttitudeCache& /*cache*/, const Vec3& s, const Vec3& ds,
                               const Vec3& dds, const Mat3& gR, const Vec3& g_omega,
                               const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds,
                               Vec3& g_dds) const {
    backward(s, ds, dds, gR, g_omega, g_omega_dot, g_s, g_ds, g_dds);
  }

  // The third order, for terms that read the angular jerk omega'' = d omega_dot / dt
  // (kNeedAngularJerk, e.g. the rate of the body torque): forward() plus omega_ddot, from
  // sigma''' too, and the vector-Jacobian product of all of it, which ADDS to g_s .. g_ddds.
  // Optional: a map whose has_angular_jerk() is false is refused, by name, when such a term is
  // in the problem (the defaults throw std::logic_error, so they are never reached from it).
  virtual bool has_angular_jerk() const { return false; }
  virtual void forward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds,
                            AttitudeState& out, Vec3& omega_ddot) const;
  virtual void backward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds,
                             const Mat3& gR, const Vec3& g_omega, const Vec3& g_omega_dot,
                             const Vec3& g_omega_ddot, Vec3& g_s, Vec3& g_ds, Vec3& g_dds,
                             Vec3& g_ddds) const;

  // An upper bound on |omega| from (sigma, sigma') alone, cheaper than forward(): the core
  // skips the attitude at samples where it shows every attitude-reading term inactive
  // (Penalty::inactive_for_any_attitude). Infinity (the default) means no bound is known.
  virtual double angular_speed_bound(const Vec3& /*s*/, const Vec3& /*ds*/) const {
    return std::numeric_limits<double>::infinity();
  }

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
