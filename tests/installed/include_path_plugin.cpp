// A plugin that includes the plugin API by its earlier path, core/plugin_api.hpp: it must still
// build against the installed package and load, and its build must show the deprecation
// warning (tools/ci-plugins.sh looks for it).
#include <memory>

#include "core/plugin_api.hpp"

namespace {

// p_z >= 0: the least a term can be.
class AboveGround final : public omnitraj::Penalty {
 public:
  unsigned needs() const override { return 0; }
  double evaluate(const omnitraj::SampleState& s, double scale,
                  omnitraj::StateGradient& grad) const override {
    const double g = -s.p.z();
    if (g <= 0.0) return 0.0;
    grad.p.z() -= scale * 3.0 * g * g;  // d(g^3)/dp_z
    return g * g * g;
  }
  double violation(const omnitraj::SampleState& s) const override { return -s.p.z(); }
  std::string unit() const override { return "m"; }
};

}  // namespace

OMNITRAJ_PLUGIN("old_include", host) {
  host.add_penalty(
      "old_include_above_ground",
      [](const omnitraj::Params& p, const omnitraj::PenaltyContext&) {
        p.allow_only({});
        return std::unique_ptr<omnitraj::Penalty>(new AboveGround());
      },
      "p_z >= 0 (m), from a plugin that includes core/plugin_api.hpp");
}
