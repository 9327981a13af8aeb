// Where the cloud readers put their points. Up to kMaxCloudPoints they are kept as read. Past
// that, when the map's voxel is known (a cloud read to become a map), the cloud is reduced
// rather than refused: the points are gathered into cells of the voxel's size (on the lattice
// of multiples of it) and each cell keeps the corners of its points' bounding box. That is
// sound for the map: a box no wider than a voxel along each axis meets at most two voxels per
// axis, each holding one of its ends, so every voxel a point of the cell lies in holds one of
// the corners and is occupied (a voxel may be occupied that no point reaches; none is lost).
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/types.hpp"

namespace omnitraj {

class CloudSink {
 public:
  // voxel > 0: reduce past the limit; 0: refuse past it (the reader says where). `limit` is
  // kMaxCloudPoints but in tests.
  explicit CloudSink(std::string path, double voxel = 0.0, std::size_t limit = 0);

  bool reduces() const { return voxel_ > 0.0; }
  // Whether a header may declare `count` points; how many to reserve for them.
  bool accepts(unsigned long long count) const;
  std::size_t reserve_for(unsigned long long count) const;
  // False when the point is one too many and the cloud is not reduced.
  bool add(const Vec3& p);
  // The points, or the reduced cloud's corners. InputError(path, "", ...) when even reduced the
  // cloud holds more than kMaxCloudPoints.
  std::vector<Vec3> finish();
  std::size_t points_read() const { return read_; }

 private:
  struct Key {
    std::int64_t i, j, k;
    bool operator==(const Key& o) const { return i == o.i && j == o.j && k == o.k; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>((k.i * 73856093) ^ (k.j * 19349663) ^ (k.k * 83492791));
    }
  };
  struct Cell {
    Vec3 lo, hi;
  };
  void gather(const Vec3& p);

  std::string path_;
  double voxel_;
  std::size_t limit_;
  std::vector<Vec3> points_;
  std::unordered_map<Key, Cell, KeyHash> cells_;
  bool reducing_ = false;
  std::size_t read_ = 0;
};

}  // namespace omnitraj
