// How many pieces each polytope gets, where the joints start, and the boundary conditions in
// z = [p; sigma].
//
// Piece rule: the initial path runs start -> centre of overlap 0 -> ... -> goal, one segment per
// polytope; polytope k gets max(min_pieces_per_polytope, ceil(segment length / piece_length))
// pieces. Joints inside polytope k start evenly along its segment (free positions, nudged 1e-3
// of their clearance off it, or with inner_waypoints "hull" the hull map of k's vertices); the
// joint that ends it lies in its overlap with polytope k+1 (always that overlap's hull map).
// Attitudes start on the slerp from the start to the goal attitude (by path length), turned
// where the body would not fit at that joint (about one body axis, then two, in 15 degree steps
// up to 90, then by a finer search: initial_guess.cpp), each turned into sigma on the branch
// nearest the previous one; durations from the segment length at the speed limit and the
// rotation at the angular-speed limit.
#pragma once

#include "problem/problem_model.hpp"

namespace omnitraj {

// Fills model.layout, model.head and model.tail; returns the initial decision vector.
VecX build_layout_and_initial_guess(ProblemModel& model, double speed, double angular_speed);

}  // namespace omnitraj
