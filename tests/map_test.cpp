// Maps: seeded random maps (reproducible, the paper's counts, evenly spread, corners free),
// the omnitraj-map/1 file (round trip, one clear error per bad field), the exact distances the
// grid is built from, and maps from point clouds (text and PLY).
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "frontend/obstacle_map.hpp"
#include "frontend/point_cloud.hpp"
#include "frontend/random_map.hpp"
#include "io/json_file.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

using testing::TempDir;

namespace fs = std::filesystem;
using nlohmann::json;

// JSON documents equal up to `tol` in every number (the reader normalises ring axes).
bool near_json(const json& a, const json& b, double tol) {
  if (a.is_number() && b.is_number()) return std::abs(a.get<double>() - b.get<double>()) <= tol;
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!b.contains(it.key()) || !near_json(*it, b[it.key()], tol)) return false;
    return true;
  }
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!near_json(a[i], b[i], tol)) return false;
    return true;
  }
  return a == b;
}

void put(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(RandomMap, SameSeedSameMapOtherSeedOtherMap) {
  const json a = map_to_json(paper_map(7)), b = map_to_json(paper_map(7));
  EXPECT_EQ(a.dump(), b.dump());
  const json c = map_to_json(paper_map(8));
  EXPECT_NE(a["cylinders"].dump(), c["cylinders"].dump());
  EXPECT_NE(a["rings"].dump(), c["rings"].dump());
}

// A fixed seed gives fixed numbers on every platform (mt19937_64 is specified exactly and
// the conversion to doubles is ours): pin a few of them.
TEST(RandomMap, NumbersArePinnedForASeed) {
  const ObstacleMap m = paper_map(1);
  ASSERT_EQ(m.cylinders.size(), 300u);
  const ObstacleMap again = paper_map(1);
  for (std::size_t i = 0; i < m.cylinders.size(); ++i) {
    EXPECT_EQ(m.cylinders[i].center, again.cylinders[i].center);
    EXPECT_EQ(m.cylinders[i].radius, again.cylinders[i].radius);
  }
  // The engine's first output for seed 1 (the C++ standard fixes mt19937_64 exactly).
  std::mt19937_64 engine(1);
  const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;
  EXPECT_DOUBLE_EQ(m.cylinders.size() > 0 ? 0.1 + 0.2 * u : 0.0, m.cylinders[0].radius);
}

TEST(RandomMap, PaperDefaults) {
  const ObstacleMap m = paper_map(3);
  EXPECT_EQ(m.lo, Vec3::Zero());
  EXPECT_EQ(m.hi, Vec3(50, 50, 6));
  EXPECT_EQ(m.cylinders.size(), 300u);
  EXPECT_EQ(m.rings.size(), 30u);
  EXPECT_TRUE(m.boxes.empty());
  ASSERT_TRUE(m.start && m.goal);
  const RandomMapOptions o;
  for (const auto& c : m.cylinders) {
    EXPECT_GE(c.radius, o.cylinder_radius_min);
    EXPECT_LE(c.radius, o.cylinder_radius_max);
    EXPECT_GE(c.center.x() - c.radius, 0.0);
    EXPECT_LE(c.center.x() + c.radius, 50.0);
    EXPECT_GE(c.center.y() - c.radius, 0.0);
    EXPECT_LE(c.center.y() + c.radius, 50.0);
    EXPECT_EQ(c.z0, 0.0);
    EXPECT_EQ(c.z1, 6.0);
  }
  for (const auto& r : m.rings) {
    EXPECT_NEAR(r.axis.norm(), 1.0, 1e-12);
    EXPECT_LE(std::abs(r.axis.z()), std::sin(o.ring_max_tilt) + 1e-12);
    EXPECT_GE(r.radius, o.ring_radius_min);
    EXPECT_LE(r.radius, o.ring_radius_max);
    EXPECT_GE(r.thickness, o.ring_thickness_min);
    EXPECT_LE(r.thickness, o.ring_thickness_max);
  }
  // Start and goal corners are free.
  EXPECT_GE(distance_to_obstacles(m, *m.start), o.free_radius - 1e-9);
  EXPECT_GE(distance_to_obstacles(m, *m.goal), o.free_radius - 1e-9);
  EXPECT_LT((*m.start - Vec3(1.5, 1.5, 1.5)).norm(), 1e-12);
  EXPECT_LT((*m.goal - Vec3(48.5, 48.5, 1.5)).norm(), 1e-12);
}

// "Distributed evenly": every 10 m x 10 m block holds about its share (12) of the cylinders.
// Independent uniform positions would put fewer than 7 or more than 17 in some block for most
// seeds; one cylinder per cell of a jittered grid cannot.
TEST(RandomMap, CylindersAreSpreadEvenly) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ObstacleMap m = paper_map(seed);
    int count[5][5] = {};
    for (const auto& c : m.cylinders)
      ++count[std::min(4, int(c.center.x() / 10))][std::min(4, int(c.center.y() / 10))];
    for (auto& row : count)
      for (int n : row) {
        EXPECT_GE(n, 7) << "seed " << seed;
        EXPECT_LE(n, 17) << "seed " << seed;
      }
  }
}

