// Input built the way an attacker would (docs/file-formats.md, "Limits"): nesting 200,000
// levels deep, hundreds of thousands of terms, polytopes, vertices, plugins, pieces, samples,
// obstacles or cloud points, files over the size limit, and names and keys of megabytes. Each
// must be refused by the real program with exit 2 and one short message naming the field,
// within 1 s and 200 MB (measured on the child: wall time and ru_maxrss, under an address
// space limit). Writes that fail (/dev/full, a file size limit standing in for a full disk)
// must fail the command and claim nothing. A problem of hundreds of terms gets a short summary.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/input_limits.hpp"
#include "io/json_file.hpp"
#include "support/limited_run.hpp"
#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::LimitedRun;
using testing::RunLimits;
using testing::TempDir;

// Under AddressSanitizer (tools/ci-sanitizers.sh) the program is several times slower and
// bigger, and its shadow memory needs an unlimited address space: the budgets grow and the
// address space limit is dropped; what they catch (quadratic cost, gigabytes) still shows.
#if defined(__SANITIZE_ADDRESS__)
#define OMNITRAJ_HOSTILE_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define OMNITRAJ_HOSTILE_SANITIZED 1
#endif
#endif
#ifdef OMNITRAJ_HOSTILE_SANITIZED
constexpr double kScale = 10.0;
constexpr std::size_t kAddressSpace = 0;
#else
constexpr double kScale = 1.0;
constexpr std::size_t kAddressSpace = std::size_t{1} << 30;  // far below the issue's 11 GB
#endif
constexpr double kBudgetSeconds = 1.0 * kScale;  // CPU time of one refusal
constexpr double kBudgetMb = 200.0 * (kScale > 1.0 ? 4.0 : 1.0);
constexpr double kWallSlack = 5.0;
constexpr int kDeep = 200'000;

std::string example(const std::string& name) {
  return (fs::path(testing::source_dir()) / "examples" / (name + ".json")).string();
}
json open_space() { return testing::read_json(example("open_space")); }

// `depth` arrays inside each other.
std::string nested_arrays(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }
// {"a": {"a": ... 0 ...}}, `depth` objects deep.
std::string nested_objects(int depth) {
  std::string s;
  s.reserve(static_cast<std::size_t>(depth) * 6 + 1);
  for (int i = 0; i < depth; ++i) s += "{\"a\":";
  s += "0";
  s += std::string(depth, '}');
  return s;
}
// "[x,x,...]" with `n` copies of `element`.
std::string repeated(const std::string& element, std::size_t n) {
  std::string s = "[";
  s.reserve(n * (element.size() + 1) + 2);
  for (std::size_t i = 0; i < n; ++i) s += (i ? "," : "") + element;
  return s + "]";
}

// The document's text with the string value "@HOSTILE@" replaced by raw JSON text, so that a
// huge value is placed exactly where a test wants it without building it as a json.
std::string with_raw(const json& doc, const std::string& raw) {
  std::string text = doc.dump();
  const std::string marker = "\"@HOSTILE@\"";
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) throw std::logic_error("no marker in the document");
  return text.replace(at, marker.size(), raw);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

LimitedRun run(const TempDir& dir, const std::vector<std::string>& args) {
  RunLimits limits;
  limits.address_space_bytes = kAddressSpace;
  limits.timeout_s = 20;
  return testing::run_limited(dir, args, limits);
}

// Exit 2, one line naming `field`, within the budget, nothing written to `output`.
void expect_refused(const std::string& label, const LimitedRun& r, const std::string& field,
                    const std::string& output = "") {
  std::printf("[hostile] %-44s %6.3f s wall %6.3f s cpu %7.1f MB  %s", label.c_str(), r.wall_s,
              r.cpu_s, r.peak_rss_mb, r.err.c_str());
  EXPECT_EQ(r.exit_code, 2) << label << ": " << r.err << " (signal " << r.signal << ")";
  EXPECT_FALSE(r.timed_out) << label;
  EXPECT_NE(r.err.find(field), std::string::npos) << label << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << label << ": " << r.err;
  EXPECT_LT(r.err.size(), 600u) << label << ": the message quotes too much";
  EXPECT_LT(r.cpu_s, kBudgetSeconds) << label;
  // Wall time follows the CPU time on an idle machine; the slack is for a loaded one (the
  // budget is the CPU time), so that only a run that waits or hangs fails here.
  EXPECT_LT(r.wall_s, kWallSlack * kBudgetSeconds) << label;
  EXPECT_LT(r.peak_rss_mb, kBudgetMb) << label;
  EXPECT_EQ(r.out.find("wrote"), std::string::npos) << label;
  if (!output.empty()) EXPECT_FALSE(fs::exists(output)) << label;
}

