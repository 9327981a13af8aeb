// The problem reader (io/problem_reader) and the JSON file helpers (io/json_file): a valid
// file becomes exactly the expected ProblemSpec, defaults fill what is absent, and every bad
// input is one InputError naming the file, the field and the problem.
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "attitude/attitude_map.hpp"
#include "plugins/builtins.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "penalties/penalty.hpp"
#include "solvers/solver.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

using testing::TempDir;

namespace fs = std::filesystem;
using nlohmann::json;

void put(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The paper's vehicle: a 1.0 x 1.0 x 0.35 m cuboid centred on the CoM.
json cuboid() {
  json shape = json::array();
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5})
      for (double z : {-0.175, 0.175}) shape.push_back({x, y, z});
  return shape;
}

json box(double x0, double x1) {
  return {{"A", {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}},
          {"b", {x1, -x0, 2, 2, 3, 0}}};
}

// The smallest valid problem: only the required fields.
json minimal_problem() {
  return {{"format", "omnitraj-problem/1"},
          {"vehicle", {{"mass", 2.0}, {"shape", cuboid()}}},
          {"start", {{"position", {0.0, 0.0, 1.0}}}},
          {"goal", {{"position", {5.0, 0.0, 1.0}}}},
          {"corridor", {box(-1, 3), box(2, 6)}}};
}

// Every field set, to values other than the defaults (no plugins, so names are checked).
json full_problem() {
  json j = minimal_problem();
  j["name"] = "slot";
  j["description"] = "";
  j["vehicle"]["mass"] = 2.5;
  j["vehicle"]["inertia"] = {{0.07, 0.001, 0.0}, {0.001, 0.08, 0.0}, {0.0, 0.0, 0.12}};
  j["gravity"] = 9.80665;
  j["start"] = {{"position", {0.0, 0.1, 1.0}},
                {"attitude", {1.0, 1.0, 0.0, 0.0}},  // not unit: normalised
                {"velocity", {0.1, 0.2, 0.3}},
                {"acceleration", {-0.1, 0.0, 0.5}},
                {"jerk", {0.0, 0.01, 0.0}},
                {"angular_velocity", {0.0, 0.0, 0.2}}};
  j["goal"] = {{"position", {5.0, -0.1, 1.5}},
               {"attitude", {0.0, 0.0, 0.0, -2.0}},
               {"velocity", {0.0, 0.0, 0.0}},
               {"angular_velocity", {0.1, 0.0, 0.0}}};
  j["penalties"] = {{{"type", "velocity"}, {"weight", 2e4}, {"max", 1.5}},
                    {{"type", "corridor"}},
                    {{"type", "acceleration"}, {"enabled", false}, {"max", 4}},
                    {{"type", "velocity"}, {"weight", 3}, {"max", 2.0}, {"enabled", true}}};
  j["settings"] = {{"order", 3},
                   {"samples_per_piece", 32},
                   {"attitude_map", "euler_zyx"},
                   {"solver", "lbfgs"},
                   {"time_weight", 8.0},
                   {"piece_length", 0.5},
                   {"min_pieces_per_polytope", 3},
                   {"safety_margin", 0.05},
                   {"max_iterations", 500},
                   {"time_limit", 2.5},
                   {"gradient_tolerance", 1e-5},
                   {"function_tolerance", 1e-8},
                   {"memory", 8},
                   {"waypoint_norm_weight", 0.0},
                   {"constraint_tolerance", 1e-3},
                   {"check_corridor_tolerance", 0.02},
                   {"check_limit_tolerance", 0.1},
                   {"inner_waypoints", "hull"}};
  return j;
}

void expect_vec(const VecX& got, std::vector<double> want, const std::string& what) {
  ASSERT_EQ(got.size(), static_cast<Eigen::Index>(want.size())) << what;
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_DOUBLE_EQ(got[static_cast<Eigen::Index>(i)], want[i]) << what << "[" << i << "]";
}

void expect_same_settings(const Settings& a, const Settings& b) {
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(a.samples_per_piece, b.samples_per_piece);
  EXPECT_EQ(a.attitude_map, b.attitude_map);
  EXPECT_EQ(a.solver, b.solver);
  EXPECT_EQ(a.time_weight, b.time_weight);
  EXPECT_EQ(a.piece_length, b.piece_length);
  EXPECT_EQ(a.min_pieces_per_polytope, b.min_pieces_per_polytope);
  EXPECT_EQ(a.safety_margin, b.safety_margin);
  EXPECT_EQ(a.max_iterations, b.max_iterations);
  EXPECT_EQ(a.time_limit, b.time_limit);
  EXPECT_EQ(a.gradient_tolerance, b.gradient_tolerance);
  EXPECT_EQ(a.function_tolerance, b.function_tolerance);
  EXPECT_EQ(a.memory, b.memory);
  EXPECT_EQ(a.waypoint_norm_weight, b.waypoint_norm_weight);
  EXPECT_EQ(a.constraint_tolerance, b.constraint_tolerance);
  EXPECT_EQ(a.check_corridor_tolerance, b.check_corridor_tolerance);
  EXPECT_EQ(a.check_limit_tolerance, b.check_limit_tolerance);
  EXPECT_EQ(a.inner_waypoints, b.inner_waypoints);
}

void expect_same_boundary(const BoundaryState& a, const BoundaryState& b) {
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.attitude, b.attitude);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.acceleration, b.acceleration);
  EXPECT_EQ(a.jerk, b.jerk);
  EXPECT_EQ(a.angular_velocity, b.angular_velocity);
}

