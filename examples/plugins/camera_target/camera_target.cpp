// Plugin "camera_target": keep a body-fixed camera pointed at a target point while flying,
// which an omnidirectional vehicle can do independently of where it goes, e.g.
//   {"type": "camera_target", "weight": 1e4, "target": [4, 3, 1], "max_angle": 0.2}
// The camera looks along "camera_axis" in the body frame (default +x). The angle between the
// camera axis c_w = R c and the line of sight u = (target - p) / |target - p| must stay below
// max_angle:
//   g = (cos(max_angle) - c_w . u) / sin(max_angle) <= 0
// (about the excess angle in rad near the limit). Penalty f = max(g, 0)^3.
#include <cmath>
#include <memory>

#include "plugins/plugin_api.hpp"

namespace {

using omnitraj::Mat3;
using omnitraj::Vec3;

class CameraTarget final : public omnitraj::Penalty {
 public:
  CameraTarget(const Vec3& target, const Vec3& axis, double max_angle)
      : target_(target),
        axis_(axis.normalized()),
        max_angle_(max_angle),
        cos_(std::cos(max_angle)),
        inv_sin_(1.0 / std::sin(max_angle)) {}

  unsigned needs() const override { return omnitraj::kNeedAttitude; }  // reads R

  double evaluate(const omnitraj::SampleState& s, double scale,
                  omnitraj::StateGradient& grad) const override {
    const Vec3 d = target_ - s.p;
    const double n = d.norm();
    if (n < 1e-9) return 0.0;  // at the target the direction is undefined
    const Vec3 u = d / n, c = s.R * axis_;
    const double g = (cos_ - c.dot(u)) * inv_sin_;
    if (g <= 0.0) return 0.0;
    const double w = scale * 3.0 * g * g * inv_sin_;  // scale * df/dg / sin
    // d(c . u)/dR = u axis^T (R as a free matrix); d(c . u)/dp = -(c - (c . u) u) / |d|.
    grad.R.noalias() -= w * u * axis_.transpose();
    grad.p += (w / n) * (c - c.dot(u) * u);
    return g * g * g;
  }

  double violation(const omnitraj::SampleState& s) const override {
    const Vec3 d = target_ - s.p;
    if (d.norm() < 1e-9) return -max_angle_;
    const Vec3 c = s.R * axis_;
    return std::atan2(c.cross(d).norm(), c.dot(d)) - max_angle_;
  }
  std::string unit() const override { return "rad"; }
  double limit() const override { return max_angle_; }

 private:
  Vec3 target_, axis_;
  double max_angle_, cos_, inv_sin_;
};

}  // namespace

OMNITRAJ_PLUGIN("camera_target", host) {
  host.add_penalty(
      "camera_target",
      [](const omnitraj::Params& p,
         const omnitraj::PenaltyContext&) -> std::unique_ptr<omnitraj::Penalty> {
        p.allow_only({"target", "camera_axis", "max_angle"});
        if (!p.has("target")) p.fail("target", "is required ([x, y, z], m)");
        const Vec3 target = p.vec3("target", Vec3::Zero());
        const Vec3 axis = p.vec3("camera_axis", Vec3::UnitX());
        if (!(axis.norm() > 0.0)) p.fail("camera_axis", "must not be the zero vector");
        const double max_angle = p.number("max_angle", 0.2);
        if (!(max_angle > 0.0 && max_angle < 3.14159))
          p.fail("max_angle", "must be an angle in (0, pi) rad");
        return std::make_unique<CameraTarget>(target, axis, max_angle);
      },
      "body-fixed camera_axis (default [1, 0, 0]) within max_angle (rad, default 0.2) of "
      "the line of sight to target [x, y, z]");
}
