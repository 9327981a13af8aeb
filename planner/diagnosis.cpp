#include "planner/diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace omnitraj {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string vec_text(const Vec3& v, int digits = 2) {
  return fmt::format("[{:.{}f}, {:.{}f}, {:.{}f}]", v.x(), digits, v.y(), digits, v.z(), digits);
}

double width_along(const std::vector<Vec3>& points, const Vec3& n) {
  double lo = kInf, hi = -kInf;
  for (const Vec3& p : points) {
    const double d = n.dot(p);
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  return hi - lo;
}

// The smallest width of a polytope we can vouch for: along its face normals (each is a true
// width) and, when it has few vertices, the exact minimum.
double polytope_width(const ConvexPolytope& P, Vec3* direction) {
  double best = kInf;
  for (int k = 0; k < P.size(); ++k) {
    const Vec3 n = P.normals.row(k).transpose();
    const double w = width_along(P.vertices, n);
    if (w < best) best = w, *direction = n;
  }
  Vec3 d;
  const double exact = minimum_width(P.vertices, &d);
  if (exact > 0.0 && exact < best) best = exact, *direction = d;
  return best;
}

// Where in the trajectory a time falls.
std::string place(const Trajectory& traj, double t) {
  const FlatState f = traj.state(t);
  double local = 0.0;
  const int piece = traj.locate(t, &local);
  return fmt::format("at t = {:.2f} s (piece {} of {}, in corridor[{}], position {})", t, piece,
                     traj.pieces(), traj.piece_polytope()[piece], vec_text(f.position));
}

// For the corridor: which vertex crosses which face of the piece's polytope, and by how much.
std::string corridor_contact(const ProblemModel& model, const Trajectory& traj, double t) {
  double local = 0.0;
  const int piece = traj.locate(t, &local);
  const int index = traj.piece_polytope()[piece];
  if (index < 0 || index >= static_cast<int>(model.corridor.given.size())) return "";
  const ConvexPolytope& P = model.corridor.given[index];
  const FlatState f = traj.state(t);
  const std::vector<Vec3>& shape = model.spec.vehicle.shape;
  double worst = -kInf;
  int vertex = -1, face = -1;
  for (size_t v = 0; v < shape.size(); ++v) {
    const Vec3 x = f.position + f.R * shape[v];
    for (int k = 0; k < P.size(); ++k) {
      const double d = P.normals.row(k).dot(x) - P.offsets[k];
      if (d > worst) worst = d, vertex = static_cast<int>(v), face = k;
    }
  }
  if (vertex < 0) return "";
  return fmt::format("vertex {} {} of the body crosses face {} of corridor[{}] (normal {}) by "
                     "{:.3f} m",
                     vertex, vec_text(shape[vertex], 3), face, index,
                     vec_text(P.normals.row(face).transpose(), 3), worst);
}

}  // namespace

double minimum_width(const std::vector<Vec3>& shape, Vec3* direction) {
  const int n = static_cast<int>(shape.size());
  if (n < 4 || n > kMaxExactWidthVertices) return 0.0;
  std::vector<Vec3> diffs;
  diffs.reserve(static_cast<size_t>(n) * (n - 1) / 2);
  double scale = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      diffs.push_back(shape[j] - shape[i]);
      scale = std::max(scale, diffs.back().norm());
    }
  if (!(scale > 0.0)) return 0.0;
  double best = kInf;
  for (size_t a = 0; a < diffs.size(); ++a)
    for (size_t b = a + 1; b < diffs.size(); ++b) {
      Vec3 c = diffs[a].cross(diffs[b]);
      const double len = c.norm();
      if (!(len > 1e-12 * scale * scale)) continue;  // parallel: no direction
      c /= len;
      const double w = width_along(shape, c);
      if (w < best) {
        best = w;
        if (direction) *direction = c;
      }
    }
  return std::isfinite(best) ? best : 0.0;
}

std::vector<std::string> geometric_infeasibility(const ProblemModel& model) {
  std::vector<std::string> out;
  const std::vector<Vec3>& shape = model.spec.vehicle.shape;
  Vec3 body_dir = Vec3::UnitX();
  const double body = minimum_width(shape, &body_dir);
  if (!(body > 0.0)) return out;  // a point vehicle or a shape too large to measure exactly
  const double tol = model.spec.settings.check_corridor_tolerance;
  const double margin = model.corridor.margin;
  // True when the body cannot fit in P in any attitude.
  auto judge = [&](const ConvexPolytope& P, const std::string& name) {
    Vec3 dir = Vec3::UnitX();
    const double w = polytope_width(P, &dir);
    if (w + 2.0 * tol < body) {
      out.push_back(fmt::format(
          "{} is {:.3f} m wide across {} but the body is at least {:.3f} m wide in every "
          "direction (across {} in the body frame): no attitude fits, the problem is infeasible",
          name, w, vec_text(dir, 3), body, vec_text(body_dir, 3)));
      return true;
    }
    if (w - 2.0 * margin < body)
      out.push_back(fmt::format(
          "{} is {:.3f} m wide across {}; shrunk by the safety margin ({} m each side) it is "
          "narrower than the body's smallest width {:.3f} m: the optimiser cannot keep the body "
          "inside it (lower settings.safety_margin or widen the corridor)",
          name, w, vec_text(dir, 3), margin, body));
    return false;
  };
  const auto& given = model.corridor.given;
  std::vector<bool> impossible(given.size());
  for (size_t i = 0; i < given.size(); ++i)
    impossible[i] = judge(given[i], fmt::format("corridor[{}]", i));
  for (size_t i = 0; i + 1 < given.size(); ++i) {
    if (impossible[i] || impossible[i + 1]) continue;  // implied: say it once
    const PolytopeResult both = intersect(given[i], given[i + 1]);
    if (!both.polytope)
      out.push_back(fmt::format("corridor[{}] and corridor[{}] do not overlap: {}", i, i + 1,
                                both.message));
    else
      judge(*both.polytope, fmt::format("the overlap of corridor[{}] and corridor[{}]", i, i + 1));
  }
  return out;
}