// ----------------------------------------------------------------------------------------
// Valid files

TEST(ProblemReader, FullFileBecomesExactlyTheExpectedSpec) {
  TempDir dir;
  const std::string path = dir.file("full.json");
  put(path, full_problem().dump(2));
  const ProblemSpec s = read_problem_file(path);

  EXPECT_EQ(s.source, path);
  EXPECT_EQ(s.vehicle.mass, 2.5);
  Mat3 J;
  J << 0.07, 0.001, 0.0, 0.001, 0.08, 0.0, 0.0, 0.0, 0.12;
  EXPECT_EQ(s.vehicle.inertia, J);
  ASSERT_EQ(s.vehicle.shape.size(), 8u);
  EXPECT_EQ(s.vehicle.shape[0], Vec3(-0.5, -0.5, -0.175));
  EXPECT_EQ(s.vehicle.shape[7], Vec3(0.5, 0.5, 0.175));
  EXPECT_EQ(s.gravity, 9.80665);

  EXPECT_EQ(s.start.position, Vec3(0.0, 0.1, 1.0));
  EXPECT_NEAR((s.start.attitude - Vec4(std::sqrt(0.5), std::sqrt(0.5), 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(s.start.velocity, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.start.acceleration, Vec3(-0.1, 0.0, 0.5));
  EXPECT_EQ(s.start.jerk, Vec3(0.0, 0.01, 0.0));
  EXPECT_EQ(s.start.angular_velocity, Vec3(0.0, 0.0, 0.2));
  EXPECT_EQ(s.goal.position, Vec3(5.0, -0.1, 1.5));
  EXPECT_EQ(s.goal.attitude, Vec4(0.0, 0.0, 0.0, -1.0));
  EXPECT_EQ(s.goal.velocity, Vec3::Zero());
  EXPECT_EQ(s.goal.acceleration, Vec3::Zero());
  EXPECT_EQ(s.goal.jerk, Vec3::Zero());
  EXPECT_EQ(s.goal.angular_velocity, Vec3(0.1, 0.0, 0.0));

  ASSERT_EQ(s.corridor.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(s.corridor[i].A.rows(), 6);
    Planes A(6, 3);
    A << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
    EXPECT_EQ(s.corridor[i].A, A);
  }
  expect_vec(s.corridor[0].b, {3, 1, 2, 2, 3, 0}, "corridor[0].b");
  expect_vec(s.corridor[1].b, {6, -2, 2, 2, 3, 0}, "corridor[1].b");

  const json given = full_problem()["penalties"];
  ASSERT_EQ(s.penalties.size(), 4u);
  const std::vector<std::string> types = {"velocity", "corridor", "acceleration", "velocity"};
  const std::vector<double> weights = {2e4, 9e4, 1e4, 3.0};  // absent: the paper's defaults
  const std::vector<bool> enabled = {true, true, false, true};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.penalties[i].type, types[i]);
    EXPECT_EQ(s.penalties[i].weight, weights[i]) << i;
    EXPECT_EQ(s.penalties[i].enabled, enabled[i]) << i;
    // The term's own keys only: name, type, weight and enabled live in the TermSpec.
    json own = given[i];
    for (const char* key : {"type", "weight", "enabled", "name"}) own.erase(key);
    EXPECT_EQ(s.penalties[i].params, own) << i;
    EXPECT_EQ(s.penalties[i].field, "penalties[" + std::to_string(i) + "]");
  }
  EXPECT_TRUE(s.plugins.empty());

  Settings want;
  want.order = 3;
  want.samples_per_piece = 32;
  want.attitude_map = "euler_zyx";
  want.solver = "lbfgs";
  want.time_weight = 8.0;
  want.piece_length = 0.5;
  want.min_pieces_per_polytope = 3;
  want.safety_margin = 0.05;
  want.max_iterations = 500;
  want.time_limit = 2.5;
  want.gradient_tolerance = 1e-5;
  want.function_tolerance = 1e-8;
  want.memory = 8;
  want.waypoint_norm_weight = 0.0;
  want.constraint_tolerance = 1e-3;
  want.check_corridor_tolerance = 0.02;
  want.check_limit_tolerance = 0.1;
  want.inner_waypoints = "hull";
  expect_same_settings(s.settings, want);
}

TEST(ProblemReader, DefaultsFillWhatIsAbsent) {
  const ProblemSpec s = parse_problem(minimal_problem(), "min.json", "");
  const Vehicle v0;
  const BoundaryState b0;
  EXPECT_EQ(s.source, "min.json");
  EXPECT_EQ(s.vehicle.mass, 2.0);
  EXPECT_EQ(s.vehicle.inertia, v0.inertia);
  EXPECT_EQ(s.vehicle.inertia, Mat3(Vec3(0.06, 0.06, 0.1).asDiagonal()));
  EXPECT_EQ(s.gravity, 9.81);
  BoundaryState start = b0, goal = b0;
  start.position = Vec3(0, 0, 1);
  goal.position = Vec3(5, 0, 1);
  expect_same_boundary(s.start, start);
  expect_same_boundary(s.goal, goal);
  EXPECT_EQ(s.start.attitude, Vec4(1, 0, 0, 0));

  const std::vector<TermSpec> d = default_penalties();
  ASSERT_EQ(s.penalties.size(), d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(s.penalties[i].type, d[i].type);
    EXPECT_EQ(s.penalties[i].weight, d[i].weight);
    EXPECT_EQ(s.penalties[i].enabled, d[i].enabled);
    EXPECT_EQ(s.penalties[i].params, d[i].params);
    EXPECT_EQ(s.penalties[i].field, d[i].field);
  }
  EXPECT_TRUE(s.plugins.empty());
  expect_same_settings(s.settings, Settings{});
  EXPECT_EQ(s.settings.order, 4);
  EXPECT_EQ(s.settings.attitude_map, "stereographic");
}

TEST(ProblemReader, PrincipalMomentsBecomeADiagonalInertia) {
  json j = minimal_problem();
  j["vehicle"]["inertia"] = {0.1, 0.2, 0.3};
  EXPECT_EQ(parse_problem(j, "p.json", "").vehicle.inertia, Mat3(Vec3(0.1, 0.2, 0.3).asDiagonal()));
}

TEST(ProblemReader, NearlySymmetricInertiaIsSymmetrised) {
  json j = minimal_problem();
  const double e = 1e-12;
  j["vehicle"]["inertia"] = {{0.1, 0.01 + e, 0}, {0.01, 0.2, 0}, {0, 0, 0.3}};
  const Mat3 J = parse_problem(j, "p.json", "").vehicle.inertia;
  EXPECT_EQ(J(0, 1), J(1, 0));
  EXPECT_NEAR(J(0, 1), 0.01 + e / 2, 1e-17);
}

TEST(ProblemReader, IntegralFloatsAreIntegersAndAShapeNeedNotContainTheOrigin) {
  json j = minimal_problem();
  j["settings"] = {{"order", 2.0}, {"samples_per_piece", 1024}, {"memory", 1}};
  for (auto& v : j["vehicle"]["shape"]) v[0] = v[0].get<double>() + 3.0;  // CoM outside
  const ProblemSpec s = parse_problem(j, "p.json", "");
  EXPECT_EQ(s.settings.order, 2);
  EXPECT_EQ(s.settings.samples_per_piece, 1024);
  EXPECT_EQ(s.settings.memory, 1);
  EXPECT_EQ(s.vehicle.shape[0], Vec3(2.5, -0.5, -0.175));
}

TEST(ProblemReader, PenaltyWeightsDefaultToThePapersForBuiltinsAndToOneElse) {
  json j = minimal_problem();
  j["plugins"] = {"libmy_term.so"};
  j["penalties"] = {{{"type", "angular_velocity"}}, {{"type", "my_term"}, {"k", 3}}};
  const ProblemSpec s = parse_problem(j, "p.json", "");
  ASSERT_EQ(s.penalties.size(), 2u);
  EXPECT_EQ(s.penalties[0].weight, 1e4);
  EXPECT_EQ(s.penalties[1].weight, 1.0);
  EXPECT_EQ(s.penalties[1].params, (json{{"k", 3}}));
}

// With plugins, a name may be one they register: the reader accepts it and
// check_registered_names (called after loading them) rejects it if it is still unknown.
TEST(ProblemReader, NamesAreCheckedAfterPluginsLoad) {
  json j = minimal_problem();
  j["plugins"] = {"libmy_term.so"};
  j["penalties"] = {{{"type", "velocity"}}, {{"type", "my_term"}}};
  j["settings"] = {{"attitude_map", "my_map"}};
  ProblemSpec s = parse_problem(j, "p.json", "");
  try {
    check_registered_names(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "p.json");
    EXPECT_EQ(e.field(), "penalties[1].type");
    EXPECT_EQ(e.problem(), "unknown penalty 'my_term' (known: " + penalties().known() + ")");
  }
  s.penalties[1].type = "corridor";
  try {
    check_registered_names(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "settings.attitude_map");
    EXPECT_EQ(e.problem(),
              "unknown attitude map 'my_map' (known: " + attitude_maps().known() + ")");
  }
  s.settings.attitude_map = "lie_algebra";
  EXPECT_NO_THROW(check_registered_names(s));
}

TEST(ProblemReader, PluginsAreResolvedAgainstTheFilesDirectory) {
  json j = minimal_problem();
  j["plugins"] = {"libs/liba.so", "/opt/omnitraj/libb.so", "../libc.so"};
  const ProblemSpec s = parse_problem(j, "p.json", "/base/dir");
  EXPECT_EQ(s.plugins, (std::vector<std::string>{"/base/dir/libs/liba.so",
                                                 "/opt/omnitraj/libb.so", "/base/libc.so"}));
  EXPECT_EQ(parse_problem(j, "p.json", "").plugins[0], "libs/liba.so");

  TempDir dir;
  put(dir.file("p.json"), j.dump());
  EXPECT_EQ(parse_problem(read_json_file(dir.file("p.json")), dir.file("p.json"),
                          dir.path().string())
                .plugins[0],
            (dir.path() / "libs/liba.so").string());
  // Reading the file loads nothing; loading its plugins (an explicit call) names plugins[0]
  // when one is missing.
  const ProblemSpec read = read_problem_file(dir.file("p.json"));
  try {
    load_problem_plugins(read);
    FAIL() << "no error for a missing plugin";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "plugins[0]");
  }
}

