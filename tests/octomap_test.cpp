// OctoMap files: a mesh written by write_octomap and read back by map_from_octomap blocks the
// same cells as the mesh (within one cell); a tree built with liboctomap itself is read as
// exactly its occupied leaves, a pruned block as one bigger box; and hostile files (truncated,
// too deep, lying headers, garbage) are refused with one InputError naming the file, before
// liboctomap reads them.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include "core/error.hpp"
#include "frontend/occupancy_grid.hpp"
#include "frontend/octomap_reader.hpp"
#include "frontend/octomap_writer.hpp"
#include "io/input_limits.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

using testing::TempDir;

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_all(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The 12 triangles of the surface of the box [lo, hi].
void add_box_surface(TriangleMesh& mesh, const Vec3& lo, const Vec3& hi) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int v = 0; v < 8; ++v)
    mesh.vertices.emplace_back(v & 1 ? hi.x() : lo.x(), v & 2 ? hi.y() : lo.y(),
                               v & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.faces.push_back({base + q[0], base + q[1], base + q[2]});
    mesh.faces.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

ObstacleMap mesh_world() {
  ObstacleMap map;
  map.lo = Vec3(0, 0, 0), map.hi = Vec3(4, 3, 2);
  // Off the cells' faces: a triangle on a face touches the cells on both sides, and one
  // touching a cell's edge blocks the diagonal cells beyond, which the within-one-cell
  // comparison cannot tell from an error.
  add_box_surface(map.mesh, Vec3(0.33, 0.41, 0.07), Vec3(1.27, 1.18, 0.93));
  add_box_surface(map.mesh, Vec3(2.04, 1.03, 0.53), Vec3(2.47, 1.96, 1.46));
  add_box_surface(map.mesh, Vec3(3.02, 0.26, 1.11), Vec3(3.31, 0.44, 1.88));
  // A slanted triangle, at no axis.
  const int base = static_cast<int>(map.mesh.vertices.size());
  map.mesh.vertices.emplace_back(0.52, 2.13, 0.31);
  map.mesh.vertices.emplace_back(1.87, 2.71, 1.44);
  map.mesh.vertices.emplace_back(1.12, 1.63, 1.79);
  map.mesh.faces.push_back({base, base + 1, base + 2});
  return map;
}

CloudMapOptions bounds_of(const ObstacleMap& map) {
  CloudMapOptions o;
  o.lo = map.lo, o.hi = map.hi;
  return o;
}

using Cells = std::vector<std::array<int, 3>>;

Cells blocked_cells(const OccupancyGrid& g) {
  Cells out;
  const auto& d = g.dims();
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
        if (g.blocked(i, j, k)) out.push_back({i, j, k});
  return out;
}

// Cells of `from` with no blocked cell of `in` among themselves and their 26 neighbours.
std::size_t unmatched(const Cells& from, const OccupancyGrid& in) {
  std::size_t n = 0;
  for (const auto& c : from) {
    bool found = false;
    for (int dk = -1; dk <= 1 && !found; ++dk)
      for (int dj = -1; dj <= 1 && !found; ++dj)
        for (int di = -1; di <= 1 && !found; ++di) {
          const int i = c[0] + di, j = c[1] + dj, k = c[2] + dk;
          found = in.inside(i, j, k) && in.blocked(i, j, k);
        }
    if (!found) ++n;
  }
  return n;
}

// The mesh's blocked cells grown by one cell (26-neighbourhood), counted.
std::size_t dilated_count(const OccupancyGrid& g) {
  const auto& d = g.dims();
  std::size_t n = 0;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        bool near = false;
        for (int dk = -1; dk <= 1 && !near; ++dk)
          for (int dj = -1; dj <= 1 && !near; ++dj)
            for (int di = -1; di <= 1 && !near; ++di)
              near = g.inside(i + di, j + dj, k + dk) && g.blocked(i + di, j + dj, k + dk);
        n += near;
      }
  return n;
}

using BoxKey = std::array<double, 4>;  // centre and edge

