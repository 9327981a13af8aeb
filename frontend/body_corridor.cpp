#include "frontend/body_corridor.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "frontend/body_fit.hpp"
#include "frontend/convex_obstacles.hpp"
#include "frontend/gjk.hpp"

namespace omnitraj {
namespace {

std::string where(const Vec3& p) {
  return fmt::format("({:.3f}, {:.3f}, {:.3f})", p.x(), p.y(), p.z());
}

struct Pose {
  Vec3 p;
  Vec4 q;
};

// Why a segment's polytope could not be grown with the body's margin.
struct TooClose {
  double distance;
  std::string what;
};

class Grower {
 public:
  Grower(const ObstacleMap& map, const std::vector<Vec3>& shape, const BodyCorridorOptions& o)
      : map_(map), shape_(shape), o_(o), solids_(convex_cover(map, o.corridor.ring_segments)) {
    for (const Vec3& v : shape) radius_ = std::max(radius_, v.norm());
  }

  // The polytope of segment a-b, or why not.
  std::optional<ConvexPolytope> grow(const Pose& a, const Pose& b, TooClose& why) const {
    const double c = o_.corridor.clearance, need = c + o_.segment_margin;
    const double need_end = c + o_.corridor.joint_margin;
    // The swept vertices.
    const double turn = rotation_between(a.q, b.q);
    const int steps = std::max(1, static_cast<int>(std::ceil(
                                      std::max((b.p - a.p).norm(), radius_ * turn) / o_.sweep_step)));
    std::vector<Vec3> S, ends;  // ends: the body at the two end poses
    for (int k = 0; k <= steps; ++k) {
      const double u = double(k) / steps;
      const Vec3 p = a.p + u * (b.p - a.p);
      const Mat3 R = rotation_matrix(quaternion_slerp(a.q, b.q, u));
      for (const Vec3& v : shape_) {
        S.push_back(p + R * v);
        if (k == 0 || k == steps) ends.push_back(S.back());
      }
    }
    Vec3 lo = S.front(), hi = S.front();
    for (const Vec3& s : S) lo = lo.cwiseMin(s), hi = hi.cwiseMax(s);
    const Vec3 blo = map_.lo + Vec3::Constant(c), bhi = map_.hi - Vec3::Constant(c);
    Vec3 elo = ends.front(), ehi = ends.front();
    for (const Vec3& e : ends) elo = elo.cwiseMin(e), ehi = ehi.cwiseMax(e);
    for (int k = 0; k < 3; ++k)
      if (lo[k] - blo[k] < need - c || bhi[k] - hi[k] < need - c ||
          elo[k] - blo[k] < need_end - c || bhi[k] - ehi[k] < need_end - c) {
        why = {std::min(lo[k] - map_.lo[k], map_.hi[k] - hi[k]), "the bounds"};
        return std::nullopt;
      }
    std::vector<Vec3> normals;
    std::vector<double> offsets;
    const Vec3 box_lo = (lo - Vec3::Constant(o_.corridor.box_margin)).cwiseMax(blo);
    const Vec3 box_hi = (hi + Vec3::Constant(o_.corridor.box_margin)).cwiseMin(bhi);
    for (int k = 0; k < 3; ++k) {
      normals.push_back(Vec3::Unit(k)), offsets.push_back(box_hi[k]);
      normals.push_back(-Vec3::Unit(k)), offsets.push_back(-box_lo[k]);
    }
    auto support_of = [](const std::vector<Vec3>& P) {
      return [&P](const Vec3& d) {
        std::size_t best = 0;
        double m = -1e300;
        for (std::size_t i = 0; i < P.size(); ++i)
          if (const double x = d.dot(P[i]); x > m) m = x, best = i;
        return P[best];
      };
    };
    const auto support_S = support_of(S), support_ends = support_of(ends);
    struct Near {
      const ConvexObstacle* solid;
      GjkResult gjk;
    };
    std::vector<Near> near;
    const Vec3 grow = Vec3::Constant(c);
    for (const ConvexObstacle& s : solids_) {
      if (!((s.lo.array() <= (box_hi + grow).array()).all() &&
            ((box_lo - grow).array() <= s.hi.array()).all()))
        continue;
      near.push_back({&s, gjk_distance(support_S, [&s](const Vec3& d) { return s.support(d); },
                                       1e-9, 200)});
    }
    std::sort(near.begin(), near.end(),
              [](const Near& x, const Near& y) { return x.gjk.lower < y.gjk.lower; });
    std::vector<std::pair<Vec3, double>> tangents;
    for (const Near& k : near) {
      bool beyond = false;
      for (const auto& [n, e] : tangents)
        if (k.solid->min_along(n) >= e) {
          beyond = true;
          break;
        }
      if (beyond) continue;
      const double d = k.gjk.upper;
      if (k.gjk.intersecting || d <= std::min(need, need_end)) {
        why = {k.gjk.intersecting ? 0.0 : d, map_.obstacle_name(k.solid->source)};
        return std::nullopt;
      }
      const Vec3 n = -k.gjk.nearest / k.gjk.nearest.norm();  // from S towards the solid
      const double e = k.solid->min_along(n);
      // Sound whatever GJK's accuracy: the plane is placed from the solid's support, and S is
      // checked against it directly.
      if (n.dot(support_S(n)) > e - need || n.dot(support_ends(n)) > e - need_end) {
        why = {std::min(e - n.dot(support_S(n)) + o_.corridor.joint_margin - o_.segment_margin,
                        e - n.dot(support_ends(n))),
               map_.obstacle_name(k.solid->source)};
        return std::nullopt;
      }
      tangents.emplace_back(n, e);
      normals.push_back(n), offsets.push_back(e - c);
    }
    PolytopeResult r = make_polytope(normals, offsets);
    if (!r.polytope) {
      why = {0.0, r.message};
      return std::nullopt;
    }
    return std::move(*r.polytope);
  }

