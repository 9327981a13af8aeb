#include "frontend/convex_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace omnitraj {
namespace {

Vec3 closest_on_segment(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return a + t * d;
}

void set_bounds(ConvexObstacle& o) {
  switch (o.kind) {
    case ConvexObstacle::Kind::box:
      o.lo = o.a, o.hi = o.b;
      break;
    case ConvexObstacle::Kind::cylinder:
      o.lo = Vec3(o.a.x() - o.radius, o.a.y() - o.radius, std::min(o.a.z(), o.b.z()));
      o.hi = Vec3(o.a.x() + o.radius, o.a.y() + o.radius, std::max(o.a.z(), o.b.z()));
      break;
    case ConvexObstacle::Kind::capsule:
      o.lo = o.a.cwiseMin(o.b) - Vec3::Constant(o.radius);
      o.hi = o.a.cwiseMax(o.b) + Vec3::Constant(o.radius);
      break;
    case ConvexObstacle::Kind::triangle:
      o.lo = o.a.cwiseMin(o.b).cwiseMin(o.c);
      o.hi = o.a.cwiseMax(o.b).cwiseMax(o.c);
      break;
  }
}

}  // namespace

Vec3 ConvexObstacle::project(const Vec3& p) const {
  switch (kind) {
    case Kind::box:
      return p.cwiseMax(a).cwiseMin(b);
    case Kind::cylinder: {
      Vec3 out(p.x(), p.y(), std::clamp(p.z(), std::min(a.z(), b.z()), std::max(a.z(), b.z())));
      const Eigen::Vector2d r = p.head<2>() - a.head<2>();
      const double len = r.norm();
      if (len > radius) out.head<2>() = a.head<2>() + r * (radius / len);
      return out;
    }
    case Kind::capsule: {
      const Vec3 c = closest_on_segment(a, b, p);
      const Vec3 r = p - c;
      const double len = r.norm();
      return len > radius ? Vec3(c + r * (radius / len)) : p;
    }
    case Kind::triangle:
      return closest_on_triangle(a, b, c, p);
  }
  return p;
}

Vec3 ConvexObstacle::support(const Vec3& d) const {
  switch (kind) {
    case Kind::box:
      return Vec3(d.x() >= 0 ? b.x() : a.x(), d.y() >= 0 ? b.y() : a.y(),
                  d.z() >= 0 ? b.z() : a.z());
    case Kind::cylinder: {
      const double zt = std::max(a.z(), b.z()), zb = std::min(a.z(), b.z());
      Vec3 s(a.x(), a.y(), d.z() >= 0 ? zt : zb);
      const double len = d.head<2>().norm();
      if (len > 0.0) s.head<2>() += d.head<2>() * (radius / len);
      return s;
    }
    case Kind::capsule: {
      Vec3 s = d.dot(b - a) >= 0 ? b : a;
      const double len = d.norm();
      if (len > 0.0) s += d * (radius / len);
      return s;
    }
    case Kind::triangle: {
      const double da = d.dot(a), db = d.dot(b), dc = d.dot(c);
      return da >= db ? (da >= dc ? a : c) : (db >= dc ? b : c);
    }
  }
  return a;
}

double ring_cover_excess(double R, int segments) {
  return R * (1.0 - std::cos(M_PI / segments));
}