std::vector<BoxKey> box_keys(const std::vector<Box>& boxes) {
  std::vector<BoxKey> out;
  for (const Box& b : boxes) {
    const Vec3 c = 0.5 * (b.min + b.max);
    const Vec3 e = b.max - b.min;
    EXPECT_NEAR(e.x(), e.y(), 1e-12);  // every leaf is a cube
    EXPECT_NEAR(e.x(), e.z(), 1e-12);
    out.push_back({c.x(), c.y(), c.z(), e.x()});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Runs `read` and expects one InputError that names `path`.
void expect_refused(const std::string& path, const std::string& what_part = "") {
  SCOPED_TRACE(path);
  try {
    map_from_octomap(path, {});
    ADD_FAILURE() << "read without an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    if (!what_part.empty()) EXPECT_NE(std::string(e.what()).find(what_part), std::string::npos)
        << e.what();
  }
}

TEST(OctomapRoundTrip, MeshWrittenAndReadBlocksTheSameCells) {
  TempDir dir;
  const ObstacleMap mesh = mesh_world();
  const OccupancyGrid expected(mesh, 0.1, 0.0);
  const Cells want = blocked_cells(expected);
  std::vector<BoxKey> first;
  for (const char* name : {"world.bt", "world.ot"}) {
    SCOPED_TRACE(name);
    const std::string path = dir.file(name);
    write_octomap(path, mesh, 0.1);
    const ObstacleMap octo = map_from_octomap(path, bounds_of(mesh));
    EXPECT_EQ(octo.generator["kind"], "octomap");
    EXPECT_EQ(octo.generator["file"], path);
    EXPECT_EQ(octo.generator["resolution"], 0.1);
    EXPECT_EQ(octo.generator["leaves"], octo.boxes.size());
    EXPECT_TRUE(octo.mesh.empty());
    EXPECT_EQ(octo.lo, mesh.lo);
    EXPECT_EQ(octo.hi, mesh.hi);

    const OccupancyGrid got(octo, 0.1, 0.0);
    const Cells have = blocked_cells(got);
    EXPECT_EQ(unmatched(want, got), 0u);
    EXPECT_EQ(unmatched(have, expected), 0u);
    // A box blocks the cells whose centre is within half a diagonal of it (a layer beyond its
    // faces), a triangle only those it overlaps: the octomap's cells hold the mesh's, and are
    // held by them grown by one cell.
    EXPECT_GE(have.size(), want.size());
    EXPECT_LE(have.size(), dilated_count(expected));
    // Pruning made some leaves bigger than a cell (the cells inside the boxes' walls are not
    // filled, but 2x2x2 blocks of a wall's two layers of cells are).
    const auto keys = box_keys(octo.boxes);
    if (first.empty())
      first = keys;
    else
      EXPECT_EQ(keys, first);  // .bt and .ot hold the same tree
  }
}

TEST(OctomapRoundTrip, BoxesCylindersAndRingsAreWritten) {
  TempDir dir;
  ObstacleMap map;
  map.lo = Vec3(0, 0, 0), map.hi = Vec3(4, 4, 3);
  map.boxes.push_back({Vec3(0.5, 0.5, 0.0), Vec3(1.5, 1.0, 2.0)});
  map.cylinders.push_back({Eigen::Vector2d(3.0, 3.0), 0.4, 0.0, 2.5});
  map.rings.push_back({Vec3(1.5, 3.0, 1.5), Vec3::UnitX(), 0.6, 0.1});
  const std::string path = dir.file("solids.bt");
  write_octomap(path, map, 0.1);
  const ObstacleMap octo = map_from_octomap(path, bounds_of(map));
  // The solid box on the cells' faces is exactly its 10 x 5 x 20 cells, pruned.
  double box_volume = 0.0;
  for (const Box& b : octo.boxes)
    if ((b.max.array() <= Vec3(1.5, 1.0, 2.0).array() + 1e-9).all() &&
        (b.min.array() >= Vec3(0.5, 0.5, 0.0).array() - 1e-9).all())
      box_volume += (b.max - b.min).prod();
  EXPECT_NEAR(box_volume, 1.0 * 0.5 * 2.0, 1e-9);
  // Every point of every solid lies in some leaf.
  const OccupancyGrid want(map, 0.1, 0.0), got(octo, 0.1, 0.0);
  EXPECT_EQ(unmatched(blocked_cells(want), got), 0u);
  EXPECT_EQ(unmatched(blocked_cells(got), want), 0u);
  for (const Vec3& p : {Vec3(3.0, 3.0, 1.0), Vec3(3.39, 3.0, 2.4), Vec3(1.5, 3.6, 1.5),
                        Vec3(1.5, 3.0, 2.1), Vec3(1.0, 0.75, 1.0)})
    EXPECT_EQ(distance_to_obstacles(octo, p), 0.0) << p.transpose();
}

// A tree built with liboctomap's own calls: three single cells, a free cell, and a 2x2x2
// block of one parent that pruning makes one leaf of twice the edge.
template <class Tree>
void fill(Tree& tree) {
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);  // cell (0, 0, 0)
  tree.updateNode(octomap::point3d(1.05f, 0.25f, 0.35f), true);  // cell (10, 2, 3)
  tree.updateNode(octomap::point3d(-0.35f, 0.15f, -0.05f), true);  // cell (-4, 1, -1)
  tree.updateNode(octomap::point3d(2.05f, 0.05f, 0.05f), false);  // free: no box
  for (int v = 0; v < 8; ++v)  // cells 4..5 on each axis: keys 32772, 32773 share a parent
    tree.updateNode(octomap::point3d(0.45f + 0.1f * (v & 1), 0.45f + 0.1f * ((v >> 1) & 1),
                                     0.45f + 0.1f * ((v >> 2) & 1)),
                    true);
  tree.prune();
}

const std::vector<BoxKey> kFilledBoxes = [] {
  std::vector<BoxKey> b = {{0.05, 0.05, 0.05, 0.1},
                           {1.05, 0.25, 0.35, 0.1},
                           {-0.35, 0.15, -0.05, 0.1},
                           {0.5, 0.5, 0.5, 0.2}};
  std::sort(b.begin(), b.end());
  return b;
}();

void expect_filled_boxes(const ObstacleMap& map) {
  const auto keys = box_keys(map.boxes);
  ASSERT_EQ(keys.size(), kFilledBoxes.size());
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (int a = 0; a < 4; ++a) EXPECT_NEAR(keys[i][a], kFilledBoxes[i][a], 1e-12) << i;
  EXPECT_EQ(map.generator["leaves"], 4);
}

TEST(OctomapReader, LiboctomapTreeIsItsOccupiedLeaves) {
  TempDir dir;
  octomap::OcTree tree(0.1);
  fill(tree);
  ASSERT_EQ(tree.getNumLeafNodes(), 5u);  // the block pruned into one leaf
  const std::string bt = dir.file("tree.bt"), ot = dir.file("tree.ot");
  ASSERT_TRUE(tree.writeBinary(bt));
  ASSERT_TRUE(tree.write(ot));
  for (const std::string& path : {bt, ot}) {
    SCOPED_TRACE(path);
    CloudMapOptions o;
    o.padding = 0.5;
    const ObstacleMap map = map_from_octomap(path, o);
    expect_filled_boxes(map);
    // Bounds: the leaves' box grown by the padding.
    EXPECT_LT((map.lo - Vec3(-0.4 - 0.5, 0.0 - 0.5, -0.1 - 0.5)).norm(), 1e-12);
    EXPECT_LT((map.hi - Vec3(1.1 + 0.5, 0.6 + 0.5, 0.6 + 0.5)).norm(), 1e-12);
  }
  // Explicit bounds drop the leaves wholly outside them.
  CloudMapOptions o;
  o.lo = Vec3(0.0, 0.0, 0.0), o.hi = Vec3(0.95, 0.95, 0.95);
  const ObstacleMap inside = map_from_octomap(bt, o);
  EXPECT_EQ(inside.lo, *o.lo);
  EXPECT_EQ(inside.boxes.size(), 2u);  // cell (0, 0, 0) and the block
}

TEST(OctomapReader, ColorAndStampedTreesAreRead) {
  TempDir dir;
  octomap::ColorOcTree color(0.1);
  fill(color);
  color.updateInnerOccupancy();
  octomap::OcTreeStamped stamped(0.1);
  fill(stamped);
  // Siblings prune only when their timestamps (the second of each update) agree as well.
  for (auto it = stamped.begin_leafs(); it != stamped.end_leafs(); ++it) it->setTimestamp(0);
  stamped.prune();
  const std::string c = dir.file("color.ot"), s = dir.file("stamped.ot");
  ASSERT_TRUE(color.write(c));
  ASSERT_TRUE(stamped.write(s));
  expect_filled_boxes(map_from_octomap(c, {}));
  expect_filled_boxes(map_from_octomap(s, {}));
}

// ---- hostile files

std::string header(const std::string& magic, const std::string& id, const std::string& size,
                   const std::string& res) {
  return magic + "\n# a comment\n#\nid " + id + "\nsize " + size + "\nres " + res + "\ndata\n";
}
const std::string kBt = "# Octomap OcTree binary file", kOt = "# Octomap OcTree file";
constexpr int kOctreeDepthForTest = 16;  // liboctomap's trees

struct ValidFiles {
  std::string bt, ot;
};
ValidFiles valid_files() {
  octomap::OcTree tree(0.1);
  fill(tree);
  std::ostringstream bt, ot;
  tree.writeBinary(bt);
  tree.write(ot);
  return {bt.str(), ot.str()};
}

TEST(OctomapHostile, TruncatedFilesAreRefused) {
  TempDir dir;
  const ValidFiles v = valid_files();
  for (const auto& [name, bytes] : {std::pair{"t.bt", v.bt}, std::pair{"t.ot", v.ot}}) {
    const std::size_t data = bytes.find("data\n") + 5;
    ASSERT_LT(data, bytes.size());
    for (std::size_t cut : {std::size_t{5}, data / 2, data - 1, data, data + 1,
                            (data + bytes.size()) / 2, bytes.size() - 1}) {
      const std::string path = dir.file(std::to_string(cut) + name);
      write_all(path, bytes.substr(0, cut));
      expect_refused(path);
    }
    // The whole file is fine.
    const std::string path = dir.file(name);
    write_all(path, bytes);
    EXPECT_NO_THROW(map_from_octomap(path, {}));
    // ... and one byte more is not.
    write_all(path, bytes + "x");
    expect_refused(path, "follow the tree's last node");
  }
}

TEST(OctomapHostile, EndlessChildBitsClaimADepthTheTreeDoesNotHave) {
  TempDir dir;
  // Every child "has children": liboctomap would recurse for as long as the file lasts.
  const std::string bt = dir.file("deep.bt");
  write_all(bt, header(kBt, "OcTree", "1000000", "0.1") + std::string(200 * 1024, '\xff'));
  expect_refused(bt, "claims a depth it does not have");
  // .ot: each node a log-odds of 1 and all 8 child bits.
  std::string node(5, '\0');
  const float one = 1.0f;
  std::memcpy(node.data(), &one, 4);
  node[4] = '\xff';
  std::string stream;
  while (stream.size() < 200 * 1024) stream += node;
  const std::string ot = dir.file("deep.ot");
  write_all(ot, header(kOt, "OcTree", "1000000", "0.1") + stream);
  expect_refused(ot, "claims a depth it does not have");
  // Only 0xFF bytes: the log-odds is a NaN.
  write_all(ot, header(kOt, "OcTree", "1000000", "0.1") + std::string(200 * 1024, '\xff'));
  expect_refused(ot, "not finite");
}

// A chain of nodes, each child 0 of the one before, down to one occupied leaf at `leaf_depth`.
std::string chain_bt(int leaf_depth) {
  std::string s;
  for (int d = 0; d + 1 < leaf_depth; ++d) s += std::string("\x03\0", 2);  // child 0 inner
  return s + std::string("\x02\0", 2);                                    // child 0 occupied
}
std::string chain_ot(int leaf_depth) {
  std::string node(5, '\0');
  const float one = 1.0f;
  std::memcpy(node.data(), &one, 4);
  std::string s;
  for (int d = 0; d < leaf_depth; ++d) s += node.substr(0, 4) + "\x01";  // child 0 only
  return s + node;                                                     // the leaf
}

TEST(OctomapHostile, SixteenLevelsAreReadSeventeenAreNot) {
  TempDir dir;
  const std::string bt = dir.file("chain.bt"), ot = dir.file("chain.ot");
  const std::string nodes = std::to_string(kOctreeDepthForTest + 1);
  write_all(bt, header(kBt, "OcTree", nodes, "0.1") + chain_bt(kOctreeDepthForTest));
  write_all(ot, header(kOt, "OcTree", nodes, "0.1") + chain_ot(kOctreeDepthForTest));
  for (const std::string& path : {bt, ot}) {
    SCOPED_TRACE(path);
    const ObstacleMap map = map_from_octomap(path, {});
    // Child 0 at every level: the cell of key 0 on each axis, 32768 cells below the origin.
    const auto keys = box_keys(map.boxes);
    ASSERT_EQ(keys.size(), 1u);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(keys[0][a], -3276.75, 1e-9);
    EXPECT_NEAR(keys[0][3], 0.1, 1e-12);
  }
  const std::string more = std::to_string(kOctreeDepthForTest + 2);
  write_all(bt, header(kBt, "OcTree", more, "0.1") + chain_bt(kOctreeDepthForTest + 1));
  expect_refused(bt, "claims a depth it does not have");
  write_all(ot, header(kOt, "OcTree", more, "0.1") + chain_ot(kOctreeDepthForTest + 1));
  expect_refused(ot, "claims a depth it does not have");
}

TEST(OctomapHostile, BadHeadersAreRefused) {
  TempDir dir;
  const ValidFiles v = valid_files();
  const std::string bt_data = v.bt.substr(v.bt.find("data\n") + 5);
  const std::string size = "44";  // fill(): 44 nodes after pruning
  ASSERT_NE(v.bt.find("size 44\n"), std::string::npos);
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"id.bt", header(kBt, "CountingOcTree", size, "0.1") + bt_data, "CountingOcTree"},
      {"id2.bt", header(kBt, "Banana", size, "0.1") + bt_data, "Banana"},
      {"res0.bt", header(kBt, "OcTree", size, "0") + bt_data, "finite and > 0"},
      {"resnan.bt", header(kBt, "OcTree", size, "nan") + bt_data, "finite and > 0"},
      {"resneg.bt", header(kBt, "OcTree", size, "-0.1") + bt_data, "finite and > 0"},
      {"resinf.bt", header(kBt, "OcTree", size, "1e999") + bt_data, "finite and > 0"},
      {"resword.bt", header(kBt, "OcTree", size, "0.1m") + bt_data, "must be a number"},
      {"size+.bt", header(kBt, "OcTree", "45", "0.1") + bt_data, "header's `size` says 45"},
      {"size-.bt", header(kBt, "OcTree", "43", "0.1") + bt_data, "more nodes than the 43"},
      {"sizeneg.bt", header(kBt, "OcTree", "-44", "0.1") + bt_data, "node count"},
      {"sizehuge.bt", header(kBt, "OcTree", "4000000000", "0.1") + bt_data, "more than the"},
      {"headeronly.bt", kBt + "\nid OcTree\nsize 44\nres 0.1\n", "before its `data` line"},
      {"nodata.bt", header(kBt, "OcTree", size, "0.1"), "truncated"},
      {"noid.bt", kBt + "\nsize 44\nres 0.1\ndata\n" + bt_data, "convert_octree"},
      {"nores.bt", kBt + "\nid OcTree\nsize 44\ndata\n" + bt_data, "no `res`"},
      {"twice.bt", kBt + "\nid OcTree\nres 0.1\nsize 44\nres 0.2\ndata\n" + bt_data, "twice"},
      {"unknown.bt", kBt + "\nid OcTree\nvoxels 3\nsize 44\nres 0.1\ndata\n" + bt_data,
       "garbled"},
      {"legacy.bt", std::string("\x03\0\0\0", 4) + std::string(20, '\x01'), "convert_octree"},
      {"full.bt", v.ot, "name the file .ot"},
      {"binary.ot", v.bt, "name the file .bt"},
      {"empty.bt", "", "is empty"},
      {"empty.ot", "", "is empty"},
      {"text.ot", "hello\nworld\n", "does not start with"},
      {"rootonly.bt", header(kBt, "OcTree", "1", "0.1") + std::string(2, '\0'),
       "no occupied leaf"},
      {"nothing.ot", header(kOt, "OcTree", "0", "0.1"), "no occupied leaf"},
      {"garbage-after-0.ot", header(kOt, "OcTree", "0", "0.1") + "junk", "follow a header"},
  };
  for (const auto& [name, bytes, part] : cases) {
    const std::string path = dir.file(name);
    write_all(path, bytes);
    expect_refused(path, part);
  }
  // Not a file, and not an OctoMap name.
  expect_refused(dir.file("missing.bt"), "cannot read");
  std::filesystem::create_directory(dir.file("folder.ot"));
  expect_refused(dir.file("folder.ot"), "cannot read");
  write_all(dir.file("tree.txt"), v.bt);
  expect_refused(dir.file("tree.txt"), ".bt or .ot");
}

