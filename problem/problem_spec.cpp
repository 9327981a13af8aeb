#include "problem/problem_spec.hpp"

namespace omnitraj {

std::vector<TermSpec> default_penalties() {
  auto term = [](const char* type, double weight, double max) {
    TermSpec t;
    t.type = type;
    t.weight = weight;
    t.params = nlohmann::json{{"type", type}, {"weight", weight}};
    if (max > 0.0) t.params["max"] = max;
    t.field = "penalties (default)";
    return t;
  };
  // The paper's settings (Sec. IV-A): v 0.8 m/s, a 5 m/s^2, omega 0.8 rad/s.
  return {term("velocity", 1e4, 0.8), term("acceleration", 1e4, 5.0),
          term("angular_velocity", 1e4, 0.8), term("corridor", 9e4, 0.0)};
}

}  // namespace omnitraj
