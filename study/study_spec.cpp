#include "study/study_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "attitude/attitude_map.hpp"
#include "bench/hard_suite.hpp"
#include "bench/problem_variants.hpp"
#include "core/build_config.hpp"
#include "core/error.hpp"
#include "frontend/mesh_worlds.hpp"
#include "frontend/pipeline.hpp"
#include "io/vehicle_file.hpp"
#include "io/json_file.hpp"
#include "penalties/penalty.hpp"
#include "plugins/plugin_loader.hpp"
#include "problem/problem_spec.hpp"
#include "problem/scenarios.hpp"
#include "solvers/solver.hpp"

namespace omnitraj::study {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Reads one study document, every message naming the file and the field.
class Reader {
 public:
  Reader(std::string file, std::string base_dir) : file_(std::move(file)), base_(std::move(base_dir)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file_, field, problem);
  }

  void only_keys(const json& obj, const std::string& field, std::initializer_list<const char*> keys) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      const std::string k = it.key();  // a copy: a structured binding cannot be captured (C++17)
      if (std::none_of(keys.begin(), keys.end(), [&](const char* known) { return k == known; })) {
        std::string list;
        for (const char* known : keys) list += (list.empty() ? "" : ", ") + std::string(known);
        fail(field.empty() ? k : field + "." + k, fmt::format("unknown field (known: {})", list));
      }
    }
  }

  const json& object(const json& j, const std::string& field) const {
    if (!j.is_object()) fail(field, "must be an object");
    return j;
  }
  std::string string(const json& j, const std::string& field) const {
    if (!j.is_string() || j.get<std::string>().empty()) fail(field, "must be a non-empty string");
    return j.get<std::string>();
  }
  double number(const json& j, const std::string& field, double lo, double hi) const {
    if (!j.is_number()) fail(field, "must be a number");
    const double v = j.get<double>();
    if (!(v >= lo && v <= hi)) fail(field, fmt::format("must be in [{:g}, {:g}] (got {:g})", lo, hi, v));
    return v;
  }
  long long integer(const json& j, const std::string& field, long long lo, long long hi) const {
    if (!j.is_number_integer() && !j.is_number_unsigned()) fail(field, "must be an integer");
    const double d = j.get<double>();
    if (!(d >= static_cast<double>(lo) && d <= static_cast<double>(hi)))
      fail(field, fmt::format("must be in [{}, {}] (got {})", lo, hi, j.dump()));
    return j.get<long long>();
  }
  // A string or a list of strings, as a list.
  std::vector<std::string> names(const json& j, const std::string& field) const {
    std::vector<std::string> out;
    if (j.is_string()) return {string(j, field)};
    if (!j.is_array() || j.empty()) fail(field, "must be a name or a non-empty list of names");
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(string(j[i], fmt::format("{}[{}]", field, i)));
    return out;
  }
  std::string path(const std::string& p) const {
    return fs::path(p).is_absolute() || base_.empty() ? p : (fs::path(base_) / p).string();
  }
  const std::string& file() const { return file_; }
  const std::string& base() const { return base_; }

 private:
  std::string file_, base_;
};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A problem file's name in the study: its path relative to the study's folder, without ".json".
std::string file_problem_name(const std::string& path, const std::string& base) {
  fs::path p = fs::path(path).lexically_normal();
  if (!base.empty()) {
    const fs::path rel = p.lexically_relative(fs::path(base).lexically_normal());
    if (!rel.empty() && *rel.begin() != "..") p = rel;
  }
  p.replace_extension();
  return p.generic_string();
}

void add_problem(std::vector<StudyProblem>& out, StudyProblem p, const Reader& r,
                 const std::string& field) {
  for (const StudyProblem& q : out)
    if (q.name == p.name)
      r.fail(field, fmt::format("problem '{}' is already in the study", p.name));
  out.push_back(std::move(p));
}

