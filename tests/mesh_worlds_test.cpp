// Mesh worlds: the generators are deterministic; each world written as OBJ, STL, PLY and COLLADA
// (also in centimetres with y up) and read back through assimp occupies the same grid cells as
// the generator's triangles; the labels of the start/goal pairs hold on the geometry (openings
// measured by rays against the triangles, connectivity of occupancy grids at the body's
// radius, at its edge-on half width and at its half thickness); walls 1-2 cm thick leak no
// path at 0.1 m cells.
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/mesh_reader.hpp"
#include "frontend/mesh_worlds.hpp"
#include "frontend/mesh_writer.hpp"
#include "frontend/occupancy_grid.hpp"
#include "io/json_file.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

using testing::run_omnitraj;
using testing::TempDir;

const MeshWorld& world_of(const std::string& kind) {
  static std::map<std::string, MeshWorld> worlds;
  auto it = worlds.find(kind);
  if (it == worlds.end()) it = worlds.emplace(kind, make_world(kind, 1)).first;
  return it->second;
}

ObstacleMap with_mesh(const ObstacleMap& map, TriangleMesh mesh) {
  ObstacleMap m = map;
  m.mesh = std::move(mesh);
  return m;
}

// Connected components of the free cells, 26-connected: the component of each storage index
// (-1 for blocked cells).
std::vector<int> components(const OccupancyGrid& g) {
  std::vector<int> comp(g.storage_size(), -1);
  std::vector<std::ptrdiff_t> steps;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if (di || dj || dk) steps.push_back(g.offset(di, dj, dk));
  int next = 0;
  std::deque<std::size_t> queue;
  for (std::size_t s = 0; s < g.storage_size(); ++s) {
    if (g.blocked(s) || comp[s] >= 0) continue;
    comp[s] = next;
    queue.push_back(s);
    while (!queue.empty()) {
      const std::size_t c = queue.front();
      queue.pop_front();
      for (std::ptrdiff_t d : steps) {  // the blocked border keeps every step in the storage
        const std::size_t n = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) + d);
        if (!g.blocked(n) && comp[n] < 0) {
          comp[n] = next;
          queue.push_back(n);
        }
      }
    }
    ++next;
  }
  return comp;
}

struct Connectivity {
  OccupancyGrid grid;
  std::vector<int> comp;
  Connectivity(const ObstacleMap& map, double clearance)
      : grid(map, 0.1, clearance), comp(components(grid)) {}
  int at(const Vec3& p) const {
    const auto c = grid.cell_of(p);
    return grid.inside(c[0], c[1], c[2]) ? comp[grid.index(c[0], c[1], c[2])] : -1;
  }
  // Whether a and b lie in free cells of one component.
  bool joined(const Vec3& a, const Vec3& b) const { return at(a) >= 0 && at(a) == at(b); }
};

// Distance from o along the unit axis direction d to the nearest triangle (Moller-Trumbore)
// or to the bounds.
double ray(const ObstacleMap& map, const Vec3& o, const Vec3& d) {
  double best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) best = std::min(best, (map.hi[a] - o[a]) / d[a]);
    if (d[a] < 0) best = std::min(best, (map.lo[a] - o[a]) / d[a]);
  }
  const auto& v = map.mesh.vertices;
  for (const auto& f : map.mesh.faces) {
    const Vec3 e1 = v[f[1]] - v[f[0]], e2 = v[f[2]] - v[f[0]];
    const Vec3 p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-12) continue;
    const Vec3 s = o - v[f[0]];
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Vec3 q = s.cross(e1);
    const double w = d.dot(q) / det;
    if (w < 0 || u + w > 1) continue;
    const double t = e2.dot(q) / det;
    if (t > 1e-9) best = std::min(best, t);
  }
  return best;
}

