#include "penalties/corridor.hpp"

#include <algorithm>
#include <limits>

namespace omnitraj {

CorridorPenalty::CorridorPenalty(const PenaltyContext& ctx)
    : shape_(ctx.vehicle.shape), given_(ctx.corridor), shrunk_(ctx.shrunk) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& v : shape_) {
    radius_ = std::max(radius_, v.norm());
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (shape_.empty()) lo = hi = Vec3::Zero();
  box_centre_ = 0.5 * (lo + hi);
  box_half_ = 0.5 * (hi - lo);
}

double CorridorPenalty::evaluate(const SampleState& s, double scale, StateGradient& grad) const {
  const ConvexPolytope& P = shrunk_[s.polytope];
  double f = 0.0;
  for (int k = 0; k < P.size(); ++k) {
    const Vec3 n = P.normals.row(k).transpose();
    const double base = n.dot(s.p) - P.offsets[k];
    if (base + radius_ <= 0.0) continue;  // no vertex can reach this plane
    const Vec3 m = s.R.transpose() * n;   // n . (R v) = (R^T n) . v
    // Nor when the body's bounding box (body frame) stays inside: a flat body passes most
    // planes parallel to its broad side here, at the cost of one dot product.
    if (base + m.dot(box_centre_) + m.cwiseAbs().dot(box_half_) <= 0.0) continue;
    for (const Vec3& v : shape_) {
      const double g = base + m.dot(v);
      if (g <= 0.0) continue;
      const double w = scale * 3.0 * g * g;
      grad.p += w * n;
      grad.R.noalias() += w * n * v.transpose();
      f += g * g * g;
    }
  }
  return f;
}

bool CorridorPenalty::inactive_for_any_attitude(const SampleState& s,
                                                const AttitudeBounds& /*bounds*/) const {
  // The test evaluate() makes per plane before its vertex loop, for all planes at once.
  const ConvexPolytope& P = shrunk_[s.polytope];
  for (int k = 0; k < P.size(); ++k)
    if (P.normals.row(k).dot(s.p.transpose()) - P.offsets[k] + radius_ > 0.0) return false;
  return true;
}

int CorridorPenalty::residual_count(int polytope) const {
  return shrunk_[polytope].size() * static_cast<int>(shape_.size());
}

void CorridorPenalty::residuals(const SampleState& s, double* r, StateGradient* rows) const {
  const ConvexPolytope& P = shrunk_[s.polytope];
  int idx = 0;
  for (int k = 0; k < P.size(); ++k) {
    const Vec3 n = P.normals.row(k).transpose();
    const double base = n.dot(s.p) - P.offsets[k];
    const Vec3 m = s.R.transpose() * n;
    for (const Vec3& v : shape_) {
      r[idx] = base + m.dot(v);
      if (rows) {
        rows[idx].p += n;
        rows[idx].R.noalias() += n * v.transpose();
      }
      ++idx;
    }
  }
}

double CorridorPenalty::violation(const SampleState& s) const {
  const ConvexPolytope& P = given_[s.polytope];
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vec3& v : shape_) worst = std::max(worst, P.signed_distance(s.p + s.R * v));
  return worst;
}

}  // namespace omnitraj
