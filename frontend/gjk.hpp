// Distance between two convex sets given by their support functions (Gilbert-Johnson-Keerthi
// on the Minkowski difference A - B). Returns a lower and an upper bound: the upper bound is
// the length of the nearest point of the current simplex, the lower bound v . w / |v| from the
// last support point, which holds whatever the convergence. Curved sets converge linearly, so
// the loop stops when the bounds agree to `tolerance` (absolute, m) or after `max_iterations`.
#pragma once

#include <limits>

#include "core/types.hpp"

namespace omnitraj {

struct GjkResult {
  double lower = 0.0;       // distance >= lower (0 when the sets may touch)
  double upper = 0.0;       // distance <= upper
  bool intersecting = false;
  int iterations = 0;
  Vec3 nearest = Vec3::Zero();  // the last nearest point of A - B to the origin (a - b)
};

namespace gjk_detail {
// Nearest point to the origin of the simplex points[0..n) (n <= 4); keeps in `points` only the
// vertices of the face that holds it and returns it. Sets `inside` when the origin lies in the
// tetrahedron.
Vec3 reduce_simplex(Vec3* points, int& n, bool& inside);
}  // namespace gjk_detail

// support_a(d), support_b(d): a point of the set maximising d . x. A caller that needs the
// distance only below `stop_above` (a nearest-obstacle search) can stop the loop once the lower
// bound, which only rises, reaches it: the result then says only that the distance is at least
// that much.
template <class SupportA, class SupportB>
GjkResult gjk_distance(const SupportA& support_a, const SupportB& support_b,
                       double tolerance = 1e-9, int max_iterations = 100,
                       double stop_above = std::numeric_limits<double>::infinity()) {
  GjkResult r;
  Vec3 simplex[4];
  int n = 1;
  const Vec3 d0 = Vec3::UnitX();
  simplex[0] = support_a(d0) - support_b(-d0);
  Vec3 v = simplex[0];
  double lower = 0.0;
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    const double vn = v.norm();
    if (vn <= 1e-14) {
      r.intersecting = true;
      break;
    }
    const Vec3 w = support_a(-v) - support_b(v);
    lower = std::max(lower, v.dot(w) / vn);
    if (vn - lower <= tolerance || lower >= stop_above) break;
    bool repeated = false;
    for (int i = 0; i < n; ++i) repeated = repeated || (simplex[i] - w).squaredNorm() < 1e-28;
    if (repeated) break;
    simplex[n++] = w;
    bool inside = false;
    const Vec3 next = gjk_detail::reduce_simplex(simplex, n, inside);
    if (inside) {
      r.intersecting = true;
      v = Vec3::Zero();
      break;
    }
    if (next.squaredNorm() >= v.squaredNorm()) break;  // no progress: rounding
    v = next;
  }
  r.nearest = v;
  r.upper = r.intersecting ? 0.0 : v.norm();
  r.lower = r.intersecting ? 0.0 : std::min(std::max(0.0, lower), r.upper);
  return r;
}

}  // namespace omnitraj
