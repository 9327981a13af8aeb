#include "frontend/se3_guide.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace omnitraj {

Se3Guide::Se3Guide(const ObstacleMap& map, const FclBodyWorld& world,
                   const std::vector<Vec3>& route, double max_spread) {
  const double step = 0.1;
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((route[i + 1] - route[i]).norm() / step)));
    for (int k = 0; k < n; ++k) points.push_back(route[i] + (double(k) / n) * (route[i + 1] - route[i]));
  }
  points.push_back(route.back());
  const std::vector<Vec4> candidates = upright_attitudes(Mat3::Identity());
  const std::vector<ConvexObstacle> solids = convex_cover(map, 24);
  double total = 0.0;
  for (const Vec3& p : points) {
    const double d = std::min(distance_to_obstacles(map, p),
                              std::min((p - map.lo).minCoeff(), (map.hi - p).minCoeff()));
    spread.push_back(std::clamp(d, 0.05, max_spread));
    std::vector<Vec4> fits;
    std::size_t tried = candidates.size();
    if (d < world.radius()) {  // farther, every attitude is free: not narrow
      for (const Vec4& q : candidates)
        if (world.free(p, rotation_matrix(q))) fits.push_back(q);
      // None of them free (walls at angles to the axes, say): the same set in the frame of the
      // surfaces around p.
      if (fits.empty())
        if (const std::optional<Mat3> F = local_frame(solids, p, world.radius())) {
          const std::vector<Vec4> local = upright_attitudes(*F);
          tried += local.size();
          for (const Vec4& q : local)
            if (world.free(p, rotation_matrix(q))) fits.push_back(q);
        }
    }
    const bool narrow = !fits.empty() && 3 * fits.size() <= tried;
    if (!narrow) fits.clear();
    free_attitudes.push_back(std::move(fits));
    total += narrow ? 9.0 : 1.0;
    cumulative.push_back(total);
  }
  for (double& c : cumulative) c /= total;
}

Se3Guide::Se3Guide(const std::vector<Vec3>& positions, const std::vector<Vec4>& attitudes,
                   double radius) {
  for (std::size_t i = 0; i + 1 < positions.size(); ++i) {
    const double move = std::max((positions[i + 1] - positions[i]).norm(),
                                 radius * rotation_between(attitudes[i], attitudes[i + 1]));
    const int n = std::max(1, static_cast<int>(std::ceil(move / 0.1)));
    for (int k = 0; k < n; ++k) {
      const double u = double(k) / n;
      points.push_back(positions[i] + u * (positions[i + 1] - positions[i]));
      free_attitudes.push_back({quaternion_slerp(attitudes[i], attitudes[i + 1], u)});
    }
  }
  points.push_back(positions.back());
  free_attitudes.push_back({attitudes.back()});
  spread.assign(points.size(), 0.1);
  for (std::size_t k = 0; k < points.size(); ++k)
    cumulative.push_back(double(k + 1) / double(points.size()));
  fit_share = 1.0, fit_spread = 0.08, fit_jitter = 3.0 * M_PI / 180.0;
}

std::size_t Se3Guide::pick(double u) const {
  return std::min<std::size_t>(
      points.size() - 1,
      static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), u) -
                               cumulative.begin()));
}

std::vector<Vec4> Se3Guide::upright_attitudes(const Mat3& F) {
  const Eigen::Quaterniond f(F);
  std::vector<Vec4> out;
  for (int up = 0; up < 3; ++up)
    for (int y = 0; y < 24; ++y) {
      const Eigen::Quaterniond base =
          up == 0 ? Eigen::Quaterniond::Identity()
                  : Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, up == 1 ? Vec3::UnitX() : Vec3::UnitY()));
      const Eigen::Quaterniond q =
          f * Eigen::Quaterniond(Eigen::AngleAxisd(y * M_PI / 12.0, Vec3::UnitZ())) * base;
      out.emplace_back(q.w(), q.x(), q.y(), q.z());
    }
  return out;
}

std::optional<Mat3> Se3Guide::local_frame(const std::vector<ConvexObstacle>& solids,
                                          const Vec3& p, double radius) {
  Mat3 S = Mat3::Zero();
  int n = 0;
  for (const ConvexObstacle& s : solids) {
    if (((s.lo - p).array() > radius).any() || ((p - s.hi).array() > radius).any()) continue;
    const Vec3 v = p - s.project(p);
    const double d = v.norm();
    if (!(d > 1e-9) || d > radius) continue;
    S += (v / d) * (v / d).transpose() / (d + 0.05);
    ++n;
  }
  if (n < 2) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(S);
  Mat3 F = eig.eigenvectors();
  if (F.determinant() < 0.0) F.col(0) = -F.col(0);
  bool aligned = true;
  for (int c = 0; c < 3; ++c)
    aligned = aligned && F.col(c).cwiseAbs().maxCoeff() > std::cos(2.0 * M_PI / 180.0);
  if (aligned) return std::nullopt;
  int up = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(F(2, c)) > std::abs(F(2, up))) up = c;
  Mat3 G;
  G.col(2) = F(2, up) >= 0.0 ? F.col(up) : Vec3(-F.col(up));
  G.col(0) = F.col((up + 1) % 3);
  G.col(1) = G.col(2).cross(G.col(0));
  return G;
}

}  // namespace omnitraj
