#include <memory>

#include "penalties/corridor.hpp"
#include "penalties/norm_limit.hpp"
#include "penalties/penalty.hpp"

namespace omnitraj {

PenaltyFactory& penalties() {
  static PenaltyFactory registry("penalty");
  return registry;
}

void register_builtin_penalties(PenaltyFactory& registry) {
  auto norm_limit = [&registry](const char* name, StateVector which, double fallback,
                                const char* what) {
    registry.add(
        name,
        [which, fallback](const Params& p, const PenaltyContext&) -> std::unique_ptr<Penalty> {
          p.allow_only({"max"});
          return std::make_unique<NormLimit>(which, p.positive("max", fallback));
        },
        what);
  };
  norm_limit("velocity", StateVector::velocity, 0.8,
             "speed |v| <= max (m/s, default 0.8), cubic penalty on |v|^2 - max^2");
  norm_limit("acceleration", StateVector::acceleration, 5.0,
             "acceleration |a| <= max (m/s^2, default 5.0), cubic penalty on |a|^2 - max^2");
  norm_limit("angular_velocity", StateVector::angular_velocity, 0.8,
             "angular speed |omega| <= max (rad/s, default 0.8), cubic penalty");
  registry.add(
      "corridor",
      [](const Params& p, const PenaltyContext& ctx) -> std::unique_ptr<Penalty> {
        p.allow_only({});
        return std::make_unique<CorridorPenalty>(ctx);
      },
      "whole body inside the corridor: every shape vertex inside the piece's polytope, "
      "shrunk by settings.safety_margin");
}

}  // namespace omnitraj
