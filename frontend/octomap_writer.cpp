#include "frontend/octomap_writer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <octomap/OcTree.h>

#include "core/error.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/octomap_stream.hpp"
#include "io/input_limits.hpp"
#include "io/json_file.hpp"

namespace omnitraj {
namespace {

constexpr long kHalfKeys = 1L << (kOctreeDepth - 1);  // liboctomap's key of cell 0

// Sets the cells of an octree occupied; a cell is its index (floor(coordinate / h)) per axis,
// so its centre is (index + 0.5) h, liboctomap's keyToCoord of key index + 32768.
class CellWriter {
 public:
  CellWriter(octomap::OcTree& tree, double h, const std::string& path)
      : tree_(tree), h_(h), path_(path), occupied_(tree.getClampingThresMaxLog()) {}

  Vec3 centre(long i, long j, long k) const { return h_ * Vec3(i + 0.5, j + 0.5, k + 0.5); }

  // Visits the cells first..last (inclusive, per axis), setting those `occupied` says.
  template <class Test>
  void cells(const std::array<long, 3>& first, const std::array<long, 3>& last, Test occupied) {
    double count = 1.0;
    for (int a = 0; a < 3; ++a) {
      if (first[a] < -kHalfKeys || last[a] >= kHalfKeys)
        throw InputError(path_, "",
                         fmt::format("an obstacle reaches beyond the +-{} m an octree of "
                                     "resolution {} m covers",
                                     h_ * kHalfKeys, h_));
      count *= static_cast<double>(std::max(0L, last[a] - first[a] + 1));
    }
    visited_ += count;
    if (visited_ > static_cast<double>(kMaxOctreeNodes))
      throw InputError(path_, "",
                       fmt::format("the obstacles cover more than {} cells at {} m (a larger "
                                   "resolution makes fewer)",
                                   kMaxOctreeNodes, h_));
    for (long k = first[2]; k <= last[2]; ++k)
      for (long j = first[1]; j <= last[1]; ++j)
        for (long i = first[0]; i <= last[0]; ++i)
          if (occupied(i, j, k)) {
            const octomap::OcTreeKey key(static_cast<octomap::key_type>(i + kHalfKeys),
                                         static_cast<octomap::key_type>(j + kHalfKeys),
                                         static_cast<octomap::key_type>(k + kHalfKeys));
            // One value for every cell, so that 8 occupied siblings prune into their parent;
            // the inner nodes are updated once at the end (lazy).
            tree_.setNodeValue(key, occupied_, /*lazy_eval=*/true);
          }
  }

  // Cell i spans [i h, (i + 1) h]. The first and last cells a closed set within [lo, hi] may
  // touch (touching counts):
  std::array<long, 3> first_touching(const Vec3& lo) const {
    return index(lo, [](double u) { return std::ceil(u) - 1.0; });
  }
  std::array<long, 3> last_touching(const Vec3& hi) const {
    return index(hi, [](double u) { return std::floor(u); });
  }
  // ... and those that meet the box [lo, hi] with some volume (a flat box: those its plane
  // touches on one side).
  std::array<long, 3> first_meeting(const Vec3& lo) const {
    return index(lo, [](double u) { return std::floor(u); });
  }
  std::array<long, 3> last_meeting(const Vec3& lo, const Vec3& hi) const {
    const auto first = first_meeting(lo);
    auto last = index(hi, [](double u) { return std::ceil(u) - 1.0; });
    for (int a = 0; a < 3; ++a) last[a] = std::max(last[a], first[a]);
    return last;
  }

 private:
  template <class Round>
  std::array<long, 3> index(const Vec3& p, Round round) const {
    std::array<long, 3> out{};
    for (int a = 0; a < 3; ++a) {
      // Far beyond the keys (or not finite): clamped there, and refused by cells().
      const double c = round(p[a] / h_);
      out[a] = static_cast<long>(std::clamp(std::isnan(c) ? 8.0 * kHalfKeys : c,
                                            -8.0 * kHalfKeys, 8.0 * kHalfKeys));
    }
    return out;
  }

  octomap::OcTree& tree_;
  double h_;
  const std::string& path_;
  float occupied_;
  double visited_ = 0.0;
};

}  // namespace

void write_octomap(const std::string& path, const ObstacleMap& map, double resolution) {
  const auto format = octomap_format(path);
  if (!format)
    throw InputError(path, "", "is not an OctoMap file name (it must end in .bt or .ot)");
  if (!std::isfinite(resolution) || !(resolution > 0.0))
    throw InputError("", "resolution", fmt::format("must be finite and > 0 (got {})", resolution));
  if (map.obstacle_count() == 0) throw InputError(path, "", "the map has no obstacle to write");

  octomap::OcTree tree(resolution);
  CellWriter w(tree, resolution, path);
  const Vec3 half = Vec3::Constant(0.5 * resolution);
  const double reach = 0.5 * std::sqrt(3.0) * resolution;  // half a cell's diagonal

  for (const auto& f : map.mesh.faces) {
    const Vec3& a = map.mesh.vertices[f[0]];
    const Vec3& b = map.mesh.vertices[f[1]];
    const Vec3& c = map.mesh.vertices[f[2]];
    w.cells(w.first_touching(a.cwiseMin(b).cwiseMin(c)), w.last_touching(a.cwiseMax(b).cwiseMax(c)),
            [&](long i, long j, long k) {
              return triangle_box_overlap(a, b, c, w.centre(i, j, k), half);
            });
  }
  // A box fills the cells it meets with some volume: the cells beside a face it shares with
  // them would only grow it by a cell.
  for (const Box& box : map.boxes)
    w.cells(w.first_meeting(box.min), w.last_meeting(box.min, box.max),
            [](long, long, long) { return true; });
  // A cell whose centre is within `reach` of a solid may lie up to `reach` outside its box.
  const Vec3 grow = Vec3::Constant(reach);
  for (const Cylinder& cyl : map.cylinders) {
    const Vec3 lo(cyl.center.x() - cyl.radius, cyl.center.y() - cyl.radius, cyl.z0);
    const Vec3 hi(cyl.center.x() + cyl.radius, cyl.center.y() + cyl.radius, cyl.z1);
    w.cells(w.first_touching(lo - grow), w.last_touching(hi + grow), [&](long i, long j, long k) {
      return distance(cyl, w.centre(i, j, k)) <= reach;
    });
  }
  for (const Ring& ring : map.rings) {
    const Vec3 r = Vec3::Constant(ring.radius + ring.thickness + reach);
    w.cells(w.first_touching(ring.center - r), w.last_touching(ring.center + r),
            [&](long i, long j, long k) { return distance(ring, w.centre(i, j, k)) <= reach; });
  }

  tree.updateInnerOccupancy();
  tree.prune();
  std::ostringstream out;
  // liboctomap writes `res` at the stream's precision: 15 digits give back any resolution
  // typed in decimal (6, the default, would not).
  out.precision(15);
  const bool ok = *format == OctomapFormat::kBinary ? tree.writeBinary(out) : tree.write(out);
  if (!ok) throw InputError(path, "", "cannot write: liboctomap could not write the tree");
  write_file_atomically(path, out.str());
}

}  // namespace omnitraj
