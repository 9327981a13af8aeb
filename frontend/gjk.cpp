#include "frontend/gjk.hpp"

#include <Eigen/Dense>

namespace omnitraj::gjk_detail {
namespace {

// The affine projection of the origin onto the face y0 .. y_{K}: minimise |y0 + E mu| through
// (E^T E) mu = -E^T y0, lambda = (1 - sum mu, mu). Sizes fixed at compile time (the check
// calls this for every sample and obstacle). False for a degenerate face.
template <int K>
bool project_face(const Vec3* const* y, Eigen::Vector4d& lambda, Vec3& x) {
  Eigen::Matrix<double, 3, K> E;
  for (int k = 0; k < K; ++k) E.col(k) = *y[k + 1] - *y[0];
  const Eigen::Matrix<double, K, K> G = E.transpose() * E;
  double gscale = 1.0;
  for (int k = 0; k < K; ++k) gscale *= std::max(G(k, k), 1e-300);
  if (!(std::abs(G.determinant()) > 1e-12 * gscale)) return false;
  const Eigen::Matrix<double, K, 1> mu = G.partialPivLu().solve(-E.transpose() * *y[0]);
  lambda[0] = 1.0 - mu.sum();
  for (int k = 0; k < K; ++k) lambda[k + 1] = mu[k];
  x = *y[0] + E * mu;
  return true;
}

}  // namespace

// Every non-empty subset of the simplex is a face; the nearest point of the simplex is the
// affine projection of the origin onto the face whose barycentric weights are all positive,
// of least norm. At most 15 faces with at most 3x3 solves: simple and robust.
Vec3 reduce_simplex(Vec3* points, int& n, bool& inside) {
  inside = false;
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_point = points[0];
  int best_mask = 1;
  for (int mask = 1; mask < (1 << n); ++mask) {
    const Vec3* y[4] = {nullptr, nullptr, nullptr, nullptr};
    int m = 0;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) y[m++] = &points[i];
    Eigen::Vector4d lambda = Eigen::Vector4d::Zero();
    Vec3 x = *y[0];
    bool face = true;
    switch (m) {
      case 1: lambda[0] = 1.0; break;
      case 2: face = project_face<1>(y, lambda, x); break;
      case 3: face = project_face<2>(y, lambda, x); break;
      default: face = project_face<3>(y, lambda, x); break;
    }
    if (!face) continue;  // degenerate face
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
