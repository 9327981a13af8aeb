// Convex polytopes {p : n_k . p <= d_k}: normalisation, vertex enumeration and the checks the
// corridor needs (non-empty interior, bounded, overlap). Robust to redundant and
// near-parallel planes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace omnitraj {

// H-representation with unit normals, plus its vertices.
struct ConvexPolytope {
  Planes normals;               // K x 3, unit rows
  VecX offsets;                 // K
  std::vector<Vec3> vertices;   // unique vertices of the polytope

  int size() const { return static_cast<int>(offsets.size()); }
  // max_k (n_k . p - d_k): <= 0 inside, > 0 is the distance outside the worst plane.
  double signed_distance(const Vec3& p) const;
  // max over the body's vertices v of signed_distance(p + R v): how far the body at (p, R)
  // sticks out (<= 0 inside). The same values as that loop over the vertices, formed with the
  // planes outside and the vertices inside, which the compiler vectorises (the dense check
  // runs it at every sample).
  double signed_distance(const std::vector<Vec3>& body, const Vec3& p, const Mat3& R) const;
  bool contains(const Vec3& p, double tol = 0.0) const { return signed_distance(p) <= tol; }
  Vec3 centroid() const;        // mean of the vertices (an interior point when full-dimensional)
};

// Why a polytope was rejected, for error messages.
enum class PolytopeDefect { none, zero_normal, empty, unbounded, flat };

struct PolytopeResult {
  std::optional<ConvexPolytope> polytope;
  PolytopeDefect defect = PolytopeDefect::none;
  std::string message;  // human-readable reason when polytope is empty
};

// Normalises rows of A p <= b to unit normals, drops exact and near duplicates, enumerates the
// vertices and checks that the set is bounded with a non-empty interior of inradius at least
// `min_inradius` (measured as the smallest slack of the vertex centroid).
PolytopeResult make_polytope(const Planes& A, const VecX& b, double min_inradius = 1e-6);
// The same for planes n_k . p <= d_k given one by one (as the corridor generators collect them).
PolytopeResult make_polytope(const std::vector<Vec3>& normals, const std::vector<double>& offsets,
                             double min_inradius = 1e-6);

// The intersection of two polytopes (stacked planes), with the same checks.
PolytopeResult intersect(const ConvexPolytope& a, const ConvexPolytope& b,
                         double min_inradius = 1e-6);

// Moves every plane inward by `margin` (d_k -= margin). Vertices are recomputed; the result is
// empty when the polytope is thinner than 2 * margin somewhere that matters.
PolytopeResult shrink(const ConvexPolytope& p, double margin);

// Smallest slack of `point` over all planes: the radius of a ball around point inside p
// (negative when point is outside).
double inner_slack(const ConvexPolytope& p, const Vec3& point);

}  // namespace omnitraj