TEST(OctomapHostile, RandomGarbageIsRefused) {
  TempDir dir;
  std::mt19937 rng(20261224);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = std::size_t{1} << (trial % 15);
    std::string garbage(n, '\0');
    for (char& c : garbage) c = static_cast<char>(byte(rng));
    const bool with_header = trial % 3 != 0;
    for (const char* ext : {".bt", ".ot"}) {
      const std::string path = dir.file("g" + std::to_string(trial) + ext);
      const std::string magic = std::string(ext) == ".bt" ? kBt : kOt;
      write_all(path, (with_header ? header(magic, "OcTree", "1000", "0.05") : "") + garbage);
      expect_refused(path);
    }
  }
}

TEST(OctomapHostile, TooManyOccupiedLeavesAreRefusedBeforeLiboctomapReads) {
  TempDir dir;
  // A chain from the root to depth 8, full below it, every node at depth 15 with 8 occupied
  // leaves: written depth first until past kMaxOctreeLeaves (the rest is never reached).
  std::string stream;
  std::size_t leaves = 0;
  std::function<void(int)> node = [&](int depth) {
    if (leaves > kMaxOctreeLeaves + 8) return;
    if (depth < 8) {
      stream += "\x03";  // child 0 has children
      stream += '\0';
      node(depth + 1);
    } else if (depth < 15) {
      stream += "\xff\xff";
      for (int i = 0; i < 8; ++i) node(depth + 1);
    } else {
      stream += "\xaa\xaa";  // 8 occupied leaves
      leaves += 8;
    }
  };
  node(0);
  const std::string path = dir.file("many.bt");
  write_all(path, header(kBt, "OcTree", std::to_string(kMaxOctreeNodes), "0.1") + stream);
  expect_refused(path, "occupied leaves");
}

