// make_polytope, intersect and shrink against polytopes whose vertices are known exactly, and
// every rejection reason.
#include "math/polytope.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace omnitraj {
namespace {

struct PlaneList {
  std::vector<Vec3> n;
  std::vector<double> d;
  void add(const Vec3& normal, double offset) {
    n.push_back(normal);
    d.push_back(offset);
  }
  Planes A() const {
    Planes a(n.size(), 3);
    for (size_t k = 0; k < n.size(); ++k) a.row(k) = n[k].transpose();
    return a;
  }
  VecX b() const {
    VecX v(d.size());
    for (size_t k = 0; k < d.size(); ++k) v[k] = d[k];
    return v;
  }
  PolytopeResult make(double min_inradius = 1e-6) const {
    return make_polytope(A(), b(), min_inradius);
  }
};

// An axis-aligned box lo <= p <= hi.
PlaneList box(const Vec3& lo, const Vec3& hi) {
  PlaneList p;
  for (int a = 0; a < 3; ++a) {
    p.add(Vec3::Unit(a), hi[a]);
    p.add(-Vec3::Unit(a), -lo[a]);
  }
  return p;
}

std::vector<Vec3> box_corners(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  return v;
}

// Same point sets up to order, each point matched exactly once within tol.
::testing::AssertionResult same_points(const std::vector<Vec3>& got,
                                       const std::vector<Vec3>& want, double tol) {
  if (got.size() != want.size())
    return ::testing::AssertionFailure()
           << "got " << got.size() << " vertices, want " << want.size();
  std::vector<bool> used(got.size(), false);
  for (const Vec3& w : want) {
    int hit = -1;
    for (size_t i = 0; i < got.size(); ++i)
      if (!used[i] && (got[i] - w).norm() <= tol) hit = static_cast<int>(i);
    if (hit < 0)
      return ::testing::AssertionFailure() << "no vertex at " << w.transpose();
    used[hit] = true;
  }
  return ::testing::AssertionSuccess();
}

// Structural checks of any accepted polytope: unit normals, every vertex inside every plane and
// on at least 3 of them, every kept plane carries a vertex.
void expect_consistent(const ConvexPolytope& p, double tol) {
  for (int k = 0; k < p.size(); ++k) EXPECT_NEAR(p.normals.row(k).norm(), 1.0, 1e-14);
  std::vector<int> per_plane(p.size(), 0);
  for (const Vec3& v : p.vertices) {
    int on = 0;
    for (int k = 0; k < p.size(); ++k) {
      const double r = p.normals.row(k).dot(v) - p.offsets[k];
      EXPECT_LE(r, tol) << "vertex " << v.transpose() << " outside plane " << k;
      if (std::abs(r) <= tol) ++on, ++per_plane[k];
    }
    EXPECT_GE(on, 3) << "vertex " << v.transpose() << " lies on " << on << " planes";
  }
  for (int k = 0; k < p.size(); ++k) EXPECT_GT(per_plane[k], 0) << "plane " << k << " kept";
}

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

TEST(MakePolytope, UnitCubeWithRedundantDuplicateAndNearParallelPlanes) {
  const Vec3 lo(-1, -1, -1), hi(1, 1, 1);
  PlaneList p;
  // The six faces, with rows of different lengths.
  p.add(Vec3(2, 0, 0), 2);
  p.add(Vec3(-0.5, 0, 0), 0.5);
  p.add(Vec3(0, 3, 0), 3);
  p.add(Vec3(0, -1, 0), 1);
  p.add(Vec3(0, 0, 1e-3), 1e-3);
  p.add(Vec3(0, 0, -7), 7);
  p.add(Vec3(4, 0, 0), 4);                                     // exact duplicate
  p.add(Vec3(0, 1, 1e-12), 1.0 + 1e-10);                       // looser near-duplicate
  p.add(Vec3(1, 1, 1), 10);                                    // far away
  const double e = 1e-5, s = std::sqrt(1 + e * e);
  p.add(Vec3(1, e, 0) / s, (1 + 2 * e) / s);                   // near-parallel, redundant
  p.add(Vec3(-1e-7, 0, -1), 1 + 1e-6);                          // near-parallel, redundant
  p.add(Vec3(1, 1, 1), 3);                                     // touches the corner (1,1,1)

  const PolytopeResult r = p.make();
  ASSERT_TRUE(r.polytope) << r.message;
  EXPECT_EQ(r.defect, PolytopeDefect::none);
  const ConvexPolytope& c = *r.polytope;
  EXPECT_TRUE(same_points(c.vertices, box_corners(lo, hi), 1e-12));
  // Six faces plus the plane through a corner; the rest carry no vertex and are dropped.
  EXPECT_EQ(c.size(), 7);
  expect_consistent(c, 1e-9);
  EXPECT_NEAR(inner_slack(c, c.centroid()), 1.0, 1e-12);
}

TEST(MakePolytope, TighterNearDuplicateWins) {
  PlaneList p = box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  p.add(Vec3(1, 1e-12, 0), 0.5);  // same normal within 1e-9, tighter
  const PolytopeResult r = p.make();
  ASSERT_TRUE(r.polytope) << r.message;
  EXPECT_EQ(r.polytope->size(), 6);
  EXPECT_TRUE(same_points(r.polytope->vertices,
                          box_corners(Vec3(-1, -1, -1), Vec3(0.5, 1, 1)), 1e-10));
}

// A plane at a small angle to the face x = 1 cuts a sliver off: the vertices on the sliver come
// from triples with |det| ~ angle.
TEST(MakePolytope, NearParallelCuttingPlane) {
  for (double e : {1e-2, 1e-4, 1e-6, 1e-7}) {
    PlaneList p = box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
    p.add(Vec3(1, e, 0), 1);  // x + e y <= 1
    const PolytopeResult r = p.make();
    ASSERT_TRUE(r.polytope) << r.message;
    std::vector<Vec3> want;
    for (double z : {-1.0, 1.0}) {
      want.emplace_back(-1, -1, z);
      want.emplace_back(-1, 1, z);
      want.emplace_back(1, -1, z);
      want.emplace_back(1, 0, z);
      want.emplace_back(1 - e, 1, z);
    }
    EXPECT_TRUE(same_points(r.polytope->vertices, want, 1e-8)) << "e = " << e;
    EXPECT_EQ(r.polytope->size(), 7);
    expect_consistent(*r.polytope, 1e-8);
  }
}

// |x| + |y| + |z| <= 1: four planes meet at every vertex.
TEST(MakePolytope, OctahedronWithDegenerateVertices) {
  PlaneList p;
  for (int i = 0; i < 8; ++i)
    p.add(Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1), 1);
  const PolytopeResult r = p.make();
  ASSERT_TRUE(r.polytope) << r.message;
  std::vector<Vec3> want;
  for (int a = 0; a < 3; ++a) {
    want.push_back(Vec3::Unit(a));
    want.push_back(-Vec3::Unit(a));
  }
  EXPECT_TRUE(same_points(r.polytope->vertices, want, 1e-12));
  EXPECT_EQ(r.polytope->size(), 8);
  expect_consistent(*r.polytope, 1e-12);
}

