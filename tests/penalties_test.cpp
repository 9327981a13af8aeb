// Every built-in penalty (and the norm limits' normalised form): its state gradient against
// central differences (each field of the state, R as a free 3x3 matrix), and zero value and
// gradient where its constraint holds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>
#include <algorithm>
#include <random>
#include <string>

#include "plugins/builtins.hpp"
#include "problem/scenarios.hpp"
#include "penalties/penalty.hpp"
#include "verify/finite_difference.hpp"
#include "support/state_fields.hpp"

namespace omnitraj {
namespace {

using testing::field;

struct Fixture {
  Fixture() {
    register_builtins();
    vehicle = paper_vehicle();
    ConvexPolytope box_p = *make_polytope(box(Vec3(-1, -1, 0), Vec3(1, 1, 2)).A,
                                          box(Vec3(-1, -1, 0), Vec3(1, 1, 2)).b).polytope;
    given = {box_p};
    shrunk = {*shrink(box_p, 0.03).polytope};
  }
  std::unique_ptr<Penalty> make(const std::string& type, nlohmann::json params) {
    params["type"] = type;
    const PenaltyContext ctx{vehicle, 9.81, given, shrunk, 0.03};
    return penalties().create(type, Params(params, "test", "penalties[0]"), ctx);
  }
  Vehicle vehicle;
  std::vector<ConvexPolytope> given, shrunk;
};

SampleState random_state(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  SampleState s;
  s.p = Vec3(n(rng), n(rng), 1.0 + n(rng));
  s.v = Vec3(n(rng), n(rng), n(rng));
  s.a = Vec3(n(rng), n(rng), n(rng)) * 5.0;
  s.j = Vec3(n(rng), n(rng), n(rng));
  s.q = Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
  s.R = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).toRotationMatrix();
  s.omega = Vec3(n(rng), n(rng), n(rng));
  s.omega_dot = Vec3(n(rng), n(rng), n(rng));
  return s;
}


struct TermCase {
  const char* type;
  const char* params;  // JSON
};

class PenaltyGradient : public ::testing::TestWithParam<TermCase> {};

TEST_P(PenaltyGradient, MatchesCentralDifferences) {
  Fixture fx;
  auto term = fx.make(GetParam().type, nlohmann::json::parse(GetParam().params));
  std::mt19937 rng(3);
  int active = 0;
  for (int trial = 0; trial < 40; ++trial) {
    SampleState s = random_state(rng, 0.9);
    StateGradient g;
    g.setZero();
    const double scale = 0.7;
    const double f = term->evaluate(s, scale, g);
    if (f > 0.0) ++active;
    for (int k = 0; k < 27; ++k) {
      auto along = [&](double u) {
        SampleState t = s;
        field(t, k) = u;
        StateGradient unused;
        unused.setZero();
        return scale * term->evaluate(t, scale, unused);
      };
      const double fd = testing::five_point(along, field(s, k), 1e-4);
      EXPECT_LT(testing::relative_error(field(g, k), fd), 1e-6)
          << GetParam().type << " trial " << trial << " field " << k;
    }
  }
  EXPECT_GT(active, 5) << "the test states should often violate the limit";
}

TEST_P(PenaltyGradient, ZeroWhereSatisfied) {
  Fixture fx;
  auto term = fx.make(GetParam().type, nlohmann::json::parse(GetParam().params));
  SampleState s;
  s.p = Vec3(0, 0, 1);
  s.v = Vec3(0.1, 0.2, 0.0);
  s.a = Vec3(1, 0, 0);
  s.j = Vec3(0, 0, 0);
  s.q = Vec4(1, 0, 0, 0);
  s.R = Mat3::Identity();
  s.omega = Vec3(0.1, 0, 0.2);
  s.omega_dot = Vec3::Zero();
  StateGradient g;
  g.setZero();
  EXPECT_EQ(term->evaluate(s, 1.0, g), 0.0);
  EXPECT_EQ(g.p.norm() + g.v.norm() + g.a.norm() + g.R.norm() + g.omega.norm(), 0.0);
  EXPECT_LE(term->violation(s), 0.0);
}

// inactive_for_any_attitude may say true only where evaluate() is 0 for every attitude within
// the bound on |omega|: checked at random states with many random attitudes each. The corridor
// and the angular-velocity limit must say true at some states (else the culling is dead).
TEST_P(PenaltyGradient, InactiveForAnyAttitudeIsSound) {
  Fixture fx;
  auto term = fx.make(GetParam().type, nlohmann::json::parse(GetParam().params));
  std::mt19937 rng(17);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int said_inactive = 0, said_maybe = 0;
  for (int trial = 0; trial < 400; ++trial) {
    SampleState s = random_state(rng, 0.4);
    const AttitudeBounds bounds(u(rng) * 1.2);
    if (!term->inactive_for_any_attitude(s, bounds)) {
      ++said_maybe;
      continue;
    }
    ++said_inactive;
    for (int a = 0; a < 50; ++a) {
      s.q = Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
      s.R = Eigen::Quaterniond(s.q[0], s.q[1], s.q[2], s.q[3]).toRotationMatrix();
      // |omega| anywhere up to the bound, the bound itself included.
      s.omega = Vec3(n(rng), n(rng), n(rng)).normalized() * bounds.angular_speed() *
                (a == 0 ? 1.0 : u(rng));
      s.omega_dot = 3.0 * Vec3(n(rng), n(rng), n(rng));
      StateGradient g;
      g.setZero();
      ASSERT_EQ(term->evaluate(s, 1.0, g), 0.0)
          << "said inactive at p = " << s.p.transpose() << ", |omega| <= "
          << bounds.angular_speed();
    }
  }
  const std::string type = GetParam().type;
  if (type == "corridor" || type == "angular_velocity") {
    EXPECT_GT(said_inactive, 20);
    EXPECT_GT(said_maybe, 20);
  }
}

// The normalised limits are below 1 (and one above) so that dividing by max^2 matters; the
// state of ZeroWhereSatisfied (|v| = |omega| = 0.224, |a| = 1) is within them.
INSTANTIATE_TEST_SUITE_P(
    BuiltIns, PenaltyGradient,
    ::testing::Values(TermCase{"velocity", "{}"}, TermCase{"acceleration", "{}"},
                      TermCase{"angular_velocity", "{}"}, TermCase{"corridor", "{}"},
                      TermCase{"velocity", R"({"max": 0.3, "normalised": true})"},
                      TermCase{"acceleration", R"({"max": 2.0, "normalised": true})"},
                      TermCase{"angular_velocity", R"({"max": 0.25, "normalised": true})"}),
    [](const ::testing::TestParamInfo<TermCase>& info) {
      return std::string(info.param.type) +
             (std::string(info.param.params) == "{}" ? "" : "_normalised");
    });

// Normalised is the paper's penalty divided by max^6 (g divided by max^2, cubed), and the
// gradient alike; the residuals of the constrained form do not change.
TEST(Penalties, NormalisedIsThePapersDividedByMaxToTheSixth) {
  Fixture fx;
  std::mt19937 rng(5);
  for (const char* type : {"velocity", "acceleration", "angular_velocity", "jerk",
                           "angular_acceleration"}) {
    const double max = 0.4;
    auto paper = fx.make(type, {{"max", max}});
    auto normalised = fx.make(type, {{"max", max}, {"normalised", true}});
    int active = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const SampleState s = random_state(rng, 0.9);
      StateGradient gp, gn;
      gp.setZero();
      gn.setZero();
      const double fp = paper->evaluate(s, 1.0, gp), fn = normalised->evaluate(s, 1.0, gn);
      active += fp > 0.0;
      const double k = std::pow(max, 6);
      EXPECT_NEAR(fn * k, fp, 1e-12 * std::max(1.0, fp)) << type;
      EXPECT_NEAR((gn.v * k - gp.v).norm() + (gn.a * k - gp.a).norm() + (gn.j * k - gp.j).norm() +
                      (gn.omega * k - gp.omega).norm() + (gn.omega_dot * k - gp.omega_dot).norm(),
                  0.0, 1e-10 * std::max(1.0, fp))
          << type;
      EXPECT_EQ(paper->violation(s), normalised->violation(s)) << type;
      double rp = 0.0, rn = 0.0;
      paper->residuals(s, &rp, nullptr);
      normalised->residuals(s, &rn, nullptr);
      EXPECT_EQ(rp, rn) << type;
    }
    EXPECT_GT(active, 3) << type;
  }
}

