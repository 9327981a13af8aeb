// Vertex enumeration of {p : n_k . p <= d_k} by plane triples, with the checks the corridor
// needs. Runs once per polytope at set-up, never per evaluation, so clarity beats speed here,
// but it is still only O(K^3 * K) on the (deduplicated) planes.
//
// What make_polytope returns, beyond the header's contract:
//  - Only planes that carry a vertex are kept (a plane is kept when it is one of the three
//    planes of an accepted vertex, or some vertex lies on it within tolerance). A plane with
//    no vertex on it cannot cut the polytope, so dropping it leaves the set unchanged and
//    saves the optimiser's corridor penalty a dot product per vehicle vertex and sample.
//    Planes that touch the polytope only in a vertex or an edge are kept.
//  - Planes whose unit normals agree within kSameNormal are merged into the tighter one.
//  - Kept planes stay in input order; vertices are cluster means of the triple solutions.
//
// Tolerances are relative to the problem's scale, max_k |d_k| (the distance of the farthest
// plane from the origin), so the result does not depend on the unit of length.
#include "math/polytope.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace omnitraj {
namespace {

constexpr double kSameNormal = 1e-9;  // |n_i - n_j| below this: one plane
constexpr double kMinDet = 1e-9;      // |n_i . (n_j x n_k)| below this: no well-defined vertex
constexpr double kFeasible = 1e-9;    // * scale: a point this far outside a plane still counts
constexpr double kMerge = 1e-8;       // * scale: vertices this close are one vertex
constexpr double kOnPlane = 1e-8;     // * scale: a vertex this close to a plane lies on it
constexpr double kMinCross = 1e-9;    // |n_i x n_j| below this: no well-defined edge direction
constexpr double kRay = 1e-9;         // n . y <= this for every plane: y is a recession direction
constexpr double kBox = 1e4;          // * scale: half-size of the box used to tell empty from
                                      // unbounded when no vertex exists

struct Enumeration {
  std::vector<Vec3> vertices;
  std::vector<bool> touched;  // per plane: some vertex lies on it
};

// The intersection points of all well-conditioned plane triples that satisfy every plane,
// merged into vertices.
Enumeration enumerate(const Planes& N, const VecX& d, double scale) {
  const int K = static_cast<int>(d.size());
  const double feasible = kFeasible * scale;
  const double merge2 = (kMerge * scale) * (kMerge * scale);
  const double on_plane = kOnPlane * scale;

  Enumeration e;
  e.touched.assign(K, false);
  std::vector<int> count;  // candidates merged into each vertex
  std::vector<Vec3> sum;

  for (int i = 0; i < K; ++i) {
    const Vec3 ni = N.row(i).transpose();
    for (int j = i + 1; j < K; ++j) {
      const Vec3 nj = N.row(j).transpose();
      const Vec3 nij = ni.cross(nj);
      if (nij.norm() < kMinDet) continue;  // parallel pair: every triple with it is singular
      for (int k = j + 1; k < K; ++k) {
        const Vec3 nk = N.row(k).transpose();
        const Vec3 njk = nj.cross(nk);
        const double det = ni.dot(njk);
        if (std::abs(det) < kMinDet) continue;
        // Cramer's rule with the adjugate of [ni nj nk]^T.
        const Vec3 v = (d[i] * njk + d[j] * nk.cross(ni) + d[k] * nij) / det;
        bool ok = true;
        for (int m = 0; m < K && ok; ++m) ok = N.row(m).dot(v) - d[m] <= feasible;
        if (!ok) continue;

        e.touched[i] = e.touched[j] = e.touched[k] = true;
        int hit = -1;
        for (int a = 0; a < static_cast<int>(e.vertices.size()); ++a) {
          if ((e.vertices[a] - v).squaredNorm() <= merge2) {
            hit = a;
            break;
          }
        }
        if (hit < 0) {
          e.vertices.push_back(v);
          sum.push_back(v);
          count.push_back(1);
        } else {
          sum[hit] += v;
          ++count[hit];
          e.vertices[hit] = sum[hit] / count[hit];
        }
      }
    }
  }
  for (const Vec3& v : e.vertices)
    for (int m = 0; m < K; ++m)
      if (!e.touched[m] && N.row(m).dot(v) - d[m] >= -on_plane) e.touched[m] = true;
  return e;
}

// A pointed polyhedron with a vertex is unbounded exactly when its recession cone
// {y : N y <= 0} has an extreme ray, and every extreme ray in 3-D is +-(n_i x n_j).
bool has_recession_ray(const Planes& N) {
  const int K = static_cast<int>(N.rows());
  for (int i = 0; i < K; ++i) {
    for (int j = i + 1; j < K; ++j) {
      Vec3 y = N.row(i).transpose().cross(N.row(j).transpose());
      const double len = y.norm();
      if (len < kMinCross) continue;
      y /= len;
      const VecX s = N * y;
      if (s.maxCoeff() <= kRay || s.minCoeff() >= -kRay) return true;
    }
  }
  return false;
}

PolytopeResult reject(PolytopeDefect defect, std::string message) {
  PolytopeResult r;
  r.defect = defect;
  r.message = std::move(message);
  return r;
}

}  // namespace

