// AttitudeMap: a smooth surjection R(sigma): R^3 -> SO(3) together with every derivative the
// planner needs. It is the only place that knows how sigma becomes an attitude; the core only
// moves a jet of sigma in (SigmaJet) and an adjoint of the attitude back (AttitudeAdjoint).
#pragma once

#include <cstddef>
#include <limits>
#include <new>
#include <string>
#include <type_traits>

#include "core/registry.hpp"
#include "core/types.hpp"

namespace omnitraj {

// sigma and its time derivatives at one instant: what a map reads. ddds (the third
// derivative) is read at the third order only.
struct SigmaJet {
  Vec3 s = Vec3::Zero(), ds = Vec3::Zero(), dds = Vec3::Zero(), ddds = Vec3::Zero();
};

// How far a map's pass goes: to omega_dot (the second order, from sigma, sigma' and sigma''),
// or to omega_ddot as well (the third, from the third derivative too; for terms that read the
// angular jerk).
enum class AttitudeOrder { second = 2, third = 3 };

// Attitude quantities at one instant: what a map gives.
struct AttitudeState {
  Vec4 q;           // unit quaternion [w, x, y, z], body -> world
  Mat3 R;           // rotation matrix of q
  Vec3 omega;       // angular velocity, world frame
  Vec3 omega_dot;   // angular acceleration, world frame
  Vec3 omega_ddot;  // angular jerk, world frame: written at the third order only
};

// dL/dR, dL/domega, dL/domega_dot (and dL/domega_ddot at the third order): what the core hands
// back to a map's backward().
struct AttitudeAdjoint {
  Mat3 R = Mat3::Zero();
  Vec3 omega = Vec3::Zero(), omega_dot = Vec3::Zero(), omega_ddot = Vec3::Zero();
};

// Scratch that a map fills in forward() and reads back in backward() at the same sample, so
// that the reverse pass does not recompute the forward one. Opaque to the core: a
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

  // The two passes through R(sigma), at `order` (never above highest_order()):
  //   forward:  the jet -> q, R, omega, omega_dot (and omega_ddot at the third order). With a
  //             cache, it also leaves there what backward() needs at the same jet and order.
  //   backward: the vector-Jacobian product of forward at the jet. Given the adjoint, it ADDS
  //             dL/dsigma, dL/dsigma', dL/dsigma'' (and dL/dsigma''' at the third order) to
  //             out.s, out.ds, out.dds (out.ddds). With the cache forward() filled at the same
  //             jet and order it reads that; with nullptr it recomputes what it needs.
  // The core calls backward only at samples where a term is active, and reuses one cache per
  // thread: a map keeps nothing between calls but what it puts in the cache.
  virtual void forward(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
                       AttitudeCache* cache) const = 0;
  virtual void backward(const SigmaJet& jet, AttitudeOrder order, const AttitudeAdjoint& adjoint,
                        const AttitudeCache* cache, SigmaJet& out) const = 0;

  // The highest order the map gives. A problem with a term that reads the angular jerk
  // (kNeedAngularJerk) is refused, by name, for a map whose highest order is the second.
  virtual AttitudeOrder highest_order() const { return AttitudeOrder::second; }
  bool has_angular_jerk() const { return highest_order() == AttitudeOrder::third; }

  // An upper bound on |omega| from (sigma, sigma') alone, cheaper than forward(): the core
  // skips the attitude at samples where it shows every attitude-reading term inactive
  // (Penalty::inactive_for_any_attitude). Infinity (the default) means no bound is known.
  virtual double angular_speed_bound(const Vec3& /*s*/, const Vec3& /*ds*/) const {
    return std::numeric_limits<double>::infinity();
  }

  // An upper bound on |omega| over an interval where |sigma - s_centre| <= s_radius and
  // |sigma'_i| <= rate_max[i] for each component i: for the certificate between samples
  // (problem/certificate.hpp), which finds these from the polynomial pieces. It must hold for
  // every such (sigma, sigma'), so that a certified interval is sound. Infinity (the default)
  // means none is known, and the certificate then leaves the attitude's terms and the body's
  // rotation unbounded (not certified).
  virtual double angular_speed_bound_over(const Vec3& /*s_centre*/, double /*s_radius*/,
                                          const Vec3& /*rate_max*/) const {
    return std::numeric_limits<double>::infinity();
  }

  // omega = J(sigma) sigma' for every map; these bound J for the certificate's tighter bound
  // of |omega| about an interval's centre (problem/piece_bounds.hpp):
  //   |omega| <= |omega(s_c, ds_c)| + G |sigma' - ds_c| + L |sigma - s_c| |sigma'|,
  // with G >= ||J(sigma)|| and L >= the Lipschitz constant of J in sigma, for every sigma.
  // Infinity (the default): not known, and only angular_speed_bound_over is used.
  virtual double jacobian_norm_bound() const { return std::numeric_limits<double>::infinity(); }
  virtual double jacobian_lipschitz() const { return std::numeric_limits<double>::infinity(); }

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