// A shape may name a mesh file: its convex hull's vertices become the shape, the file is
// resolved against the problem's folder, kept, and written back as the mesh (absolute).
TEST(ProblemReader, AShapeMayBeAMeshFileWhoseHullIsTheShape) {
  TempDir dir;
  std::filesystem::create_directory(dir.path() / "meshes");
  // A box of 1 x 0.8 x 0.3 m with a vertex inside it and one at a face's centre: the hull
  // keeps the eight corners only.
  std::string obj;
  for (int i = 0; i < 8; ++i)
    obj += "v " + std::to_string(i & 1 ? 0.5 : -0.5) + " " + std::to_string(i & 2 ? 0.4 : -0.4) +
           " " + std::to_string(i & 4 ? 0.15 : -0.15) + "\n";
  obj += "v 0 0 0\nv 0.5 0 0\n";
  obj += "f 1 2 4\nf 1 4 3\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 4 8\nf 3 8 7\n"
         "f 1 3 7\nf 1 7 5\nf 2 4 8\nf 2 8 6\nf 9 10 1\n";
  put(dir.file("meshes/body.obj"), obj);
  json j = minimal_problem();
  j["vehicle"]["shape"] = "meshes/body.obj";
  put(dir.file("p.json"), j.dump());
  const ProblemSpec s = read_problem_file(dir.file("p.json"));
  ASSERT_EQ(s.vehicle.shape.size(), 8u);
  for (const Vec3& v : s.vehicle.shape)
    EXPECT_NEAR(v.cwiseAbs().cwiseQuotient(Vec3(0.5, 0.4, 0.15)).minCoeff(), 1.0, 1e-12);
  ASSERT_TRUE(s.vehicle.shape_mesh.has_value());
  EXPECT_EQ(s.vehicle.shape_mesh->file, (dir.path() / "meshes/body.obj").string());
  // Written back as the mesh, read again to the same hull.
  std::filesystem::create_directory(dir.path() / "elsewhere");
  write_problem(dir.file("elsewhere/w.json"), s);
  const ProblemSpec back = read_problem_file(dir.file("elsewhere/w.json"));
  EXPECT_EQ(back.vehicle.shape, s.vehicle.shape);
  ASSERT_TRUE(back.vehicle.shape_mesh.has_value());
  EXPECT_EQ(back.vehicle.shape_mesh->file, s.vehicle.shape_mesh->file);
  // Scale and up axis: y up turns the 0.8 m side into z.
  j["vehicle"]["shape"] = {{"mesh", "meshes/body.obj"}, {"scale", 2.0}, {"up_axis", "y"}};
  put(dir.file("q.json"), j.dump());
  const ProblemSpec q = read_problem_file(dir.file("q.json"));
  double top = 0.0;
  for (const Vec3& v : q.vehicle.shape) top = std::max(top, v.z());
  EXPECT_NEAR(top, 0.8, 1e-6);  // assimp keeps coordinates as floats
  // A missing mesh names the field and the file.
  j["vehicle"]["shape"] = "meshes/none.obj";
  try {
    parse_problem(j, "p.json", dir.path().string());
    FAIL() << "no error for a missing mesh";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "vehicle.shape");
    EXPECT_NE(e.problem().find("none.obj"), std::string::npos) << e.what();
  }
  // A flat mesh has no hull.
  put(dir.file("meshes/flat.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  j["vehicle"]["shape"] = "meshes/flat.obj";
  EXPECT_THROW(parse_problem(j, "p.json", dir.path().string()), InputError);
}

// ----------------------------------------------------------------------------------------
// Bad inputs: each is one InputError with the expected file, field and problem.

struct BadInput {
  const char* name;
  std::function<void(json&)> change;
  std::string field;
  std::string problem;
  bool prefix = false;  // problem ends with a computed number: compare up to it
};

std::string known_top = "corridor, corridor_joints, description, format, goal, gravity, name, penalties, "
                        "plugins, settings, start, vehicle";
std::string known_boundary = "acceleration, angular_velocity, attitude, jerk, position, velocity";
std::string known_settings =
    "attitude_map, check_corridor_tolerance, check_limit_tolerance, constraint_tolerance, "
    "feasibility_growth, feasibility_refinement, feasibility_rounds, feasibility_time, "
    "function_tolerance, gradient_tolerance, inner_waypoints, max_iterations, memory, "
    "min_pieces_per_polytope, order, piece_length, safety_margin, samples_per_piece, solver, "
    "threads, time_limit, time_weight, waypoint_norm_weight";
const double kInf = std::numeric_limits<double>::infinity();

std::vector<BadInput> bad_inputs() {
  register_builtins();
  const std::string shape_msg = "must be 3 principal moments [Jxx, Jyy, Jzz] or a 3x3 matrix";
  return {
      {"document is an array", [](json& j) { j = json::array(); }, "",
       "must be a JSON object with \"format\": \"omnitraj-problem/1\" (got array)"},
      {"format missing", [](json& j) { j.erase("format"); }, "format",
       "is required (expected \"omnitraj-problem/1\")"},
      {"format other version", [](json& j) { j["format"] = "omnitraj-problem/2"; }, "format",
       "unsupported format \"omnitraj-problem/2\" (expected \"omnitraj-problem/1\")"},
      {"format a number", [](json& j) { j["format"] = 1; }, "format",
       "must be a string (got number)"},
      {"unknown top-level key", [](json& j) { j["vehical"] = json::object(); }, "vehical",
       "unknown key; did you mean 'vehicle'? (known: " + known_top + ")"},
      {"name not a string", [](json& j) { j["name"] = 5; }, "name",
       "must be a string (got number)"},
      {"corridor_joints an object", [](json& j) { j["corridor_joints"] = json::object(); },
       "corridor_joints",
       "must be an array of joint poses {\"position\": [x, y, z], \"attitude\": [w, x, y, z]} "
       "(got object)"},
      {"corridor joint without attitude",
       [](json& j) { j["corridor_joints"] = {{{"position", {0, 0, 1}}}}; },
       "corridor_joints[0].attitude", "is required"},
      {"corridor joint zero quaternion",
       [](json& j) { j["corridor_joints"] = {{{"position", {0, 0, 1}}, {"attitude", {0, 0, 0, 0}}}}; },
       "corridor_joints[0].attitude", "is a zero quaternion (it has no attitude to normalise)"},
      {"corridor joint unknown key",
       [](json& j) {
         j["corridor_joints"] = {{{"position", {0, 0, 1}}, {"attitude", {1, 0, 0, 0}}, {"yaw", 0}}};
       },
       "corridor_joints[0].yaw", "unknown key (known: attitude, position)"},
      {"vehicle missing", [](json& j) { j.erase("vehicle"); }, "vehicle", "is required"},
      {"vehicle an array", [](json& j) { j["vehicle"] = json::array(); }, "vehicle",
       "must be an object (got array)"},
      {"unknown vehicle key", [](json& j) { j["vehicle"]["Mass"] = 2; }, "vehicle.Mass",
       "unknown key; did you mean 'mass'? (known: actuators, inertia, mass, shape)"},
      {"mass missing", [](json& j) { j["vehicle"].erase("mass"); }, "vehicle.mass",
       "is required"},
      {"mass zero", [](json& j) { j["vehicle"]["mass"] = 0; }, "vehicle.mass",
       "must be > 0 (got 0)"},
      {"mass a string", [](json& j) { j["vehicle"]["mass"] = "2"; }, "vehicle.mass",
       "must be a number (got string)"},
      {"mass a boolean", [](json& j) { j["vehicle"]["mass"] = true; }, "vehicle.mass",
       "must be a number (got boolean)"},
      {"mass infinite", [](json& j) { j["vehicle"]["mass"] = kInf; }, "vehicle.mass",
       "must be finite (got inf)"},
      {"inertia moment negative", [](json& j) { j["vehicle"]["inertia"] = {0.06, -0.1, 0.1}; },
       "vehicle.inertia[1]", "must be > 0 (got -0.1)"},
      {"inertia of 2 entries", [](json& j) { j["vehicle"]["inertia"] = {0.06, 0.1}; },
       "vehicle.inertia", shape_msg + " (got 2 entries)"},
      {"inertia a number", [](json& j) { j["vehicle"]["inertia"] = 0.1; }, "vehicle.inertia",
       shape_msg + " (got number)"},
      {"inertia row too short",
       [](json& j) { j["vehicle"]["inertia"] = {{1, 0, 0}, {0, 1}, {0, 0, 1}}; },
       "vehicle.inertia[1]", "must be an array of 3 numbers (got 2)"},
      {"inertia matrix entry infinite",
       [](json& j) { j["vehicle"]["inertia"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, -kInf}}; },
       "vehicle.inertia[2][2]", "must be finite (got -inf)"},
      {"inertia not symmetric",
       [](json& j) { j["vehicle"]["inertia"] = {{1, 0.25, 0}, {0.5, 1, 0}, {0, 0, 1}}; },
       "vehicle.inertia", "must be symmetric (element [0][1] is 0.25 but [1][0] is 0.5)"},
      {"inertia indefinite",
       [](json& j) { j["vehicle"]["inertia"] = {{1, 2, 0}, {2, 1, 0}, {0, 0, 1}}; },
       "vehicle.inertia", "is not positive definite (smallest eigenvalue -", true},
      {"inertia singular",
       [](json& j) { j["vehicle"]["inertia"] = {{1, 1, 0}, {1, 1, 0}, {0, 0, 1}}; },
       "vehicle.inertia", "is not positive definite (smallest eigenvalue ", true},
      {"shape missing", [](json& j) { j["vehicle"].erase("shape"); }, "vehicle.shape",
       "is required"},
      {"shape an object without a mesh", [](json& j) { j["vehicle"]["shape"] = json::object(); },
       "vehicle.shape.mesh", "is required"},
      {"shape a number", [](json& j) { j["vehicle"]["shape"] = 3; },
       "vehicle.shape", "must be an array of vertices [x, y, z] (got number)"},
      {"vertex of 2 numbers", [](json& j) { j["vehicle"]["shape"][3] = {0.5, 0.5}; },
       "vehicle.shape[3]", "must be an array of 3 numbers (got 2)"},
      {"vertex coordinate a string", [](json& j) { j["vehicle"]["shape"][2][1] = "x"; },
       "vehicle.shape[2][1]", "must be a number (got string)"},
      {"shape of 3 vertices",
       [](json& j) { j["vehicle"]["shape"] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}; },
       "vehicle.shape", "needs at least 4 vertices (got 3)"},
      {"shape coplanar",
       [](json& j) {
         j["vehicle"]["shape"] = {{-1, -1, 0.1}, {1, -1, 0.1}, {1, 1, 0.1}, {-1, 1, 0.1}, {0, 0, 0.1}};
       },
       "vehicle.shape", "degenerate shape: the vertices are coplanar"},
      {"shape collinear",
       [](json& j) { j["vehicle"]["shape"] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {-1, -1, -1}}; },
       "vehicle.shape", "degenerate shape: the vertices are collinear"},
      {"shape a single point repeated",
       [](json& j) { j["vehicle"]["shape"] = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}; },
       "vehicle.shape", "degenerate shape: all vertices coincide"},
      {"gravity negative", [](json& j) { j["gravity"] = -9.81; }, "gravity",
       "must be >= 0 (got -9.81)"},
      {"start missing", [](json& j) { j.erase("start"); }, "start", "is required"},
      {"start position missing", [](json& j) { j["start"].erase("position"); },
       "start.position", "is required"},
      {"goal position of 2 numbers", [](json& j) { j["goal"]["position"] = {1, 2}; },
       "goal.position", "must be an array of 3 numbers (got 2)"},
      {"goal velocity a string", [](json& j) { j["goal"]["velocity"] = "fast"; },
       "goal.velocity", "must be an array of 3 numbers (got string)"},
      {"start velocity infinite", [](json& j) { j["start"]["velocity"] = {kInf, 0, 0}; },
       "start.velocity[0]", "must be finite (got inf)"},
      {"zero quaternion", [](json& j) { j["start"]["attitude"] = {0, 0, 0, 0}; },
       "start.attitude", "is a zero quaternion (it has no attitude to normalise)"},
      {"quaternion of 3 numbers", [](json& j) { j["goal"]["attitude"] = {1, 0, 0}; },
       "goal.attitude", "must be an array of 4 numbers (got 3)"},
      {"unknown start key", [](json& j) { j["start"]["angular_velocty"] = {0, 0, 0}; },
       "start.angular_velocty",
       "unknown key; did you mean 'angular_velocity'? (known: " + known_boundary + ")"},
      {"unknown goal key without a near match", [](json& j) { j["goal"]["yaw"] = 1; },
       "goal.yaw", "unknown key (known: " + known_boundary + ")"},
      {"corridor missing", [](json& j) { j.erase("corridor"); }, "corridor", "is required"},
      {"corridor empty", [](json& j) { j["corridor"] = json::array(); }, "corridor",
       "must contain at least one polytope"},
      {"corridor an object", [](json& j) { j["corridor"] = box(0, 1); }, "corridor",
       "must be an array of polytopes {\"A\": [...], \"b\": [...]} (got object)"},
      {"polytope a number", [](json& j) { j["corridor"][1] = 3; }, "corridor[1]",
       "must be an object (got number)"},
      {"unknown polytope key", [](json& j) { j["corridor"][0]["B"] = {1}; }, "corridor[0].B",
       "unknown key; did you mean 'b'? (known: A, b)"},
      {"A missing", [](json& j) { j["corridor"][1].erase("A"); }, "corridor[1].A",
       "is required"},
      {"A empty", [](json& j) { j["corridor"][0]["A"] = json::array(); j["corridor"][0]["b"] = json::array(); },
       "corridor[0].A", "must have at least one row"},
      {"row of A of length 2", [](json& j) { j["corridor"][1]["A"][1] = {1, 0}; },
       "corridor[1].A[1]", "must be an array of 3 numbers (got 2)"},
      {"row of A zero", [](json& j) { j["corridor"][0]["A"][2] = {0, 0, 0}; },
       "corridor[0].A[2]", "is a zero normal (a row must not be [0, 0, 0])"},
      {"b missing", [](json& j) { j["corridor"][0].erase("b"); }, "corridor[0].b",
       "is required"},
      {"b shorter than A", [](json& j) { j["corridor"][0]["b"].erase(5); }, "corridor[0].b",
       "has 5 entries but A has 6 rows"},
      {"b entry a string", [](json& j) { j["corridor"][1]["b"][3] = "1"; }, "corridor[1].b[3]",
       "must be a number (got string)"},
      {"b entry infinite", [](json& j) { j["corridor"][1]["b"][0] = kInf; }, "corridor[1].b[0]",
       "must be finite (got inf)"},
      {"penalty a string", [](json& j) { j["penalties"] = {"velocity"}; }, "penalties[0]",
       "must be an object (got string)"},
      {"penalty type missing", [](json& j) { j["penalties"] = {{{"weight", 1}}}; },
       "penalties[0].type", "is required"},
      {"penalty type unknown",
       [](json& j) { j["penalties"] = {{{"type", "velocity"}}, {{"type", "velocityy"}}}; },
       "penalties[1].type",
       "unknown penalty 'velocityy' (known: " + penalties().known() + ")"},
      {"penalty weight zero",
       [](json& j) { j["penalties"] = {{{"type", "corridor"}, {"weight", 0}}}; },
       "penalties[0].weight", "must be > 0 (got 0)"},
      {"penalty enabled a string",
       [](json& j) { j["penalties"] = {{{"type", "corridor"}, {"enabled", "yes"}}}; },
       "penalties[0].enabled", "must be true or false (got string)"},
      {"penalty max negative",
       [](json& j) {
         j["penalties"] = {{{"type", "corridor"}}, {{"type", "velocity"}, {"max", -1}}};
       },
       "penalties[1].max", "must be > 0 (got -1)"},
      {"plugins a string", [](json& j) { j["plugins"] = "liba.so"; }, "plugins",
       "must be an array of paths of shared libraries (got string)"},
      {"plugin path a number", [](json& j) { j["plugins"] = {3}; }, "plugins[0]",
       "must be a string (got number)"},
      {"plugin path empty", [](json& j) { j["plugins"] = {"a.so", ""}; }, "plugins[1]",
       "must not be empty"},
      {"settings a string", [](json& j) { j["settings"] = "fast"; }, "settings",
       "must be an object (got string)"},
      {"unknown settings key", [](json& j) { j["settings"]["ordr"] = 4; }, "settings.ordr",
       "unknown key; did you mean 'order'? (known: " + known_settings + ")"},
      {"order 5", [](json& j) { j["settings"]["order"] = 5; }, "settings.order",
       "unsupported order 5 (supported: 2, 3, 4)"},
      {"order 3.5", [](json& j) { j["settings"]["order"] = 3.5; }, "settings.order",
       "unsupported order 3.5 (supported: 2, 3, 4)"},
      {"order a string", [](json& j) { j["settings"]["order"] = "4"; }, "settings.order",
       "must be a number (got string)"},
      {"samples_per_piece 0", [](json& j) { j["settings"]["samples_per_piece"] = 0; },
       "settings.samples_per_piece", "must be between 1 and 1024 (got 0)"},
      {"samples_per_piece 1025", [](json& j) { j["settings"]["samples_per_piece"] = 1025; },
       "settings.samples_per_piece", "must be between 1 and 1024 (got 1025)"},
      {"memory not an integer", [](json& j) { j["settings"]["memory"] = 4.5; },
       "settings.memory", "must be an integer (got 4.5)"},
      {"max_iterations 0", [](json& j) { j["settings"]["max_iterations"] = 0; },
       "settings.max_iterations", "must be >= 1 (got 0)"},
      {"max_iterations beyond int", [](json& j) { j["settings"]["max_iterations"] = 1e10; },
       "settings.max_iterations", "must be >= 1 (got 10000000000.0)"},
      {"inner_waypoints unknown", [](json& j) { j["settings"]["inner_waypoints"] = "convex"; },
       "settings.inner_waypoints", "must be \"free\" or \"hull\" (got \"convex\")"},
      {"inner_waypoints not a name", [](json& j) { j["settings"]["inner_waypoints"] = 1; },
       "settings.inner_waypoints", "must be a string (got number)"},
      {"min_pieces_per_polytope 0",
       [](json& j) { j["settings"]["min_pieces_per_polytope"] = 0; },
       "settings.min_pieces_per_polytope", "must be between 1 and 1000 (got 0)"},
      {"time_weight negative", [](json& j) { j["settings"]["time_weight"] = -1; },
       "settings.time_weight", "must be > 0 (got -1)"},
      {"time_limit zero", [](json& j) { j["settings"]["time_limit"] = 0.0; },
       "settings.time_limit", "must be > 0 (got 0.0)"},
      {"gradient_tolerance zero", [](json& j) { j["settings"]["gradient_tolerance"] = 0; },
       "settings.gradient_tolerance", "must be > 0 (got 0)"},
      {"constraint_tolerance zero", [](json& j) { j["settings"]["constraint_tolerance"] = 0; },
       "settings.constraint_tolerance", "must be > 0 (got 0)"},
      {"safety_margin negative", [](json& j) { j["settings"]["safety_margin"] = -0.01; },
       "settings.safety_margin", "must be >= 0 (got -0.01)"},
      {"check_limit_tolerance a boolean",
       [](json& j) { j["settings"]["check_limit_tolerance"] = false; },
       "settings.check_limit_tolerance", "must be a number (got boolean)"},
      {"attitude map unknown", [](json& j) { j["settings"]["attitude_map"] = "quaternion"; },
       "settings.attitude_map",
       "unknown attitude map 'quaternion' (known: " + attitude_maps().known() + ")"},
      {"solver unknown", [](json& j) { j["settings"]["solver"] = "simplex"; }, "settings.solver",
       "unknown solver 'simplex' (known: " + solvers().known() + ")"},
      {"solver empty", [](json& j) { j["settings"]["solver"] = ""; }, "settings.solver",
       "must not be empty"},
  };
}

