// A map's mesh, checked against independent computations: the nearest point of a triangle
// against dense sampling, the box-triangle overlap against GJK's distance between the two
// convex sets, the grid of a mesh against that rule cell by cell (and its promise: every free
// cell keeps the clearance), the map file's round trip, and the assimp reader on files written
// here (units, up axis, node transforms, scale) and on bad files.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "frontend/convex_obstacles.hpp"
#include "frontend/gjk.hpp"
#include "io/mesh_reader.hpp"
#include "frontend/obstacle_map.hpp"
#include "frontend/occupancy_grid.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

Vec3 random_point(std::mt19937_64& rng, double r) {
  std::uniform_real_distribution<double> u(-r, r);
  return Vec3(u(rng), u(rng), u(rng));
}

TEST(MeshMap, ClosestPointOnTriangleIsTheNearestOfDenseSamples) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 400; ++trial) {
    const Vec3 a = random_point(rng, 1), b = random_point(rng, 1), c = random_point(rng, 1);
    const Vec3 p = random_point(rng, 2);
    const Vec3 x = closest_on_triangle(a, b, c, p);
    // x lies on the triangle: its barycentric coordinates are in [0, 1].
    const Vec3 n = (b - a).cross(c - a);
    ASSERT_LT(std::abs(n.normalized().dot(x - a)), 1e-9);
    double best = 1e300;
    const int N = 120;
    for (int i = 0; i <= N; ++i)
      for (int j = 0; i + j <= N; ++j) {
        const Vec3 y = a + (b - a) * (double(i) / N) + (c - a) * (double(j) / N);
        best = std::min(best, (y - p).norm());
      }
    const double d = (x - p).norm();
    // Never farther than a sample, and at most a sample spacing nearer.
    ASSERT_LE(d, best + 1e-12) << trial;
    ASSERT_GE(d, best - 4.0 / N) << trial;
  }
}

TEST(MeshMap, ClosestPointOnADegenerateTriangleIsOnItsLongestEdge) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  EXPECT_NEAR((closest_on_triangle(a, b, c, Vec3(1.5, 1, 0)) - Vec3(1.5, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((closest_on_triangle(a, a, a, Vec3(0, 2, 0)) - a).norm(), 0, 1e-12);
}

// The exact segment-triangle distance against the golden-section search over the segment.
TEST(MeshMap, SegmentTriangleDistanceIsTheSearchs) {
  std::mt19937_64 rng(13);
  int piercing = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    ConvexObstacle t;
    t.kind = ConvexObstacle::Kind::triangle;
    t.a = random_point(rng, 1), t.b = random_point(rng, 1), t.c = random_point(rng, 1);
    const Vec3 p = random_point(rng, 1.5), q = random_point(rng, 1.5);
    Vec3 s1, o1, s2, o2;
    const double exact = closest_points(t, p, q, s1, o1);
    const double search = closest_points_search(t, p, q, s2, o2);
    ASSERT_NEAR(exact, search, 1e-6) << trial;
    ASSERT_LE(exact, search + 1e-9) << trial;  // never farther than a point the search found
    ASSERT_NEAR((s1 - o1).norm(), exact, 1e-9);  // the points are where the distance is
    piercing += exact == 0.0;
  }
  EXPECT_GT(piercing, 100);
}

// GJK's distance between the triangle and the box (an independent test of the same question).
double gjk_triangle_box(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& centre,
                        const Vec3& half) {
  ConvexObstacle t, box;
  t.kind = ConvexObstacle::Kind::triangle, t.a = a, t.b = b, t.c = c;
  box.kind = ConvexObstacle::Kind::box, box.a = centre - half, box.b = centre + half;
  const GjkResult g = gjk_distance([&](const Vec3& d) { return t.support(d); },
                                   [&](const Vec3& d) { return box.support(d); }, 1e-12, 200);
  return g.upper;
}

TEST(MeshMap, TriangleBoxOverlapAgreesWithGjk) {
  std::mt19937_64 rng(11);
  int overlaps = 0, apart = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec3 centre = random_point(rng, 0.3);
    const Vec3 half = (random_point(rng, 0.5).cwiseAbs().array() + 0.05).matrix();
    const Vec3 a = random_point(rng, 1), b = a + random_point(rng, 0.8),
               c = a + random_point(rng, 0.8);
    const double d = gjk_triangle_box(a, b, c, centre, half);
    if (d > 0.0 && d < 1e-6) continue;  // touching within rounding: either answer is right
    const bool overlap = triangle_box_overlap(a, b, c, centre, half);
    ASSERT_EQ(overlap, d <= 0.0) << "trial " << trial << ", distance " << d;
    (overlap ? overlaps : apart) += 1;
  }
  // Both answers were exercised.
  EXPECT_GT(overlaps, 2000);
  EXPECT_GT(apart, 2000);
}