TEST(OctomapWriter, RefusesWhatItCannotWrite) {
  TempDir dir;
  ObstacleMap map = mesh_world();
  EXPECT_THROW(write_octomap(dir.file("w.obj"), map, 0.1), InputError);
  EXPECT_THROW(write_octomap(dir.file("w.bt"), map, 0.0), InputError);
  EXPECT_THROW(write_octomap(dir.file("w.bt"), map, std::nan("")), InputError);
  EXPECT_THROW(write_octomap(dir.file("w.bt"), ObstacleMap{}, 0.1), InputError);
  // Beyond the octree's reach (32768 cells from the origin).
  ObstacleMap far;
  far.boxes.push_back({Vec3(4000.0, 0.0, 0.0), Vec3(4000.5, 0.5, 0.5)});
  EXPECT_THROW(write_octomap(dir.file("w.bt"), far, 0.1), InputError);
  // More cells than allowed.
  ObstacleMap huge;
  huge.boxes.push_back({Vec3(0.0, 0.0, 0.0), Vec3(100.0, 100.0, 100.0)});
  EXPECT_THROW(write_octomap(dir.file("w.bt"), huge, 0.1), InputError);
  EXPECT_TRUE(dir.entries().empty());  // nothing written, no temporary file left
  // The written resolution reads back exactly.
  write_octomap(dir.file("w.ot"), map, 0.123456789);
  EXPECT_EQ(map_from_octomap(dir.file("w.ot"), {}).generator["resolution"], 0.123456789);
}

}  // namespace
}  // namespace omnitraj