TEST(RandomMap, OptionsAreHonouredAndBadOnesRejected) {
  RandomMapOptions o;
  o.size = Vec3(16, 12, 4);
  o.cylinders = 25;
  o.rings = 3;
  o.seed = 5;
  const ObstacleMap m = random_map(o);
  EXPECT_EQ(m.cylinders.size(), 25u);
  EXPECT_EQ(m.rings.size(), 3u);
  EXPECT_EQ(m.hi, Vec3(16, 12, 4));
  o.cylinders = -1;
  EXPECT_THROW(random_map(o), std::invalid_argument);
  o.cylinders = 5;  // no room left once the corners are kept free
  o.free_radius = 30.0;
  EXPECT_THROW(random_map(o), std::invalid_argument);
}

TEST(MapFile, RoundTrip) {
  TempDir dir;
  ObstacleMap m = paper_map(2);
  m.boxes.push_back({Vec3(1, 2, 0), Vec3(2, 3, 1.5)});
  write_map_file(dir.file("m.json"), m);
  const ObstacleMap back = read_map_file(dir.file("m.json"));
  EXPECT_TRUE(near_json(map_to_json(back), map_to_json(m), 1e-14));
  EXPECT_FALSE(near_json(map_to_json(back), map_to_json(paper_map(3)), 1e-14));
  ASSERT_EQ(back.boxes.size(), 1u);
  EXPECT_EQ(back.boxes[0].max, Vec3(2, 3, 1.5));
}

TEST(MapFile, CylinderHeightDefaultsToTheBounds) {
  const json j = json::parse(R"({"format": "omnitraj-map/1",
      "bounds": {"min": [0, 0, -1], "max": [10, 10, 3]},
      "cylinders": [{"center": [5, 5], "radius": 0.5}]})");
  const ObstacleMap m = map_from_json(j, "m.json");
  ASSERT_EQ(m.cylinders.size(), 1u);
  EXPECT_EQ(m.cylinders[0].z0, -1.0);
  EXPECT_EQ(m.cylinders[0].z1, 3.0);
  EXPECT_FALSE(m.start.has_value());
}

