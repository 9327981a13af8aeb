// Plugins: loading (and refusing, with one clear error naming the file) shared libraries built
// from examples/plugins/ and tests/plugins/ (the test plugins), through the library and
// through the real program: a missing file, a library that is no plugin, another ABI, another
// omnitraj version, another type layout, a clashing name (a plugin is refused as a whole);
// "plugins" in a problem file relative to it; --plugin on every command; a plugin's
// attitude map and solver in use; and the example terms changing the planned trajectory in the
// expected direction (measured on the written samples).
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plugins/builtins.hpp"
#include "core/error.hpp"
#include "planner/planner.hpp"
#include "plugins/plugin_api.hpp"  // OMNITRAJ_PLUGIN_ABI_VERSION
#include "plugins/plugin_loader.hpp"
#include "io/problem_reader.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

using testing::TempDir;

namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------- files and the program

fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }
// The plugins cmake/omnitrajInTreePlugins.cmake and tests/plugins/ build, in <build>/plugins.
std::string plugin(const std::string& name) {
  return (bin_dir().parent_path() / "plugins" / ("lib" + name + ".so")).string();
}
fs::path source_dir() {
  const char* s = std::getenv("OMNITRAJ_SOURCE_DIR");
  return s && *s ? fs::path(s) : bin_dir().parent_path().parent_path();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};
CliRun omnitraj(const TempDir& dir, const std::string& args) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = quote((bin_dir() / "omnitraj").string()) + " " + args + " >" +
                          quote(out) + " 2>" + quote(err);
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

json example(const std::string& name) {
  return json::parse(slurp(source_dir() / "examples" / "plugins" / name / "problem.json"));
}
void put(const std::string& path, const json& j) { std::ofstream(path) << j.dump(2); }

class Environment : public ::testing::Environment {
 public:
  void SetUp() override { register_builtins(); }
};
const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new Environment);

// ---------------------------------------------------------------- the loader (in process)

// The problem text of the InputError load_plugin throws for `path`.
std::string load_error(const std::string& path, std::string* field = nullptr) {
  try {
    load_plugin(path, "", "--plugin");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "");
    if (field) *field = e.field();
    return e.problem();
  }
  return "(loaded)";
}

TEST(PluginLoader, LoadsAnExampleOnceAndItsTermsAreRegistered) {
  const LoadedPlugin& p = load_plugin(plugin("clearance"));
  EXPECT_EQ(p.name, "clearance");
  EXPECT_EQ(p.omnitraj_version, "0.1.0");
  EXPECT_EQ(p.penalties, std::vector<std::string>{"clearance"});
  EXPECT_TRUE(p.attitude_maps.empty() && p.solvers.empty());
  ASSERT_TRUE(penalties().contains("clearance"));
  bool described = false;
  for (const auto& e : penalties().entries())
    if (e.name == "clearance") described = e.description.find("[plugin clearance]") != std::string::npos;
  EXPECT_TRUE(described);
  // The same file again, also through another spelling of its path: a no-op.
  const std::string other = (fs::path(plugin("clearance")).parent_path() / "." /
                             "libclearance.so").string();
  EXPECT_EQ(&load_plugin(other), &p);
  int count = 0;
  for (const auto& l : loaded_plugins()) count += l.name == "clearance";
  EXPECT_EQ(count, 1);
}

TEST(PluginLoader, RefusesWhatIsNotAPluginNamingTheFile) {
  TempDir dir;
  std::string field;
  EXPECT_EQ(load_error(dir.file("nope.so"), &field),
            "cannot load plugin '" + dir.file("nope.so") + "': the file does not exist");
  EXPECT_EQ(field, "--plugin");
  EXPECT_EQ(load_error(dir.path().string()),
            "cannot load plugin '" + dir.path().string() + "': it is a directory, not a shared library");
  std::ofstream(dir.file("text.so")) << "not a library\n";
  EXPECT_NE(load_error(dir.file("text.so")).find("': not a loadable shared library ("),
            std::string::npos);
  EXPECT_EQ(load_error(plugin("test_no_entry")),
            "cannot load plugin '" + plugin("test_no_entry") +
                "': it is not an omnitraj plugin: it has no 'omnitraj_plugin_entry' entry point "
                "(a plugin defines it with OMNITRAJ_PLUGIN from plugins/plugin_api.hpp)");
  EXPECT_EQ(load_error(""), "cannot load plugin '': the path is empty");
}

