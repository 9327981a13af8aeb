// Worlds and bodies from the command line: `map --from` on each kind of world file (a mesh in
// each format the generator writes, an OctoMap, a cloud) gives the map the library gives;
// `corridor` plans in a mesh world for the body given by --vehicle (a mesh whose hull is the
// shape) or --template (its attitudes, terms and settings too), and the problem file says so;
// `bench worlds` runs, verifies its runs with the check against the mesh, and refuses bad
// options; bad world files are one clear error with nothing written.
#include <fstream>

#include <gtest/gtest.h>

#include "frontend/mesh_worlds.hpp"
#include "frontend/mesh_writer.hpp"
#include "frontend/octomap_writer.hpp"
#include "frontend/world_reader.hpp"
#include "io/problem_reader.hpp"
#include "support/run_binary.hpp"

namespace omnitraj {
namespace {

using testing::read_json;
using testing::run_omnitraj;
using testing::shell_quote;
using testing::TempDir;

TEST(WorldsCli, MapFromEachWorldFileIsTheLibrarysMap) {
  TempDir dir;
  const MeshWorld w = make_world("rooms", 3);
  for (const char* ext : {"obj", "stl", "ply", "dae"}) {
    const std::string mesh = dir.file(std::string("w.") + ext);
    write_mesh_file(mesh, w.map.mesh);
    const auto r = run_omnitraj(dir, "map --from " + shell_quote(mesh) + " -o " +
                                         shell_quote(dir.file("m.json")) + " --padding 0.5");
    ASSERT_EQ(r.exit_code, 0) << ext << ": " << r.err;
    EXPECT_NE(r.out.find(std::to_string(w.map.mesh.faces.size()) + " triangles"), std::string::npos)
        << r.out;
    CloudMapOptions o;
    o.padding = 0.5;
    const ObstacleMap lib = load_world(mesh, o);
    const ObstacleMap cli = read_map_file(dir.file("m.json"));
    EXPECT_EQ(cli.mesh.faces, lib.mesh.faces) << ext;
    EXPECT_EQ(cli.lo, lib.lo);
    EXPECT_EQ(cli.hi, lib.hi);
  }
  write_octomap(dir.file("w.bt"), w.map, 0.1);
  const auto r = run_omnitraj(dir, "map --from " + shell_quote(dir.file("w.bt")) + " -o " +
                                       shell_quote(dir.file("o.json")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ObstacleMap from_lib = read_map_file(dir.file("o.json"));
  EXPECT_GT(from_lib.boxes.size(), 10u);
  // `omnitraj world ... -o W.bt` writes the same OctoMap.
  const auto made = run_omnitraj(dir, "world rooms --seed 3 -q -o " + shell_quote(dir.file("c.bt")));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  ASSERT_EQ(run_omnitraj(dir, "map --from " + shell_quote(dir.file("c.bt")) + " -o " +
                                  shell_quote(dir.file("c.json"))).exit_code, 0);
  EXPECT_EQ(read_map_file(dir.file("c.json")).boxes.size(), from_lib.boxes.size());
}

TEST(WorldsCli, BadWorldFilesAreOneErrorAndWriteNothing) {
  TempDir dir;
  std::ofstream(dir.file("bad.obj")) << "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir.file("bad.bt")) << "# Octomap OcTree binary file\nid OcTree\nsize 3\nres 0\ndata\n";
  for (const char* f : {"bad.obj", "bad.bt", "missing.dae"}) {
    const auto r = run_omnitraj(dir, std::string("map --from ") + shell_quote(dir.file(f)) +
                                         " -o " + shell_quote(dir.file("m.json")));
    EXPECT_EQ(r.exit_code, 2) << f;
    EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("m.json"))) << f;
  }
  const auto r = run_omnitraj(dir, "map --from-cloud " + shell_quote(dir.file("bad.obj")) +
                                       " --from " + shell_quote(dir.file("bad.obj")) + " -o " +
                                       shell_quote(dir.file("m.json")));
  EXPECT_EQ(r.exit_code, 2);
}

// A box mesh of 0.8 x 0.6 x 0.2 m as the vehicle's shape file.
void write_body_obj(const std::string& path) {
  std::ofstream f(path);
  for (int i = 0; i < 8; ++i)
    f << "v " << (i & 1 ? 0.4 : -0.4) << " " << (i & 2 ? 0.3 : -0.3) << " " << (i & 4 ? 0.1 : -0.1) << "\n";
  f << "f 1 2 4\nf 1 4 3\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 4 8\nf 3 8 7\nf 1 3 7\nf 1 7 5\n"
       "f 2 4 8\nf 2 8 6\n";
}

TEST(WorldsCli, CorridorPlansForTheUsersBody) {
  TempDir dir;
  const MeshWorld w = make_world("rooms", 1);
  write_map_file(dir.file("rooms.json"), w.map);
  write_body_obj(dir.file("body.obj"));
  std::ofstream(dir.file("vehicle.json"))
      << R"({"mass": 1.2, "inertia": [0.02, 0.02, 0.03], "shape": "body.obj"})";
  const auto r = run_omnitraj(dir, "corridor " + shell_quote(dir.file("rooms.json")) +
                                       " --vehicle " + shell_quote(dir.file("vehicle.json")) +
                                       " --safety-margin 0.004 -o " + shell_quote(dir.file("p.json")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the vehicle of"), std::string::npos) << r.out;
  const ProblemSpec p = read_problem_file(dir.file("p.json"));
  EXPECT_EQ(p.vehicle.mass, 1.2);
  ASSERT_TRUE(p.vehicle.shape_mesh.has_value());
  EXPECT_EQ(p.vehicle.shape.size(), 8u);
  EXPECT_EQ(p.settings.safety_margin, 0.004);

  // A template: its attitudes (a yaw of 90 degrees at both ends) and its terms come along.
  nlohmann::json t = read_json(dir.file("p.json"));
  const double h = std::sqrt(0.5);
  t["start"]["attitude"] = {h, 0, 0, h};
  t["goal"]["attitude"] = {h, 0, 0, h};
  t["penalties"] = nlohmann::json::array({{{"type", "corridor"}, {"weight", 5000.0}}});
  std::ofstream(dir.file("template.json")) << t.dump();
  const auto q = run_omnitraj(dir, "corridor " + shell_quote(dir.file("rooms.json")) +
                                       " --template " + shell_quote(dir.file("template.json")) +
                                       " -o " + shell_quote(dir.file("q.json")));
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const ProblemSpec s = read_problem_file(dir.file("q.json"));
  EXPECT_NEAR(s.start.attitude[3], h, 1e-12);
  EXPECT_NEAR(s.goal.attitude[3], h, 1e-12);
  ASSERT_EQ(s.penalties.size(), 1u);
  EXPECT_EQ(s.penalties[0].weight, 5000.0);

  const auto both = run_omnitraj(dir, "corridor " + shell_quote(dir.file("rooms.json")) +
                                          " --template " + shell_quote(dir.file("template.json")) +
                                          " --vehicle " + shell_quote(dir.file("vehicle.json")) +
                                          " -o " + shell_quote(dir.file("z.json")));
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("z.json")));
}

// The demo for a vehicle whose shape is a mesh: planned, checked, and its figures drawn from the
// hull the problem file carries beside the mesh's name.
TEST(WorldsCli, TheDemoFliesAMeshVehicle) {
  TempDir dir;
  write_body_obj(dir.file("body.obj"));
  std::ofstream(dir.file("vehicle.json"))
      << R"({"mass": 1.2, "inertia": [0.02, 0.02, 0.03], "shape": "body.obj"})";
  const auto r = run_omnitraj(dir, "demo --vehicle " + shell_quote(dir.file("vehicle.json")) +
                                       " --out " + shell_quote(dir.file("demo")));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json p = read_json(dir.file("demo/problem.json"));
  const nlohmann::json& shape = p.at("vehicle").at("shape");
  ASSERT_TRUE(shape.is_object() && shape.contains("hull")) << shape.dump();
  EXPECT_EQ(shape.at("hull").size(), 8u);
  EXPECT_TRUE(std::filesystem::exists(dir.file("demo/swept_body.obj")));
  // Figures when this machine has matplotlib (CI's does; the demo says it skipped them
  // otherwise), and never a figure script that failed.
  EXPECT_EQ(r.out.find("FAILED"), std::string::npos) << r.out;
  if (r.out.find("view_3d.png") != std::string::npos)
    EXPECT_TRUE(std::filesystem::exists(dir.file("demo/view_3d.png")));
}

TEST(WorldsCli, BenchWorldsVerifiesItsRunsAgainstTheMesh) {
  TempDir dir;
  const auto r = run_omnitraj(dir, "bench worlds --kinds rooms,thin_walls --seeds 1 -q --jsonl " +
                                       shell_quote(dir.file("rows.jsonl")));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::ifstream in(dir.file("rows.jsonl"));
  std::string line;
  int rows = 0, verified = 0;
  while (std::getline(in, line)) {
    const auto row = nlohmann::json::parse(line);
    ++rows;
    verified += row["verified"].get<bool>();
    EXPECT_EQ(row["label"], "passable");
    if (row["verified"].get<bool>()) EXPECT_TRUE(row["collision_free"].get<bool>());
    EXPECT_FALSE(row["false_claim"].get<bool>());
  }
  EXPECT_GT(rows, 3);
  EXPECT_GE(verified * 100, 95 * rows);
  EXPECT_EQ(run_omnitraj(dir, "bench worlds --kinds moon").exit_code, 2);
  EXPECT_EQ(run_omnitraj(dir, "bench worlds --labels easy").exit_code, 2);
}

}  // namespace
}  // namespace omnitraj