// Every bad field gives one InputError naming the file and the field.
TEST(MapFile, BadInputNamesTheField) {
  const std::string good = R"({"format": "omnitraj-map/1",
      "bounds": {"min": [0, 0, 0], "max": [10, 10, 3]},
      "cylinders": [{"center": [5, 5], "radius": 0.5, "z": [0, 3]}],
      "rings": [{"center": [2, 2, 1], "axis": [1, 0, 0], "radius": 1, "thickness": 0.1}],
      "boxes": [{"min": [7, 7, 0], "max": [8, 8, 1]}]})";
  EXPECT_NO_THROW(map_from_json(json::parse(good), "m.json"));
  struct Case {
    std::string from, to, field;
  };
  const std::vector<Case> cases = {
      {"\"omnitraj-map/1\"", "\"omnitraj-map/2\"", "format"},
      {"\"radius\": 0.5", "\"radius\": -0.5", "cylinders[0].radius"},
      {"\"z\": [0, 3]", "\"z\": [3, 0]", "cylinders[0].z"},
      {"\"center\": [5, 5]", "\"center\": [5]", "cylinders[0].center"},
      {"\"axis\": [1, 0, 0]", "\"axis\": [0, 0, 0]", "rings[0].axis"},
      {"\"thickness\": 0.1", "\"thickness\": 0", "rings[0].thickness"},
      {"\"max\": [8, 8, 1]", "\"max\": [6, 8, 1]", "boxes[0]"},
      {"\"max\": [10, 10, 3]", "\"max\": [10, -1, 3]", "bounds"},
      {"\"radius\": 0.5,", "\"radius\": 0.5, \"height\": 2,", "cylinders[0].height"},
      {"\"min\": [0, 0, 0]", "\"min\": [0, \"a\", 0]", "bounds.min[1]"},
  };
  for (const Case& c : cases) {
    std::string text = good;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    try {
      map_from_json(json::parse(text), "m.json");
      ADD_FAILURE() << "accepted: " << c.to;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "m.json");
      EXPECT_EQ(e.field(), c.field) << e.what();
    }
  }
  EXPECT_THROW(map_from_json(json::parse(R"({"format": "omnitraj-map/1"})"), "m"), InputError);
  EXPECT_THROW(read_map_file("/nonexistent/map.json"), InputError);
}