// The grid's rule for the bounds: a centre less than `reach` inside a face is blocked.
bool near_bounds(const ObstacleMap& map, const Vec3& c, double reach) {
  for (int a = 0; a < 3; ++a)
    if (!(std::min(c[a] - map.lo[a], map.hi[a] - c[a]) >= reach)) return true;
  return false;
}

TriangleMesh slanted_mesh() {
  TriangleMesh m;
  m.vertices = {{1.03, 1.07, 0.21}, {3.91, 1.52, 1.13}, {2.22, 3.77, 2.71},  // slanted
                {0.53, 3.01, 0.4},  {0.57, 3.02, 2.6},  {0.55, 3.9, 1.4}};   // near-vertical
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  return m;
}

TEST(MeshMap, GridBlocksExactlyTheCellsATriangleOverlapsGrownByTheClearance) {
  ObstacleMap map;
  map.lo = Vec3(0, 0, 0), map.hi = Vec3(4.5, 4.5, 3.2);
  map.mesh = slanted_mesh();
  for (double clearance : {0.0, 0.04, 0.13}) {
    const double h = 0.1;
    const OccupancyGrid g(map, h, clearance);
    const double reach = clearance + 0.5 * std::sqrt(3.0) * h;  // the bounds' rule
    const auto& v = map.mesh.vertices;
    std::size_t from_mesh = 0;
    for (int k = 0; k < g.dims()[2]; ++k)
      for (int j = 0; j < g.dims()[1]; ++j)
        for (int i = 0; i < g.dims()[0]; ++i) {
          const Vec3 c = g.center(i, j, k);
          if (near_bounds(map, c, reach)) {
            ASSERT_TRUE(g.blocked(i, j, k));
            continue;
          }
          // Blocked for sure when the triangle meets the box shrunk by a rounding's worth,
          // free for sure when it stays clear of the box by that much; a vertex on a face of
          // the box (within rounding) may go either way.
          bool inside = false, touching = false;
          for (const auto& f : map.mesh.faces) {
            const Vec3 half = Vec3::Constant(0.5 * h + clearance);
            inside = inside || gjk_triangle_box(v[f[0]], v[f[1]], v[f[2]], c,
                                                half - Vec3::Constant(1e-9)) <= 0.0;
            touching = touching || gjk_triangle_box(v[f[0]], v[f[1]], v[f[2]], c, half) <= 1e-9;
          }
          from_mesh += inside;
          if (inside != touching) continue;
          const bool by_gjk = inside;
          ASSERT_EQ(g.blocked(i, j, k), by_gjk) << i << " " << j << " " << k << " c " << clearance;
          // The grid's promise: a free cell's centre keeps clearance + half a cell from the mesh.
          if (by_gjk) continue;
          for (const auto& f : map.mesh.faces) {
            ASSERT_GT(distance_to_triangle(v[f[0]], v[f[1]], v[f[2]], c), clearance + 0.5 * h);
          }
        }
    EXPECT_GT(from_mesh, 100u);
  }
}