void read_file_source(std::vector<StudyProblem>& out, const std::string& given, const Reader& r,
                      const std::string& field) {
  const std::string resolved = r.path(given);
  std::error_code ec;
  if (!fs::exists(resolved, ec)) r.fail(field, fmt::format("'{}' does not exist", resolved));
  std::vector<std::string> files;
  try {
    files = bench::problem_files({resolved}, field);
  } catch (const InputError& e) {
    r.fail(field, e.what());
  }
  for (const std::string& f : files) {
    if (!fs::is_regular_file(f, ec)) r.fail(field, fmt::format("'{}' is not a regular file", f));
    StudyProblem p;
    p.kind = StudyProblem::Kind::file;
    p.family = "file";
    p.path = f;
    p.name = file_problem_name(f, r.base());
    p.content_hash = stable_hash(file_bytes(f));
    add_problem(out, std::move(p), r, field);
  }
}

void read_problem_source(std::vector<StudyProblem>& out, const json& j, const Reader& r,
                         const std::string& field) {
  if (j.is_string()) return read_file_source(out, r.string(j, field), r, field);
  r.object(j, field);
  if (j.contains("file") || j.contains("folder")) {
    r.only_keys(j, field, {"file", "folder"});
    if (j.contains("file") && j.contains("folder")) r.fail(field, "give either file or folder");
    const char* key = j.contains("file") ? "file" : "folder";
    return read_file_source(out, r.string(j[key], field + "." + key), r, field + "." + key);
  }
  if (j.contains("suite")) {
    r.only_keys(j, field, {"suite", "seed", "count"});
    std::vector<std::string> families;
    std::string list;
    for (const std::string& f : r.names(j["suite"], field + ".suite")) list += (list.empty() ? "" : ",") + f;
    try {
      families = parse_suite_families(list);
    } catch (const SuiteError& e) {
      r.fail(field + ".suite", e.what());
    }
    const auto seed = static_cast<std::uint64_t>(
        j.contains("seed") ? r.integer(j["seed"], field + ".seed", 0, 1LL << 52) : 1);
    if (!j.contains("count")) r.fail(field + ".count", "is required (problems in all)");
    const int count = static_cast<int>(r.integer(j["count"], field + ".count", 1, 100000));
    const std::vector<int> shares = suite_shares(families, count);
    for (std::size_t f = 0; f < families.size(); ++f)
      for (int i = 0; i < shares[f]; ++i) {
        StudyProblem p;
        p.kind = StudyProblem::Kind::suite;
        p.family = families[f];
        p.seed = seed;
        p.index = i;
        p.name = fmt::format("{}-s{}-{}", families[f], seed, i);
        add_problem(out, std::move(p), r, field);
      }
    return;
  }
  // The body the maps' and worlds' corridors are made for (a vehicle file, relative to the
  // study's folder): part of the problems' identity through its bytes.
  std::string vehicle, vehicle_hash;
  if ((j.contains("maps") || j.contains("worlds")) && j.contains("vehicle")) {
    if (!j["vehicle"].is_string()) r.fail(field + ".vehicle", "must be a vehicle file's path");
    vehicle = fs::path(r.path(j["vehicle"].get<std::string>())).lexically_normal().string();
    std::error_code ec;
    if (!fs::is_regular_file(vehicle, ec)) r.fail(field + ".vehicle", "no such file: " + vehicle);
    vehicle_hash = stable_hash(file_bytes(vehicle));
  }
  // Which front end makes the corridors of maps and worlds.
  std::string front_end = "grid";
  if ((j.contains("maps") || j.contains("worlds")) && j.contains("front_end")) {
    if (!j["front_end"].is_string()) r.fail(field + ".front_end", "must be grid, se3 or auto");
    front_end = j["front_end"].get<std::string>();
    if (front_end != "grid" && front_end != "se3" && front_end != "auto")
      r.fail(field + ".front_end", fmt::format("unknown front end '{}' (known: grid, se3, auto)", front_end));
    if (front_end != "grid" && !se3_front_end_built())
      r.fail(field + ".front_end", build::kOmpl.what_it_takes);
  }
  if (j.contains("worlds")) {
    r.only_keys(j, field, {"worlds", "seeds", "seed", "labels", "vehicle", "front_end", "turn"});
    // "turn": [yaw, tilt] degrees, the worlds turned as a whole (walls at angles).
    double yaw = 0.0, tilt = 0.0;
    if (j.contains("turn")) {
      const json& t = j["turn"];
      if (!t.is_array() || t.size() != 2)
        r.fail(field + ".turn", "must be [yaw, tilt] in degrees");
      yaw = r.number(t[0], field + ".turn[0]", -180.0, 180.0);
      tilt = r.number(t[1], field + ".turn[1]", -180.0, 180.0);
    }
    // The project's mesh worlds: each labelled start/goal pair of each world is a problem.
    std::vector<std::string> kinds;
    for (const std::string& k : r.names(j["worlds"], field + ".worlds")) {
      if (std::find(world_kinds().begin(), world_kinds().end(), k) == world_kinds().end())
        r.fail(field + ".worlds", fmt::format("unknown world kind '{}' (known: {})", k,
                                              fmt::join(world_kinds(), ", ")));
      kinds.push_back(k);
    }
    const int seeds = j.contains("seeds") ? static_cast<int>(r.integer(j["seeds"], field + ".seeds", 1, 10000)) : 1;
    const auto seed = static_cast<std::uint64_t>(
        j.contains("seed") ? r.integer(j["seed"], field + ".seed", 0, 1LL << 52) : 1);
    std::vector<std::string> labels{"passable"};
    if (j.contains("labels")) labels = r.names(j["labels"], field + ".labels");
    for (const std::string& l : labels)
      if (l != "passable" && l != "needs_turn" && l != "blocked")
        r.fail(field + ".labels", fmt::format("unknown label '{}' (known: passable, needs_turn, blocked)", l));
    const WorldBody body = world_body_of(vehicle.empty() ? paper_vehicle().shape
                                                          : read_vehicle_file(vehicle).shape);
    for (const std::string& k : kinds)
      for (int i = 0; i < seeds; ++i) {
        const std::uint64_t s = seed + static_cast<std::uint64_t>(i);
        const MeshWorld w = make_world(k, s, body);
        for (std::size_t q = 0; q < w.pairs.size(); ++q) {
          const std::string label = passage_name(w.pairs[q].label);
          if (std::find(labels.begin(), labels.end(), label) == labels.end()) continue;
          StudyProblem p;
          p.kind = StudyProblem::Kind::world;
          p.family = fmt::format("world-{}-{}-{}{}", k, label, front_end,
                                 yaw != 0.0 || tilt != 0.0 ? "-turned" : "");
          p.world_kind = k;
          p.seed = s;
          p.index = static_cast<int>(q);
          p.vehicle = vehicle;
          p.content_hash = vehicle_hash;
          p.front_end = front_end;
          p.turn_yaw = yaw, p.turn_tilt = tilt;
          p.name = front_end == "grid" ? fmt::format("{}-s{}-p{}", k, s, q)
                                       : fmt::format("{}-s{}-p{}-{}", k, s, q, front_end);
          if (yaw != 0.0 || tilt != 0.0) p.name += fmt::format("-turned-{:g}-{:g}", yaw, tilt);
          add_problem(out, std::move(p), r, field);
        }
      }
    return;
  }
  if (j.contains("maps")) {
    r.only_keys(j, field, {"maps", "seed", "cylinders", "rings", "vehicle", "front_end"});
    const int count = static_cast<int>(r.integer(j["maps"], field + ".maps", 1, 100000));
    const auto seed = static_cast<std::uint64_t>(
        j.contains("seed") ? r.integer(j["seed"], field + ".seed", 0, 1LL << 52) : 1);
    RandomMapOptions o;
    if (j.contains("cylinders")) o.cylinders = static_cast<int>(r.integer(j["cylinders"], field + ".cylinders", 0, 5000));
    if (j.contains("rings")) o.rings = static_cast<int>(r.integer(j["rings"], field + ".rings", 0, 1000));
    for (int i = 0; i < count; ++i) {
      StudyProblem p;
      p.kind = StudyProblem::Kind::map;
      p.family = "map";
      p.seed = seed + static_cast<std::uint64_t>(i);
      p.map = o;
      p.map.seed = p.seed;
      p.vehicle = vehicle;
      p.content_hash = vehicle_hash;
      p.front_end = front_end;
      const bool paper = o.cylinders == RandomMapOptions{}.cylinders && o.rings == RandomMapOptions{}.rings;
      p.name = paper ? fmt::format("map-s{}", p.seed)
                     : fmt::format("map-c{}-r{}-s{}", o.cylinders, o.rings, p.seed);
      if (front_end != "grid") p.name += "-" + front_end;
      add_problem(out, std::move(p), r, field);
    }
    return;
  }
  r.fail(field, "must be a file or folder path, or an object with file, folder, suite, maps or worlds");
}

