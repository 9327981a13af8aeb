#include "frontend/body_fit.hpp"

#include <algorithm>
#include <cmath>

namespace omnitraj {
namespace {

Vec4 quat(const Eigen::Quaterniond& q) { return Vec4(q.w(), q.x(), q.y(), q.z()); }

std::vector<Vec4> candidate_attitudes() {
  std::vector<Vec4> out;
  const Eigen::Quaterniond tilts[3] = {
      Eigen::Quaterniond::Identity(),
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX())),
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()))};
  for (const auto& tilt : tilts)
    for (int k = 0; k < 12; ++k) {
      const Eigen::Quaterniond yaw(Eigen::AngleAxisd(k * M_PI / 12, Vec3::UnitZ()));
      out.push_back(quat(yaw * tilt));
    }
  return out;
}

}  // namespace

double body_protrusion(const ConvexPolytope& region, const std::vector<Vec3>& shape,
                       const Vec3& p, const Vec4& q) {
  return std::max(-1e300, region.signed_distance(shape, p, rotation_matrix(q)));
}

std::optional<BodyFit> fit_body(const ConvexPolytope& region, const std::vector<Vec3>& shape,
                                double margin) {
  static const std::vector<Vec4> attitudes = candidate_attitudes();
  const int K = region.size();
  for (const Vec4& q : attitudes) {
    const Mat3 R = rotation_matrix(q);
    VecX d(K);
    for (int k = 0; k < K; ++k) {
      const Vec3 n = region.normals.row(k).transpose();
      double h = -1e300;
      for (const Vec3& v : shape) h = std::max(h, n.dot(R * v));
      d[k] = region.offsets[k] - margin - h;
    }
    PolytopeResult r = make_polytope(region.normals, d, 1e-6);
    if (!r.polytope) continue;
    BodyFit fit;
    fit.attitude = q;
    fit.position = r.polytope->centroid();
    fit.slack = -r.polytope->signed_distance(fit.position);
    return fit;
  }
  return std::nullopt;
}

}  // namespace omnitraj