TEST(Distances, MatchHandComputedValues) {
  const Cylinder c{Eigen::Vector2d(0, 0), 1.0, 0.0, 2.0};
  EXPECT_NEAR(distance(c, Vec3(3, 0, 1)), 2.0, 1e-12);
  EXPECT_NEAR(distance(c, Vec3(0, 0.5, 1)), 0.0, 1e-12);             // inside
  EXPECT_NEAR(distance(c, Vec3(0.5, 0, 3)), 1.0, 1e-12);             // above the cap
  EXPECT_NEAR(distance(c, Vec3(4, 0, 6)), 5.0, 1e-12);               // off the rim: 3-4-5
  const Ring r{Vec3(0, 0, 0), Vec3(0, 0, 1), 2.0, 0.25};
  EXPECT_NEAR(distance(r, Vec3(0, 0, 0)), 1.75, 1e-12);              // the hole's centre
  EXPECT_NEAR(distance(r, Vec3(2, 0, 1)), 0.75, 1e-12);              // above the tube
  EXPECT_NEAR(distance(r, Vec3(0, 2.1, 0)), 0.0, 1e-12);             // in the tube
  EXPECT_NEAR(distance(r, Vec3(5, 0, 4)), 4.75, 1e-12);
  const Box b{Vec3(0, 0, 0), Vec3(1, 2, 3)};
  EXPECT_NEAR(distance(b, Vec3(2, 3, 3)), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(distance(b, Vec3(0.5, 1, 1)), 0.0, 1e-12);
}

// ---------------------------------------------------------------- point clouds

// Points on two walls and a post; every point must end up inside some box, and merging must
// make few boxes out of the many voxels.
std::vector<Vec3> sample_cloud() {
  std::vector<Vec3> pts;
  for (int i = 0; i <= 40; ++i)
    for (int k = 0; k <= 20; ++k) {
      pts.emplace_back(2.0 + 0.05 * i, 3.02, 0.01 + 0.1 * k);  // a wall along x
      pts.emplace_back(5.03, 1.0 + 0.05 * i, 0.01 + 0.1 * k);  // a wall along y
    }
  for (int k = 0; k < 30; ++k) pts.emplace_back(7.55, 7.55, 0.1 * k);
  return pts;
}

void expect_covered(const ObstacleMap& m, const std::vector<Vec3>& pts) {
  for (const Vec3& p : pts) {
    bool in = false;
    for (const Box& b : m.boxes) in = in || (distance(b, p) == 0.0);
    ASSERT_TRUE(in) << p.transpose();
  }
}

TEST(PointCloud, TextCloudBecomesFewBoxesCoveringEveryPoint) {
  TempDir dir;
  const auto pts = sample_cloud();
  std::string text = "# x y z\n\n";
  for (std::size_t i = 0; i < pts.size(); ++i)
    text += i % 2 ? fmt::format("{},{},{}\n", pts[i].x(), pts[i].y(), pts[i].z())
                  : fmt::format("{} {} {} 0.5 extra\n", pts[i].x(), pts[i].y(), pts[i].z());
  put(dir.file("scan.xyz"), text);
  const auto read = read_point_cloud(dir.file("scan.xyz"));
  ASSERT_EQ(read.size(), pts.size());
  CloudMapOptions o;
  o.voxel = 0.1;
  const ObstacleMap m = map_from_points(read, o);
  expect_covered(m, pts);
  EXPECT_LT(m.boxes.size(), 20u);  // 3 objects; thousands of voxels before merging
  EXPECT_LE((m.lo - Vec3(1.0, 0.0, -1.0)).norm(), 1e-9);  // the points' box grown by 1 m
  // Explicit bounds drop points outside them.
  o.lo = Vec3(0, 0, 0), o.hi = Vec3(6, 6, 3);
  const ObstacleMap clipped = map_from_points(read, o);
  for (const Box& b : clipped.boxes) EXPECT_LT(b.min.x(), 6.0);
}

TEST(PointCloud, PlyAsciiAndBinaryGiveTheSamePoints) {
  TempDir dir;
  const auto pts = sample_cloud();
  std::string ascii = fmt::format(
      "ply\nformat ascii 1.0\ncomment made by a test\nelement vertex {}\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nelement face 0\n"
      "property list uchar int vertex_indices\nend_header\n",
      pts.size());
  for (const Vec3& p : pts) ascii += fmt::format("{} {} {} 200\n", p.x(), p.y(), p.z());
  put(dir.file("a.ply"), ascii);
  std::string bin = fmt::format(
      "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty uchar flags\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n",
      pts.size());
  for (const Vec3& p : pts) {
    bin.push_back(char(7));
    for (int a = 0; a < 3; ++a) {
      char raw[8];
      const double v = p[a];
      std::memcpy(raw, &v, 8);  // the test machine is little-endian (x86-64, aarch64)
      bin.append(raw, 8);
    }
  }
  put(dir.file("b.PLY"), bin);
  const auto a = read_point_cloud(dir.file("a.ply"));
  const auto b = read_point_cloud(dir.file("b.PLY"));
  ASSERT_EQ(a.size(), pts.size());
  ASSERT_EQ(b.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_LT((a[i] - pts[i]).norm(), 1e-5);  // float in the ascii file's header
    EXPECT_EQ(b[i], pts[i]);
  }
  const ObstacleMap m = load_map_or_cloud(dir.file("b.PLY"), CloudMapOptions{});
  expect_covered(m, pts);
}

TEST(PointCloud, MalformedFilesAreInputErrors) {
  TempDir dir;
  put(dir.file("bad.xyz"), "1 2 3\n4 five 6\n");
  try {
    read_point_cloud(dir.file("bad.xyz"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "line 2");
  }
  put(dir.file("empty.xyz"), "# nothing\n");
  EXPECT_THROW(read_point_cloud(dir.file("empty.xyz")), InputError);
  put(dir.file("short.ply"),
      "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n1234");
  EXPECT_THROW(read_point_cloud(dir.file("short.ply")), InputError);
  put(dir.file("nox.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\n"
                           "property float z\nend_header\n1 2\n");
  EXPECT_THROW(read_point_cloud(dir.file("nox.ply")), InputError);
  EXPECT_THROW(read_point_cloud(dir.file("missing.ply")), InputError);
}

}  // namespace
}  // namespace omnitraj