TEST(ProblemReader, EachBadInputIsOneClearError) {
  const std::vector<BadInput> cases = bad_inputs();
  ASSERT_GE(cases.size(), 30u);
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.name);
    json j = full_problem();
    c.change(j);
    try {
      parse_problem(j, "bad.json", "/base");
      ADD_FAILURE() << "accepted: " << c.name;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.json");
      EXPECT_EQ(e.field(), c.field);
      if (c.prefix) {
        EXPECT_EQ(e.problem().substr(0, c.problem.size()), c.problem) << e.problem();
      } else {
        EXPECT_EQ(e.problem(), c.problem);
      }
      const std::string where = c.field.empty() ? "" : ": " + c.field;
      EXPECT_EQ(std::string(e.what()), "bad.json" + where + ": " + e.problem());
    }
  }
}

// Every case must start from a valid problem, or the table would prove nothing.
TEST(ProblemReader, TheBadInputsStartFromValidProblems) {
  EXPECT_NO_THROW(parse_problem(full_problem(), "full.json", ""));
  EXPECT_NO_THROW(parse_problem(minimal_problem(), "min.json", ""));
}

// ----------------------------------------------------------------------------------------
// Errors found in the text of the file

InputError error_reading(const std::string& path) {
  try {
    read_problem_file(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error reading " << path;
  return InputError("", "", "");
}

TEST(ProblemReader, ParseErrorReportsLineAndColumn) {
  TempDir dir;
  const std::string path = dir.file("problem.json");
  put(path, "{\n  \"format\": \"omnitraj-problem/1\",\n  \"gra\" 9.81\n}\n");
  const InputError e = error_reading(path);
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.field(), "");
  // The position is the end of the offending token, 9.81.
  const std::string want = "line 3, column 12: syntax error";
  EXPECT_EQ(e.problem().substr(0, want.size()), want) << e.problem();
  EXPECT_NE(e.problem().find("expected ':'"), std::string::npos) << e.problem();
  EXPECT_EQ(std::string(e.what()).substr(0, path.size() + 2), path + ": ");

  put(path, "{\"a\": [1, 2,\n");
  EXPECT_EQ(error_reading(path).problem().substr(0, 16), "line 2, column 1");
  put(path, "");
  EXPECT_EQ(error_reading(path).problem().substr(0, 16), "line 1, column 1");
}

TEST(ProblemReader, HugeNumbersInTheTextAreNotFinite) {
  TempDir dir;
  const std::string path = dir.file("p.json");
  put(path, "{\"format\": \"omnitraj-problem/1\",\n \"vehicle\": {\"mass\": 1e999}}");
  InputError e = error_reading(path);
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.field(), "vehicle.mass");
  EXPECT_EQ(e.problem(), "must be finite (1e999 at line 2, column 26 is out of the range of a double)");
  put(path, "{\"corridor\": [{\"b\": [1, -1e400]}]}");
  e = error_reading(path);
  EXPECT_EQ(e.field(), "corridor[0].b[1]");
  EXPECT_EQ(e.problem(), "must be finite (-1e400 at line 1, column 30 is out of the range of a double)");
}

