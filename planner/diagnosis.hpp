// Why a plan is not usable, in words: the binding term (the one furthest beyond its
// tolerance), where (time, piece, polytope, position; for the corridor also the vertex and the
// face) and, when the geometry alone decides it, that the body cannot fit a polytope or an
// overlap in any attitude. Built from PlanResult::check, so it costs a few samples only.
#pragma once

#include <string>
#include <vector>

#include "planner/planner.hpp"

namespace omnitraj {

struct Diagnosis {
  std::string binding_term;          // type of the binding term ("" when none exceeds)
  std::string summary;               // one sentence; empty when the result is usable
  std::vector<std::string> details;  // facts that explain it (geometry, solver stop)
};

Diagnosis diagnose(const PlanResult& result, const ProblemModel& model);

// The smallest width of the convex hull of `shape` over all directions, and that direction.
// Exact: the minimum is attained across a face normal or across the cross product of two
// edges, and each such direction is the cross product of two vertex differences, so it
// tries all of them (O(n^5)). Shapes of more than kMaxExactWidthVertices vertices return 0
// (unknown), so that no claim is made from them.
inline constexpr int kMaxExactWidthVertices = 40;
double minimum_width(const std::vector<Vec3>& shape, Vec3* direction);

// Facts of the corridor that make the problem infeasible for this method whatever the
// solver does: a polytope, or the overlap of two consecutive ones, narrower across one of
// its faces than the body is in every direction (so no attitude fits), measured on the
// polytopes as given (with the check's tolerance) and, separately, after the safety margin.
std::vector<std::string> geometric_infeasibility(const ProblemModel& model);

}  // namespace omnitraj
