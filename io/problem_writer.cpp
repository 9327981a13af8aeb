#include "io/problem_writer.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "io/actuators_json.hpp"
#include "io/json_file.hpp"
#include "io/json_vector.hpp"
#include "io/problem_reader.hpp"

namespace omnitraj {
namespace {

nlohmann::json vec(const Eigen::Ref<const VecX>& v) { return json_array(v); }

nlohmann::json boundary(const BoundaryState& b) {
  return {{"position", vec(b.position)},         {"attitude", vec(b.attitude)},
          {"velocity", vec(b.velocity)},         {"acceleration", vec(b.acceleration)},
          {"jerk", vec(b.jerk)},                 {"angular_velocity", vec(b.angular_velocity)}};
}

}  // namespace

nlohmann::json problem_to_json(const ProblemSpec& spec) {
  nlohmann::json j;
  j["format"] = kProblemFormat;
  nlohmann::json shape = nlohmann::json::array();
  for (const Vec3& v : spec.vehicle.shape) shape.push_back(vec(v));
  nlohmann::json inertia = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) inertia.push_back(vec(spec.vehicle.inertia.row(r).transpose()));
  // A shape read from a mesh is written as that mesh (an absolute path, so that the problem
  // reads the same from any folder): reading it makes the same hull again. The hull's vertices
  // go beside it for readers without a mesh reader (the figure scripts); the reader ignores
  // them.
  if (const auto& m = spec.vehicle.shape_mesh) {
    shape = {{"mesh", std::filesystem::absolute(m->file).lexically_normal().string()},
             {"scale", m->scale},
             {"up_axis", m->up_axis},
             {"hull", shape}};
  }
  j["vehicle"] = {{"mass", spec.vehicle.mass}, {"inertia", inertia}, {"shape", shape}};
  if (spec.vehicle.has_actuators()) j["vehicle"]["actuators"] = actuators_to_json(spec.vehicle.actuators);
  j["gravity"] = spec.gravity;
  j["start"] = boundary(spec.start);
  j["goal"] = boundary(spec.goal);
  nlohmann::json corridor = nlohmann::json::array();
  for (const PolytopeSpec& p : spec.corridor) {
    nlohmann::json A = nlohmann::json::array();
    for (int r = 0; r < p.A.rows(); ++r) A.push_back(vec(p.A.row(r).transpose()));
    corridor.push_back({{"A", A}, {"b", vec(p.b)}});
  }
  j["corridor"] = corridor;
  if (!spec.corridor_joints.empty()) {
    nlohmann::json joints = nlohmann::json::array();
    for (const CorridorJoint& c : spec.corridor_joints)
      joints.push_back({{"position", vec(c.position)}, {"attitude", vec(c.attitude)}});
    j["corridor_joints"] = joints;
  }
  nlohmann::json terms = nlohmann::json::array();
  for (const TermSpec& t : spec.penalties) {
    if (t.object || t.maker)
      throw InputError(spec.source, t.field,
                       "the term '" + t.name + "' was made in code and has no file form");
    nlohmann::json o = t.params.is_object() ? t.params : nlohmann::json::object();
    if (!t.name.empty()) o["name"] = t.name;
    o["type"] = t.type;
    o["weight"] = t.weight;
    if (!t.enabled) o["enabled"] = false;
    terms.push_back(o);
  }
  j["penalties"] = terms;
  const Settings& S = spec.settings;
  j["settings"] = {{"order", S.order},
                   {"samples_per_piece", S.samples_per_piece},
                   {"attitude_map", S.attitude_map},
                   {"solver", S.solver},
                   {"time_weight", S.time_weight},
                   {"piece_length", S.piece_length},
                   {"min_pieces_per_polytope", S.min_pieces_per_polytope},
                   {"safety_margin", S.safety_margin},
                   {"max_iterations", S.max_iterations},
                   {"time_limit", S.time_limit},
                   {"gradient_tolerance", S.gradient_tolerance},
                   {"function_tolerance", S.function_tolerance},
                   {"memory", S.memory},
                   {"waypoint_norm_weight", S.waypoint_norm_weight},
                   {"constraint_tolerance", S.constraint_tolerance},
                   {"check_corridor_tolerance", S.check_corridor_tolerance},
                   {"check_limit_tolerance", S.check_limit_tolerance}};
  // The feasibility loop's keys, threads and inner_waypoints only when they are not the
  // defaults, so that the files written before they existed (examples/, suites) stay byte for
  // byte as they were.
  const Settings defaults;
  if (S.feasibility_rounds != defaults.feasibility_rounds)
    j["settings"]["feasibility_rounds"] = S.feasibility_rounds;
  if (S.feasibility_growth != defaults.feasibility_growth)
    j["settings"]["feasibility_growth"] = S.feasibility_growth;
  if (S.feasibility_time != defaults.feasibility_time)
    j["settings"]["feasibility_time"] = S.feasibility_time;
  if (S.feasibility_refinement != defaults.feasibility_refinement)
    j["settings"]["feasibility_refinement"] = S.feasibility_refinement;
  if (S.threads != defaults.threads) j["settings"]["threads"] = S.threads;
  if (S.inner_waypoints != defaults.inner_waypoints)
    j["settings"]["inner_waypoints"] = S.inner_waypoints;
  return j;
}

void write_problem(const std::string& path, const ProblemSpec& spec) {
  write_file_atomically(path, problem_to_json(spec).dump(1) + "\n");
}

}  // namespace omnitraj