TEST(PluginLoader, RefusesAPluginBuiltForAnotherOmnitraj) {
  const std::string abi = load_error(plugin("test_other_abi"));
  // The foreign build's ABI is ours + 100 (tests/plugins/CMakeLists.txt).
  const int ours = OMNITRAJ_PLUGIN_ABI_VERSION;
  EXPECT_NE(abi.find("it was built for omnitraj plugin ABI " + std::to_string(ours + 100) +
                     ", but this omnitraj (0.1.0) has plugin ABI " + std::to_string(ours) +
                     ": rebuild the plugin against this omnitraj"),
            std::string::npos)
      << abi;
  const std::string version = load_error(plugin("test_other_version"));
  EXPECT_NE(version.find("it was built against omnitraj 0.0.1, but this is omnitraj 0.1.0"),
            std::string::npos)
      << version;
  // The clearance example compiled with another Eigen alignment: same ABI and version, but its
  // SampleState has another layout; loading it would corrupt memory, so it is refused.
  const std::string layout = load_error(plugin("test_unaligned"));
  EXPECT_NE(layout.find("different layout of the types it shares with omnitraj"), std::string::npos)
      << layout;
  EXPECT_NE(layout.find("SampleState"), std::string::npos) << layout;
  for (const auto& l : loaded_plugins()) EXPECT_NE(l.name, "foreign");
}

TEST(PluginLoader, AClashingNameRefusesThePluginAsAWhole) {
  EXPECT_EQ(load_error(plugin("test_clash")),
            "cannot load plugin '" + plugin("test_clash") +
                "': penalty 'velocity' is already registered (built in); a plugin cannot replace "
                "a registered name, choose another one");
  EXPECT_FALSE(penalties().contains("clash_first"));  // its other name was not kept either

  // A second copy of a loaded plugin, in another file, clashes with the first.
  load_plugin(plugin("clearance"));
  TempDir dir;
  fs::copy_file(plugin("clearance"), dir.file("libclearance_copy.so"));
  const std::string copy = load_error(dir.file("libclearance_copy.so"));
  EXPECT_NE(copy.find("penalty 'clearance' is already registered (by plugin 'clearance' from " +
                      fs::canonical(plugin("clearance")).string() + ")"),
            std::string::npos)
      << copy;
}

// A plugin term's own parameter error comes out of the plugin as an InputError naming the
// problem file and the field, like a built-in term's.
TEST(PluginLoader, APluginTermsParametersAreCheckedLikeABuiltins) {
  load_plugin(plugin("clearance"));
  TempDir dir;
  json j = example("clearance");
  j["penalties"].back()["radius"] = -1.0;
  put(dir.file("p.json"), j);
  try {
    Planner planner(read_problem_file(dir.file("p.json")));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("p.json"));
    EXPECT_EQ(e.field(), "penalties[4].radius");
    EXPECT_EQ(e.problem(), "must be > 0");
  }
  j["penalties"].back().erase("radius");
  j["penalties"].back()["radius_m"] = 1.0;
  put(dir.file("p.json"), j);
  EXPECT_THROW(Planner(read_problem_file(dir.file("p.json"))), InputError);
}