TEST(ProblemReader, RepeatedKeysAreErrors) {
  TempDir dir;
  const std::string path = dir.file("p.json");
  std::string text = minimal_problem().dump();
  text.replace(text.find("\"mass\":"), 7, "\"mass\":1,\"mass\":");
  put(path, text);
  InputError e = error_reading(path);
  EXPECT_EQ(e.field(), "vehicle.mass");
  EXPECT_EQ(e.problem(), "appears more than once in its object");

  e = InputError("", "", "");
  try {
    parse_json_text("{\"corridor\": [{\"A\": [[1,0,0]]}, {\"A\": [], \"b\": [], \"b\": [1]}]}",
                    "c.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& x) {
    e = x;
  }
  EXPECT_EQ(e.file(), "c.json");
  EXPECT_EQ(e.field(), "corridor[1].b");
}

TEST(ProblemReader, MissingOrUnreadableFiles) {
  TempDir dir;
  InputError e = error_reading(dir.file("absent.json"));
  EXPECT_EQ(e.file(), dir.file("absent.json"));
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.problem(), "cannot read: no such file or directory");
  e = error_reading(dir.path().string());
  EXPECT_EQ(e.problem(), "cannot read: is a directory");
}

// ----------------------------------------------------------------------------------------
// Atomic writes