// The clear width and height of an opening, measured against the triangles from points spread
// over the hole (three depths through the wall, three heights, three places along it): the
// least distance between the jambs and between sill and lintel.
std::pair<double, double> measure(const ObstacleMap& map, const WorldOpening& o) {
  const int n = o.axis, u = o.axis == 2 ? 0 : 1 - o.axis, v = o.axis == 2 ? 1 : 2;
  const Vec3 c = 0.5 * (o.hole.min + o.hole.max), size = o.hole.max - o.hole.min;
  double width = std::numeric_limits<double>::infinity(), height = width;
  for (double fn : {-0.45, 0.0, 0.45})
    for (double fu : {-0.3, 0.0, 0.3})
      for (double fv : {-0.3, 0.0, 0.3}) {
        Vec3 p = c;
        p[n] += fn * size[n], p[u] += fu * size[u], p[v] += fv * size[v];
        const Vec3 eu = Vec3::Unit(u), ev = Vec3::Unit(v);
        width = std::min(width, ray(map, p, eu) + ray(map, p, -eu));
        height = std::min(height, ray(map, p, ev) + ray(map, p, -ev));
      }
  return {width, height};
}

int count(const MeshWorld& w, Passage label) {
  int n = 0;
  for (const WorldPair& p : w.pairs) n += p.label == label;
  return n;
}

TEST(MeshWorlds, SameSeedSameWorldOtherSeedOtherWorld) {
  for (const std::string& kind : world_kinds()) {
    const MeshWorld a = make_world(kind, 5), b = make_world(kind, 5);
    ASSERT_EQ(a.map.mesh.vertices.size(), b.map.mesh.vertices.size()) << kind;
    EXPECT_EQ(a.map.mesh.vertices, b.map.mesh.vertices) << kind;
    EXPECT_EQ(a.map.mesh.faces, b.map.mesh.faces) << kind;
    EXPECT_EQ(map_to_json(a.map).dump(), map_to_json(b.map).dump()) << kind;
  }
  for (const std::string kind : {"warehouse", "rooms"}) {
    const MeshWorld a = make_world(kind, 1), b = make_world(kind, 2);
    EXPECT_NE(a.map.mesh.vertices, b.map.mesh.vertices) << kind;
    EXPECT_NE(world_pairs_json(a).dump(), world_pairs_json(b).dump()) << kind;
  }
}

TEST(MeshWorlds, BoxesAreClosedTwelveTriangleSurfaces) {
  for (const std::string& kind : world_kinds()) {
    const MeshWorld& w = world_of(kind);
    ASSERT_EQ(w.map.mesh.faces.size(), 12 * w.solids.size()) << kind;
    // Every edge of a box's surface is shared by exactly two of its triangles, once each way.
    for (std::size_t b = 0; b < w.solids.size(); ++b) {
      std::map<std::pair<int, int>, int> edges;
      for (std::size_t f = 12 * b; f < 12 * b + 12; ++f)
        for (int e = 0; e < 3; ++e)
          ++edges[{w.map.mesh.faces[f][e], w.map.mesh.faces[f][(e + 1) % 3]}];
      for (const auto& [e, n] : edges) {
        EXPECT_EQ(n, 1);
        EXPECT_EQ(edges.count({e.second, e.first}), 1u) << kind << " box " << b;
      }
      // Outward: the triangles' normals point away from the box's centre.
      const Vec3 c = 0.5 * (w.solids[b].min + w.solids[b].max);
      const auto& v = w.map.mesh.vertices;
      for (std::size_t f = 12 * b; f < 12 * b + 12; ++f) {
        const auto& t = w.map.mesh.faces[f];
        EXPECT_GT((v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).dot(v[t[0]] - c), 0.0);
      }
    }
  }
}

TEST(MeshWorlds, FilesReadBackThroughAssimpOccupyTheSameCells) {
  TempDir dir;
  for (const std::string& kind : world_kinds()) {
    const MeshWorld& w = world_of(kind);
    const OccupancyGrid expected(w.map, 0.1, 0.0);
    ASSERT_GT(expected.blocked_count(), 0u);
    struct Case {
      std::string name;
      MeshWriteOptions options;
    };
    MeshWriteOptions cm_y_up;
    cm_y_up.collada_meter = 0.01;
    cm_y_up.collada_up_axis = "Y_UP";
    for (const auto& [name, options] : std::vector<Case>{{"w.obj", {}}, {"w.stl", {}},
                                                         {"w.ply", {}}, {"w.dae", {}},
                                                         {"w_cm_y_up.dae", cm_y_up}}) {
      const std::string path = dir.file(kind + "_" + name);
      write_mesh_file(path, w.map.mesh, options);
      const TriangleMesh back = read_mesh_file(path);
      ASSERT_EQ(back.faces.size(), w.map.mesh.faces.size()) << kind << " " << name;
      const OccupancyGrid got(with_mesh(w.map, back), 0.1, 0.0);
      ASSERT_EQ(got.storage_size(), expected.storage_size());
      std::size_t differ = 0;
      std::string first;
      for (std::size_t s = 0; s < got.storage_size(); ++s)
        if (got.blocked(s) != expected.blocked(s) && differ++ == 0) {
          const auto c = got.cell_at(s);
          first = fmt::format("({}, {}, {})", c[0], c[1], c[2]);
        }
      EXPECT_EQ(differ, 0u) << kind << " " << name << ": first at " << first;
    }
  }
}

