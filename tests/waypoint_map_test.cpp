// The duration map and the convex-hull waypoint map: values, smoothness, derivatives against
// central differences, and inverses.
#include "math/waypoint_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "math/polytope.hpp"

namespace omnitraj {
namespace {

// ---------------------------------------------------------------- time map

TEST(TimeMap, Values) {
  EXPECT_DOUBLE_EQ(time_map::forward(0.0), 1.0);
  EXPECT_DOUBLE_EQ(time_map::forward(1.0), 2.5);
  EXPECT_DOUBLE_EQ(time_map::forward(2.0), 5.0);
  EXPECT_DOUBLE_EQ(time_map::forward(-1.0), 1.0 / 2.5);
  EXPECT_DOUBLE_EQ(time_map::forward(-2.0), 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(time_map::derivative(0.0), 1.0);
  EXPECT_DOUBLE_EQ(time_map::derivative(1.0), 2.0);
  EXPECT_DOUBLE_EQ(time_map::derivative(-1.0), 2.0 / (2.5 * 2.5));
  for (double tau = -50; tau <= 50; tau += 0.37) {
    EXPECT_GT(time_map::forward(tau), 0.0);
    EXPECT_GT(time_map::derivative(tau), 0.0);
  }
}

// One-sided limits of T, T' and T'' at 0 agree (T'' from one-sided differences of T').
TEST(TimeMap, C2AtZero) {
  for (double h : {1e-3, 1e-4, 1e-5}) {
    EXPECT_NEAR(time_map::forward(h), time_map::forward(-h), 2.1 * h);
    EXPECT_NEAR(time_map::forward(h) - 1.0, h, h * h);
    EXPECT_NEAR(time_map::forward(-h) - 1.0, -h, h * h);
    EXPECT_NEAR(time_map::derivative(h), 1.0, 1.01 * h);
    EXPECT_NEAR(time_map::derivative(-h), 1.0, 1.01 * h);
    const double right = (time_map::derivative(h) - time_map::derivative(0.0)) / h;
    const double left = (time_map::derivative(0.0) - time_map::derivative(-h)) / h;
    EXPECT_NEAR(right, 1.0, 10 * h);
    EXPECT_NEAR(left, 1.0, 10 * h);
  }
}

TEST(TimeMap, DerivativeMatchesCentralDifferences) {
  std::vector<double> taus = {0.0, 1e-9, -1e-9, 1e-3, -1e-3, 0.5, -0.5, 3.0, -3.0, 40.0, -40.0};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20, 20);
  for (int i = 0; i < 200; ++i) taus.push_back(u(rng));
  for (double tau : taus) {
    const double h = 1e-5 * std::max(1.0, std::abs(tau));
    const double fd = (time_map::forward(tau + h) - time_map::forward(tau - h)) / (2 * h);
    const double an = time_map::derivative(tau);
    EXPECT_NEAR(fd, an, 1e-7 * std::abs(an)) << "tau = " << tau;
  }
}

TEST(TimeMap, InverseRoundTrip) {
  for (double e = -4.0; e <= 4.0; e += 0.01) {
    const double T = std::pow(10.0, e);
    const double tau = time_map::inverse(T);
    EXPECT_NEAR(time_map::forward(tau), T, 4e-16 * T * std::max(1.0, std::abs(tau)))
        << "T = " << T;
    EXPECT_EQ(tau > 0, T > 1) << "T = " << T;
  }
  for (double tau = -150; tau <= 150; tau += 0.25)
    EXPECT_NEAR(time_map::inverse(time_map::forward(tau)), tau, 1e-12 * std::max(1.0, std::abs(tau)));
  // Near T = 1 the inverse keeps full relative precision: both branches agree with
  // T = 1 + tau + tau^2/2 + O(tau^3), so tau = dt - dt^2/2 + O(dt^3) for T = 1 + dt.
  for (double step : {1e-15, -1e-15, 1e-10, -1e-10, 1e-6, -1e-6, 1e-4, -1e-4}) {
    const double T = 1.0 + step;
    const double dt = T - 1.0;  // exact
    EXPECT_NEAR(time_map::inverse(T), dt - 0.5 * dt * dt, 1e-14 * std::abs(dt) + std::abs(dt * dt * dt));
  }
  EXPECT_EQ(time_map::inverse(1.0), 0.0);
}

TEST(TimeMap, InverseRejectsNonPositive) {
  for (double T : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()})
    EXPECT_THROW(time_map::inverse(T), std::domain_error) << T;
}

// ---------------------------------------------------------------- hull map

std::vector<Vec3> cube_vertices(double h, const Vec3& c = Vec3::Zero()) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i) v.push_back(c + h * Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  return v;
}

