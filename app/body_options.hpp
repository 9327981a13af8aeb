// --vehicle FILE and --template PROBLEM.json: the body that `corridor`, `demo` and `bench`
// plan for instead of the paper's 1.0 x 1.0 x 0.35 m cuboid. A vehicle file is a vehicle
// object (as a problem file's "vehicle"; its shape may name a mesh), a file {"vehicle": {...}},
// or a problem file whose vehicle is taken. A template is a problem file whose vehicle, start
// and goal attitudes, terms (with their plugins) and settings the generated problems take; its
// positions and corridor are replaced.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "frontend/pipeline.hpp"
#include "problem/problem_spec.hpp"

namespace omnitraj::cli {

struct BodyOptions {
  std::string vehicle_file, template_file;
};

struct Body {
  Vehicle vehicle;
  std::optional<ProblemSpec> templ;
  std::string describe() const;  // "the paper's vehicle", "the vehicle of FILE", ...
  std::string source;
};

void add_body_options(CLI::App* cmd, BodyOptions& options);

// Reads the files (InputError naming the file and field; both options at once is an error);
// the paper's vehicle when neither is given. A template's plugins are loaded.
Body resolve_body(const BodyOptions& options);

// The template's attitudes and settings into the front end's options.
void apply_body(const Body& body, FrontendOptions& options);
// The template's terms and plugins into the problem the front end made.
void finish_problem(const Body& body, ProblemSpec& problem);

}  // namespace omnitraj::cli