TEST(MeshWorlds, EveryKindHasPairsOfEveryLabel) {
  for (const std::string& kind : world_kinds()) {
    const MeshWorld& w = world_of(kind);
    EXPECT_GT(count(w, Passage::passable), 0) << kind;
    EXPECT_GT(count(w, Passage::needs_turn), 0) << kind;
    EXPECT_GT(count(w, Passage::blocked), 0) << kind;
  }
  for (std::uint64_t seed = 2; seed <= 6; ++seed) {
    const MeshWorld w = make_world("rooms", seed);
    for (Passage p : {Passage::passable, Passage::needs_turn, Passage::blocked})
      EXPECT_GT(count(w, p), 0) << "rooms seed " << seed << " " << passage_name(p);
  }
}

TEST(MeshWorlds, EndpointsLieInFreeSpaceWithRoomForTheBody) {
  for (const std::string& kind : world_kinds()) {
    const MeshWorld& w = world_of(kind);
    const double r = w.body.radius();
    for (const WorldPair& p : w.pairs)
      for (const Vec3& x : {p.start, p.goal}) {
        EXPECT_GE(distance_to_obstacles(w.map, x), r) << kind;
        EXPECT_GE((x - w.map.lo).minCoeff(), r) << kind;
        EXPECT_GE((w.map.hi - x).minCoeff(), r) << kind;
      }
  }
}

// The openings the generator reports are the holes of its triangles, and each class's
// openings have the sizes of the class.
TEST(MeshWorlds, OpeningsMeasuredOnTheTrianglesHaveTheirSizes) {
  for (const std::string& kind : world_kinds()) {
    const MeshWorld& w = world_of(kind);
    const WorldBody& b = w.body;
    for (const WorldOpening& o : w.openings) {
      const auto [width, height] = measure(w.map, o);
      const std::string what = fmt::format("{} {} of {}", kind, o.name, w.rooms[o.room_a].name);
      EXPECT_NEAR(width, o.width, 1e-6) << what;
      EXPECT_NEAR(height, o.height, 1e-6) << what;
      const double small = std::min(width, height), large = std::max(width, height);
      switch (o.passage) {
        case Passage::passable:
          EXPECT_GE(small, b.passable_size()) << what;
          break;
        case Passage::needs_turn:
          EXPECT_LT(small, b.passable_size()) << what;
          EXPECT_GE(small, 2 * b.half.minCoeff() + 2 * b.margin) << what;
          EXPECT_GE(large, 1.0 + 2 * b.margin) << what;  // the paper body's middle width
          break;
        case Passage::blocked:
          EXPECT_TRUE(small < 2 * b.half.minCoeff() + 2 * b.margin ||
                      large < 1.0 + 2 * b.margin) << what;
          break;
      }
    }
  }
}

// Each passable pair's route: a chain of openings from the start's room to the goal's, every
// one measured wide and high enough for the body at any attitude.
TEST(MeshWorlds, PassableRoutesGoThroughWideEnoughOpenings) {
  for (const std::string& kind : world_kinds()) {
    const MeshWorld& w = world_of(kind);
    for (const WorldPair& p : w.pairs) {
      if (p.label != Passage::passable) continue;
      int room = p.start_room;
      for (int i : p.route) {
        const WorldOpening& o = w.openings[i];
        ASSERT_TRUE(o.room_a == room || o.room_b == room) << kind;
        room = o.room_a == room ? o.room_b : o.room_a;
        const auto [width, height] = measure(w.map, o);
        EXPECT_GE(std::min(width, height), w.body.passable_size())
            << kind << " " << o.name << " of " << w.rooms[o.room_a].name;
      }
      EXPECT_EQ(room, p.goal_room) << kind;
    }
  }
}

