#include "app/body_options.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/problem_reader.hpp"
#include "io/vehicle_file.hpp"
#include "problem/scenarios.hpp"

namespace omnitraj::cli {

void add_body_options(CLI::App* cmd, BodyOptions& o) {
  cmd->add_option("--vehicle", o.vehicle_file,
                  "JSON file with the vehicle to plan for (a vehicle object, {\"vehicle\": ...} "
                  "or a problem file; its shape may name a mesh); default: the paper's "
                  "1.0 x 1.0 x 0.35 m cuboid");
  cmd->add_option("--template", o.template_file,
                  "problem file whose vehicle, start and goal attitudes, terms and settings the "
                  "generated problems take");
}

Body resolve_body(const BodyOptions& o) {
  Body b;
  if (!o.vehicle_file.empty() && !o.template_file.empty())
    throw InputError("", "--vehicle", "give --vehicle or --template, not both");
  if (!o.template_file.empty()) {
    b.templ = read_problem_file(o.template_file);
    load_problem_plugins(*b.templ);
    b.vehicle = b.templ->vehicle;
    b.source = o.template_file;
    return b;
  }
  if (o.vehicle_file.empty()) {
    b.vehicle = paper_vehicle();
    return b;
  }
  b.vehicle = read_vehicle_file(o.vehicle_file);
  b.source = o.vehicle_file;
  return b;
}

std::string Body::describe() const {
  if (source.empty()) return "the paper's 1.0 x 1.0 x 0.35 m vehicle";
  return fmt::format("the vehicle of {} ({} vertices{})", source, vehicle.shape.size(),
                     vehicle.shape_mesh ? ", the hull of " + vehicle.shape_mesh->file : "");
}

void apply_body(const Body& b, FrontendOptions& options) {
  if (!b.templ) return;
  options.start_attitude = b.templ->start.attitude;
  options.goal_attitude = b.templ->goal.attitude;
  options.settings = b.templ->settings;
}

void finish_problem(const Body& b, ProblemSpec& problem) {
  if (!b.templ) return;
  problem.penalties = b.templ->penalties;
  problem.plugins = b.templ->plugins;
  problem.gravity = b.templ->gravity;
}

}  // namespace omnitraj::cli