double ConvexPolytope::signed_distance(const Vec3& p) const {
  double worst = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < size(); ++k) worst = std::max(worst, normals.row(k).dot(p) - offsets[k]);
  return worst;
}

double ConvexPolytope::signed_distance(const std::vector<Vec3>& body, const Vec3& p,
                                       const Mat3& R) const {
  constexpr std::size_t kChunk = 8;
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t first = 0; first < body.size(); first += kChunk) {
    const std::size_t m = std::min(kChunk, body.size() - first);
    double x[kChunk], y[kChunk], z[kChunk], lane[kChunk];
    for (std::size_t l = 0; l < m; ++l) {
      const Vec3 w = p + R * body[first + l];
      x[l] = w.x(), y[l] = w.y(), z[l] = w.z();
      lane[l] = -std::numeric_limits<double>::infinity();
    }
    for (int k = 0; k < size(); ++k) {
      const double a = normals(k, 0), b = normals(k, 1), c = normals(k, 2), d = offsets[k];
      // (a x + b y) + c z: the association of Eigen's dot of a row of the row-major
      // normals (one packet of two, then the third), so every value is the one
      // signed_distance(p) forms (tests/polytope_test.cpp).
      for (std::size_t l = 0; l < m; ++l)
        lane[l] = std::max(lane[l], (a * x[l] + b * y[l]) + c * z[l] - d);
    }
    for (std::size_t l = 0; l < m; ++l) worst = std::max(worst, lane[l]);
  }
  return worst;
}

Vec3 ConvexPolytope::centroid() const {
  if (vertices.empty()) return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 c = Vec3::Zero();
  for (const Vec3& v : vertices) c += v;
  return c / static_cast<double>(vertices.size());
}

double inner_slack(const ConvexPolytope& p, const Vec3& point) {
  return -p.signed_distance(point);
}

PolytopeResult make_polytope(const std::vector<Vec3>& normals, const std::vector<double>& offsets,
                             double min_inradius) {
  if (normals.size() != offsets.size())
    throw std::invalid_argument(fmt::format("make_polytope: {} normals but {} offsets",
                                            normals.size(), offsets.size()));
  Planes A(static_cast<Eigen::Index>(normals.size()), 3);
  VecX b(static_cast<Eigen::Index>(normals.size()));
  for (std::size_t i = 0; i < normals.size(); ++i) {
    A.row(static_cast<Eigen::Index>(i)) = normals[i].transpose();
    b[static_cast<Eigen::Index>(i)] = offsets[i];
  }
  return make_polytope(A, b, min_inradius);
}