// The labels against occupancy grids at 0.1 m: a passable pair is joined with the cells grown
// by the body's radius (any attitude), a pair that needs a turn only with them grown by half
// its edge-on width, and a blocked pair not even at half its thickness.
void check_labels_on_grids(const MeshWorld& w, const std::string& name) {
  const WorldBody& b = w.body;
  const Connectivity any(w.map, b.radius());
  const Connectivity turned(w.map, 0.5 * b.turn_across());
  const Connectivity thin(w.map, b.half.minCoeff());
  for (const WorldPair& p : w.pairs) {
    const std::string what = fmt::format("{}: {} -> {} ({})", name, w.rooms[p.start_room].name,
                                         w.rooms[p.goal_room].name, passage_name(p.label));
    switch (p.label) {
      case Passage::passable:
        EXPECT_TRUE(any.joined(p.start, p.goal)) << what;
        break;
      case Passage::needs_turn:
        EXPECT_FALSE(any.joined(p.start, p.goal)) << what;
        EXPECT_TRUE(turned.joined(p.start, p.goal)) << what;
        break;
      case Passage::blocked:
        EXPECT_GE(thin.at(p.start), 0) << what;
        EXPECT_GE(thin.at(p.goal), 0) << what;
        EXPECT_FALSE(thin.joined(p.start, p.goal)) << what;
        break;
    }
  }
}

TEST(MeshWorlds, LabelsHoldOnOccupancyGrids) {
  for (const std::string& kind : world_kinds())
    for (std::uint64_t seed : {1, 2, 3})
      check_labels_on_grids(make_world(kind, seed), fmt::format("{} seed {}", kind, seed));
  // Other shapes of building: a row of five rooms, two by two, and a larger body.
  RoomsOptions row;
  row.columns = 5, row.rows = 1, row.seed = 7;
  check_labels_on_grids(rooms_world(row), "rooms 5 x 1");
  RoomsOptions square;
  square.columns = 2, square.rows = 2, square.seed = 8;
  check_labels_on_grids(rooms_world(square), "rooms 2 x 2");
  WarehouseOptions big;
  big.body.half = Vec3(0.6, 0.45, 0.15);
  big.aisle_min = 2.9, big.aisle_max = 4.0;
  const MeshWorld hall = warehouse_world(big);
  EXPECT_GT(count(hall, Passage::needs_turn), 0);
  check_labels_on_grids(hall, "warehouse, body 1.2 x 0.9 x 0.3");
}

// Walls 1-2 cm thick in cells of 10 cm: with every opening closed by a box of triangles as
// thin as its wall, no room reaches another or the outside; open, the rooms joined by an
// opening a cell can pass are joined.
TEST(MeshWorlds, ThinWallsLeakNothing) {
  const MeshWorld& w = world_of("thin_walls");
  double thickest = 0.0;
  for (const Box& b : w.solids) thickest = std::max(thickest, (b.max - b.min).minCoeff());
  EXPECT_LE(thickest, 0.02 + 1e-9);
  int outside = -1;
  for (std::size_t r = 0; r < w.rooms.size(); ++r)
    if (w.rooms[r].name == "outside") outside = static_cast<int>(r);
  ASSERT_GE(outside, 0);
  auto centre = [&](int r) { return 0.5 * (w.rooms[r].lo + w.rooms[r].hi); };

  const Connectivity open(w.map, 0.0);
  ObstacleMap closed_map = w.map;
  for (const WorldOpening& o : w.openings) append_box(closed_map.mesh, o.hole);
  const Connectivity closed(closed_map, 0.0);
  int joined_open = 0;
  for (int a = 0; a < static_cast<int>(w.rooms.size()); ++a) {
    EXPECT_GE(closed.at(centre(a)), 0);
    for (int b = a + 1; b < static_cast<int>(w.rooms.size()); ++b)
      EXPECT_FALSE(closed.joined(centre(a), centre(b)))
          << w.rooms[a].name << " and " << w.rooms[b].name;
    if (a != outside) EXPECT_FALSE(open.joined(centre(a), centre(outside))) << w.rooms[a].name;
  }
  for (const WorldOpening& o : w.openings)
    if (std::min(o.width, o.height) >= 0.3) {
      EXPECT_TRUE(open.joined(centre(o.room_a), centre(o.room_b))) << o.name;
      ++joined_open;
    }
  EXPECT_GT(joined_open, 0);
}