TEST(PluginLoader, AProblemLoadsItsPluginsRelativeToItsFile) {
  TempDir dir;
  fs::create_directories(dir.path() / "lib");
  fs::copy_file(plugin("camera_target"), dir.path() / "lib" / "libcamera_target.so");
  json j = example("camera_target");
  j["plugins"] = {"lib/libcamera_target.so"};
  put(dir.file("p.json"), j);
  const ProblemSpec spec = read_problem_file(dir.file("p.json"));
  EXPECT_EQ(spec.plugins[0], (dir.path() / "lib" / "libcamera_target.so").string());
  load_problem_plugins(spec);  // reading loads nothing; this explicit call does
  EXPECT_TRUE(penalties().contains("camera_target"));

  j["plugins"] = {"lib/libcamera_target.so", "missing.so"};
  put(dir.file("p.json"), j);
  try {
    load_problem_plugins(read_problem_file(dir.file("p.json")));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("p.json"));
    EXPECT_EQ(e.field(), "plugins[1]");
    EXPECT_EQ(e.problem(), "cannot load plugin '" + dir.file("missing.so") +
                               "': the file does not exist");
  }
  // Loaded, but the term is still unknown: the names are checked after loading.
  j["plugins"] = {"lib/libcamera_target.so"};
  j["penalties"].back()["type"] = "camera_targt";
  put(dir.file("p.json"), j);
  try {
    load_problem_plugins(read_problem_file(dir.file("p.json")));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "penalties[4].type");
    EXPECT_EQ(e.problem().substr(0, 32), "unknown penalty 'camera_targt' (");
  }
}

// ---------------------------------------------------------------- the program