namespace {

// The built-in terms that take "normalised" (penalties/norm_limit.hpp).
bool is_norm_limit(const std::string& type) {
  for (const char* t : {"velocity", "acceleration", "angular_velocity", "jerk",
                        "angular_acceleration"})
    if (type == t) return true;
  return false;
}

}  // namespace

Diagnosis diagnose(const PlanResult& r, const ProblemModel& model) {
  Diagnosis d;
  if (r.usable()) return d;
  if (!r.summary.usable()) {
    d.summary = fmt::format("the solver returned no usable trajectory (status {}): {}",
                            to_string(r.summary.status), r.summary.message);
    if (r.summary.status == SolverStatus::non_finite)
      d.details.push_back(
          "a cost or gradient was NaN or infinite; the trajectory shown is the initial guess or "
          "the last finite iterate, and no non-finite value was written as a number");
  } else {
    // The binding term: the furthest beyond its tolerance, relative to it.
    const TermReport* worst = nullptr;
    double worst_ratio = -kInf;
    for (const TermReport& t : r.check.terms) {
      if (!t.enabled || t.ok) continue;
      const double ratio = t.allowed > 0.0 ? t.max_violation / t.allowed : kInf;
      if (!worst || ratio > worst_ratio) worst = &t, worst_ratio = ratio;
    }
    if (worst) {
      d.binding_term = worst->type;
      const std::string where = place(r.trajectory, worst->at_time);
      if (!std::isfinite(worst->max_violation)) {
        d.summary = fmt::format("{} is the binding term: its violation is not finite {}",
                                worst->type, where);
      } else {
        double limit = 0.0;
        const Term* spec = nullptr;
        for (const Term& t : model.terms)
          if (t.type == worst->type && t.enabled) {
            limit = t.penalty->limit();
            spec = &t;
          }
        if (limit > 0.0)
          d.summary = fmt::format(
              "{} is the binding term: it reaches {:.4g} {} {}, {:.0f} % over its limit {:.4g} "
              "(allowed {:.0f} %)",
              worst->type, limit + worst->max_violation, worst->unit, where,
              100.0 * worst->max_violation / limit, limit, 100.0 * worst->allowed / limit);
        else
          d.summary = fmt::format("{} is the binding term: violated by {:.4g} {} {} (allowed {:.4g})",
                                  worst->type, worst->max_violation, worst->unit, where,
                                  worst->allowed);
        if (spec && limit > 0.0 && limit < 1.0 && is_norm_limit(worst->type) &&
            !spec->params.value("normalised", false))
          d.details.push_back(fmt::format(
              "the paper's penalty pulls weakly at a limit below 1 (for a given relative "
              "overshoot its pull falls as max^6); \"normalised\": true on {} holds such "
              "limits (docs/method.md)",
              spec->field.empty() ? worst->type : spec->field));
        if (worst->type == "corridor") {
          const std::string contact = corridor_contact(model, r.trajectory, worst->at_time);
          if (!contact.empty()) d.details.push_back(contact);
        }
      }
    } else {
      d.summary = "the dense check rejected the trajectory";
    }
    if (r.summary.status == SolverStatus::time_limit ||
        r.summary.status == SolverStatus::max_iterations)
      d.details.push_back(fmt::format("the solver stopped early ({}): {}",
                                      to_string(r.summary.status), r.summary.message));
    else if (r.summary.status == SolverStatus::stopped)
      d.details.push_back("the run was stopped before it converged (interrupt or callback)");
    const FeasibilityReport& F = r.feasibility;
    if (F.exhausted)
      d.details.push_back(fmt::format(
          "the feasibility loop spent its budget ({}: {} rounds, settings.feasibility_rounds "
          "{}, feasibility_time {} s) without passing the check; the round closest to passing "
          "(round {}) is returned",
          F.budget, F.rounds.size(), model.spec.settings.feasibility_rounds,
          model.spec.settings.feasibility_time, F.returned_round + 1));
    else if (F.stopped)
      d.details.push_back(fmt::format("the feasibility loop was stopped in round {}",
                                      F.rounds.size()));
  }
  for (std::string& fact : geometric_infeasibility(model)) d.details.push_back(std::move(fact));
  return d;
}

}  // namespace omnitraj