PolytopeResult make_polytope(const Planes& A, const VecX& b, double min_inradius) {
  if (A.rows() != b.size())
    throw std::invalid_argument(fmt::format("make_polytope: {} plane rows but {} offsets",
                                            A.rows(), b.size()));
  const int rows = static_cast<int>(A.rows());

  // Unit normals; reject rows that do not define a plane.
  Planes N(rows, 3);
  VecX d(rows);
  for (int k = 0; k < rows; ++k) {
    const Vec3 a = A.row(k).transpose();
    if (!a.allFinite())
      return reject(PolytopeDefect::zero_normal,
                    fmt::format("has a non-finite normal in plane row {}", k));
    if (!std::isfinite(b[k]))
      return reject(PolytopeDefect::zero_normal,
                    fmt::format("has a non-finite offset in plane row {}", k));
    const double len = a.norm();
    if (!(len > std::numeric_limits<double>::min()) || !std::isfinite(b[k] / len))
      return reject(PolytopeDefect::zero_normal,
                    fmt::format("has a zero normal in plane row {} (it is not a plane)", k));
    N.row(k) = (a / len).transpose();
    d[k] = b[k] / len;
  }

  // One plane per normal direction, with the tightest offset.
  std::vector<int> keep;
  keep.reserve(rows);
  for (int k = 0; k < rows; ++k) {
    bool merged = false;
    for (int& u : keep) {
      if ((N.row(u) - N.row(k)).norm() <= kSameNormal) {
        if (d[k] < d[u]) u = k;
        merged = true;
        break;
      }
    }
    if (!merged) keep.push_back(k);
  }
  const int K = static_cast<int>(keep.size());
  Planes Nu(K, 3);
  VecX du(K);
  for (int k = 0; k < K; ++k) {
    Nu.row(k) = N.row(keep[k]);
    du[k] = d[keep[k]];
  }

  double scale = du.size() > 0 ? du.cwiseAbs().maxCoeff() : 0.0;
  if (!(scale > 0.0)) scale = 1.0;  // every plane through the origin: a cone or a point

  Enumeration e = enumerate(Nu, du, scale);
  if (e.vertices.empty()) {
    // No vertex: empty, or unbounded containing a line (a slab, a prism). A large box tells
    // them apart: the box-clipped set has a vertex exactly when the set is not empty.
    Planes Nb(K + 6, 3);
    VecX db(K + 6);
    Nb.topRows(K) = Nu;
    db.head(K) = du;
    const double half = kBox * scale;
    for (int a = 0; a < 3; ++a) {
      Nb.row(K + 2 * a) = Vec3::Unit(a).transpose();
      Nb.row(K + 2 * a + 1) = -Vec3::Unit(a).transpose();
      db[K + 2 * a] = db[K + 2 * a + 1] = half;
    }
    const Enumeration boxed = enumerate(Nb, db, scale);
    if (boxed.vertices.empty())
      return reject(PolytopeDefect::empty, "is empty (the planes have no common point)");
    return reject(PolytopeDefect::unbounded,
                  "is unbounded (the planes do not enclose a finite region)");
  }
  if (has_recession_ray(Nu))
    return reject(PolytopeDefect::unbounded,
                  "is unbounded (the planes do not enclose a finite region)");

  ConvexPolytope poly;
  int kept = 0;
  for (int k = 0; k < K; ++k) kept += e.touched[k] ? 1 : 0;
  poly.normals.resize(kept, 3);
  poly.offsets.resize(kept);
  for (int k = 0, r = 0; k < K; ++k) {
    if (!e.touched[k]) continue;
    poly.normals.row(r) = Nu.row(k);
    poly.offsets[r] = du[k];
    ++r;
  }
  poly.vertices = std::move(e.vertices);

  const double slack = inner_slack(poly, poly.centroid());
  if (poly.vertices.size() < 4 || !(slack >= min_inradius))
    return reject(PolytopeDefect::flat,
                  fmt::format("is flat (no interior: its vertex centroid is {:.3g} from the "
                              "nearest plane, less than the required {:.3g})",
                              std::max(slack, 0.0), min_inradius));

  PolytopeResult r;
  r.polytope = std::move(poly);
  return r;
}

PolytopeResult intersect(const ConvexPolytope& a, const ConvexPolytope& b,
                         double min_inradius) {
  Planes N(a.size() + b.size(), 3);
  VecX d(a.size() + b.size());
  N.topRows(a.size()) = a.normals;
  N.bottomRows(b.size()) = b.normals;
  d.head(a.size()) = a.offsets;
  d.tail(b.size()) = b.offsets;
  return make_polytope(N, d, min_inradius);
}

PolytopeResult shrink(const ConvexPolytope& p, double margin) {
  if (!std::isfinite(margin))
    throw std::invalid_argument("shrink: the margin must be finite");
  // The planes of p are exactly those that carry a vertex; moving each inward by margin is
  // the erosion of p by a ball of radius margin (the dropped planes would stay redundant).
  return make_polytope(p.normals, (p.offsets.array() - margin).matrix());
}

}  // namespace omnitraj
