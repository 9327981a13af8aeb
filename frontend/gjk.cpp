#include "frontend/gjk.hpp"

#include <Eigen/Dense>

namespace omnitraj::gjk_detail {

// Every non-empty subset of the simplex is a face; the nearest point of the simplex is the
// affine projection of the origin onto the face whose barycentric weights are all positive,
// of least norm. At most 15 faces with at most 3x3 solves: simple and robust.
Vec3 reduce_simplex(Vec3* points, int& n, bool& inside) {
  inside = false;
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_point = points[0];
  int best_mask = 1;
  for (int mask = 1; mask < (1 << n); ++mask) {
    int idx[4] = {0, 0, 0, 0}, m = 0;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) idx[m++] = i;
    const Vec3& y0 = points[idx[0]];
    Eigen::Vector4d lambda = Eigen::Vector4d::Zero();
    Vec3 x = y0;
    if (m == 1) {
      lambda[0] = 1.0;
    } else {
      // Minimise |y0 + E mu|: (E^T E) mu = -E^T y0; lambda = (1 - sum mu, mu).
      Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3> E(3, m - 1);
      for (int k = 1; k < m; ++k) E.col(k - 1) = points[idx[k]] - y0;
      using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;  // no heap
      const Small G = E.transpose() * E;
      const double det = G.determinant();
      double gscale = 1.0;
      for (int k = 0; k < m - 1; ++k) gscale *= std::max(G(k, k), 1e-300);
      if (!(std::abs(det) > 1e-12 * gscale)) continue;  // degenerate face
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> mu =
          G.partialPivLu().solve(-E.transpose() * y0);
      lambda[0] = 1.0 - mu.sum();
      for (int k = 1; k < m; ++k) lambda[k] = mu[k - 1];
      x = y0 + E * mu;
    }
    bool positive = true;
    for (int k = 0; k < m; ++k) positive = positive && lambda[k] > 0.0;
    if (!positive) continue;
    if (m == 4) {  // the origin is inside the tetrahedron
      inside = true;
      return Vec3::Zero();
    }
    const double norm2 = x.squaredNorm();
    if (norm2 < best) best = norm2, best_point = x, best_mask = mask;
  }
  int m = 0;
  Vec3 kept[4];
  for (int i = 0; i < n; ++i)
    if (best_mask & (1 << i)) kept[m++] = points[i];
  for (int i = 0; i < m; ++i) points[i] = kept[i];
  n = m;
  return best_point;
}

}  // namespace omnitraj::gjk_detail