// A settings object {key: value or [values]} as the list of its sweeps, in file order.
std::vector<std::pair<std::string, std::vector<json>>> read_sweeps(const json& j, const Reader& r,
                                                                  const std::string& field,
                                                                  bool allow_lists) {
  r.object(j, field);
  std::vector<std::pair<std::string, std::vector<json>>> out;
  for (const auto& [key, value] : j.items()) {
    const std::string f = field + "." + key;
    if (value.is_array()) {
      if (!allow_lists) r.fail(f, "must be one value (sweeps belong in variants)");
      if (value.empty()) r.fail(f, "an empty sweep makes no variant");
      out.push_back({key, std::vector<json>(value.begin(), value.end())});
    } else {
      if (value.is_object() || value.is_null()) r.fail(f, "must be a number, a string, a boolean or a list of them");
      out.push_back({key, {value}});
    }
  }
  return out;
}

std::string variant_name(const StudyVariant& v) {
  std::string name = (v.solver.empty() ? "own" : v.solver) + "/" + (v.attitude_map.empty() ? "own" : v.attitude_map);
  if (!v.settings.empty()) name += " " + bench::settings_label(v.settings);
  for (const json& t : v.terms) name += " +" + t.value("name", t.value("type", std::string("?")));
  return name;
}

// A variant's added terms: problem-file penalty entries, each with a registered "type" (the
// rest is checked when a problem is built with them).
json read_terms(const json& j, const Reader& r, const std::string& field) {
  if (!j.is_array() || j.empty()) r.fail(field, "must be a non-empty list of terms (as in a problem's \"penalties\")");
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string f = fmt::format("{}[{}]", field, i);
    if (!j[i].is_object() || !j[i].contains("type")) r.fail(f, "must be an object with a \"type\"");
    const std::string type = r.string(j[i]["type"], f + ".type");
    if (!penalties().contains(type))
      r.fail(f + ".type", fmt::format("unknown term '{}' (known: {})", type, penalties().known()));
  }
  return j;
}

