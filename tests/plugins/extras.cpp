// Test plugin: one of each thing a plugin may register, for tests/plugin_test.cpp and
// tests/check_test.cpp:
//  - "bad_clearance": the clearance term with a DELIBERATELY WRONG gradient (the 1/radius of
//    dg/dp is missing), which `omnitraj check` must catch;
//  - "plugin_stereographic": an attitude map (the built-in one under another name);
//  - "plugin_lbfgs": a solver (the built-in one under another name).
#include <memory>

#include "plugins/plugin_api.hpp"

namespace {

using omnitraj::Vec3;

class BadClearance final : public omnitraj::Penalty {
 public:
  BadClearance(const Vec3& point, double radius) : point_(point), radius_(radius) {}
  unsigned needs() const override { return 0; }
  double evaluate(const omnitraj::SampleState& s, double scale,
                  omnitraj::StateGradient& grad) const override {
    const Vec3 d = s.p - point_;
    const double g = (radius_ * radius_ - d.squaredNorm()) / (2.0 * radius_);
    if (g <= 0.0) return 0.0;
    grad.p -= (scale * 3.0 * g * g) * d;  // wrong: should be divided by radius_
    return g * g * g;
  }
  double violation(const omnitraj::SampleState& s) const override {
    return radius_ - (s.p - point_).norm();
  }
  std::string unit() const override { return "m"; }

 private:
  Vec3 point_;
  double radius_;
};

// The built-in map under another name: forwards everything.
class RenamedMap final : public omnitraj::AttitudeMap {
 public:
  RenamedMap() : inner_(omnitraj::attitude_maps().create("stereographic")) {}
  std::string name() const override { return "plugin_stereographic"; }
  std::string description() const override { return "stereographic, from a plugin"; }
  void forward(const omnitraj::SigmaJet& jet, omnitraj::AttitudeOrder order,
               omnitraj::AttitudeState& out, omnitraj::AttitudeCache* cache) const override {
    inner_->forward(jet, order, out, cache);
  }
  void backward(const omnitraj::SigmaJet& jet, omnitraj::AttitudeOrder order,
                const omnitraj::AttitudeAdjoint& adjoint, const omnitraj::AttitudeCache* cache,
                omnitraj::SigmaJet& out) const override {
    inner_->backward(jet, order, adjoint, cache, out);
  }
  Vec3 from_quaternion(const omnitraj::Vec4& q, const Vec3& near) const override {
    return inner_->from_quaternion(q, near);
  }

 private:
  std::unique_ptr<omnitraj::AttitudeMap> inner_;
};

class RenamedSolver final : public omnitraj::Solver {
 public:
  RenamedSolver() : inner_(omnitraj::solvers().create("lbfgs")) {}
  std::string name() const override { return "plugin_lbfgs"; }
  omnitraj::SolverSummary solve(omnitraj::Objective& f, omnitraj::VecX& x,
                                const omnitraj::SolverOptions& options) override {
    return inner_->solve(f, x, options);
  }

 private:
  std::unique_ptr<omnitraj::Solver> inner_;
};

}  // namespace

OMNITRAJ_PLUGIN("test_extras", host) {
  host.add_penalty(
      "bad_clearance",
      [](const omnitraj::Params& p,
         const omnitraj::PenaltyContext&) -> std::unique_ptr<omnitraj::Penalty> {
        p.allow_only({"point", "radius"});
        return std::make_unique<BadClearance>(p.vec3("point", Vec3::Zero()),
                                              p.positive("radius", 1.0));
      },
      "clearance with a deliberately wrong gradient (for tests)");
  host.add_attitude_map(
      "plugin_stereographic", [] { return std::make_unique<RenamedMap>(); },
      "the stereographic map, registered by a plugin (for tests)");
  host.add_solver(
      "plugin_lbfgs", [] { return std::make_unique<RenamedSolver>(); },
      "the built-in L-BFGS, registered by a plugin (for tests)");
}