// The rasteriser's shortcuts (slabs that hold a whole triangle share their columns' runs,
// horizontal triangles fill without clipping, the bounds' margin skipped) against the
// separating-axis test cell by cell, on random triangles of every orientation and on
// axis-aligned ones (walls, floors) as meshes of buildings have them. Cells whose verdict is
// within rounding of the boundary are not compared.
TEST(MeshMap, GridAgreesWithTheSeparatingAxisTestOnRandomAndAxisAlignedTriangles) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.3, 3.7);
  for (int trial = 0; trial < 12; ++trial) {
    ObstacleMap map;
    map.lo = Vec3(0, 0, 0), map.hi = Vec3(4, 4, 4);
    for (int t = 0; t < 6; ++t) {
      Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
      const int flat = t % 4;  // 0: any; 1, 2, 3: in a plane x, y or z = const
      if (flat > 0) b[flat - 1] = c[flat - 1] = a[flat - 1];
      const int base = static_cast<int>(map.mesh.vertices.size());
      map.mesh.vertices.insert(map.mesh.vertices.end(), {a, b, c});
      map.mesh.faces.push_back({base, base + 1, base + 2});
    }
    const double clearance = trial % 3 == 0 ? 0.0 : 0.07 * (trial % 3);
    const double h = 0.1;
    const OccupancyGrid g(map, h, clearance);
    const double reach = clearance + 0.5 * std::sqrt(3.0) * h;
    const auto& v = map.mesh.vertices;
    for (int k = 0; k < g.dims()[2]; ++k)
      for (int j = 0; j < g.dims()[1]; ++j)
        for (int i = 0; i < g.dims()[0]; ++i) {
          const Vec3 c = g.center(i, j, k);
          if (near_bounds(map, c, reach)) continue;
          const Vec3 half = Vec3::Constant(0.5 * h + clearance);
          bool inner = false, outer = false;
          for (const auto& f : map.mesh.faces) {
            inner = inner || triangle_box_overlap(v[f[0]], v[f[1]], v[f[2]], c,
                                                  half - Vec3::Constant(1e-9));
            outer = outer || triangle_box_overlap(v[f[0]], v[f[1]], v[f[2]], c,
                                                  half + Vec3::Constant(1e-9));
          }
          if (inner != outer) continue;  // within rounding of a face
          ASSERT_EQ(g.blocked(i, j, k), inner)
              << "trial " << trial << " cell " << i << " " << j << " " << k;
        }
  }
}

TEST(MeshMap, MapFileRoundTripKeepsTheMesh) {
  testing::TempDir dir;
  ObstacleMap map;
  map.lo = Vec3(0, 0, 0), map.hi = Vec3(5, 5, 3);
  map.mesh = slanted_mesh();
  write_map_file(dir.file("m.json"), map);
  const ObstacleMap back = read_map_file(dir.file("m.json"));
  ASSERT_EQ(back.mesh.faces, map.mesh.faces);
  ASSERT_EQ(back.mesh.vertices.size(), map.mesh.vertices.size());
  for (std::size_t i = 0; i < map.mesh.vertices.size(); ++i)
    EXPECT_EQ(back.mesh.vertices[i], map.mesh.vertices[i]);
  EXPECT_EQ(back.obstacle_count(), 2);
  EXPECT_EQ(back.obstacle_name(1), "mesh.faces[1]");
}