void expect_problem_refused(const std::string& label, const std::string& text,
                            const std::string& field) {
  TempDir dir;
  write_text(dir.file("p.json"), text);
  expect_refused(label, run(dir, {"plan", dir.file("p.json"), "-o", dir.file("t.json")}), field,
                 dir.file("t.json"));
}

// ---------------------------------------------------------------- problem files

TEST(HostileProblem, DeepNestingAnywhereIsRefusedInLinearTime) {
  json doc = open_space();
  doc["settings"]["order"] = "@HOSTILE@";
  expect_problem_refused("problem: settings.order 200k arrays deep",
                         with_raw(doc, nested_arrays(kDeep)), "settings.order");
  doc = open_space();
  doc["vehicle"]["shape"] = "@HOSTILE@";
  expect_problem_refused("problem: vehicle.shape 200k arrays deep",
                         with_raw(doc, nested_arrays(kDeep)), "vehicle.shape");
  doc = open_space();
  doc["penalties"] = json::array({{{"type", "velocity"}, {"max", "@HOSTILE@"}}});
  expect_problem_refused("problem: penalties[0].max 200k arrays deep",
                         with_raw(doc, nested_arrays(kDeep)), "penalties[0].max");
  doc = open_space();
  doc["start"]["velocity"] = "@HOSTILE@";
  expect_problem_refused("problem: start.velocity 200k objects deep",
                         with_raw(doc, nested_objects(kDeep)), "start.velocity.a");
  // The root and "settings" are two levels: 62 arrays reach the limit and only the field's
  // own check speaks, 63 pass it.
  doc = open_space();
  doc["settings"]["order"] = "@HOSTILE@";
  expect_problem_refused("problem: settings.order 62 arrays deep", with_raw(doc, nested_arrays(62)),
                         "settings.order: must be a number");
  expect_problem_refused("problem: settings.order 63 arrays deep", with_raw(doc, nested_arrays(63)),
                         "nests arrays and objects deeper than 64 levels");
}