// A random polytope: planes tangent to spheres of radius 1 .. ~1.5 around centre, so the
// vertex set is non-trivial; retried until bounded.
ConvexPolytope random_polytope(std::mt19937& rng, const Vec3& centre, int planes) {
  std::normal_distribution<double> g;
  while (true) {
    Planes A(planes, 3);
    VecX b(planes);
    for (int k = 0; k < planes; ++k) {
      const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
      A.row(k) = n.transpose();
      b[k] = n.dot(centre) + 1.0 + 0.2 * std::abs(g(rng));
    }
    PolytopeResult r = make_polytope(A, b);
    if (r.polytope) return *r.polytope;
  }
}

std::vector<Vec3> random_polytope_vertices(std::mt19937& rng, const Vec3& centre, int planes) {
  return random_polytope(rng, centre, planes).vertices;
}

double diameter(const std::vector<Vec3>& v) {
  double d = 0;
  for (const Vec3& a : v)
    for (const Vec3& b : v) d = std::max(d, (a - b).norm());
  return d;
}

// Image of xi as explicit convex weights, to check that forward stays in the hull.
VecX weights_of(const VecX& xi) { return xi.cwiseAbs2() / xi.squaredNorm(); }

// A few hulls of different character: a cube, a random polytope far from the origin, a flat
// square, a set with duplicate and non-extreme points, a single point.
std::vector<std::vector<Vec3>> test_hulls() {
  std::mt19937 rng(21);
  std::vector<std::vector<Vec3>> hulls;
  hulls.push_back(cube_vertices(1.0));
  hulls.push_back(random_polytope_vertices(rng, Vec3(300, -200, 50), 14));
  hulls.push_back(random_polytope_vertices(rng, Vec3(0.1, 0.2, 0.3), 9));
  hulls.push_back({Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(2, 2, 1), Vec3(0, 2, 1)});  // flat
  std::vector<Vec3> messy = cube_vertices(0.5, Vec3(1, 1, 1));
  messy.push_back(Vec3(1, 1, 1));             // interior point
  messy.push_back(messy[0]);                  // duplicate vertex
  messy.push_back(Vec3(1.5, 1.5, 1.0));       // on a face
  hulls.push_back(messy);
  std::normal_distribution<double> g;
  for (int k = 0; k < 3; ++k) {  // nearly flat: thin tetrahedra make the solver's corner cases
    std::vector<Vec3> thin;
    for (int i = 0; i < 8; ++i) thin.emplace_back(g(rng), g(rng), 1e-3 * g(rng));
    hulls.push_back(thin);
  }
  hulls.push_back({Vec3(4, 5, 6)});           // single point
  hulls.push_back({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  return hulls;
}

TEST(HullMap, ForwardStaysInTheHull) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const ConvexPolytope poly = random_polytope(rng, Vec3(1, 2, 3), 12);
  const std::vector<Vec3>& v = poly.vertices;
  const HullMap map(v);
  for (int trial = 0; trial < 2000; ++trial) {
    VecX xi(map.dimension());
    for (int i = 0; i < xi.size(); ++i) xi[i] = g(rng) * (trial % 3 == 0 ? 1e3 : 1.0);
    if (trial % 5 == 0) xi[trial % xi.size()] = 0.0;
    const Vec3 q = map.forward(xi.data());
    EXPECT_LE(poly.signed_distance(q), 1e-12);
    Vec3 direct = Vec3::Zero();
    const VecX w = weights_of(xi);
    for (int i = 0; i < xi.size(); ++i) direct += w[i] * v[i];
    EXPECT_LE((q - direct).norm(), 1e-13);
  }
}

// d(gq . q)/dxi by central differences against backward, which must ADD to gxi.
TEST(HullMap, BackwardMatchesCentralDifferences) {
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  int checked = 0;
  for (const auto& v : test_hulls()) {
    const HullMap map(v);
    const int n = map.dimension();
    for (int trial = 0; trial < 30; ++trial) {
      VecX xi(n);
      for (int i = 0; i < n; ++i) xi[i] = g(rng);
      if (trial % 4 == 1 && n > 1) xi[0] = 0.0;                  // a zero entry
      if (trial % 4 == 2) xi *= 1e-3;                             // small norm
      if (trial % 4 == 3) xi *= 1e3;                              // large norm
      if (trial == 0) xi = VecX::Constant(n, 1.0 / std::sqrt(n));  // the uniform point
      const Vec3 gq(g(rng), g(rng), g(rng));
      const VecX base = VecX::Constant(n, 0.25);
      VecX gxi = base;
      map.backward(xi.data(), gq, gxi.data());
      gxi -= base;
      VecX fd(n);
      const double h = 1e-6 * xi.norm();
      for (int i = 0; i < n; ++i) {
        VecX xp = xi, xm = xi;
        xp[i] += h;
        xm[i] -= h;
        fd[i] = (gq.dot(map.forward(xp.data())) - gq.dot(map.forward(xm.data()))) / (2 * h);
      }
      // Rounding noise of the differences: ~eps |gq| max|v| / h.
      double vmax = 0;
      for (const Vec3& a : v) vmax = std::max(vmax, a.norm());
      const double noise = 1e-15 * gq.norm() * vmax / h;
      EXPECT_LE((gxi - fd).cwiseAbs().maxCoeff(), 1e-6 * fd.cwiseAbs().maxCoeff() + noise)
          << "hull of " << n << ", trial " << trial << "\n an " << gxi.transpose() << "\n fd "
          << fd.transpose();
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(HullMap, NormPenaltyValueAndGradient) {
  std::mt19937 rng(13);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 9;
    VecX xi(n);
    for (int i = 0; i < n; ++i) xi[i] = g(rng) * (trial % 2 ? 0.1 : 2.0);
    const double w = 0.5 + trial;
    const VecX base = VecX::LinSpaced(n, -1, 1);
    VecX gxi = base;
    const double value = HullMap::norm_penalty(xi.data(), n, w, gxi.data());
    EXPECT_NEAR(value, w * std::pow(xi.squaredNorm() - 1.0, 2), 1e-12 * (1 + value));
    gxi -= base;
    for (int i = 0; i < n; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(xi[i]));
      VecX xp = xi, xm = xi;
      xp[i] += h;
      xm[i] -= h;
      const double fd = (HullMap::norm_penalty(xp.data(), n, w, nullptr) -
                         HullMap::norm_penalty(xm.data(), n, w, nullptr)) / (2 * h);
      EXPECT_NEAR(gxi[i], fd, 1e-6 * std::max(1.0, std::abs(fd)));
    }
  }
  // Zero value and gradient on the unit sphere.
  VecX xi = VecX::Constant(4, 0.5);
  VecX gxi = VecX::Zero(4);
  EXPECT_NEAR(HullMap::norm_penalty(xi.data(), 4, 3.0, gxi.data()), 0.0, 1e-30);
  EXPECT_LE(gxi.cwiseAbs().maxCoeff(), 1e-15);
}

// forward(inverse(p)) == p for points in the hull, with |xi| = 1 and (for interior points)
// no zero entry.
TEST(HullMap, InverseOfInteriorPointsAndVertices) {
  std::mt19937 rng(17);
  std::gamma_distribution<double> gamma(1.0);
  for (const auto& v : test_hulls()) {
    const HullMap map(v);
    const int n = map.dimension();
    const double diam = std::max(diameter(v), 1e-300);
    std::vector<Vec3> points = v;  // every vertex
    for (int trial = 0; trial < 200; ++trial) {
      VecX w(n);
      for (int i = 0; i < n; ++i) w[i] = gamma(rng) + 1e-3;
      w /= w.sum();
      Vec3 p = Vec3::Zero();
      for (int i = 0; i < n; ++i) p += w[i] * v[i];
      points.push_back(p);
    }
    const size_t interior_end = points.size();
    for (int trial = 0; trial < 200; ++trial) {  // on chords and triangles: often on the boundary
      Vec3 p = Vec3::Zero();
      double total = 0;
      for (int k = 0; k < 2 + trial % 2; ++k) {
        const double w = gamma(rng);
        p += w * v[rng() % n];
        total += w;
      }
      points.push_back(p / total);
    }
    for (size_t k = 0; k < points.size(); ++k) {
      const Vec3& p = points[k];
      const VecX xi = map.inverse(p);
      ASSERT_EQ(xi.size(), n);
      EXPECT_NEAR(xi.norm(), 1.0, 1e-14);
      const Vec3 q = map.forward(xi.data());
      EXPECT_LE((q - p).norm(), 1e-9 * diam + 1e-15 * p.norm()) << "hull of " << n << ", point " << p.transpose();
      if (k >= v.size() && k < interior_end && n > 1)
        EXPECT_GT(xi.minCoeff(), 0.0) << "interior point " << k;
    }
  }
}

// Points outside map to the nearest point of the hull, checked by the projection's
// variational inequality (p - r) . (v_i - r) <= 0 for every vertex, and against the exact
// projection onto a box.
TEST(HullMap, InverseOfOutsidePointsIsTheNearestHullPoint) {
  std::mt19937 rng(19);
  std::normal_distribution<double> g;
  for (const auto& v : test_hulls()) {
    const HullMap map(v);
    const double diam = std::max(diameter(v), 1.0);
    Vec3 c = Vec3::Zero();
    for (const Vec3& a : v) c += a;
    c /= v.size();
    for (int trial = 0; trial < 200; ++trial) {
      const double far = trial % 4 == 0 ? 1e3 : (trial % 4 == 1 ? 1e-3 : 1.0);
      const Vec3 p = c + far * diam * Vec3(g(rng), g(rng), g(rng));
      const VecX xi = map.inverse(p);
      const Vec3 r = map.forward(xi.data());
      double worst = -1e300;
      for (const Vec3& a : v) worst = std::max(worst, (p - r).dot(a - r));
      EXPECT_LE(worst, 1e-9 * diam * std::max(diam, (p - r).norm())) << p.transpose();
    }
  }
  const HullMap cube(cube_vertices(1.0, Vec3(10, 0, 0)));
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p = Vec3(10, 0, 0) + 3.0 * Vec3(g(rng), g(rng), g(rng));
    const Vec3 want = p.cwiseMax(Vec3(9, -1, -1)).cwiseMin(Vec3(11, 1, 1));
    const VecX xi = cube.inverse(p);
    EXPECT_LE((cube.forward(xi.data()) - want).norm(), 1e-10) << p.transpose();
  }
}

TEST(HullMap, AFreePointIsTheIdentityWithoutARegulariser) {
  const HullMap free = HullMap::free_point();
  EXPECT_TRUE(free.is_free());
  EXPECT_FALSE(HullMap(cube_vertices(1.0)).is_free());
  EXPECT_EQ(free.dimension(), 3);
  EXPECT_TRUE(free.vertices().empty());
  const double xi[3] = {0.3, -2.0, 7.5};
  EXPECT_EQ(free.forward(xi), Vec3(0.3, -2.0, 7.5));
  // backward ADDS gq (dq/dxi is the identity).
  double g[3] = {1.0, 2.0, 3.0};
  free.backward(xi, Vec3(0.5, -0.25, 4.0), g);
  EXPECT_EQ(Vec3(g[0], g[1], g[2]), Vec3(1.5, 1.75, 7.0));
  // Any point, inside a polytope or not, is its own preimage.
  const VecX back = free.inverse(Vec3(-4.0, 1e3, 0.125));
  ASSERT_EQ(back.size(), 3);
  EXPECT_EQ(Vec3(back[0], back[1], back[2]), Vec3(-4.0, 1e3, 0.125));
  // No |xi| term: the position is the variable itself. A hull's regulariser is norm_penalty.
  double gr[3] = {0.0, 0.0, 0.0};
  EXPECT_EQ(free.regulariser(xi, 10.0, gr), 0.0);
  EXPECT_EQ(Vec3(gr[0], gr[1], gr[2]), Vec3::Zero());
  const HullMap cube(cube_vertices(1.0));
  VecX w = VecX::Constant(cube.dimension(), 0.5), gw = VecX::Zero(cube.dimension()),
       gn = VecX::Zero(cube.dimension());
  EXPECT_EQ(cube.regulariser(w.data(), 2.0, gw.data()),
            HullMap::norm_penalty(w.data(), cube.dimension(), 2.0, gn.data()));
  EXPECT_EQ(gw, gn);
}

TEST(HullMap, RejectsBadInput) {
  EXPECT_THROW(HullMap(std::vector<Vec3>{}), std::invalid_argument);
  EXPECT_THROW(HullMap({Vec3(0, 0, std::nan(""))}), std::invalid_argument);
  const HullMap map(cube_vertices(1.0));
  EXPECT_THROW(map.inverse(Vec3(0, std::numeric_limits<double>::infinity(), 0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace omnitraj
