// Built-in problems: the demo, the scenario tests and the benches use the same ones.
#pragma once

#include <string>
#include <vector>

#include "problem/problem_spec.hpp"

namespace omnitraj {

// The paper's vehicle: a 1.0 x 1.0 x 0.35 m cuboid (8 vertices), 2 kg.
Vehicle paper_vehicle();

// A wall at x in [4, 5] with a vertical slot 0.6 m wide and 2 m tall: the level body (1 m wide)
// cannot pass, rolled by 90 degrees (0.35 m thick) it can.
ProblemSpec slot_problem();
// The same slot turned 45 degrees about the flight direction.
ProblemSpec tilted_slot_problem();
// One box of free space, a turn of 90 degrees in yaw on the way.
ProblemSpec open_space_problem();
// Open space with the goal pitched by 90 degrees: Euler ZYX angles meet gimbal lock there.
ProblemSpec pitch_up_problem();

// name -> problem, for the command line ("slot", "tilted_slot", "open_space", "pitch_up").
std::vector<std::string> scenario_names();
ProblemSpec scenario(const std::string& name);  // throws std::invalid_argument

// {p : A p <= b} of an axis-aligned box.
PolytopeSpec box(const Vec3& lo, const Vec3& hi);

}  // namespace omnitraj
