#include "frontend/octomap_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <istream>
#include <memory>
#include <streambuf>

#include <fmt/format.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include "core/error.hpp"
#include "frontend/octomap_stream.hpp"
#include "io/input_limits.hpp"
#include "io/json_file.hpp"

namespace omnitraj {
namespace {

// An istream over a string without copying it; liboctomap's readBinary asks tellg().
class StringViewBuf : public std::streambuf {
 public:
  explicit StringViewBuf(std::string& s) { setg(s.data(), s.data(), s.data() + s.size()); }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    char* base = dir == std::ios_base::beg ? eback() : dir == std::ios_base::cur ? gptr() : egptr();
    if (off < eback() - base || off > egptr() - base) return pos_type(off_type(-1));
    setg(eback(), base + off, egptr());
    return pos_type(gptr() - eback());
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }
};

// Every occupied leaf as the box of its cell. The centre is the leaf's key at its depth as a
// double (it.getCoordinate() is the same point rounded to float).
template <class Tree>
std::size_t collect(const Tree& tree, std::vector<Box>& boxes) {
  std::size_t leaves = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    ++leaves;
    const octomap::OcTreeKey key = it.getKey();
    const unsigned depth = it.getDepth();
    const Vec3 centre(tree.keyToCoord(key[0], depth), tree.keyToCoord(key[1], depth),
                      tree.keyToCoord(key[2], depth));
    const Vec3 half = Vec3::Constant(0.5 * it.getSize());
    boxes.push_back({centre - half, centre + half});
  }
  return leaves;
}

}  // namespace

bool is_octomap_file(const std::string& path) { return octomap_format(path).has_value(); }

ObstacleMap map_from_octomap(const std::string& path, const CloudMapOptions& options) {
  const auto format = octomap_format(path);
  if (!format)
    throw InputError(path, "", "is not an OctoMap file (the name must end in .bt or .ot)");
  CheckedOctomap checked = check_octomap(read_file_bytes(path, kMaxOctreeFileBytes), *format, path);
  if (checked.occupied_leaves == 0) throw InputError(path, "", "has no occupied leaf");

  // liboctomap reads the checked text, not the file: what it reads is what was checked.
  std::vector<Box> boxes;
  boxes.reserve(checked.occupied_leaves);
  std::size_t leaves = 0;
  {
    StringViewBuf buf(checked.text);
    std::istream in(&buf);
    if (*format == OctomapFormat::kBinary) {
      octomap::OcTree tree(checked.resolution);
      if (!tree.readBinary(in)) throw InputError(path, "", "liboctomap cannot read it");
      leaves = collect(tree, boxes);
    } else {
      const std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(in));
      if (auto* t = dynamic_cast<const octomap::OcTree*>(tree.get()))
        leaves = collect(*t, boxes);
      else if (auto* c = dynamic_cast<const octomap::ColorOcTree*>(tree.get()))
        leaves = collect(*c, boxes);
      else if (auto* s = dynamic_cast<const octomap::OcTreeStamped*>(tree.get()))
        leaves = collect(*s, boxes);
      else
        throw InputError(path, "", fmt::format("liboctomap cannot read its {}", checked.id));
    }
  }
  checked.text = std::string();
  if (leaves != checked.occupied_leaves)  // the check and liboctomap read the stream alike
    throw InputError(path, "data", fmt::format("liboctomap read {} occupied leaves, the check {}",
                                               leaves, checked.occupied_leaves));

  ObstacleMap map;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Box& b : boxes) lo = lo.cwiseMin(b.min), hi = hi.cwiseMax(b.max);
  map.lo = options.lo ? *options.lo : Vec3(lo - Vec3::Constant(options.padding));
  map.hi = options.hi ? *options.hi : Vec3(hi + Vec3::Constant(options.padding));
  for (int a = 0; a < 3; ++a)
    if (!(map.lo[a] < map.hi[a])) throw InputError("", "--bounds", "min must be < max");
  // Outside the bounds everything counts as occupied already.
  for (const Box& b : boxes)
    if ((b.max.array() >= map.lo.array()).all() && (b.min.array() <= map.hi.array()).all())
      map.boxes.push_back(b);
  map.generator = {{"kind", "octomap"},
                   {"file", path},
                   {"resolution", checked.resolution},
                   {"leaves", leaves}};
  return map;
}

}  // namespace omnitraj