TEST(Penalties, ViolationIsInPhysicalUnits) {
  Fixture fx;
  SampleState s = random_state(*std::make_unique<std::mt19937>(1), 0.0);
  s.v = Vec3(1.0, 0, 0);
  EXPECT_NEAR(fx.make("velocity", {{"max", 0.8}})->violation(s), 0.2, 1e-12);
  s.omega = Vec3(0, 0, -1.5);
  EXPECT_NEAR(fx.make("angular_velocity", {{"max", 1.0}})->violation(s), 0.5, 1e-12);
  // Body at x = 0.7 with identity attitude: its +x face is at 1.2, 0.2 m beyond the box.
  s.p = Vec3(0.7, 0, 1);
  s.R.setIdentity();
  EXPECT_NEAR(fx.make("corridor", nlohmann::json::object())->violation(s), 0.2, 1e-12);
}

// The corridor term takes its planes two at a time and culls by the circumradius and the body
// box; it must still be sum_{k,l} max(n_k . (p + R v_l) - d_k, 0)^3 with its gradient, which
// the residuals (one plane and vertex at a time) give directly. Polytopes of even and odd
// plane counts (an odd count is padded with a plane nothing reaches), several polytopes in
// one context, and states from deep inside to beyond the walls.
TEST(Penalties, CorridorIsItsDefinitionForAnyPlaneCount) {
  Fixture fx;
  const auto prism = [](int sides, double radius, double z0, double z1) {
    Planes A(sides + 2, 3);
    VecX b(sides + 2);
    for (int k = 0; k < sides; ++k) {
      const double a = 2.0 * M_PI * k / sides;
      A.row(k) << std::cos(a), std::sin(a), 0.0;
      b[k] = radius;
    }
    A.row(sides) << 0, 0, -1;
    b[sides] = -z0;
    A.row(sides + 1) << 0, 0, 1;
    b[sides + 1] = z1;
    return *make_polytope(A, b).polytope;
  };
  fx.given = {prism(3, 1.2, 0.0, 2.0), prism(4, 1.0, 0.0, 2.0), prism(5, 1.1, 0.2, 2.2),
              prism(7, 0.9, 0.0, 1.8), prism(16, 1.0, 0.0, 2.0)};  // 5, 6, 7, 9 and 18 planes
  fx.shrunk.clear();
  for (const ConvexPolytope& P : fx.given) fx.shrunk.push_back(*shrink(P, 0.03).polytope);
  auto term = fx.make("corridor", nlohmann::json::object());
  std::mt19937 rng(5);
  int active = 0;
  for (int polytope = 0; polytope < static_cast<int>(fx.shrunk.size()); ++polytope)
    for (int trial = 0; trial < 200; ++trial) {
      SampleState s = random_state(rng, 0.5);
      s.polytope = polytope;
      const int n = term->residual_count(polytope);
      std::vector<double> r(static_cast<std::size_t>(n));
      std::vector<StateGradient> rows(static_cast<std::size_t>(n));
      for (StateGradient& g : rows) g.setZero();
      term->residuals(s, r.data(), rows.data());
      double f = 0.0;
      StateGradient want;
      want.setZero();
      for (int i = 0; i < n; ++i) {
        if (r[i] <= 0.0) continue;
        f += r[i] * r[i] * r[i];
        want.p += 3.0 * r[i] * r[i] * rows[i].p;
        want.R += 3.0 * r[i] * r[i] * rows[i].R;
      }
      StateGradient got;
      got.setZero();
      const double value = term->evaluate(s, 1.0, got);
      active += value > 0.0;
      ASSERT_NEAR(value, f, 1e-12 * std::max(1.0, f)) << "polytope " << polytope;
      EXPECT_LT((got.p - want.p).norm(), 1e-12 * std::max(1.0, want.p.norm()));
      EXPECT_LT((got.R - want.R).norm(), 1e-12 * std::max(1.0, want.R.norm()));
      EXPECT_EQ(term->inactive_for_any_attitude(s, AttitudeBounds(1.0)),
                [&] {  // no plane within the circumradius of p
                  const ConvexPolytope& P = fx.shrunk[polytope];
                  double radius = 0.0;
                  for (const Vec3& v : fx.vehicle.shape) radius = std::max(radius, v.norm());
                  for (int k = 0; k < P.size(); ++k)
                    if (P.normals.row(k).dot(s.p.transpose()) - P.offsets[k] + radius > 0.0)
                      return false;
                  return true;
                }());
    }
  EXPECT_GT(active, 200);  // the walls are reached often enough to test the sums
}

TEST(Penalties, UnknownParameterIsAnInputError) {
  Fixture fx;
  EXPECT_THROW(fx.make("velocity", {{"maxx", 1.0}}), InputError);
  EXPECT_THROW(fx.make("velocity", {{"max", -1.0}}), InputError);
  EXPECT_THROW(fx.make("corridor", {{"margin", 0.1}}), InputError);
  EXPECT_THROW(fx.make("velocity", {{"normalised", 1}}), InputError);  // not a boolean
}

}  // namespace
}  // namespace omnitraj
