#include "frontend/corridor_generator.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "frontend/convex_obstacles.hpp"

namespace omnitraj {
namespace {

std::string where(const Vec3& p) {
  return fmt::format("({:.3f}, {:.3f}, {:.3f})", p.x(), p.y(), p.z());
}

struct Candidate {
  const ConvexObstacle* solid;
  double distance;
  Vec3 on_segment, on_solid;
};

bool boxes_overlap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
  return (alo.array() <= bhi.array()).all() && (blo.array() <= ahi.array()).all();
}

ConvexPolytope grow_polytope(const ObstacleMap& map, const std::vector<ConvexObstacle>& solids,
                             const Vec3& p, const Vec3& q, const CorridorOptions& o,
                             const std::string& name, int& considered) {
  const double c = o.clearance;
  // The local box: along the segment, `end_margin` beyond its ends; across it, `box_margin`
  // to either side; never beyond the map's bounds less the clearance. Short end margins keep
  // the overlap of consecutive polytopes around their common path point, where the planner
  // puts the joint between them.
  const Vec3 u = (q - p).normalized();
  const Vec3 v = (std::abs(u.z()) < 0.9 ? u.cross(Vec3::UnitZ()) : u.cross(Vec3::UnitX())).normalized();
  const Vec3 w = u.cross(v);
  const Vec3 blo = map.lo + Vec3::Constant(c), bhi = map.hi - Vec3::Constant(c);
  for (const Vec3* e : {&p, &q})
    if (((*e - blo).array() <= 0.0).any() || ((bhi - *e).array() <= 0.0).any())
      throw CorridorError(fmt::format("{}: the path point {} is within {} m of the map's bounds",
                                      name, where(*e), c));

  std::vector<Vec3> normals;
  std::vector<double> offsets;
  for (int a = 0; a < 3; ++a) {
    normals.push_back(Vec3::Unit(a)), offsets.push_back(bhi[a]);
    normals.push_back(-Vec3::Unit(a)), offsets.push_back(-blo[a]);
  }
  normals.push_back(u), offsets.push_back(u.dot(q) + o.end_margin);
  normals.push_back(-u), offsets.push_back(-u.dot(p) + o.end_margin);
  for (const Vec3& n : {v, w}) {
    normals.push_back(n), offsets.push_back(n.dot(p) + o.box_margin);
    normals.push_back(-n), offsets.push_back(-n.dot(p) + o.box_margin);
  }
  // The bounding box of that region, for picking the obstacles near it.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (double a : {-o.end_margin, o.end_margin + (q - p).norm()})
    for (double b : {-o.box_margin, o.box_margin})
      for (double d : {-o.box_margin, o.box_margin}) {
        const Vec3 corner = p + a * u + b * v + d * w;
        lo = lo.cwiseMin(corner), hi = hi.cwiseMax(corner);
      }
  lo = lo.cwiseMax(blo), hi = hi.cwiseMin(bhi);

  // Solids that could come within `clearance` of the local box, nearest first.
  std::vector<Candidate> near;
  const Vec3 grow = Vec3::Constant(c);
  for (const auto& s : solids) {
    if (!boxes_overlap(s.lo, s.hi, lo - grow, hi + grow)) continue;
    Candidate k{&s, 0.0, Vec3::Zero(), Vec3::Zero()};
    k.distance = closest_points(s, p, q, k.on_segment, k.on_solid);
    near.push_back(k);
  }
  considered += static_cast<int>(near.size());
  std::sort(near.begin(), near.end(),
            [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });

  std::vector<std::pair<Vec3, double>> tangents;  // (n, n . b) of the planes added so far
  for (const Candidate& k : near) {
    bool beyond = false;  // entirely on the far side of a tangent plane already added
    for (const auto& [n, e] : tangents)
      if (k.solid->min_along(n) >= e) {
        beyond = true;
        break;
      }
    if (beyond) continue;
    if (k.distance <= c * 1.01)
      throw CorridorError(fmt::format(
          "{}: the segment {} - {} passes within {:.3g} m of {} (the corridor keeps {} m)", name,
          where(p), where(q), k.distance, map.obstacle_name(k.solid->source), c));
    const Vec3 n = (k.on_solid - k.on_segment) / k.distance;
    const double e = n.dot(k.on_solid);
    // The search is exact to ~1e-12; make sure anyway that the segment is strictly inside.
    if (std::max(n.dot(p), n.dot(q)) > e - c - 1e-9)
      throw CorridorError(fmt::format("{}: cannot separate the segment from {}", name,
                                      map.obstacle_name(k.solid->source)));
    tangents.emplace_back(n, e);
    normals.push_back(n), offsets.push_back(e - c);
  }

  PolytopeResult r = make_polytope(normals, offsets);
  if (!r.polytope) throw CorridorError(fmt::format("{}: {}", name, r.message));
  return std::move(*r.polytope);
}

}  // namespace

