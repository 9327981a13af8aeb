#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "penalties/body_axis_limit.hpp"
#include "penalties/body_wrench.hpp"
#include "penalties/corridor.hpp"
#include "penalties/force_cone.hpp"
#include "penalties/norm_limit.hpp"
#include "penalties/penalty.hpp"
#include "penalties/rotor_limits.hpp"
#include "penalties/tilt_limit.hpp"
#include "penalties/tilt_rate.hpp"

namespace omnitraj {
namespace {

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A number or [x, y, z] (a number is the same bound on every axis).
Vec3 per_axis(const Params& p, const std::string& key) {
  if (p.has(key) && p.json().at(key).is_number()) {
    const double v = p.required_number(key);
    return Vec3::Constant(v);
  }
  if (p.has(key) && !p.json().at(key).is_array())
    p.fail(key, "must be a number or an array of 3 numbers");
  return p.vec3(key, Vec3::Zero());
}

// "max" (required) and "min" (default -max) of a per-axis box; min < max on every axis.
void axis_box(const Params& p, Vec3& lower, Vec3& upper) {
  if (!p.has("max")) p.fail("max", "is required (a number or [x, y, z])");
  upper = per_axis(p, "max");
  if (p.has("min")) {
    lower = per_axis(p, "min");
  } else {
    for (int i = 0; i < 3; ++i)
      if (!(upper[i] > 0.0))
        p.fail("max", "must be > 0 on every axis when there is no \"min\" (got " +
                          number_text(upper[i]) + ")");
    lower = -upper;
  }
  for (int i = 0; i < 3; ++i)
    if (!(lower[i] < upper[i]))
      p.fail("min", "must be below max on every axis (axis " + std::to_string(i) + ": min " +
                        number_text(lower[i]) + ", max " + number_text(upper[i]) + ")");
}

constexpr double kPi = 3.14159265358979323846;

// A required angle in (0, pi) rad.
double angle(const Params& p, const std::string& key) {
  const double a = p.required_number(key);
  if (!(a > 0.0 && a < kPi))
    p.fail(key, "must be an angle in (0, pi) rad (got " + number_text(a) + ")");
  return a;
}

double required_positive(const Params& p, const std::string& key) {
  const double v = p.required_number(key);
  if (!(v > 0.0)) p.fail(key, "must be > 0 (got " + number_text(v) + ")");
  return v;
}

// A norm limit from its parameters: "max" (required when `fallback` is 0) and "normalised".
std::unique_ptr<Penalty> norm_limit_from(const Params& p, StateVector which, double fallback) {
  p.allow_only({"max", "normalised"});
  const double max = fallback > 0.0 ? p.positive("max", fallback) : required_positive(p, "max");
  return std::make_unique<NormLimit>(which, max, p.boolean("normalised", false));
}

// The OMAV's own limits, on the flatness maps Psi_x and Psi_u.
void register_omav_limits(PenaltyRegistry& registry) {
  registry.add(
      "jerk",
      [](const Params& p, const PenaltyContext&) -> std::unique_ptr<Penalty> {
        return norm_limit_from(p, StateVector::jerk, 0.0);
      },
      "jerk |j| <= max (m/s^3, required), cubic penalty on |j|^2 - max^2 (divided by "
      "max^2 with \"normalised\": true)");
  registry.add(
      "angular_acceleration",
      [](const Params& p, const PenaltyContext&) -> std::unique_ptr<Penalty> {
        return norm_limit_from(p, StateVector::angular_acceleration, 0.0);
      },
      "angular acceleration |omega_dot| <= max (rad/s^2, required), cubic penalty "
      "on |omega_dot|^2 - max^2 (divided by max^2 with \"normalised\": true)");
  registry.add(
      "body_force",
      [](const Params& p, const PenaltyContext& ctx) -> std::unique_ptr<Penalty> {
        p.allow_only({"max", "min"});
        Vec3 lower, upper;
        axis_box(p, lower, upper);
        return std::make_unique<BodyAxisLimit>(BodyVector::force, RigidBody::of(ctx), lower,
                                               upper);
      },
      "body-frame force m R^T (a - g) per axis: min <= f_i <= max (N; max a number or [x, y, "
      "z], required; min default -max)");
  registry.add(
      "body_torque",
      [](const Params& p, const PenaltyContext& ctx) -> std::unique_ptr<Penalty> {
        p.allow_only({"max", "min"});
        Vec3 lower, upper;
        axis_box(p, lower, upper);
        return std::make_unique<BodyAxisLimit>(BodyVector::torque, RigidBody::of(ctx), lower,
                                               upper);
      },
      "body-frame torque w_b x J w_b + J dw_b per axis: min <= tau_i <= max (N m; max a "
      "number or [x, y, z], required; min default -max)");
  registry.add(
      "body_force_cone",
      [](const Params& p, const PenaltyContext& ctx) -> std::unique_ptr<Penalty> {
        p.allow_only({"half_angle", "axis"});
        const Vec3 axis = p.vec3("axis", Vec3::UnitZ());
        if (!(axis.norm() > 0.0)) p.fail("axis", "must not be the zero vector");
        return std::make_unique<ForceCone>(RigidBody::of(ctx), angle(p, "half_angle"), axis);
      },
      "body force inside a cone of half_angle (rad, required) around the body axis (default "
      "[0, 0, 1]), as fixed tilted rotors allow");
  registry.add(
      "tilt",
      [](const Params& p, const PenaltyContext&) -> std::unique_ptr<Penalty> {
        p.allow_only({"max"});
        return std::make_unique<TiltLimit>(angle(p, "max"));
      },
      "angle between the body z axis and the vertical <= max (rad, required)");
}

// A rotor limit on the problem's own rotors, with any fault of them (or of the term on them)
// as the term's Params error.
std::unique_ptr<Penalty> rotor_limit_from(const Params& p, const char* term, RotorQuantity which,
                                          const PenaltyContext& ctx, const Actuators& rotors) {
  try {
    return std::make_unique<RotorLimit>(which, RigidBody::of(ctx), rotors);
  } catch (const std::invalid_argument& e) {
    p.fail("type", std::string(term) + ": vehicle.actuators." + e.what());
  }
}

// The terms on the rotors themselves, through the allocation of the body wrench
// (state/actuators.hpp); both refuse a vehicle without actuators.
void register_rotor_limits(PenaltyRegistry& registry) {
  auto need_actuators = [](const Params& p, const PenaltyContext& ctx, const char* term) {
    if (!ctx.vehicle.has_actuators())
      p.fail("type", std::string(term) +
                         " needs vehicle.actuators (a preset or rotors; docs/file-formats.md)");
  };
  registry.add(
      "rotor_thrust",
      [need_actuators](const Params& p, const PenaltyContext& ctx) -> std::unique_ptr<Penalty> {
        p.allow_only({});
        need_actuators(p, ctx, "rotor_thrust");
        return rotor_limit_from(p, "rotor_thrust", RotorQuantity::thrust, ctx,
                                ctx.vehicle.actuators);
      },
      "every rotor's thrust (minimum-norm allocation of the body wrench) within its "
      "[f_min, f_max] (N; needs vehicle.actuators)");
  registry.add(
      "tilt_angle",
      [need_actuators](const Params& p, const PenaltyContext& ctx) -> std::unique_ptr<Penalty> {
        p.allow_only({"min", "max"});
        need_actuators(p, ctx, "tilt_angle");
        Actuators rotors = ctx.vehicle.actuators;
        if (std::none_of(rotors.rotors.begin(), rotors.rotors.end(),
                         [](const Rotor& r) { return r.tilting; }))
          p.fail("type", "tilt_angle needs tilting rotors, but vehicle.actuators" +
                             (rotors.preset.empty() ? std::string()
                                                    : " (preset " + rotors.preset + ")") +
                             " has fixed-tilt rotors; rotor_thrust limits their thrusts");
        // "min" / "max" replace every rotor's own tilt_min / tilt_max.
        auto tilt_bound = [&p](const char* key) {
          const double a = p.required_number(key);
          if (!(a >= -kPi && a <= kPi))
            p.fail(key, "must be an angle in [-pi, pi] rad (got " + number_text(a) + ")");
          return a;
        };
        if (p.has("min")) {
          const double min = tilt_bound("min");
          for (Rotor& r : rotors.rotors) r.tilt_min = min;
        }
        if (p.has("max")) {
          const double max = tilt_bound("max");
          for (Rotor& r : rotors.rotors) r.tilt_max = max;
        }
        if (p.has("min") || p.has("max"))
          for (std::size_t i = 0; i < rotors.rotors.size(); ++i) {
            const Rotor& r = rotors.rotors[i];
            if (!(r.tilt_min < r.tilt_max))
              p.fail(p.has("min") ? "min" : "max",
                     "leaves no tilt range on rotor " + std::to_string(i) + ": min " +
                         number_text(r.tilt_min) + " is not below max " +
                         number_text(r.tilt_max) +
                         " rad (a bound not given is the rotor's own)");
          }
        return rotor_limit_from(p, "tilt_angle", RotorQuantity::tilt, ctx, rotors);
      },
      "every rotor's tilt angle (minimum-norm allocation of the body wrench) within "
      "[min, max] (rad, in [-pi, pi]; default each rotor's [tilt_min, tilt_max]; tilt-rotors "
      "only)");
  registry.add(
      "tilt_rate",
      [need_actuators](const Params& p, const PenaltyContext& ctx) -> std::unique_ptr<Penalty> {
        p.allow_only({"max"});
        need_actuators(p, ctx, "tilt_rate");
        const Actuators& rotors = ctx.vehicle.actuators;
        if (std::none_of(rotors.rotors.begin(), rotors.rotors.end(),
                         [](const Rotor& r) { return r.tilting; }))
          p.fail("type", "tilt_rate needs tilting rotors, but vehicle.actuators" +
                             (rotors.preset.empty() ? std::string()
                                                    : " (preset " + rotors.preset + ")") +
                             " has fixed-tilt rotors");
        double max = rotors.tilt_rate_limit;
        if (p.has("max")) {
          max = p.required_number("max");
          if (!(max > 0.0) || !std::isfinite(max))
            p.fail("max", "must be a positive number of rad/s (got " + number_text(max) + ")");
        } else if (!(max > 0.0)) {
          p.fail("type",
                 "tilt_rate needs a limit: vehicle.actuators.tilt_rate_limit is 0 (none); set "
                 "it, or give the term a 'max' (rad/s)");
        }
        try {
          return std::make_unique<TiltRateLimit>(RigidBody::of(ctx), rotors, max);
        } catch (const std::invalid_argument& e) {
          p.fail("type", std::string("tilt_rate: vehicle.actuators.") + e.what());
        }
      },
      "every rotor's tilt rate (of the minimum-norm allocation; it reads the angular jerk) "
      "within [-max, max] (rad/s; default vehicle.actuators.tilt_rate_limit; tilt-rotors only)");
}

}  // namespace

PenaltyRegistry& penalties() {
  // Filled with the built-ins on first use, so no caller can meet an empty registry.
  static PenaltyRegistry registry("penalty");
  static const bool filled = (register_builtin_penalties(registry), true);
  (void)filled;
  return registry;
}

void register_builtin_penalties(PenaltyRegistry& registry) {
  auto norm_limit = [&registry](const char* name, StateVector which, double fallback,
                                const char* what) {
    registry.add(
        name,
        [which, fallback](const Params& p, const PenaltyContext&) -> std::unique_ptr<Penalty> {
          return norm_limit_from(p, which, fallback);
        },
        what);
  };
  norm_limit("velocity", StateVector::velocity, 0.8,
             "speed |v| <= max (m/s, default 0.8), cubic penalty on |v|^2 - max^2 "
             "(divided by max^2 with \"normalised\": true)");
  norm_limit("acceleration", StateVector::acceleration, 5.0,
             "acceleration |a| <= max (m/s^2, default 5.0), cubic penalty on |a|^2 - max^2 "
             "(divided by max^2 with \"normalised\": true)");
  norm_limit("angular_velocity", StateVector::angular_velocity, 0.8,
             "angular speed |omega| <= max (rad/s, default 0.8), cubic penalty on "
             "|omega|^2 - max^2 (divided by max^2 with \"normalised\": true)");
  registry.add(
      "corridor",
      [](const Params& p, const PenaltyContext& ctx) -> std::unique_ptr<Penalty> {
        p.allow_only({});
        return std::make_unique<CorridorPenalty>(ctx);
      },
      "whole body inside the corridor: every shape vertex inside the piece's polytope, "
      "shrunk by settings.safety_margin");
  register_omav_limits(registry);
  register_rotor_limits(registry);
}

}  // namespace omnitraj