TEST(MakePolytope, RandomRotatedBoxes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Mat3 R = random_rotation(rng);
    const Vec3 c = 20.0 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 h = Vec3(u(rng), u(rng), u(rng)).cwiseAbs() + Vec3::Constant(0.05);
    PlaneList p;
    for (int a = 0; a < 3; ++a) {
      const Vec3 n = R.col(a);
      p.add(n, n.dot(c) + h[a]);
      p.add(-n, -n.dot(c) + h[a]);
    }
    const PolytopeResult r = p.make();
    ASSERT_TRUE(r.polytope) << r.message;
    std::vector<Vec3> want;
    for (int i = 0; i < 8; ++i)
      want.push_back(c + R * Vec3(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(),
                                  i & 4 ? h.z() : -h.z()));
    EXPECT_TRUE(same_points(r.polytope->vertices, want, 1e-11));
    expect_consistent(*r.polytope, 1e-10);
    EXPECT_NEAR(inner_slack(*r.polytope, r.polytope->centroid()), h.minCoeff(), 1e-11);
  }
}

// The facets of conv(points) by brute force over point triples (random points are in general
// position), so the expected vertex set is the set of points on some facet.
TEST(MakePolytope, RandomHullOfPoints) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Vec3> pts;
    const Vec3 shift = 5.0 * Vec3(u(rng), u(rng), u(rng));
    for (int i = 0; i < 25; ++i) pts.push_back(shift + Vec3(u(rng), u(rng), u(rng)));
    const int n = static_cast<int>(pts.size());
    std::vector<std::pair<Vec3, double>> planes;
    std::vector<bool> extreme(n, false);
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        for (int k = j + 1; k < n; ++k) {
          Vec3 nn = (pts[j] - pts[i]).cross(pts[k] - pts[i]).normalized();
          double lo = 0, hi = 0;
          for (int m = 0; m < n; ++m) {
            const double t = nn.dot(pts[m] - pts[i]);
            lo = std::min(lo, t);
            hi = std::max(hi, t);
          }
          if (hi > 1e-12 && lo < -1e-12) continue;  // points on both sides: not a facet
          if (hi > 1e-12) nn = -nn;
          planes.emplace_back(nn, nn.dot(pts[i]));
          extreme[i] = extreme[j] = extreme[k] = true;
        }
    const size_t facets = planes.size();
    for (size_t f = 0; f < facets; ++f)  // redundant: every facet moved outward
      planes.emplace_back(planes[f].first, planes[f].second + 0.1 * (1 + u(rng)));
    std::shuffle(planes.begin(), planes.end(), rng);
    PlaneList p;
    for (const auto& [nn, dd] : planes) p.add(nn, dd);

    std::vector<Vec3> want;
    for (int i = 0; i < n; ++i)
      if (extreme[i]) want.push_back(pts[i]);
    const PolytopeResult r = p.make();
    ASSERT_TRUE(r.polytope) << r.message;
    EXPECT_TRUE(same_points(r.polytope->vertices, want, 1e-10));
    EXPECT_EQ(r.polytope->size(), static_cast<int>(facets));
    expect_consistent(*r.polytope, 1e-10);
  }
}

