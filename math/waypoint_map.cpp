// The duration map T(tau) and the convex-hull map q(xi), with their derivatives and inverses.
#include "math/waypoint_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/QR>
#include <fmt/format.h>

namespace omnitraj {

// T = 1 + tau + tau^2/2 above 0 and 1 / (1 - tau + tau^2/2) below: both branches have value 1,
// slope 1 and curvature 1 at 0, so T is C2, positive and strictly increasing on all of R.
namespace time_map {

double forward(double tau) {
  if (tau > 0.0) return 1.0 + tau * (1.0 + 0.5 * tau);
  return 1.0 / (1.0 - tau * (1.0 - 0.5 * tau));
}

double derivative(double tau) {
  if (tau > 0.0) return 1.0 + tau;
  const double den = 1.0 - tau * (1.0 - 0.5 * tau);
  return (1.0 - tau) / (den * den);
}

double inverse(double T) {
  if (!(T > 0.0) || !std::isfinite(T))
    throw std::domain_error(fmt::format("time_map::inverse: duration {} is not positive", T));
  // Roots of tau^2/2 + tau + 1 - T = 0 (T >= 1) and tau^2/2 - tau + 1 - 1/T = 0 (T < 1),
  // written without the cancellation of 1 - sqrt(.) near T = 1.
  if (T >= 1.0) return 2.0 * (T - 1.0) / (1.0 + std::sqrt(2.0 * T - 1.0));
  if (T < 0.5) return 1.0 - std::sqrt(2.0 / T - 1.0);  // no cancellation: sqrt(.) > sqrt(3)
  return 2.0 * (T - 1.0) / (T * (1.0 + std::sqrt(2.0 / T - 1.0)));
}

}  // namespace time_map

namespace {

// The point of conv{v_i} nearest to p, as convex weights: Wolfe's algorithm (P. Wolfe,
// "Finding the nearest point in a polytope", Math. Programming 11, 1976) on the points
// x_i = v_i - p. It keeps a "corral" of at most 4 affinely independent points whose
// affine-hull minimum-norm point has positive weights, and terminates finitely.
struct Nearest {
  VecX weights;    // convex weights over all vertices
  Vec3 offset;     // sum_i w_i v_i - p
};

Nearest nearest_in_hull(const std::vector<Vec3>& v, const Vec3& p) {
  const int n = static_cast<int>(v.size());
  // Stop when no point lies more than kGap * R beyond the plane through x normal to x: then
  // |x| exceeds the true distance by at most that much. (The rounding error of the test
  // itself is a few eps * |x| * R, so the threshold stays above it.)
  constexpr double kGap = 1e-13;
  constexpr double kZero = 1e-15;  // * R: |x| below this is the origin
  double R2 = 0.0;  // R = max_i |x_i|
  int start = 0;
  for (int i = 0; i < n; ++i) {
    const double r2 = (v[i] - p).squaredNorm();
    R2 = std::max(R2, r2);
    if (r2 < (v[start] - p).squaredNorm()) start = i;
  }

  int S[4] = {start, 0, 0, 0};
  double w[4] = {1.0, 0.0, 0.0, 0.0};
  int m = 1;
  Vec3 x = v[start] - p;
  const double R = std::sqrt(R2);
  const int max_iter = 100 + 20 * n;
  for (int iter = 0; iter < max_iter; ++iter) {
    if (x.squaredNorm() <= kZero * kZero * R2) break;
    int j = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const double t = x.dot(v[i] - p);
      if (t < best) best = t, j = i;
    }
    if (x.squaredNorm() - best <= kGap * x.norm() * R) break;
    bool in_corral = false;
    for (int a = 0; a < m; ++a) in_corral = in_corral || S[a] == j;
    if (in_corral || m == 4) break;  // only reachable through rounding
    int prev_S[4];
    double prev_w[4];
    const int prev_m = m;
    const Vec3 prev_x = x;
    std::copy(S, S + 4, prev_S);
    std::copy(w, w + 4, prev_w);
    S[m] = j;
    w[m] = 0.0;
    ++m;

    // Minor cycles: move toward the affine minimum-norm point of the corral, dropping points
    // whose affine weight is not positive, until that point lies inside the corral's hull.
    bool stalled = false;
    while (true) {
      double alpha[4] = {1.0, 0.0, 0.0, 0.0};
      if (m > 1) {
        Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3> D(3, m - 1);
        const Vec3 x0 = v[S[0]] - p;
        for (int a = 1; a < m; ++a) D.col(a - 1) = v[S[a]] - v[S[0]];
        Eigen::ColPivHouseholderQR<decltype(D)> qr(D);
        if (qr.rank() < m - 1) {  // the new point is numerically in the corral's affine hull
          stalled = true;
          break;
        }
        const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1> beta = qr.solve(-x0);
        alpha[0] = 1.0 - beta.sum();
        for (int a = 1; a < m; ++a) alpha[a] = beta[a - 1];
      }
      bool positive = true;
      for (int a = 0; a < m; ++a) positive = positive && alpha[a] > 0.0;
      if (positive) {
        for (int a = 0; a < m; ++a) w[a] = alpha[a];
        break;
      }
      double theta = 1.0;
      int drop = -1;
      for (int a = 0; a < m; ++a) {
        if (alpha[a] > 0.0) continue;
        const double t = w[a] - alpha[a] > 0.0 ? w[a] / (w[a] - alpha[a]) : 0.0;
        if (t < theta || drop < 0) theta = t, drop = a;
      }
      for (int a = 0; a < m; ++a) w[a] = theta * alpha[a] + (1.0 - theta) * w[a];
      w[drop] = 0.0;
      int kept = 0;
      double total = 0.0;
      for (int a = 0; a < m; ++a) {
        if (w[a] <= 0.0) continue;
        S[kept] = S[a];
        w[kept] = w[a];
        total += w[a];
        ++kept;
      }
      m = kept;
      for (int a = 0; a < m; ++a) w[a] /= total;
    }
    if (!stalled) {
      x.setZero();
      for (int a = 0; a < m; ++a) x += w[a] * (v[S[a]] - p);
    }
    // Each major cycle strictly decreases |x| in exact arithmetic; when rounding stops that,
    // the previous corral is as good as it gets.
    if (stalled || !(x.squaredNorm() < prev_x.squaredNorm())) {
      m = prev_m;
      x = prev_x;
      std::copy(prev_S, prev_S + 4, S);
      std::copy(prev_w, prev_w + 4, w);
      break;
    }
  }

