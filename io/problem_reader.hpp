// Reads an `omnitraj-problem/1` file (see docs and /work/shared/interface.md) into a
// ProblemSpec, checking everything that can be checked from the file alone: structure, JSON
// types, vector lengths, finite numbers, ranges, registered names and unknown keys. The first
// problem found is thrown as InputError(file, field, problem) with a field path such as
// "corridor[2].A[1]" or "settings.order".
//
// Left to the planner: the corridor's geometry (empty or unbounded polytopes, overlap of
// consecutive ones, start and goal inside) and a penalty's own parameters beyond type, weight,
// enabled (and "max" of the built-in limits).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "problem/problem_spec.hpp"

namespace omnitraj {

inline constexpr const char* kProblemFormat = "omnitraj-problem/1";

// Reads and parses the file; `path` names it in messages and plugins are resolved relative
// to its directory. It loads nothing: a problem's "plugins" are loaded by an explicit
// load_problem_plugins(spec) (the command line makes it), after which the names it uses are
// checked. A problem without plugins has its names checked here.
ProblemSpec read_problem_file(const std::string& path);

// Loads the problem's plugins (a missing or refused one is an InputError on "plugins[i]"),
// then checks every name against the registries (check_registered_names). No-op without
// plugins; loading a library again is a no-op too.
void load_problem_plugins(const ProblemSpec& spec);

// Validates an already parsed document. `source_name` names it in messages (and becomes
// ProblemSpec::source); relative plugin paths are resolved against `base_dir` ("" = keep
// them relative to the working directory).
//
// Conversions: principal moments become a diagonal inertia, a symmetric inertia matrix is
// symmetrised exactly, attitudes are normalised, an absent "penalties" becomes
// default_penalties() (an empty list is a problem without terms), an absent weight is the
// paper's for the built-in terms (1.0 else), and a term's params are its own keys (without
// name, type, weight and enabled, which TermSpec holds).
ProblemSpec parse_problem(const nlohmann::json& document, const std::string& source_name,
                          const std::string& base_dir);

// A "settings" object alone, by the rules a problem file's obeys (InputError(source_name,
// "settings.<key>", ...)); absent keys keep their defaults.
Settings parse_settings(const nlohmann::json& settings, const std::string& source_name);
// A "vehicle" object alone (as in a problem file; a shape's mesh relative to base_dir).
Vehicle parse_vehicle(const nlohmann::json& vehicle, const std::string& source_name,
                      const std::string& base_dir);

// The keys "settings" may hold (docs/method.md lists them with their defaults).
const std::vector<std::string>& setting_keys();

// Checks that every penalty type, the attitude map and the solver are registered, throwing
// InputError(spec.source, "penalties[i].type" | "settings.attitude_map" | "settings.solver",
// "unknown ... (known: ...)"). parse_problem calls it when the problem lists no plugins; with
// plugins, a name may be one a plugin registers, so whoever loads the plugins calls it after.
void check_registered_names(const ProblemSpec& spec);

}  // namespace omnitraj
