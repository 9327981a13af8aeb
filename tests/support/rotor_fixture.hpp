// The vehicle the rotor-term tests share: the default 2 kg vehicle with a preset's rotors
// ("" = none) in a 2 x 2 x 2 m box, making terms by name as the registry does.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "penalties/body_wrench.hpp"
#include "penalties/penalty.hpp"
#include "plugins/builtins.hpp"
#include "problem/scenarios.hpp"
#include "state/actuators.hpp"

namespace omnitraj::testing {

// `skew` makes the inertia non-diagonal, so that a transposed J in a torque's VJP would show.
struct RotorFixture {
  explicit RotorFixture(const std::string& preset, bool skew = false) {
    register_builtins();
    vehicle = paper_vehicle();
    if (skew) vehicle.inertia << 0.06, 0.004, -0.002, 0.004, 0.07, 0.003, -0.002, 0.003, 0.1;
    if (!preset.empty()) vehicle.actuators = actuator_preset(preset);
    const PolytopeSpec b = box(Vec3(-1, -1, 0), Vec3(1, 1, 2));
    given = {*make_polytope(b.A, b.b).polytope};
    shrunk = {*shrink(given[0], 0.03).polytope};
  }
  // Refusals are InputErrors naming test.json, penalties[0].
  std::unique_ptr<Penalty> make(const std::string& type, nlohmann::json params) const {
    params["type"] = type;
    const PenaltyContext ctx{vehicle, 9.81, given, shrunk, 0.03};
    return penalties().create(type, Params(params, "test.json", "penalties[0]"), ctx);
  }
  RigidBody body() const { return RigidBody{vehicle.mass, vehicle.inertia, 9.81}; }
  // The allocation's own thrusts and tilts at s.
  RotorCommands allocate(const SampleState& s) const {
    return Allocation(vehicle.actuators).allocate(body_force(body(), s), body_torque(body(), s));
  }
  Vehicle vehicle;
  std::vector<ConvexPolytope> given, shrunk;
};

}  // namespace omnitraj::testing
