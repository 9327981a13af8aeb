#include "bench/problem_variants.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "io/trajectory_writer.hpp"
#include "verify/independent_check.hpp"

namespace omnitraj::bench {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> split_dots(const std::string& key) {
  std::vector<std::string> parts(1);
  for (char c : key) {
    if (c == '.') parts.emplace_back();
    else parts.back() += c;
  }
  return parts;
}

}  // namespace

void apply_setting(json& doc, const std::string& key, const json& value, const std::string& file,
                   const std::string& field) {
  const auto parts = split_dots(key);
  json& settings = doc["settings"];
  // Known keys, not the file's: a writer may leave a setting at its default out.
  const auto& known = setting_keys();
  const auto is_setting = [&](const std::string& k) {
    return std::find(known.begin(), known.end(), k) != known.end();
  };
  if (parts.size() == 1 && is_setting(key)) {
    settings[key] = value;
    return;
  }
  if (parts.size() == 2 && parts[0] == "settings") {
    if (!is_setting(parts[1]))
      throw InputError(file, field, fmt::format("unknown setting '{}'", parts[1]));
    settings[parts[1]] = value;
    return;
  }
  if (parts.size() == 2 && doc.contains("penalties")) {
    bool found = false;
    for (json& term : doc["penalties"])
      if (term.value("type", std::string()) == parts[0]) {
        term[parts[1]] = value;
        found = true;
      }
    if (found) return;
  }
  json* node = &doc;
  for (const std::string& p : parts) {
    if (!node->is_object() || !node->contains(p))
      throw InputError(file, field,
                       fmt::format("'{}' is neither a setting, a '<penalty type>.<parameter>' of "
                                   "this problem nor a field of its file",
                                   key));
    node = &(*node)[p];
  }
  *node = value;
}

ProblemSpec with_settings(const ProblemSpec& base, const std::vector<Setting>& settings,
                          const std::string& file, const std::string& field) {
  if (settings.empty()) return base;
  json doc = problem_to_json(base);
  for (const Setting& s : settings) apply_setting(doc, s.key, s.value, file, field);
  const std::string dir =
      fs::path(base.source).has_parent_path() ? fs::path(base.source).parent_path().string() : "";
  ProblemSpec spec;
  try {
    spec = parse_problem(doc, base.source, dir);
  } catch (const InputError& e) {
    throw InputError(file, e.field() + " (from " + field + " " + settings_label(settings) + ")",
                     e.problem());
  }
  spec.plugins = base.plugins;
  return spec;
}

std::vector<std::string> problem_files(const std::vector<std::string>& args,
                                       const std::string& field) {
  std::vector<std::string> files;
  for (const std::string& a : args) {
    if (fs::is_directory(a)) {
      std::vector<std::string> here;
      for (const auto& e : fs::directory_iterator(a))
        if (e.is_regular_file() && e.path().extension() == ".json") here.push_back(e.path().string());
      std::sort(here.begin(), here.end());
      if (here.empty()) throw InputError(a, field, "the folder has no .json files");
      files.insert(files.end(), here.begin(), here.end());
    } else {
      files.push_back(a);
    }
  }
  return files;
}

Verification independent_verification(const PlanResult& result, const ProblemModel& model) {
  Verification v;
  const json traj = trajectory_to_json(result, model, 0.01);
  const testing::IndependentReport report = testing::independent_check(traj, stated_problem(model), 0.01);
  v.ok = report.ok();
  v.failures = report.failures;
  return v;
}

}  // namespace omnitraj::bench
