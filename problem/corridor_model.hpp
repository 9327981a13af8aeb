// The corridor as the optimiser uses it: every polytope normalised and checked, its shrunk
// copy (the safety margin), and the overlaps of consecutive polytopes where the joint
// waypoints live. Building it validates the corridor; problems raise InputError naming the
// polytope.
#pragma once

#include <vector>

#include "math/polytope.hpp"
#include "problem/problem_spec.hpp"

namespace omnitraj {

struct CorridorModel {
  std::vector<ConvexPolytope> given;     // as in the file, unit normals
  std::vector<ConvexPolytope> shrunk;    // given, moved inward by `margin`
  std::vector<ConvexPolytope> overlaps;  // shrunk[i] intersected with shrunk[i+1]
  double margin = 0.0;
};

CorridorModel build_corridor(const ProblemSpec& spec);

// Throws InputError unless the body at `state` lies inside `polytope` (field names `which`).
void check_body_inside(const ProblemSpec& spec, const ConvexPolytope& polytope, int index,
                       const BoundaryState& state, const char* which);

}  // namespace omnitraj