TEST(HostileProblem, HugeCountsAreRefusedNamingTheField) {
  json doc = open_space();
  doc["penalties"] = "@HOSTILE@";
  expect_problem_refused("problem: 200k terms",
                         with_raw(doc, repeated("{\"type\":\"velocity\",\"weight\":1}", 200'000)),
                         "penalties: has 200000 terms, more than the 1000 allowed");
  doc = open_space();
  doc["corridor"] = "@HOSTILE@";
  expect_problem_refused("problem: 100k polytopes",
                         with_raw(doc, repeated("{\"A\":[[1,0,0]],\"b\":[1]}", 100'000)),
                         "corridor: has 100000 polytopes, more than the 10000 allowed");
  doc = open_space();
  doc["corridor"][0]["A"] = "@HOSTILE@";
  expect_problem_refused("problem: 100k planes in a polytope",
                         with_raw(doc, repeated("[1,0,0]", 100'000)), "corridor[0].A: has 100000");
  doc = open_space();
  doc["vehicle"]["shape"] = "@HOSTILE@";
  expect_problem_refused("problem: 200k shape vertices", with_raw(doc, repeated("[1,2,3]", 200'000)),
                         "vehicle.shape: has 200000 vertices");
  doc = open_space();
  doc["plugins"] = "@HOSTILE@";
  expect_problem_refused("problem: 200k plugins", with_raw(doc, repeated("\"x.so\"", 200'000)),
                         "plugins: has 200000 plugins");
  // Many tiny values in a field no count limit covers: the document's value limit.
  doc = open_space();
  doc["penalties"] = json::array({{{"type", "velocity"}, {"extra", "@HOSTILE@"}}});
  expect_problem_refused("problem: 3M numbers in a term's parameter",
                         with_raw(doc, repeated("0", 3'000'000)), "penalties[0].extra[");
}

TEST(HostileProblem, OversizeFilesAreRefusedUnread) {
  TempDir dir;
  // Sparse: 65 MiB that cost no disk and would take seconds to parse if they were read.
  const std::string path = dir.file("p.json");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(kMaxJsonFileBytes + kMiB)), 0);
  ::close(fd);
  expect_refused("problem: 65 MiB file",
                 run(dir, {"plan", path, "-o", dir.file("t.json")}),
                 "bytes, more than the 64 MiB", dir.file("t.json"));
}

TEST(HostileProblem, HugeNamesKeysAndTokensAreNotQuotedWhole) {
  json doc = open_space();
  doc["penalties"] = json::array({{{"type", std::string(4 << 20, 'v')}}});
  expect_problem_refused("problem: 4 MB term type", doc.dump(), "penalties[0].type: is 4194304");
  doc = open_space();
  doc["settings"]["solver"] = std::string(1 << 20, 's');
  expect_problem_refused("problem: 1 MB solver name", doc.dump(), "settings.solver");
  doc = open_space();
  doc[std::string(4 << 20, 'k')] = 1;
  expect_problem_refused("problem: 4 MB unknown key", doc.dump(), "unknown key");
  doc = open_space();
  doc["format"] = std::string(4 << 20, 'f');
  expect_problem_refused("problem: 4 MB format", doc.dump(), "format: unsupported format");
  // An unterminated string: nlohmann would quote all of it.
  expect_problem_refused("problem: unterminated 4 MB string",
                         "{\"format\": \"" + std::string(4 << 20, 'x'), "syntax error");
  // A repeated key of 4 MB.
  const std::string key = std::string(4 << 20, 'd');
  expect_problem_refused("problem: repeated 4 MB key",
                         "{\"settings\": {\"" + key + "\": 1, \"" + key + "\": 2}}",
                         "appears more than once");
}

// ---------------------------------------------------------------- trajectory files

json small_trajectory() {
  json t;
  t["format"] = "omnitraj-trajectory/1";
  t["attitude_map"] = "stereographic";
  json rows = json::array();
  for (int k = 0; k < 8; ++k) rows.push_back({k == 0 ? 1.0 : 0.0, 0, 1, 0, 0, 0});
  t["pieces"] = json::array({{{"duration", 1.0}, {"polytope", 0}, {"coefficients", rows}}});
  return t;
}

void expect_trajectory_refused(const std::string& label, const std::string& text,
                               const std::string& field) {
  TempDir dir;
  write_text(dir.file("t.json"), text);
  expect_refused(label,
                 run(dir, {"simulate", example("open_space"), dir.file("t.json"), "-o",
                           dir.file("sim.json")}),
                 field, dir.file("sim.json"));
  // The other commands that read a trajectory file refuse it alike.
  expect_refused(label + " (export)",
                 run(dir, {"export", dir.file("t.json"), "--format", "px4-csv", "-o",
                           dir.file("x.csv"), "--max-thrust", "60"}),
                 field, dir.file("x.csv"));
  expect_refused(label + " (replan)",
                 run(dir, {"replan", dir.file("t.json"), example("open_space"), "--at", "0", "-o",
                           dir.file("r.json")}),
                 field, dir.file("r.json"));
}

TEST(HostileTrajectory, DeepNestingAndHugeCountsAreRefused) {
  json t = small_trajectory();
  t["pieces"][0]["coefficients"] = "@HOSTILE@";
  expect_trajectory_refused("trajectory: coefficients 200k arrays deep",
                            with_raw(t, nested_arrays(kDeep)), "pieces[0].coefficients");
  t = small_trajectory();
  t["samples"] = "@HOSTILE@";
  expect_trajectory_refused("trajectory: samples 200k objects deep",
                            with_raw(t, "[" + nested_objects(kDeep) + "]"), "samples[0].a");
  t = small_trajectory();
  t["pieces"] = "@HOSTILE@";
  expect_trajectory_refused("trajectory: 100001 pieces", with_raw(t, repeated("{}", 100'001)),
                            "pieces: has 100001 pieces");
  t = small_trajectory();
  t["samples"] = "@HOSTILE@";
  expect_trajectory_refused("trajectory: 200002 samples", with_raw(t, repeated("{\"t\":0}", 200'002)),
                            "samples: has 200002 samples");
  t = small_trajectory();
  t["attitude_map"] = std::string(4 << 20, 'm');
  expect_trajectory_refused("trajectory: 4 MB attitude map name", t.dump(), "attitude_map: is");
}

// The samples are parsed but not kept: a file of the writer's largest size costs little more
// than its text.
TEST(HostileTrajectory, TheWritersLargestSampleCountIsRead) {
  TempDir dir;
  json t = small_trajectory();
  t["samples"] = "@HOSTILE@";
  write_text(dir.file("t.json"),
             with_raw(t, repeated("{\"t\":0,\"position\":[1,2,3],\"attitude\":[1,0,0,0]}",
                                  kMaxTrajectorySamples)));
  const LimitedRun r = run(dir, {"simulate", example("open_space"), dir.file("t.json"), "-q"});
  std::printf("[hostile] %-44s %6.3f s wall %6.3f s cpu %7.1f MB\n",
              "trajectory: 200001 samples read", r.wall_s, r.cpu_s, r.peak_rss_mb);
  EXPECT_NE(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.find("samples"), std::string::npos) << r.err;
  EXPECT_LT(r.peak_rss_mb, kBudgetMb);
}

// ---------------------------------------------------------------- map files and clouds

json small_map() {
  return {{"format", "omnitraj-map/1"},
          {"bounds", {{"min", {0, 0, 0}}, {"max", {10, 10, 3}}}},
          {"start", {1, 1, 1}},
          {"goal", {9, 9, 1}}};
}

void expect_map_refused(const std::string& label, const std::string& file_name,
                        const std::string& text, const std::string& field) {
  TempDir dir;
  write_text(dir.file(file_name), text);
  expect_refused(label, run(dir, {"corridor", dir.file(file_name), "-o", dir.file("p.json")}),
                 field, dir.file("p.json"));
  // `fly` reads a world the same way.
  expect_refused(label + " (fly)", run(dir, {"fly", dir.file(file_name), "-o", dir.file("f.json")}),
                 field, dir.file("f.json"));
}

TEST(HostileMap, DeepNestingAndHugeCountsAreRefused) {
  json m = small_map();
  m["generator"] = {{"kind", "@HOSTILE@"}};
  expect_map_refused("map: generator 200k arrays deep", "m.json",
                     with_raw(m, nested_arrays(kDeep)), "generator.kind");
  m = small_map();
  m["cylinders"] = "@HOSTILE@";
  expect_map_refused("map: 200001 cylinders", "m.json", with_raw(m, repeated("{}", 200'001)),
                     "cylinders: the map holds 200001 obstacles");
  m = small_map();
  m[std::string(4 << 20, 'k')] = 1;
  expect_map_refused("map: 4 MB unknown key", "m.json", m.dump(), "is not a known key");
}

TEST(HostileCloud, HugeDeclaredCountsAndLongLinesAreRefused) {
  const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex {}\n"
                             "property float x\nproperty float y\nproperty float z\nend_header\n";
  auto ply = [&](unsigned long long n) {
    std::string h = header;
    return h.replace(h.find("{}"), 2, std::to_string(n));
  };
  // A map's cloud past the limit is reduced, not refused: what is refused is the claim.
  expect_map_refused("cloud: 10000001 vertices declared", "c.ply", ply(10'000'001),
                     "header: declares 10000001 vertices, but the 0 bytes");
  expect_map_refused("cloud: 1M vertices declared, none there", "c.ply", ply(1'000'000),
                     "header: declares 1000000 vertices, but the 0 bytes");
  expect_map_refused("cloud: a 1 MB line", "c.xyz", std::string(1 << 20, '1') + "\n",
                     "line 1: is longer than 4096 bytes");
}

// World files (meshes, OctoMaps, PCD): what their headers claim is checked against the limits
// and against the file before anything is reserved, and their contents before they are used.
TEST(HostileWorld, ClaimsTruncationNaNAndDepthAreRefused) {
  // A PLY mesh declaring 10^8 triangles in a few hundred bytes.
  expect_map_refused("mesh: 10^8 faces declared", "w.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                     "property float y\nproperty float z\nelement face 100000000\n"
                     "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
                     "header: declares 100000000 triangles, more than the 5000000");
  // A binary STL whose count says 10^8 triangles (5 GB) in 134 bytes.
  std::string stl(84, '\0');
  const std::uint32_t n = 100'000'000;
  std::memcpy(&stl[80], &n, 4);
  expect_map_refused("mesh: binary STL of 10^8 triangles", "w.stl", stl + std::string(50, '\0'),
                     "header: declares 100000000 triangles, more than the 5000000");
  expect_map_refused("mesh: NaN vertex", "w.obj", "v 0 nan 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
                     "coordinates must be finite");
  expect_map_refused("mesh: a COLLADA cut in half", "w.dae",
                     "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/"
                     "COLLADASchema\" version=\"1.4.1\">\n<library_geometries><geometry id=\"g\">"
                     "<mesh><source id=\"p\"><float_array id=\"pa\" count=\"9\">0 0",
                     "w.dae");
  expect_map_refused("mesh: not a mesh at all", "w.stl", "solid x\nthis is not STL\n", "w.stl");
  // An OctoMap whose child bits claim inner nodes without end (deeper than its 16 levels).
  expect_map_refused("octomap: a tree deeper than it can be", "w.bt",
                     "# Octomap OcTree binary file\nid OcTree\nsize 100000\nres 0.1\ndata\n" +
                         std::string(200'000, '\xff'),
                     "w.bt");
  expect_map_refused("octomap: truncated", "w.ot",
                     "# Octomap OcTree file\nid OcTree\nsize 9\nres 0.1\ndata\n\x01\x02", "w.ot");
  expect_map_refused("pcd: 10^9 points declared", "w.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                     "WIDTH 1000000000\nHEIGHT 1\nPOINTS 1000000000\nDATA binary\n",
                     "w.pcd");
}

// ---------------------------------------------------------------- writes that fail

bool is_character_device(const char* path) {
  struct stat st;
  return ::stat(path, &st) == 0 && S_ISCHR(st.st_mode);
}

TEST(FailedWrites, ToDevFullFailTheCommandAndClaimNothing) {
  // As root a rename over /dev/full would replace the device itself: it must stay one.
  ASSERT_TRUE(is_character_device("/dev/full"));
  TempDir dir;
  const LimitedRun plan = run(dir, {"plan", example("open_space"), "-o", "/dev/full"});
  EXPECT_EQ(plan.exit_code, 2) << plan.err;
  EXPECT_EQ(plan.out.find("wrote"), std::string::npos) << plan.out;
  EXPECT_NE(plan.err.find("/dev/full: cannot write: no space left on device"), std::string::npos)
      << plan.err;
  EXPECT_TRUE(is_character_device("/dev/full"));

  const LimitedRun map = run(dir, {"map", "-o", "/dev/full"});
  EXPECT_EQ(map.exit_code, 2) << map.err;
  EXPECT_EQ(map.out.find("-> /dev/full"), std::string::npos) << map.out;
  EXPECT_NE(map.err.find("cannot write"), std::string::npos) << map.err;
  EXPECT_TRUE(is_character_device("/dev/full"));

  // A device that takes the bytes is written into, not replaced.
  ASSERT_TRUE(is_character_device("/dev/null"));
  const LimitedRun null = run(dir, {"plan", example("open_space"), "-o", "/dev/null"});
  EXPECT_LE(null.exit_code, 1) << null.err;
  EXPECT_NE(null.out.find("wrote /dev/null"), std::string::npos) << null.out;
  EXPECT_TRUE(is_character_device("/dev/null"));
}

// A file size limit makes the write of the temporary file fail as a full disk would: the
// command fails, the old file is kept whole and no temporary file is left.
TEST(FailedWrites, AFullDiskKeepsTheOldFileAndLeavesNoTemporary) {
  TempDir dir;
  const std::string out = dir.file("t.json");
  write_text(out, "old content\n");
  RunLimits limits;
  limits.file_size_bytes = 64 * 1024;  // the trajectory file is far larger, stdout is not
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"plan", example("open_space"), "-o", out},
        std::vector<std::string>{"map", "--cylinders", "3000", "--size", "200,200,5", "-o", out}}) {
    const LimitedRun r = testing::run_limited(dir, args, limits);
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(out + ": cannot write: file too large"), std::string::npos)
        << args[0] << ": " << r.err;
    EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("-> " + out), std::string::npos) << r.out;
    EXPECT_EQ(testing::slurp(out), "old content\n");
    for (const std::string& name : dir.entries())
      EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
  }
}

// A symbolic link to a file stays a link: the file it names is replaced.
TEST(FailedWrites, ASymbolicLinkIsFollowed) {
  TempDir dir;
  write_text(dir.file("real.json"), "old\n");
  fs::create_symlink(dir.file("real.json"), dir.file("link.json"));
  write_file_atomically(dir.file("link.json"), "new\n");
  EXPECT_TRUE(fs::is_symlink(dir.file("link.json")));
  EXPECT_EQ(testing::slurp(dir.file("real.json")), "new\n");
}

// ---------------------------------------------------------------- the summary

json with_terms(int copies) {
  json doc = open_space();
  json terms = json::array();
  for (int i = 0; i < copies; ++i) {
    terms.push_back({{"type", "velocity"}, {"weight", 1e4}, {"max", 0.8}});
    terms.push_back({{"type", "acceleration"}, {"weight", 1e4}, {"max", 5.0}});
    terms.push_back({{"type", "angular_velocity"}, {"weight", 1e4}, {"max", 0.8}});
    terms.push_back({{"type", "corridor"}, {"weight", 9e4}});
  }
  doc["penalties"] = terms;
  doc["settings"]["max_iterations"] = 2;
  doc["settings"]["feasibility_rounds"] = 0;  // one solve: the summary without round lines
  return doc;
}

// Occurrences of `what` in `text`.
int lines_with(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Summary, HundredsOfTermsAreCondensedAndTwelveAreNot) {
  TempDir dir;
  write_text(dir.file("many.json"), with_terms(75).dump());
  const LimitedRun many = run(dir, {"plan", dir.file("many.json"), "-o", dir.file("t.json")});
  ASSERT_LE(many.exit_code, 1) << many.err;
  EXPECT_EQ(lines_with(many.out, " s  (allowed"), 4) << many.out;  // one per type
  EXPECT_NE(many.out.find("velocity (worst of 75)"), std::string::npos) << many.out;
  EXPECT_NE(many.out.find("corridor (worst of 75)"), std::string::npos) << many.out;
  EXPECT_NE(many.out.find("(75 terms)"), std::string::npos) << many.out;
  EXPECT_LT(lines_with(many.out, "\n"), 20) << many.out;
  EXPECT_NE(many.out.find("wrote"), std::string::npos) << many.out;

  write_text(dir.file("twelve.json"), with_terms(3).dump());
  const LimitedRun twelve = run(dir, {"plan", dir.file("twelve.json"), "-o", dir.file("t.json")});
  ASSERT_LE(twelve.exit_code, 1) << twelve.err;
  EXPECT_EQ(lines_with(twelve.out, " s  (allowed"), 12) << twelve.out;  // one per term
  EXPECT_EQ(twelve.out.find("worst of"), std::string::npos) << twelve.out;
}

// ---------------------------------------------------------------- in the library

// The same limits hold for text parsed directly (the fuzz targets' path).
TEST(HostileText, ParseJsonTextRefusesDeepNestingAndHugeText) {
  try {
    parse_json_text("{\"corridor\": " + nested_arrays(kDeep) + "}", "x.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "corridor[0][0][0][0][0][0][0]...");
  }
  JsonLimits small;
  small.max_bytes = 10;
  EXPECT_THROW(parse_json_text("[1, 2, 3, 4, 5]", "x.json", small), InputError);
  // Brackets inside strings are text, not nesting.
  EXPECT_NO_THROW(parse_json_text("[\"" + std::string(1000, '[') + "\\\"[\"]", "x.json"));
}

}  // namespace
}  // namespace omnitraj
