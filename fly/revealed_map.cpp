#include "fly/revealed_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "frontend/point_cloud.hpp"

namespace omnitraj {

namespace {
constexpr int kBits = 21;  // per axis: 2^21 voxels, 200 km at 0.1 m
constexpr std::uint64_t kMask = (std::uint64_t{1} << kBits) - 1;
}  // namespace

RevealedMap::RevealedMap(const Vec3& lo, const Vec3& hi, double voxel)
    : lo_(lo), hi_(hi), voxel_(voxel) {
  if (!(voxel > 0.0) || !((hi - lo).array() > 0.0).all() ||
      ((hi - lo) / voxel).maxCoeff() >= static_cast<double>(kMask))
    throw std::invalid_argument("revealed map: empty bounds or a voxel that does not fit them");
}

std::uint64_t RevealedMap::key(const Eigen::Vector3i& c) const {
  return (std::uint64_t(c.x()) << (2 * kBits)) | (std::uint64_t(c.y()) << kBits) |
         std::uint64_t(c.z());
}

Eigen::Vector3i RevealedMap::cell_of(std::uint64_t k) const {
  return Eigen::Vector3i(int((k >> (2 * kBits)) & kMask), int((k >> kBits) & kMask),
                         int(k & kMask));
}

void RevealedMap::add(const std::vector<Vec3>& points) {
  for (const Vec3& p : points) {
    if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) continue;
    const Eigen::Vector3i c = ((p - lo_) / voxel_).array().floor().cast<int>();
    cells_.insert(key(c));
  }
}

ObstacleMap RevealedMap::local(const Vec3& lo, const Vec3& hi) const {
  // The local bounds start on the voxel grid, so that the cloud map's voxels are these
  // voxels and each return lies in a box.
  const Vec3 a = lo_ + (((lo.cwiseMax(lo_) - lo_) / voxel_).array().floor() * voxel_).matrix();
  const Vec3 b = hi.cwiseMin(hi_);
  ObstacleMap map;
  map.lo = a;
  map.hi = b;
  if (!((b - a).array() > 0.0).all()) return map;
  // The voxels' centres, merged by map_from_points into few boxes on the same grid.
  std::vector<Vec3> corners;
  for (std::uint64_t k : cells_) {
    const Vec3 c0 = lo_ + cell_of(k).cast<double>() * voxel_;
    const Vec3 centre = c0 + Vec3::Constant(0.5 * voxel_);
    if ((centre.array() < a.array()).any() || (centre.array() > b.array()).any()) continue;
    corners.push_back(centre);
  }
  if (corners.empty()) return map;
  CloudMapOptions options;
  options.voxel = voxel_;
  options.lo = a;
  options.hi = b;
  ObstacleMap cloud = map_from_points(corners, options);
  cloud.start.reset();
  cloud.goal.reset();
  return cloud;
}

}  // namespace omnitraj