std::vector<ConvexObstacle> convex_cover(const ObstacleMap& map, int ring_segments) {
  ring_segments = std::max(8, ring_segments);
  std::vector<ConvexObstacle> out;
  out.reserve(map.cylinders.size() + map.rings.size() * ring_segments + map.boxes.size() +
              map.mesh.faces.size());
  // The chords' angles are the same on every torus: their sines and cosines once.
  std::vector<Eigen::Vector2d> turn(map.rings.empty() ? 0 : ring_segments + 1);
  for (int i = 0; i < static_cast<int>(turn.size()); ++i) {
    const double th = 2.0 * M_PI * i / ring_segments;
    turn[i] = Eigen::Vector2d(std::cos(th), std::sin(th));
  }
  int source = 0;
  for (const auto& c : map.cylinders) {
    ConvexObstacle o;
    o.kind = ConvexObstacle::Kind::cylinder;
    o.a = Vec3(c.center.x(), c.center.y(), c.z0);
    o.b = Vec3(c.center.x(), c.center.y(), c.z1);
    o.radius = c.radius;
    o.source = source++;
    set_bounds(o);
    out.push_back(o);
  }
  for (const auto& r : map.rings) {
    // An orthonormal basis (u, v) of the ring's plane.
    const Vec3 n = r.axis.normalized();
    const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 u = n.cross(helper).normalized(), v = n.cross(u);
    auto at = [&](int i) { return Vec3(r.center + r.radius * (turn[i].x() * u + turn[i].y() * v)); };
    const double radius = r.thickness + ring_cover_excess(r.radius, ring_segments);
    Vec3 a = at(0);
    for (int i = 0; i < ring_segments; ++i) {
      ConvexObstacle o;
      o.kind = ConvexObstacle::Kind::capsule;
      o.a = a, o.b = at(i + 1);  // each chord's end is the next one's start
      a = o.b;
      o.radius = radius;
      o.source = source;
      set_bounds(o);
      out.push_back(o);
    }
    ++source;
  }
  for (const auto& b : map.boxes) {
    ConvexObstacle o;
    o.kind = ConvexObstacle::Kind::box;
    o.a = b.min, o.b = b.max;
    o.source = source++;
    set_bounds(o);
    out.push_back(o);
  }
  const auto& v = map.mesh.vertices;
  for (const auto& f : map.mesh.faces) {
    ConvexObstacle o;
    o.kind = ConvexObstacle::Kind::triangle;
    o.a = v[f[0]], o.b = v[f[1]], o.c = v[f[2]];
    o.source = source++;
    set_bounds(o);
    out.push_back(o);
  }
  return out;
}

namespace {

// Closest points of the segments p1-q1 and p2-q2: s and t on each, from the two lines' closest
// parameters clamped to [0, 1] in turn (the squared distance is convex in (s, t)).
double segment_segment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1,
                       Vec3& c2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-300 && e <= 1e-300) {
    s = t = 0.0;
  } else if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0, s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0, s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1, c2 = p2 + t * d2;
  return (c1 - c2).norm();
}

// A segment and a triangle: 0 where the segment pierces it; else the nearest of the ends
// against the triangle and the segment against its three edges (a segment in the triangle's
// plane that crosses it crosses an edge).
double segment_triangle(const ConvexObstacle& o, const Vec3& p, const Vec3& q, Vec3& on_segment,
                        Vec3& on_solid) {
  const Vec3 n = (o.b - o.a).cross(o.c - o.a);
  const double dp = n.dot(p - o.a), dq = n.dot(q - o.a);
  if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) {
    const Vec3 x = p + (q - p) * (dp / (dp - dq));
    const Vec3 y = closest_on_triangle(o.a, o.b, o.c, x);
    if ((y - x).norm() <= 1e-12 * (1.0 + x.cwiseAbs().maxCoeff())) {
      on_segment = on_solid = x;
      return 0.0;
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3* e : {&p, &q}) {
    const Vec3 y = closest_on_triangle(o.a, o.b, o.c, *e);
    const double d = (y - *e).norm();
    if (d < best) best = d, on_segment = *e, on_solid = y;
  }
  for (const auto& [u, w] : {std::pair{&o.a, &o.b}, std::pair{&o.b, &o.c}, std::pair{&o.c, &o.a}}) {
    Vec3 c1, c2;
    const double d = segment_segment(p, q, *u, *w, c1, c2);
    if (d < best) best = d, on_segment = c1, on_solid = c2;
  }
  return best;
}

}  // namespace

double closest_points(const ConvexObstacle& o, const Vec3& p, const Vec3& q, Vec3& on_segment,
                      Vec3& on_solid) {
  if (o.kind == ConvexObstacle::Kind::triangle) return segment_triangle(o, p, q, on_segment, on_solid);
  return closest_points_search(o, p, q, on_segment, on_solid);
}

double closest_points_search(const ConvexObstacle& o, const Vec3& p, const Vec3& q,
                             Vec3& on_segment, Vec3& on_solid) {
  // The squared distance to a convex set is convex along the segment: golden-section search
  // narrows [0, 1] to about 1e-12 in 60 steps.
  auto f = [&](double t) {
    const Vec3 x = p + t * (q - p);
    return (o.project(x) - x).squaredNorm();
  };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = 1.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 60; ++it) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo), f2 = f(x2);
    }
  }
  double t = 0.5 * (lo + hi);
  // The ends are candidates too (the search cannot land exactly on them).
  double best = f(t);
  for (double e : {0.0, 1.0})
    if (f(e) < best) best = f(e), t = e;
  on_segment = p + t * (q - p);
  on_solid = o.project(on_segment);
  return std::sqrt(best);
}

}  // namespace omnitraj