TEST(MakePolytope, ScaleInvariant) {
  for (double size : {1e-4, 1.0, 1e4}) {
    for (double far : {0.0, 1e3}) {
      const Vec3 lo = Vec3(far, -far, 2 * far) - size * Vec3(1, 2, 3);
      const Vec3 hi = Vec3(far, -far, 2 * far) + size * Vec3(1, 2, 3);
      const PolytopeResult r = box(lo, hi).make(1e-6 * size);
      ASSERT_TRUE(r.polytope) << r.message;
      EXPECT_TRUE(same_points(r.polytope->vertices, box_corners(lo, hi), 1e-12 * (size + far)));
    }
  }
}

TEST(MakePolytope, RejectsEmpty) {
  PlaneList p = box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  p.add(Vec3(1, 1, 1), -0.1);  // x + y + z <= -0.1 misses the box
  PolytopeResult r = p.make();
  EXPECT_FALSE(r.polytope);
  EXPECT_EQ(r.defect, PolytopeDefect::empty);
  EXPECT_NE(r.message.find("empty"), std::string::npos) << r.message;

  PlaneList slab;  // 1 <= x <= 0: empty and without any vertex
  slab.add(Vec3(1, 0, 0), 0);
  slab.add(Vec3(-1, 0, 0), -1);
  r = slab.make();
  EXPECT_EQ(r.defect, PolytopeDefect::empty) << r.message;
}

