// One plugin built twice (CMakeLists.txt): as old_include it includes the plugin API by its
// earlier path, core/plugin_api.hpp, and must still build against the installed package, load,
// and show the deprecation warning; as new_include it includes plugins/plugin_api.hpp and must
// build without it (tools/ci-plugins.sh reads both builds). PLUGIN_NAME names the build.
#include <memory>

#if defined(OMNITRAJ_TEST_OLD_INCLUDE)
#include "core/plugin_api.hpp"
#else
#include "plugins/plugin_api.hpp"
#endif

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

OMNITRAJ_PLUGIN(PLUGIN_NAME, host) {
  host.add_penalty(
      PLUGIN_NAME "_above_ground",
      [](const omnitraj::Params& p, const omnitraj::PenaltyContext&) {
        p.allow_only({});
        return std::unique_ptr<omnitraj::Penalty>(new AboveGround());
      },
      "p_z >= 0 (m), from the plugin " PLUGIN_NAME);
}