TEST(PluginCli, ListShowsPluginEntriesWithPluginAnywhereOnTheLine) {
  TempDir dir;
  for (const std::string& args :
       {"list --plugin " + quote(plugin("clearance")), "--plugin " + quote(plugin("clearance")) + " list"}) {
    const CliRun r = omnitraj(dir, args);
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    EXPECT_NE(r.out.find("clearance"), std::string::npos);
    EXPECT_NE(r.out.find("[plugin clearance]"), std::string::npos);
  }
  const CliRun r = omnitraj(dir, "list --json --plugin " + quote(plugin("test_extras")) + " --plugin " +
                                  quote(plugin("camera_target")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  auto has = [&](const char* kind, const char* name) {
    for (const auto& e : j[kind])
      if (e["name"] == name) return true;
    return false;
  };
  EXPECT_TRUE(has("penalties", "camera_target"));
  EXPECT_TRUE(has("penalties", "bad_clearance"));
  EXPECT_TRUE(has("attitude_maps", "plugin_stereographic"));
  EXPECT_TRUE(has("solvers", "plugin_lbfgs"));
  EXPECT_FALSE(has("penalties", "clearance"));  // not loaded in this process
}

TEST(PluginCli, BadPluginsAreOneClearErrorAndExitTwo) {
  TempDir dir;
  put(dir.file("p.json"), example("clearance"));
  struct Case {
    std::string args, error;
  };
  const Case cases[] = {
      {"--plugin " + quote(dir.file("missing.so")),
       "omnitraj: error: --plugin: cannot load plugin '" + dir.file("missing.so") +
           "': the file does not exist\n"},
      {"--plugin " + quote(plugin("test_no_entry")),
       "omnitraj: error: --plugin: cannot load plugin '" + plugin("test_no_entry") +
           "': it is not an omnitraj plugin"},
      {"--plugin " + quote(plugin("test_other_abi")),
       "omnitraj: error: --plugin: cannot load plugin '" + plugin("test_other_abi") +
           "': it was built for omnitraj plugin ABI " +
           std::to_string(OMNITRAJ_PLUGIN_ABI_VERSION + 100)},
      {"--plugin " + quote(plugin("test_clash")),
       "omnitraj: error: --plugin: cannot load plugin '" + plugin("test_clash") +
           "': penalty 'velocity' is already registered (built in)"},
      // Without the plugin the problem's term is unknown.
      {"", "omnitraj: error: " + dir.file("p.json") + ": penalties[4].type: unknown penalty "
           "'clearance'"},
  };
  for (const Case& c : cases) {
    const CliRun r = omnitraj(dir, "plan " + quote(dir.file("p.json")) + " -o " +
                                    quote(dir.file("out.json")) + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out << r.err;
    EXPECT_EQ(r.err.substr(0, c.error.size()), c.error) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir.file("out.json")));
  }
  // A problem naming a plugin that does not exist, relative to the problem's directory.
  json j = example("clearance");
  j["plugins"] = {"sub/libclearance.so"};
  put(dir.file("q.json"), j);
  const CliRun r = omnitraj(dir, "plan " + quote(dir.file("q.json")) + " -o " + quote(dir.file("out.json")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "omnitraj: error: " + dir.file("q.json") + ": plugins[0]: cannot load plugin '" +
                       dir.file("sub/libclearance.so") + "': the file does not exist\n");
}

TEST(PluginCli, APluginsAttitudeMapAndSolverPlan) {
  TempDir dir;
  json j = example("clearance");
  j["penalties"].erase(j["penalties"].end() - 1);  // the built-in terms only
  j["settings"]["attitude_map"] = "plugin_stereographic";
  j["settings"]["solver"] = "plugin_lbfgs";
  j["plugins"] = {plugin("test_extras")};
  put(dir.file("p.json"), j);
  const CliRun r = omnitraj(dir, "plan " + quote(dir.file("p.json")) + " -o " + quote(dir.file("t.json")));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json t = json::parse(slurp(dir.file("t.json")));
  EXPECT_EQ(t["attitude_map"], "plugin_stereographic");
  EXPECT_EQ(t["solver"], "plugin_lbfgs");
  EXPECT_EQ(t["verified"], true);
}

// ---------------------------------------------------------------- the terms do their job

Vec3 vec(const json& a) { return Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); }

// Plans the example with its plugin term on and off; returns the written samples of both.
std::pair<json, json> plan_with_and_without(const std::string& name) {
  TempDir dir;
  json j = example(name);
  put(dir.file("on.json"), j);
  j["penalties"].back()["enabled"] = false;
  put(dir.file("off.json"), j);
  json out[2];
  int k = 0;
  for (const char* which : {"on", "off"}) {
    const CliRun r = omnitraj(dir, std::string("plan ") + quote(dir.file(std::string(which) + ".json")) +
                                    " -o " + quote(dir.file("t.json")) + " --plugin " +
                                    quote(plugin(name)));
    EXPECT_EQ(r.exit_code, 0) << which << "\n" << r.out << r.err;
    out[k++] = json::parse(slurp(dir.file("t.json")))["samples"];
  }
  return {out[0], out[1]};
}

TEST(PluginTerms, ClearanceKeepsThePathAwayFromThePoint) {
  const json term = example("clearance")["penalties"].back();
  const Vec3 point = vec(term["point"]);
  const double radius = term["radius"];
  const auto [on, off] = plan_with_and_without("clearance");
  auto closest = [&](const json& samples) {
    double d = 1e9;
    for (const auto& s : samples) d = std::min(d, (vec(s["position"]) - point).norm());
    return d;
  };
  std::cout << "[clearance] closest approach without the term " << closest(off) << " m, with it "
            << closest(on) << " m (radius " << radius << ")\n";
  EXPECT_LT(closest(off), 0.5 * radius);                  // the direct path passes close by
  EXPECT_GE(closest(on), radius * (1.0 - 0.05));          // the term keeps it away
}

TEST(PluginTerms, CameraTargetKeepsTheTargetInView) {
  const json term = example("camera_target")["penalties"].back();
  const Vec3 target = vec(term["target"]), axis = vec(term["camera_axis"]).normalized();
  const double max_angle = term["max_angle"];
  const auto [on, off] = plan_with_and_without("camera_target");
  auto worst = [&](const json& samples) {
    double w = 0.0;
    for (const auto& s : samples) {
      const json& q = s["attitude"];
      const Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
      const Vec3 c = r.normalized() * axis, d = target - vec(s["position"]);
      w = std::max(w, std::atan2(c.cross(d).norm(), c.dot(d)));
    }
    return w;
  };
  std::cout << "[camera_target] worst angle off the target without the term " << worst(off)
            << " rad, with it " << worst(on) << " rad (max " << max_angle << ")\n";
  EXPECT_GT(worst(off), 1.5 * max_angle);
  EXPECT_LE(worst(on), max_angle * (1.0 + 0.05));
}

}  // namespace
}  // namespace omnitraj
