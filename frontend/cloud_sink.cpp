#include "frontend/cloud_sink.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/input_limits.hpp"

namespace omnitraj {

CloudSink::CloudSink(std::string path, double voxel, std::size_t limit)
    : path_(std::move(path)), voxel_(voxel), limit_(limit > 0 ? limit : kMaxCloudPoints) {}

bool CloudSink::accepts(unsigned long long count) const { return reduces() || count <= limit_; }

std::size_t CloudSink::reserve_for(unsigned long long count) const {
  return static_cast<std::size_t>(std::min<unsigned long long>(count, limit_));
}

void CloudSink::gather(const Vec3& p) {
  const Vec3 u = p / voxel_;
  // Coordinates beyond 2^62 voxels cannot be mapped anyway; clamped so the key is defined.
  const auto at = [](double x) {
    return static_cast<std::int64_t>(std::clamp(std::floor(x), -4.6e18, 4.6e18));
  };
  const Key key{at(u.x()), at(u.y()), at(u.z())};
  auto [it, added] = cells_.try_emplace(key, Cell{p, p});
  if (!added) it->second.lo = it->second.lo.cwiseMin(p), it->second.hi = it->second.hi.cwiseMax(p);
}

bool CloudSink::add(const Vec3& p) {
  ++read_;
  if (!reducing_) {
    if (points_.size() < limit_) {
      points_.push_back(p);
      return true;
    }
    if (!reduces()) return false;
    reducing_ = true;
    for (const Vec3& q : points_) gather(q);
    points_ = std::vector<Vec3>();
  }
  gather(p);
  return true;
}

std::vector<Vec3> CloudSink::finish() {
  if (!reducing_) return std::move(points_);
  std::vector<Vec3> out;
  for (const auto& [key, c] : cells_) {
    (void)key;
    // The box's distinct corners: one per axis where the points share a coordinate.
    for (int m = 0; m < 8; ++m) {
      if (((m & 1) && c.lo.x() == c.hi.x()) || ((m & 2) && c.lo.y() == c.hi.y()) ||
          ((m & 4) && c.lo.z() == c.hi.z()))
        continue;
      out.emplace_back(m & 1 ? c.hi.x() : c.lo.x(), m & 2 ? c.hi.y() : c.lo.y(),
                       m & 4 ? c.hi.z() : c.lo.z());
    }
    if (out.size() > limit_)
      throw InputError(path_, "",
                       fmt::format("holds {} points; reduced to the corners of each {} m cell "
                                   "they fill, they are still more than the {} a cloud may "
                                   "have (a larger --voxel reduces more)",
                                   read_, voxel_, limit_));
  }
  return out;
}

}  // namespace omnitraj