TEST(MeshWriter, RefusesUnknownExtensionsAndWritesNothingHalf) {
  TempDir dir;
  const MeshWorld& w = world_of("rooms");
  EXPECT_THROW(write_mesh_file(dir.file("w.gltf"), w.map.mesh), InputError);
  EXPECT_THROW(write_mesh_file(dir.file("w"), w.map.mesh), InputError);
  MeshWriteOptions bad;
  bad.collada_up_axis = "X_UP";
  EXPECT_THROW(write_mesh_file(dir.file("w.dae"), w.map.mesh, bad), InputError);
  TriangleMesh broken = w.map.mesh;
  broken.faces.push_back({0, 1, static_cast<int>(broken.vertices.size())});
  EXPECT_THROW(write_mesh_file(dir.file("w.obj"), broken), InputError);
  EXPECT_TRUE(dir.entries().empty());
  write_mesh_file(dir.file("w.STL"), w.map.mesh);
  EXPECT_EQ(std::filesystem::file_size(dir.file("w.STL")), 84 + 50 * w.map.mesh.faces.size());
}

TEST(MeshWorlds, RefusesOptionsThatMakeNoWorld) {
  RoomsOptions rooms;
  rooms.columns = 3, rooms.rows = 1;
  EXPECT_THROW(rooms_world(rooms), std::invalid_argument);
  WarehouseOptions hall;
  hall.aisle_min = 1.0;
  EXPECT_THROW(warehouse_world(hall), std::invalid_argument);
  EXPECT_THROW(make_world("castle", 1), std::invalid_argument);
}

TEST(WorldCommand, WritesTheMapTheMeshAndThePairs) {
  TempDir dir;
  const MeshWorld w = make_world("warehouse", 4);
  auto r = run_omnitraj(dir, "world warehouse --seed 4 -o " + dir.file("w.json") + " --pairs " +
                                 dir.file("pairs.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ObstacleMap map = read_map_file(dir.file("w.json"));
  EXPECT_EQ(map.mesh.faces, w.map.mesh.faces);
  ASSERT_TRUE(map.start && map.goal);
  EXPECT_EQ(*map.start, *w.map.start);
  const nlohmann::json pairs = read_json_file(dir.file("pairs.json"));
  EXPECT_EQ(pairs, world_pairs_json(w));
  EXPECT_EQ(map.generator["pairs"], pairs["pairs"]);
  EXPECT_EQ(map.generator["pairs"][0]["label"], passage_name(w.pairs[0].label));
  // The first passable pair is the map's start and goal.
  for (const WorldPair& p : w.pairs)
    if (p.label == Passage::passable && p.start_room != p.goal_room) {
      EXPECT_EQ(p.start, *map.start);
      EXPECT_EQ(p.goal, *map.goal);
      break;
    }

  const TriangleMesh shaft = make_world("shaft", 1).map.mesh;
  r = run_omnitraj(dir, "world shaft -o " + dir.file("s.stl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::slurp(dir.file("s.stl")), mesh_file_bytes(shaft, "stl"));
  r = run_omnitraj(dir, "world shaft --format ply -o " + dir.file("s.mesh"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::slurp(dir.file("s.mesh")), mesh_file_bytes(shaft, "ply"));
}

TEST(WorldCommand, BadInputIsExitTwoAndWritesNothing) {
  for (const std::string args :
       {"world castle -o OUT.obj", "world rooms -o OUT.gltf", "world rooms --format pie -o OUT.obj",
        "world rooms -o OUT.obj --dae-up-axis Y_UP", "world rooms -o OUT.dae --dae-up-axis X_UP",
        "world rooms -o OUT.dae --dae-meter 0", "world rooms --seed -3 -o OUT.obj",
        "world rooms --seed 18446744073709551616 -o OUT.obj", "world rooms --seed 1x -o OUT.obj",
        "world rooms -o OUT.obj --pairs OUT.obj",
        "world rooms -o OUT.obj --pairs no/such/p.json"}) {
    TempDir dir;
    std::string line = args;
    for (std::size_t at; (at = line.find("OUT")) != std::string::npos;)
      line.replace(at, 3, dir.file("out"));
    const auto r = run_omnitraj(dir, line);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args;
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"stderr.txt", "stdout.txt"})) << args;
  }
}

}  // namespace
}  // namespace omnitraj