InputError error_writing(const std::string& path, const std::string& text) {
  try {
    write_file_atomically(path, text);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error writing " << path;
  return InputError("", "", "");
}

TEST(AtomicWrite, CreatesAndReplacesLeavingNoTemporaryFile) {
  TempDir dir;
  const std::string path = dir.file("out.json");
  write_file_atomically(path, "first\n");
  EXPECT_EQ(slurp(path), "first\n");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  write_file_atomically(path, std::string(100000, 'x'));
  EXPECT_EQ(slurp(path), std::string(100000, 'x'));
  struct stat st;
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);  // an existing file keeps its permissions
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.json"});
}

TEST(AtomicWrite, MissingDirectoryIsAClearErrorAndTouchesNothing) {
  TempDir dir;
  const std::string old_file = dir.file("out.json");
  put(old_file, "old");
  const std::string path = dir.file("missing/out.json");
  const InputError e = error_writing(path, "new");
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.problem(), "cannot write: directory '" + dir.file("missing") + "' does not exist");
  EXPECT_EQ(slurp(old_file), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.json"});

  const InputError f = error_writing(dir.file("out.json/x.json"), "new");
  EXPECT_EQ(f.problem(), "cannot write: '" + old_file + "' is not a directory");
  EXPECT_EQ(slurp(old_file), "old");
}

