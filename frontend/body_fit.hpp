// Does the vehicle's body fit in a convex region, and where? Used to check, not assume, that
// consecutive corridor polytopes overlap by enough for the planner: at a joint between two
// pieces the whole body is inside both polytopes at once.
#pragma once

#include <optional>
#include <vector>

#include "math/polytope.hpp"

namespace omnitraj {

struct BodyFit {
  Vec3 position = Vec3::Zero();
  Vec4 attitude = Vec4(1, 0, 0, 0);  // [w, x, y, z]
  double slack = 0.0;                 // m left between the body and the region beyond margin
};

// Tries attitudes level, rolled by 90 degrees and pitched by 90 degrees, each at yaw
// 0, 15, ..., 165 degrees (in that order, first fit wins). For attitude R the body fits at p
// with `margin` to spare exactly when n_k . p <= d_k - margin - max_l n_k . (R v_l) for every
// plane k; the returned position is the centre of that set's vertices.
std::optional<BodyFit> fit_body(const ConvexPolytope& region, const std::vector<Vec3>& shape,
                                double margin);

// The body's worst vertex's signed distance to the region at (p, q): <= 0 inside.
double body_protrusion(const ConvexPolytope& region, const std::vector<Vec3>& shape,
                       const Vec3& p, const Vec4& q);

}  // namespace omnitraj