TEST(MakePolytope, RejectsUnbounded) {
  std::vector<PlaneList> cases;
  cases.emplace_back();  // no planes at all
  PlaneList half;
  half.add(Vec3(0, 0, 1), 1);
  cases.push_back(half);
  PlaneList slab = half;  // contains lines
  slab.add(Vec3(0, 0, -1), 1);
  cases.push_back(slab);
  PlaneList prism = slab;  // an infinite square prism along x
  prism.add(Vec3(0, 1, 0), 1);
  prism.add(Vec3(0, -1, 0), 1);
  cases.push_back(prism);
  PlaneList octant;  // pointed: a vertex at the origin and rays along the axes
  for (int a = 0; a < 3; ++a) octant.add(-Vec3::Unit(a), 0);
  cases.push_back(octant);
  PlaneList open = box(Vec3(0, 0, 0), Vec3(1, 1, 1));  // a box without its top
  open.n.erase(open.n.begin() + 4);
  open.d.erase(open.d.begin() + 4);
  cases.push_back(open);
  PlaneList wedge = open;  // a leaning plane on top that never closes it: z >= x - 0.5
  wedge.add(Vec3(1, 0, -1), 0.5);
  cases.push_back(wedge);
  for (size_t i = 0; i < cases.size(); ++i) {
    const PolytopeResult r = cases[i].make();
    EXPECT_FALSE(r.polytope) << "case " << i;
    EXPECT_EQ(r.defect, PolytopeDefect::unbounded) << "case " << i << ": " << r.message;
    EXPECT_NE(r.message.find("unbounded"), std::string::npos) << r.message;
  }
}

TEST(MakePolytope, RejectsFlat) {
  // A unit square in the plane z = 0.
  PlaneList p = box(Vec3(0, 0, 0), Vec3(1, 1, 0));
  PolytopeResult r = p.make();
  EXPECT_FALSE(r.polytope);
  EXPECT_EQ(r.defect, PolytopeDefect::flat) << r.message;
  EXPECT_NE(r.message.find("flat"), std::string::npos) << r.message;
  // A box 1e-7 thick: it has an interior, but less than the default inradius 1e-6.
  r = box(Vec3(0, 0, 0), Vec3(1, 1, 1e-7)).make();
  EXPECT_EQ(r.defect, PolytopeDefect::flat) << r.message;
  // The same box passes when the caller asks for less.
  r = box(Vec3(0, 0, 0), Vec3(1, 1, 1e-7)).make(1e-8);
  EXPECT_TRUE(r.polytope) << r.message;
  // A single point: three pairs of coincident opposite planes.
  r = box(Vec3(1, 2, 3), Vec3(1, 2, 3)).make();
  EXPECT_EQ(r.defect, PolytopeDefect::flat) << r.message;
  // A segment.
  r = box(Vec3(1, 2, 3), Vec3(2, 2, 3)).make();
  EXPECT_EQ(r.defect, PolytopeDefect::flat) << r.message;
}

TEST(MakePolytope, RejectsBadRowsNamingTheRow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    Vec3 n;
    double d;
  };
  for (const Case& c : {Case{Vec3(0, 0, 0), 1.0}, Case{Vec3(nan, 0, 1), 1.0},
                        Case{Vec3(0, inf, 0), 1.0}, Case{Vec3(0, 0, 1), nan},
                        Case{Vec3(0, 0, 1), inf}}) {
    PlaneList p = box(Vec3(0, 0, 0), Vec3(1, 1, 1));
    p.n.insert(p.n.begin() + 3, c.n);
    p.d.insert(p.d.begin() + 3, c.d);
    const PolytopeResult r = p.make();
    EXPECT_FALSE(r.polytope);
    EXPECT_EQ(r.defect, PolytopeDefect::zero_normal) << r.message;
    EXPECT_NE(r.message.find("row 3"), std::string::npos) << r.message;
  }
}

TEST(MakePolytope, RejectsMismatchedSizes) {
  EXPECT_THROW(make_polytope(Planes::Zero(3, 3), VecX::Zero(2)), std::invalid_argument);
}