void read_variant_block(std::vector<StudyVariant>& out, const json& j, const Reader& r,
                        const std::string& field) {
  r.object(j, field);
  r.only_keys(j, field, {"solver", "solvers", "attitude_map", "attitude_maps", "settings", "terms"});
  const json terms = j.contains("terms") ? read_terms(j["terms"], r, field + ".terms") : json::array();
  const auto list = [&](const char* one, const char* many, const auto& registry) {
    if (j.contains(one) && j.contains(many)) r.fail(field, fmt::format("give either {} or {}", one, many));
    std::vector<std::string> names = {""};
    std::string f = field;
    if (j.contains(one)) names = {r.string(j[one], f = field + "." + one)};
    if (j.contains(many)) {
      f = field + "." + many;
      names.clear();
      for (const std::string& n : r.names(j[many], f)) {
        if (n == "all") {
          for (const auto& e : registry.entries()) names.push_back(e.name);
          continue;
        }
        names.push_back(n);
      }
    }
    for (std::size_t i = 0; i < names.size(); ++i)
      if (!names[i].empty() && !registry.contains(names[i]))
        r.fail(f, registry.unknown(names[i]));
    return names;
  };
  const std::vector<std::string> solver_names = list("solver", "solvers", solvers());
  const std::vector<std::string> map_names =
      list("attitude_map", "attitude_maps", attitude_maps());
  std::vector<std::vector<bench::Setting>> combos(1);
  if (j.contains("settings"))
    for (const auto& [key, values] : read_sweeps(j["settings"], r, field + ".settings", true)) {
      std::vector<std::vector<bench::Setting>> next;
      for (const auto& c : combos)
        for (const json& v : values) {
          auto d = c;
          d.push_back({key, v});
          next.push_back(std::move(d));
        }
      combos = std::move(next);
    }
  for (const std::string& s : solver_names)
    for (const std::string& m : map_names)
      for (const auto& c : combos) {
        StudyVariant v{"", s, m, c, terms};
        v.name = variant_name(v);
        for (const StudyVariant& w : out)
          if (w.name == v.name) r.fail(field, fmt::format("variant '{}' appears twice", v.name));
        out.push_back(std::move(v));
      }
}

