#include "problem/corridor_model.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace omnitraj {

CorridorModel build_corridor(const ProblemSpec& spec) {
  CorridorModel model;
  model.margin = spec.settings.safety_margin;
  const std::string& file = spec.source;
  if (spec.corridor.empty()) throw InputError(file, "corridor", "must hold at least one polytope");
  for (size_t i = 0; i < spec.corridor.size(); ++i) {
    const std::string field = fmt::format("corridor[{}]", i);
    PolytopeResult r = make_polytope(spec.corridor[i].A, spec.corridor[i].b);
    if (!r.polytope) throw InputError(file, field, r.message);
    PolytopeResult s = shrink(*r.polytope, model.margin);
    if (!s.polytope)
      throw InputError(file, field,
                       fmt::format("leaves no room once shrunk by the safety margin of {} m "
                                   "(settings.safety_margin): {}",
                                   model.margin, s.message));
    model.given.push_back(std::move(*r.polytope));
    model.shrunk.push_back(std::move(*s.polytope));
  }
  for (size_t i = 0; i + 1 < model.given.size(); ++i) {
    PolytopeResult o = intersect(model.shrunk[i], model.shrunk[i + 1]);
    if (!o.polytope)
      throw InputError(file, fmt::format("corridor[{}]", i + 1),
                       fmt::format("does not overlap corridor[{}] with a non-empty interior "
                                   "(after the {} m safety margin): {}",
                                   i, model.margin, o.message));
    model.overlaps.push_back(std::move(*o.polytope));
  }
  if (!spec.corridor_joints.empty() && spec.corridor_joints.size() != model.overlaps.size())
    throw InputError(file, "corridor_joints",
                     fmt::format("has {} entries; it needs one per overlap of consecutive "
                                 "polytopes ({})", spec.corridor_joints.size(),
                                 model.overlaps.size()));
  for (size_t k = 0; k < spec.corridor_joints.size(); ++k)
    if (!model.overlaps[k].contains(spec.corridor_joints[k].position))
      throw InputError(file, fmt::format("corridor_joints[{}].position", k),
                       fmt::format("is not inside the overlap of corridor[{}] and corridor[{}] "
                                   "(after the {} m safety margin)", k, k + 1, model.margin));
  check_body_inside(spec, model.given.front(), 0, spec.start, "start");
  check_body_inside(spec, model.given.back(), static_cast<int>(model.given.size()) - 1,
                    spec.goal, "goal");
  return model;
}

void check_body_inside(const ProblemSpec& spec, const ConvexPolytope& polytope, int index,
                       const BoundaryState& state, const char* which) {
  const double out = polytope.signed_distance(state.position);
  if (out > 1e-9)
    throw InputError(spec.source, std::string(which) + ".position",
                     fmt::format("is outside corridor[{}] by {:.4g} m", index, out));
  const Mat3 R = rotation_matrix(state.attitude);
  double worst = -1e300;
  int worst_vertex = 0;
  for (size_t l = 0; l < spec.vehicle.shape.size(); ++l) {
    const double d = polytope.signed_distance(state.position + R * spec.vehicle.shape[l]);
    if (d > worst) worst = d, worst_vertex = static_cast<int>(l);
  }
  if (worst > 1e-9)
    throw InputError(spec.source, std::string(which),
                     fmt::format("the body does not fit in corridor[{}] at this position and "
                                 "attitude: vehicle.shape[{}] is {:.4g} m outside",
                                 index, worst_vertex, worst));
}

}  // namespace omnitraj