TEST(Polytope, DistancesAndCentroid) {
  const PolytopeResult r = box(Vec3(0, 0, 0), Vec3(2, 4, 6)).make();
  ASSERT_TRUE(r.polytope);
  const ConvexPolytope& p = *r.polytope;
  EXPECT_TRUE(p.centroid().isApprox(Vec3(1, 2, 3), 1e-14));
  EXPECT_DOUBLE_EQ(inner_slack(p, Vec3(1, 2, 3)), 1.0);
  EXPECT_DOUBLE_EQ(p.signed_distance(Vec3(1, 2, 3)), -1.0);
  EXPECT_DOUBLE_EQ(p.signed_distance(Vec3(3.5, 2, 3)), 1.5);
  EXPECT_DOUBLE_EQ(inner_slack(p, Vec3(1, -0.25, 3)), -0.25);
  EXPECT_TRUE(p.contains(Vec3(2, 4, 6)));
  EXPECT_FALSE(p.contains(Vec3(2, 4, 6.1)));
  EXPECT_TRUE(p.contains(Vec3(2, 4, 6.1), 0.2));
}

// The body's signed distance is the loop over its vertices, bit for bit: the same values (an
// association of the dot product other than Eigen's differs in the last bits at about a third
// of them), for bodies of fewer vertices than one chunk, exactly one, and several.
TEST(Polytope, BodySignedDistanceIsTheLoopOverItsVertices) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int outside = 0, inside = 0;
  for (int trial = 0; trial < 200; ++trial) {
    PlaneList planes;  // a random polytope around a far-off centre, as in UTM-like maps
    const Vec3 centre(3e5 + 10 * u(rng), 5e6 + 10 * u(rng), 20 * u(rng));
    for (int k = 0; k < 8 + trial % 13; ++k) {
      const Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized();
      planes.add(n, n.dot(centre) + 1.5 + u(rng));
    }
    for (int a = 0; a < 3; ++a) {  // bounded
      planes.add(Vec3::Unit(a), centre[a] + 3.0);
      planes.add(-Vec3::Unit(a), -centre[a] + 3.0);
    }
    const PolytopeResult r = planes.make();
    ASSERT_TRUE(r.polytope) << r.message;
    const ConvexPolytope& P = *r.polytope;
    std::vector<Vec3> body(static_cast<std::size_t>(1 + trial % 20));
    for (Vec3& v : body) v = 0.6 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 p = centre + 1.2 * Vec3(u(rng), u(rng), u(rng));
    const Mat3 R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    double loop = -std::numeric_limits<double>::infinity();
    for (const Vec3& v : body) loop = std::max(loop, P.signed_distance(p + R * v));
    EXPECT_EQ(P.signed_distance(body, p, R), loop) << "trial " << trial;
    ++(loop > 0.0 ? outside : inside);
  }
  EXPECT_GT(outside, 20);
  EXPECT_GT(inside, 20);
  EXPECT_EQ(ConvexPolytope().signed_distance(std::vector<Vec3>{}, Vec3::Zero(), Mat3::Identity()),
            -std::numeric_limits<double>::infinity());
}

TEST(Intersect, OverlappingBoxes) {
  const PolytopeResult a = box(Vec3(0, 0, 0), Vec3(2, 2, 2)).make();
  const PolytopeResult b = box(Vec3(1, 1, 1), Vec3(3, 3, 3)).make();
  ASSERT_TRUE(a.polytope && b.polytope);
  const PolytopeResult r = intersect(*a.polytope, *b.polytope);
  ASSERT_TRUE(r.polytope) << r.message;
  EXPECT_TRUE(same_points(r.polytope->vertices, box_corners(Vec3(1, 1, 1), Vec3(2, 2, 2)),
                          1e-12));
  EXPECT_EQ(r.polytope->size(), 6);  // the six outer planes of the pair carry no vertex
  expect_consistent(*r.polytope, 1e-12);
}

