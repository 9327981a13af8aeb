// Plugin "clearance": keep the vehicle's centre at least `radius` metres from a point of
// interest (a person, a fragile structure, a sensor that must not be overflown), e.g.
//   {"type": "clearance", "weight": 1e5, "point": [4, 0.5, 1.5], "radius": 1.2}
// The radius should include the vehicle's own size (its largest vertex distance).
//
// With d = p - point, the constraint is g = (radius^2 - |d|^2) / (2 radius) <= 0; g is smooth
// everywhere (unlike radius - |d|) and close to the clearance deficit in metres near the
// boundary. Penalty f = max(g, 0)^3, so df/dp = 3 g^2 dg/dp with dg/dp = -d / radius.
#include <memory>

#include "plugins/plugin_api.hpp"

namespace {

using omnitraj::Vec3;

class Clearance final : public omnitraj::Penalty {
 public:
  Clearance(const Vec3& point, double radius) : point_(point), radius_(radius) {}

  unsigned needs() const override { return 0; }  // reads p only (p, v, a are always there)

  double evaluate(const omnitraj::SampleState& s, double scale,
                  omnitraj::StateGradient& grad) const override {
    const Vec3 d = s.p - point_;
    const double g = (radius_ * radius_ - d.squaredNorm()) / (2.0 * radius_);
    if (g <= 0.0) return 0.0;  // far enough: zero value, zero gradient
    grad.p -= (scale * 3.0 * g * g / radius_) * d;  // ADD scale * df/dp
    return g * g * g;
  }

  // Metres by which the centre is inside the ball (<= 0 when clear).
  double violation(const omnitraj::SampleState& s) const override {
    return radius_ - (s.p - point_).norm();
  }
  std::string unit() const override { return "m"; }
  double limit() const override { return radius_; }  // tolerances are a fraction of it

  // The hard-constrained form: one residual per sample, g itself.
  int residual_count(int) const override { return 1; }
  void residuals(const omnitraj::SampleState& s, double* r,
                 omnitraj::StateGradient* rows) const override {
    const Vec3 d = s.p - point_;
    r[0] = (radius_ * radius_ - d.squaredNorm()) / (2.0 * radius_);
    if (rows) rows[0].p -= d / radius_;
  }

 private:
  Vec3 point_;
  double radius_;
};

}  // namespace

OMNITRAJ_PLUGIN("clearance", host) {
  host.add_penalty(
      "clearance",
      [](const omnitraj::Params& p,
         const omnitraj::PenaltyContext&) -> std::unique_ptr<omnitraj::Penalty> {
        p.allow_only({"point", "radius"});  // a typo in a key is an error, not a default
        if (!p.has("point")) p.fail("point", "is required ([x, y, z], m)");
        const Vec3 point = p.vec3("point", Vec3::Zero());
        const double radius = p.required_number("radius");
        if (!(radius > 0.0)) p.fail("radius", "must be > 0");
        return std::make_unique<Clearance>(point, radius);
      },
      "vehicle centre at least radius (m) from point [x, y, z]");
}