TEST(AtomicWrite, ATargetThatIsADirectoryIsLeftAlone) {
  TempDir dir;
  fs::create_directory(dir.file("out.json"));
  put(dir.file("out.json/inner"), "keep");
  const InputError e = error_writing(dir.file("out.json"), "new");
  EXPECT_EQ(e.problem(), "cannot write: is a directory");
  EXPECT_EQ(slurp(dir.file("out.json/inner")), "keep");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.json"});
}

// A write that fails half-way (here: the file size limit, which binds root too) must leave the
// old content in place and remove the temporary file.
TEST(AtomicWrite, AFailedWriteKeepsTheOldContent) {
  TempDir dir;
  const std::string path = dir.file("out.json");
  put(path, "old content");
  struct rlimit saved;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  struct rlimit small = saved;
  small.rlim_cur = 1000;
  auto previous = ::signal(SIGXFSZ, SIG_IGN);  // get EFBIG instead of being killed
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string problem;
  try {
    write_file_atomically(path, std::string(5000, 'n'));
  } catch (const InputError& e) {
    problem = e.problem();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  ::signal(SIGXFSZ, previous);
  EXPECT_EQ(problem, "cannot write: file too large");
  EXPECT_EQ(slurp(path), "old content");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.json"});
}

TEST(JsonFile, ReadsWhatWasWritten) {
  TempDir dir;
  const json j = full_problem();
  write_file_atomically(dir.file("p.json"), j.dump(2));
  EXPECT_EQ(read_json_file(dir.file("p.json")), j);
}

}  // namespace
}  // namespace omnitraj