  Nearest r;
  r.weights = VecX::Zero(n);
  for (int a = 0; a < m; ++a) r.weights[S[a]] += w[a];
  r.offset = x;
  return r;
}

}  // namespace

HullMap::HullMap(std::vector<Vec3> vertices) : vertices_(std::move(vertices)) {
  if (vertices_.empty()) throw std::invalid_argument("HullMap: no vertices");
  for (const Vec3& v : vertices_)
    if (!v.allFinite()) throw std::invalid_argument("HullMap: a vertex is not finite");
}

HullMap HullMap::free_point() {
  HullMap h;
  h.free_ = true;
  return h;
}

Vec3 HullMap::forward(const double* xi) const {
  if (free_) return Vec3(xi[0], xi[1], xi[2]);
  double s = 0.0;
  Vec3 q = Vec3::Zero();
  for (int i = 0; i < dimension(); ++i) {
    const double w = xi[i] * xi[i];
    s += w;
    q += w * vertices_[i];
  }
  return q / s;
}

// q = sum_i xi_i^2 v_i / s with s = |xi|^2, so dq/dxi_j = (2 xi_j / s) (v_j - q).
void HullMap::backward(const double* xi, const Vec3& gq, double* gxi) const {
  if (free_) {
    for (int a = 0; a < 3; ++a) gxi[a] += gq[a];
    return;
  }
  double s = 0.0;
  Vec3 q = Vec3::Zero();
  for (int i = 0; i < dimension(); ++i) {
    const double w = xi[i] * xi[i];
    s += w;
    q += w * vertices_[i];
  }
  q /= s;
  const double gq_q = gq.dot(q);
  for (int i = 0; i < dimension(); ++i)
    gxi[i] += 2.0 * xi[i] / s * (gq.dot(vertices_[i]) - gq_q);
}

double HullMap::regulariser(const double* xi, double weight, double* gxi) const {
  return free_ ? 0.0 : norm_penalty(xi, dimension(), weight, gxi);
}

double HullMap::norm_penalty(const double* xi, int n, double weight, double* gxi) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += xi[i] * xi[i];
  const double e = s - 1.0;
  if (gxi != nullptr)
    for (int i = 0; i < n; ++i) gxi[i] += 4.0 * weight * e * xi[i];
  return weight * e * e;
}

// Any convex weights lambda with sum lambda_i v_i = point give xi = sqrt(lambda). Weights on
// few vertices (what the nearest-point solver returns) put xi on the boundary of the orthant,
// where some directions of q are lost to first order, so for interior points we mix with the
// uniform weights: with r = point + a (point - c) in the hull (c the vertex centroid),
// point = (r + a c) / (1 + a), so lambda = (lambda_r + a / n) / (1 + a) > 0 everywhere.
VecX HullMap::inverse(const Vec3& point) const {
  if (!point.allFinite()) throw std::invalid_argument("HullMap::inverse: point is not finite");
  if (free_) return VecX(point);
  const int n = dimension();
  Vec3 c = Vec3::Zero();
  for (const Vec3& v : vertices_) c += v;
  c /= n;
  double radius = 0.0;
  for (const Vec3& v : vertices_) radius = std::max(radius, (v - c).norm());
  const VecX uniform = VecX::Constant(n, 1.0 / n);

  VecX lambda = uniform;
  if (radius > 0.0) {
    constexpr double kInside = 1e-12;  // * radius: a point this close to the hull is in it
    const Nearest at_point = nearest_in_hull(vertices_, point);
    lambda = at_point.weights;
    if (at_point.offset.norm() <= kInside * radius) {
      for (double a = 4.0; a > 1e-9; a *= 0.5) {
        const Nearest at_r = nearest_in_hull(vertices_, point + a * (point - c));
        if (at_r.offset.norm() <= kInside * radius) {
          lambda = (at_r.weights + a * uniform) / (1.0 + a);
          break;
        }
      }
    }
  }
  VecX xi = lambda.cwiseMax(0.0).cwiseSqrt();
  return xi / xi.norm();
}

}  // namespace omnitraj