json settings_json(const std::vector<bench::Setting>& settings) {
  json j = json::array();
  for (const bench::Setting& s : settings) j.push_back({s.key, s.value});
  return j;
}

}  // namespace

nlohmann::json StudyVariant::to_json() const {
  json j = {{"name", name}, {"solver", solver}, {"attitude_map", attitude_map}, {"settings", settings_json(settings)}};
  if (!terms.empty()) j["terms"] = terms;  // absent when none, so older identities stay as they were
  return j;
}

double default_deadline(double time_limit) {
  return time_limit + Settings{}.feasibility_time + 60.0;
}

std::string stable_hash(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

StudySpec parse_study(const json& doc, const std::string& file, const std::string& base_dir) {
  const Reader r(file, base_dir);
  r.object(doc, "");
  r.only_keys(doc, "", {"format", "name", "description", "problems", "variants", "settings", "plugins",
                        "repeats", "time_limit", "max_iterations", "deadline", "target_gap"});
  if (!doc.contains("format")) r.fail("format", fmt::format("is required (\"{}\")", kStudyFormat));
  if (doc["format"] != kStudyFormat)
    r.fail("format", fmt::format("must be \"{}\" (got {})", kStudyFormat, doc["format"].dump()));
  StudySpec s;
  s.file = file;
  if (!doc.contains("name")) r.fail("name", "is required");
  s.name = r.string(doc["name"], "name");
  if (s.name.size() > 100 || s.name.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") != std::string::npos)
    r.fail("name", "must be 1 to 100 letters, digits, '_', '.' or '-'");
  if (doc.contains("description")) s.description = r.string(doc["description"], "description");

  // Plugins first: they may register the solvers, maps and terms the variants name.
  if (doc.contains("plugins")) {
    if (!doc["plugins"].is_array()) r.fail("plugins", "must be a list of paths");
    for (std::size_t i = 0; i < doc["plugins"].size(); ++i)
      s.plugins.push_back(r.path(r.string(doc["plugins"][i], fmt::format("plugins[{}]", i))));
    load_plugins(s.plugins, file, "plugins");
  }

  if (!doc.contains("problems")) r.fail("problems", "is required");
  const json& problems = doc["problems"];
  if (!problems.is_array() || problems.empty()) r.fail("problems", "must be a non-empty list");
  for (std::size_t i = 0; i < problems.size(); ++i)
    read_problem_source(s.problems, problems[i], r, fmt::format("problems[{}]", i));

  if (!doc.contains("variants")) {
    s.variants.push_back({"own/own", "", "", {}});
  } else if (doc["variants"].is_array()) {
    if (doc["variants"].empty()) r.fail("variants", "must not be empty");
    for (std::size_t i = 0; i < doc["variants"].size(); ++i)
      read_variant_block(s.variants, doc["variants"][i], r, fmt::format("variants[{}]", i));
  } else {
    read_variant_block(s.variants, doc["variants"], r, "variants");
  }
  if (doc.contains("settings"))
    for (const auto& [key, values] : read_sweeps(doc["settings"], r, "settings", false))
      s.settings.push_back({key, values.front()});

  if (doc.contains("repeats")) s.repeats = static_cast<int>(r.integer(doc["repeats"], "repeats", 1, 1000));
  if (doc.contains("time_limit")) s.time_limit = r.number(doc["time_limit"], "time_limit", 1e-3, 3600.0);
  if (doc.contains("max_iterations"))
    s.max_iterations = static_cast<int>(r.integer(doc["max_iterations"], "max_iterations", 1, 100000000));
  s.deadline = default_deadline(s.time_limit);
  if (doc.contains("deadline")) s.deadline = r.number(doc["deadline"], "deadline", s.time_limit, 86400.0);
  if (doc.contains("target_gap")) s.target_gap = r.number(doc["target_gap"], "target_gap", 0.0, 1.0);
  const long long runs = static_cast<long long>(s.problems.size()) *
                         static_cast<long long>(s.variants.size()) * s.repeats;
  if (runs > 10000000) r.fail("", fmt::format("{} runs are more than 10^7", runs));

  // The identity (see the header): the resolved definition, not the file's spelling.
  json problems_id = json::array();
  for (const StudyProblem& p : s.problems) {
    json q = {{"name", p.name}, {"family", p.family}, {"seed", p.seed}, {"index", p.index}};
    if (p.kind == StudyProblem::Kind::file) q["content"] = p.content_hash;
    if (!p.vehicle.empty()) q["vehicle"] = p.content_hash;
    if (p.kind == StudyProblem::Kind::map) q["cylinders"] = p.map.cylinders, q["rings"] = p.map.rings;
    if (p.kind == StudyProblem::Kind::world) q["world"] = p.world_kind;
    if (p.turn_yaw != 0.0 || p.turn_tilt != 0.0) q["turn"] = {p.turn_yaw, p.turn_tilt};
    if (p.front_end != "grid") q["front_end"] = p.front_end;  // (old studies keep their hash)
    problems_id.push_back(q);
  }
  json variants_id = json::array();
  for (const StudyVariant& v : s.variants) variants_id.push_back(v.to_json());
  s.identity = {{"format", kStudyFormat}, {"name", s.name}, {"problems", problems_id},
                {"variants", variants_id}, {"settings", settings_json(s.settings)},
                {"repeats", s.repeats}, {"time_limit", s.time_limit},
                {"max_iterations", s.max_iterations}, {"deadline", s.deadline}};
  s.hash = stable_hash(s.identity.dump());
  return s;
}

StudySpec read_study_file(const std::string& file) {
  const json doc = read_json_file(file);
  const fs::path parent = fs::path(file).parent_path();
  return parse_study(doc, file, parent.string());
}

StudyRun study_run(const StudySpec& study, int index) {
  const int V = static_cast<int>(study.variants.size()), R = study.repeats;
  StudyRun run;
  run.index = index;
  run.problem = index / (V * R);
  run.variant = (index / R) % V;
  run.repeat = index % R;
  run.key = study.problems[run.problem].name + "|" + study.variants[run.variant].name + "|" +
            std::to_string(run.repeat);
  return run;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto bad = [&](const std::string& why) -> Shard {
    throw InputError("", "--shard", fmt::format("'{}': {}", text, why));
  };
  if (slash == std::string::npos) return bad("must be K/N, e.g. 2/8");
  const auto whole = [](const std::string& t, int& v) {
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos) return false;
    v = std::stoi(t);
    return true;
  };
  Shard s;
  if (!whole(text.substr(0, slash), s.k) || !whole(text.substr(slash + 1), s.n))
    return bad("K and N must be whole numbers, e.g. 2/8");
  if (s.n < 1) return bad("N must be at least 1");
  if (s.k < 1 || s.k > s.n) return bad(fmt::format("K must be in [1, {}]", s.n));
  return s;
}

}  // namespace omnitraj::study