 private:
  const ObstacleMap& map_;
  const std::vector<Vec3>& shape_;
  BodyCorridorOptions o_;
  std::vector<ConvexObstacle> solids_;
  double radius_ = 0.0;
};

}  // namespace

Corridor generate_body_corridor(const ObstacleMap& map, const std::vector<Vec3>& positions,
                                const std::vector<Vec4>& attitudes, const std::vector<Vec3>& shape,
                                const BodyCorridorOptions& o) {
  const CorridorOptions& co = o.corridor;
  if (!(co.clearance > 0.0) || !(co.box_margin > 0.0) || !(co.joint_margin >= 0.0) ||
      !(o.sweep_step > 0.0) || o.max_splits < 0 || !(o.segment_margin >= 0.0))
    throw CorridorError(
        "body corridor options: need clearance > 0, box_margin > 0, joint_margin >= 0, "
        "sweep_step > 0, max_splits >= 0, segment_margin >= 0");
  if (positions.size() != attitudes.size())
    throw CorridorError("body corridor: as many attitudes as positions are needed");
  std::vector<Pose> path;
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (path.empty() || (positions[i] - path.back().p).norm() > 1e-9 ||
        std::abs(std::abs(attitudes[i].normalized().dot(path.back().q)) - 1.0) > 1e-12)
      path.push_back({positions[i], attitudes[i].normalized()});
  if (path.size() < 2) throw CorridorError("the SE(3) path needs two distinct poses");

  const Grower grower(map, shape, o);
  Corridor out;
  std::vector<Pose> poses{path.front()};
  // The polytope of a-b (segment i of the path, halved `depth` times so far), or of its two
  // halves in turn, split at the middle pose, when it cannot be grown.
  std::function<void(std::size_t, const Pose&, const Pose&, int)> grow =
      [&](std::size_t i, const Pose& a, const Pose& b, int depth) {
        TooClose why{0.0, ""};
        if (std::optional<ConvexPolytope> P = grower.grow(a, b, why)) {
          out.polytopes.push_back(std::move(*P));
          poses.push_back(b);
          return;
        }
        if (depth >= o.max_splits)
          throw CorridorError(fmt::format(
              "body corridor, segment {}: the body swept from {} to {} comes within {:.3f} m of "
              "{} (the corridor needs clearance {} + {} m along a segment, + {} m at its ends), "
              "also after {} halvings; search the SE(3) path with a larger margin",
              i, where(a.p), where(b.p), why.distance, why.what, co.clearance, o.segment_margin,
              co.joint_margin, o.max_splits));
        const Pose middle{0.5 * (a.p + b.p), quaternion_slerp(a.q, b.q, 0.5)};
        grow(i, a, middle, depth + 1);
        grow(i, middle, b, depth + 1);
      };
  for (std::size_t i = 0; i + 1 < path.size(); ++i) grow(i, path[i], path[i + 1], 0);
  for (const Pose& p : poses) out.path.push_back(p.p), out.attitudes.push_back(p.q);
  // Check, do not assume: the body at every joint pose lies in the overlap with the margin.
  for (std::size_t k = 0; k + 1 < out.polytopes.size(); ++k) {
    PolytopeResult overlap = intersect(out.polytopes[k], out.polytopes[k + 1]);
    const Pose& j = poses[k + 1];
    double out_by = 1e300;
    if (overlap.polytope) {
      ConvexPolytope shrunk = *overlap.polytope;
      shrunk.offsets.array() -= co.joint_margin;
      out_by = body_protrusion(shrunk, shape, j.p, j.q);
    }
    if (!(out_by <= 0.0))
      throw CorridorError(fmt::format(
          "body corridor: polytopes {} and {} do not hold the body at the path's pose {} with "
          "{} m to spare{}", k, k + 1, where(j.p), co.joint_margin,
          overlap.polytope ? "" : " (they do not overlap)"));
    out.joints.push_back(BodyFit{j.p, j.q, -out_by});
  }
  return out;
}

}  // namespace omnitraj