Corridor generate_corridor(const ObstacleMap& map, const std::vector<Vec3>& path_in,
                           const std::vector<Vec3>& shape, const CorridorOptions& o,
                           const Vec4& start_attitude, const Vec4& goal_attitude) {
  if (!(o.clearance > 0.0) || !(o.box_margin > 0.0) || !(o.end_margin > 0.0) ||
      !(o.joint_margin >= 0.0))
    throw CorridorError(
        "corridor options: need clearance > 0, box_margin > 0, end_margin > 0, joint_margin >= 0");
  std::vector<Vec3> path;
  for (const Vec3& p : path_in)
    if (path.empty() || (p - path.back()).norm() > 1e-9) path.push_back(p);
  if (path.size() < 2) throw CorridorError("the path needs two distinct points");
  const std::vector<ConvexObstacle> solids = convex_cover(map, o.ring_segments);
  Corridor out;
  auto grow = [&](std::size_t i) {
    return grow_polytope(map, solids, path[i], path[i + 1], o, fmt::format("polytope {}", i),
                         out.obstacles_considered);
  };
  for (std::size_t i = 0; i + 1 < path.size(); ++i) out.polytopes.push_back(grow(i));

  // Check, do not assume: the body fits at start and goal and in every overlap.
  auto protrusion = [&](const ConvexPolytope& P, const Vec3& p, const Vec4& q) {
    ConvexPolytope shrunk = P;
    shrunk.offsets.array() -= o.joint_margin;
    return body_protrusion(shrunk, shape, p, q);
  };
  // A tangent plane of an obstacle near the far part of the first (last) segment can cut
  // close to the start (goal): then split the segment near its end and grow again, a few
  // times, each time closer.
  for (int end = 0; end < 2; ++end) {
    for (int attempt = 0;; ++attempt) {
      const bool start = end == 0;
      const std::size_t k = start ? 0 : out.polytopes.size() - 1;
      const Vec3& p = start ? path.front() : path.back();
      const double out_by = protrusion(out.polytopes[k], p, start ? start_attitude : goal_attitude);
      if (out_by <= 0.0) break;
      const char* which = start ? "start" : "goal";
      if (attempt == 4)
        throw CorridorError(fmt::format(
            "the body at the {} {} sticks {:.3f} m out of polytope {} (less {} m): the {} is "
            "too close to an obstacle or the bounds",
            which, where(p), out_by, k, o.joint_margin, which));
      const Vec3& next = start ? path[1] : path[path.size() - 2];
      const double len = (next - p).norm();
      const Vec3 cut = p + (next - p) * (std::min(1.0, 0.5 * len) / len);
      if (start) {
        path.insert(path.begin() + 1, cut);
        out.polytopes.insert(out.polytopes.begin(), grow(0));
        out.polytopes[1] = grow(1);
      } else {
        path.insert(path.end() - 1, cut);
        const std::size_t n = path.size() - 1;  // segments
        out.polytopes.back() = grow(n - 2);
        out.polytopes.push_back(grow(n - 1));
      }
    }
  }
  for (std::size_t i = 0; i + 1 < out.polytopes.size(); ++i) {
    PolytopeResult overlap = intersect(out.polytopes[i], out.polytopes[i + 1]);
    std::optional<BodyFit> fit;
    if (overlap.polytope) fit = fit_body(*overlap.polytope, shape, o.joint_margin);
    if (!fit)
      throw CorridorError(fmt::format(
          "polytopes {} and {} (around the path point {}) overlap too little to hold the body "
          "with {} m to spare{}; search the path with a larger clearance",
          i, i + 1, where(path[i + 1]), o.joint_margin,
          overlap.polytope ? "" : " (they do not overlap at all)"));
    out.joints.push_back(*fit);
  }
  out.path = path;
  return out;
}

}  // namespace omnitraj