void expect_input_error(const std::string& text, const std::string& needle) {
  try {
    map_from_json(nlohmann::json::parse(text), "m.json");
    FAIL() << "no error for " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(MeshMap, BadMeshInAMapFileIsOneClearError) {
  const std::string head = R"({"format": "omnitraj-map/1", "bounds": {"min": [0,0,0], "max": [1,1,1]}, )";
  expect_input_error(head + R"("mesh": {"vertices": [[0,0,0]], "faces": [[0,0,1]]}})",
                     "m.json: mesh.faces[0][2]: must be a vertex index, 0 to 0 (got 1)");
  expect_input_error(head + R"("mesh": {"vertices": [[0,0]], "faces": []}})",
                     "mesh.vertices[0]: must have 3 numbers");
  expect_input_error(head + R"("mesh": {"vertices": [[0,0,0]], "faces": [[0,0,0.5]]}})",
                     "mesh.faces[0][2]: must be a vertex index");
  expect_input_error(head + R"("mesh": {"faces": []}})", "mesh.vertices: is required");
  expect_input_error(head + R"("mesh": {"vertices": [], "faces": [], "normals": []}})",
                     "mesh.normals: is not a known key");
}

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// One triangle (0,0,0), (100,0,0), (0,200,0) in the unit and up axis given, under a node that
// moves it by (10, 20, 30) in the file's own axes.
std::string collada(const std::string& unit, const std::string& up) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" + unit + R"("/><up_axis>)" + up + R"(</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 100 0 0 0 200 0</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <matrix>1 0 0 10 0 1 0 20 0 0 1 30 0 0 0 1</matrix><instance_geometry url="#g"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

void expect_vertices(const TriangleMesh& m, const std::vector<Vec3>& want) {
  ASSERT_EQ(m.faces.size(), 1u);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT((m.vertices[m.faces[0][k]] - want[k]).norm(), 1e-5) << k << ": "
        << m.vertices[m.faces[0][k]].transpose();
}

TEST(MeshReader, ColladaUnitsUpAxisAndNodeTransformsAreHonoured) {
  testing::TempDir dir;
  // Z up, centimetres: the file's own axes are the world's, divided by 100.
  write(dir.file("z.dae"), collada("0.01", "Z_UP"));
  expect_vertices(read_mesh_file(dir.file("z.dae")),
                  {Vec3(0.1, 0.2, 0.3), Vec3(1.1, 0.2, 0.3), Vec3(0.1, 2.2, 0.3)});
  // Y up, metres: the file's y is the world's z, and its z points to the world's -y.
  write(dir.file("y.dae"), collada("1", "Y_UP"));
  expect_vertices(read_mesh_file(dir.file("y.dae")),
                  {Vec3(10, -30, 20), Vec3(110, -30, 20), Vec3(10, -30, 220)});
  // --scale applies after the file's unit.
  MeshReadOptions o;
  o.scale = 2.0;
  expect_vertices(read_mesh_file(dir.file("z.dae"), o),
                  {Vec3(0.2, 0.4, 0.6), Vec3(2.2, 0.4, 0.6), Vec3(0.2, 4.4, 0.6)});
}

TEST(MeshReader, ObjIsTakenAsZUpUnlessToldOtherwise) {
  testing::TempDir dir;
  write(dir.file("t.obj"), "v 0 0 0\nv 1 0 0\nv 0 2 3\nf 1 2 3\n");
  expect_vertices(read_mesh_file(dir.file("t.obj")), {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 2, 3)});
  MeshReadOptions o;
  o.up_axis = "y";
  expect_vertices(read_mesh_file(dir.file("t.obj"), o),
                  {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, -3, 2)});
  // A quad is two triangles; lines and points are dropped.
  write(dir.file("q.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nl 1 3\n");
  EXPECT_EQ(read_mesh_file(dir.file("q.obj")).faces.size(), 2u);
}

void expect_mesh_error(const std::string& path, const std::string& needle,
                       const MeshReadOptions& o = {}) {
  try {
    read_mesh_file(path, o);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(MeshReader, BadFilesGetOneClearError) {
  testing::TempDir dir;
  expect_mesh_error(dir.file("none.obj"), "not a regular file");
  write(dir.file("x.notamesh"), "v 0 0 0\n");
  expect_mesh_error(dir.file("x.notamesh"), "is not a mesh format assimp reads");
  write(dir.file("empty.obj"), "");
  expect_mesh_error(dir.file("empty.obj"), "empty.obj");
  write(dir.file("lines.obj"), "v 0 0 0\nv 1 0 0\nl 1 2\n");
  expect_mesh_error(dir.file("lines.obj"), "holds no triangles");
  write(dir.file("nan.obj"), "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_mesh_error(dir.file("nan.obj"), "coordinates must be finite");
  // Declared sizes beyond the limit or beyond the file are refused before assimp reserves them.
  write(dir.file("huge.ply"),
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 100000000\nproperty list uchar int vertex_indices\n"
        "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_mesh_error(dir.file("huge.ply"), "header: declares 100000000 triangles");
  write(dir.file("short.ply"),
        "ply\nformat ascii 1.0\nelement vertex 3000\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1000\nproperty list uchar int vertex_indices\n"
        "end_header\n0 0 0\n");
  expect_mesh_error(dir.file("short.ply"), "more than its");
  std::string stl(84, '\0');
  const std::uint32_t n = 1000;
  std::memcpy(&stl[80], &n, 4);
  write(dir.file("short.stl"), stl + std::string(50, '\0'));
  expect_mesh_error(dir.file("short.stl"), "declares 1000 triangles, but the file is 134 bytes");
  write(dir.file("t.obj"), "v 0 0 0\nv 1 0 0\nv 0 2 3\nf 1 2 3\n");
  MeshReadOptions o;
  o.scale = 0.0;
  expect_mesh_error(dir.file("t.obj"), "--scale: must be a finite number > 0", o);
  o.scale = 1.0, o.up_axis = "w";
  expect_mesh_error(dir.file("t.obj"), "--up-axis: must be auto, x, y or z", o);
}

}  // namespace
}  // namespace omnitraj
