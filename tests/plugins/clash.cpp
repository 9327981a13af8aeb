// Test plugin whose second name clashes with a built-in ("velocity"): the loader must refuse
// it as a whole, so "clash_first" must not be registered either.
#include <memory>

#include "plugins/plugin_api.hpp"

namespace {

class Nothing final : public omnitraj::Penalty {
 public:
  unsigned needs() const override { return 0; }
  double evaluate(const omnitraj::SampleState&, double, omnitraj::StateGradient&) const override {
    return 0.0;
  }
  double violation(const omnitraj::SampleState&) const override { return 0.0; }
  std::string unit() const override { return "-"; }
};

}  // namespace

OMNITRAJ_PLUGIN("clash", host) {
  auto make = [](const omnitraj::Params&,
                 const omnitraj::PenaltyContext&) -> std::unique_ptr<omnitraj::Penalty> {
    return std::make_unique<Nothing>();
  };
  host.add_penalty("clash_first", make, "a fresh name");
  host.add_penalty("velocity", make, "a name that is taken");
}