TEST(Intersect, RotatedBoxes) {
  // A cube and the same cube turned 45 degrees about z: an octagonal prism.
  const PolytopeResult a = box(Vec3(-1, -1, -1), Vec3(1, 1, 1)).make();
  PlaneList turned;
  const double c = std::sqrt(0.5);
  for (const Vec3& n : {Vec3(c, c, 0), Vec3(-c, c, 0), Vec3(c, -c, 0), Vec3(-c, -c, 0),
                        Vec3(0, 0, 1), Vec3(0, 0, -1)})
    turned.add(n, 1.0);
  const PolytopeResult b = turned.make();
  ASSERT_TRUE(a.polytope && b.polytope);
  const PolytopeResult r = intersect(*a.polytope, *b.polytope);
  ASSERT_TRUE(r.polytope) << r.message;
  EXPECT_EQ(r.polytope->vertices.size(), 16u);
  EXPECT_EQ(r.polytope->size(), 10);
  expect_consistent(*r.polytope, 1e-12);
  const double t = std::sqrt(2.0) - 1.0;  // octagon vertices at (1, t), (t, 1), ...
  EXPECT_TRUE(r.polytope->contains(Vec3(1, t, 1), 1e-12));
  EXPECT_FALSE(r.polytope->contains(Vec3(1, t + 1e-6, 0), 1e-9));
}

TEST(Intersect, DisjointAndTouchingBoxes) {
  const PolytopeResult a = box(Vec3(0, 0, 0), Vec3(1, 1, 1)).make();
  const PolytopeResult b = box(Vec3(2, 0, 0), Vec3(3, 1, 1)).make();
  const PolytopeResult t = box(Vec3(1, 0, 0), Vec3(2, 1, 1)).make();
  ASSERT_TRUE(a.polytope && b.polytope && t.polytope);
  PolytopeResult r = intersect(*a.polytope, *b.polytope);
  EXPECT_FALSE(r.polytope);
  EXPECT_EQ(r.defect, PolytopeDefect::empty) << r.message;
  r = intersect(*a.polytope, *t.polytope);  // they share the face x = 1
  EXPECT_FALSE(r.polytope);
  EXPECT_EQ(r.defect, PolytopeDefect::flat) << r.message;
}

TEST(Shrink, BoxAndTetrahedron) {
  const PolytopeResult a = box(Vec3(0, 0, 0), Vec3(1, 2, 3)).make();
  ASSERT_TRUE(a.polytope);
  PolytopeResult r = shrink(*a.polytope, 0.25);
  ASSERT_TRUE(r.polytope) << r.message;
  EXPECT_TRUE(same_points(r.polytope->vertices,
                          box_corners(Vec3(0.25, 0.25, 0.25), Vec3(0.75, 1.75, 2.75)), 1e-12));

  // Every vertex of a shrunk tetrahedron is exactly margin inside the original.
  PlaneList tet;
  tet.add(Vec3(-1, 0, 0), 0);
  tet.add(Vec3(0, -1, 0), 0);
  tet.add(Vec3(0, 0, -1), 0);
  tet.add(Vec3(1, 1, 1), 1);
  const PolytopeResult t = tet.make();
  ASSERT_TRUE(t.polytope);
  r = shrink(*t.polytope, 0.05);
  ASSERT_TRUE(r.polytope) << r.message;
  ASSERT_EQ(r.polytope->vertices.size(), 4u);
  for (const Vec3& v : r.polytope->vertices)
    EXPECT_NEAR(t.polytope->signed_distance(v), -0.05, 1e-12);
}

TEST(Shrink, ThinnerThanTwiceTheMarginIsRejected) {
  const PolytopeResult a = box(Vec3(0, 0, 0), Vec3(1, 1, 0.1)).make();
  ASSERT_TRUE(a.polytope);
  EXPECT_TRUE(shrink(*a.polytope, 0.04).polytope);
  PolytopeResult r = shrink(*a.polytope, 0.05);  // exactly half the thickness: a square
  EXPECT_FALSE(r.polytope);
  EXPECT_EQ(r.defect, PolytopeDefect::flat) << r.message;
  r = shrink(*a.polytope, 0.06);
  EXPECT_FALSE(r.polytope);
  EXPECT_EQ(r.defect, PolytopeDefect::empty) << r.message;
  EXPECT_THROW(shrink(*a.polytope, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

}  // namespace
}  // namespace omnitraj
