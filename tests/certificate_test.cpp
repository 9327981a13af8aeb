// The certificate between samples (problem/certificate.hpp, frontend/map_certificate.hpp).
// Each test can fail: the bounds are checked against sampling; a spin that sweeps a vertex
// across a plane between the check's samples and a fast crossing of a wall thinner than the
// samples' spacing pass the sampled checks and are refused by the certificate; on 120 random
// trajectories (40 per attitude map) the certificate never certifies one that sampling at
// 1e-5 s finds outside the corridor or over a limit; and the two mutations of the bound (half
// of it; the centre's motion instead of the vertices') certify such trajectories, so the
// tests would catch either.
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "attitude/attitude_map.hpp"
#include "plugins/builtins.hpp"
#include "frontend/map_certificate.hpp"
#include "frontend/map_check.hpp"
#include "planner/planner.hpp"
#include "problem/certificate.hpp"
#include "problem/piece_bounds.hpp"
#include "problem/plan_check.hpp"
#include "problem/scenarios.hpp"

namespace omnitraj {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A problem whose corridor is one box [-hx, hx] x [-hy, hy] x [0, hz] with the given body and
// terms ("corridor" always; "velocity" and "angular_velocity" at 2 m/s and 3 rad/s if asked).
ProblemSpec box_problem(Vec3 half, double body_scale, bool limits, const std::string& map) {
  ProblemSpec spec = slot_problem();
  PolytopeSpec box;
  Eigen::Matrix<double, 6, 3> A;
  A << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  box.A = A;
  box.b = (VecX(6) << half.x(), half.x(), half.y(), half.y(), half.z(), 0).finished();
  spec.corridor = {box};
  spec.start.position = Vec3(0, 0, 0.5 * half.z());
  spec.goal.position = Vec3(0.1, 0, 0.5 * half.z());
  for (Vec3& v : spec.vehicle.shape) v *= body_scale;
  spec.penalties.clear();
  spec.add_term("corridor", 1e4);
  if (limits) {
    spec.add_term("velocity", 1e4, {{"max", 2.0}});
    spec.add_term("angular_velocity", 1e4, {{"max", 3.0}});
  }
  spec.settings.attitude_map = map;
  return spec;
}

// A trajectory of given pieces (coefficients 2s rows of 6 each, ascending powers), all in
// polytope 0.
Trajectory make_trajectory(const ProblemModel& m, int order,
                           const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6>>& pieces,
                           const std::vector<double>& durations) {
  Minco::RowMat c(2 * order * static_cast<int>(pieces.size()), 6);
  VecX T(static_cast<int>(pieces.size()));
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    c.middleRows(2 * order * static_cast<int>(i), 2 * order) = pieces[i];
    T[static_cast<int>(i)] = durations[i];
  }
  return Trajectory(order, c, T, std::vector<int>(pieces.size(), 0), m.attitude, m.spec.vehicle,
                    m.spec.gravity);
}

// The body's worst distance outside the corridor and the worst |v| and |omega| over [0, T]
// every `dt` s.
struct Brute {
  double outside = -1e9, speed = 0.0, spin = 0.0;
};
Brute brute_force(const ProblemModel& m, const Trajectory& t, double dt) {
  Brute b;
  const double T = t.duration();
  for (double s = 0.0;; s = std::min(T, s + dt)) {
    const SampleState x = t.sample(s);
    b.outside = std::max(b.outside, m.corridor.given[x.polytope].signed_distance(
                                        m.spec.vehicle.shape, x.p, x.R));
    b.speed = std::max(b.speed, x.v.norm());
    b.spin = std::max(b.spin, x.omega.norm());
    if (s >= T) break;
  }
  return b;
}

TEST(PieceBounds, BoundEveryDerivativeAndTheAngularSpeedOnRandomIntervals) {
  std::mt19937 rng(7);
  std::normal_distribution<double> coef(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  register_builtins();
  for (const std::string map : {"stereographic", "euler_zyx", "lie_algebra"}) {
    const std::shared_ptr<const AttitudeMap> A = attitude_maps().create(map);
    for (int trial = 0; trial < 50; ++trial) {
      const int order = 3 + trial % 2;
      Eigen::Matrix<double, Eigen::Dynamic, 6> c(2 * order, 6);
      for (int r = 0; r < c.rows(); ++r)
        for (int k = 0; k < 6; ++k) c(r, k) = coef(rng) / (1.0 + r);
      const double a = unit(rng), b = a + 0.5 * unit(rng);
      const PieceBounds pb(c.data(), order, a, b);
      double v = 0, acc = 0, jerk = 0, radius = 0, spin = 0;
      Vec3 rate = Vec3::Zero();
      const Vec3 centre = piece_derivative(c.data(), order, 0.5 * (a + b), 0).tail<3>();
      for (int k = 0; k <= 2000; ++k) {
        const double t = a + (b - a) * k / 2000.0;
        PieceSampler::Row6 z[4];
        piece_derivatives(c.data(), order, t, 3, z);
        v = std::max(v, z[1].head<3>().norm());
        acc = std::max(acc, z[2].head<3>().norm());
        jerk = std::max(jerk, z[3].head<3>().norm());
        radius = std::max(radius, (z[0].tail<3>().transpose() - centre).norm());
        rate = rate.cwiseMax(z[1].tail<3>().transpose().cwiseAbs());
        const SigmaJet jet{z[0].tail<3>(), z[1].tail<3>(), z[2].tail<3>(), Vec3::Zero()};
        AttitudeState out;
        A->forward(jet, AttitudeOrder::second, out, nullptr);
        spin = std::max(spin, out.omega.norm());
      }
      EXPECT_GE(pb.position(1), v);
      EXPECT_GE(pb.position(2), acc);
      EXPECT_GE(pb.position(3), jerk);
      EXPECT_GE(pb.sigma_radius(), radius);
      for (int i = 0; i < 3; ++i) EXPECT_GE(pb.sigma_rate()[i], rate[i]);
      EXPECT_TRUE(pb.sigma_centre().isApprox(centre, 1e-12));
      EXPECT_GE(A->angular_speed_bound_over(pb.sigma_centre(), pb.sigma_radius(), pb.sigma_rate()),
                spin * (1 - 1e-12)) << map;
      EXPECT_GE(pb.angular_speed(*A), spin * (1 - 1e-12)) << map;
      double rate_dev = 0.0;
      for (int k = 0; k <= 200; ++k) {
        const double t = a + (b - a) * k / 200.0;
        rate_dev = std::max(rate_dev, (piece_derivative(c.data(), order, t, 1).tail<3>().transpose() -
                                       pb.sigma_rate_centre()).norm());
      }
      EXPECT_GE(pb.sigma_rate_radius(), rate_dev);
      // Halving tightens: the bound on a tiny interval is near the value at its centre.
      const PieceBounds tiny(c.data(), order, a, a + 1e-6);
      PieceSampler::Row6 z1 = piece_derivative(c.data(), order, a + 5e-7, 1);
      EXPECT_NEAR(tiny.position(1), z1.head<3>().norm(), 1e-4 * (1 + z1.norm()));
    }
  }
}

// omega = J(sigma) sigma': the maps' bounds on ||J|| and on J's Lipschitz constant hold on
// random samples, and the Lie algebra map's constant bounds the function it is derived from.
TEST(PieceBounds, TheMapsJacobianBoundsHold) {
  register_builtins();
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> scale(0.0, 8.0);
  for (const std::string map : {"euler_zyx", "lie_algebra"}) {
    const std::shared_ptr<const AttitudeMap> A = attitude_maps().create(map);
    const double G = A->jacobian_norm_bound(), L = A->jacobian_lipschitz();
    ASSERT_TRUE(std::isfinite(G) && std::isfinite(L)) << map;
    const auto omega = [&](const Vec3& s, const Vec3& v) {
      AttitudeState st;
      A->forward(SigmaJet{s, v, Vec3::Zero(), Vec3::Zero()}, AttitudeOrder::second, st, nullptr);
      return st.omega;
    };
    double worst_g = 0.0, worst_l = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const Vec3 s = Vec3(n(rng), n(rng), n(rng)) * scale(rng) / 2;
      const Vec3 v = Vec3(n(rng), n(rng), n(rng));
      const Vec3 d = Vec3(n(rng), n(rng), n(rng)) * std::pow(10.0, -4.0 * scale(rng) / 8);
      worst_g = std::max(worst_g, omega(s, v).norm() / v.norm());
      worst_l = std::max(worst_l, (omega(s + d, v) - omega(s, v)).norm() / (d.norm() * v.norm()));
    }
    EXPECT_LE(worst_g, G * (1 + 1e-12)) << map;
    EXPECT_LE(worst_l, L) << map;
    std::printf("%s: ||J|| up to %.4f (bound %.4f), Lipschitz up to %.4f (bound %.4f)\n",
                map.c_str(), worst_g, G, worst_l, L);
  }
  // |a'| theta + a + |b'| theta^2 + 2 b theta on a fine grid (it tends to 0 beyond).
  double sup = 0.0;
  for (double th = 1e-3; th < 200.0; th += 1e-3) {
    const double a = (1 - std::cos(th)) / (th * th), b = (th - std::sin(th)) / (th * th * th);
    const double da = (th * std::sin(th) - 2 + 2 * std::cos(th)) / (th * th * th);
    const double db = (1 - std::cos(th)) / (th * th * th) - 3 * (th - std::sin(th)) / (th * th * th * th);
    sup = std::max(sup, std::abs(da) * th + a + std::abs(db) * th * th + 2 * b * th);
  }
  EXPECT_LT(sup, 1.6);
  EXPECT_LE(sup, attitude_maps().create("lie_algebra")->jacobian_lipschitz());
}

TEST(Certificate, LowerBoundBetweenEnds) {
  EXPECT_DOUBLE_EQ(lower_bound_between(1.0, 1.0, 1.0, 1.0), 0.5);   // the cones meet at 0.5
  EXPECT_DOUBLE_EQ(lower_bound_between(0.2, 3.0, 1.0, 1.0), 0.2);   // one end far above
  EXPECT_DOUBLE_EQ(lower_bound_between(0.0, 0.0, 0.0, 1.0), 0.0);
  EXPECT_LT(lower_bound_between(0.1, 0.1, 1.0, 1.0), 0.0);
  EXPECT_EQ(lower_bound_between(1.0, 1.0, HUGE_VAL, 1.0), -HUGE_VAL);
  EXPECT_EQ(lower_bound_between(NAN, 1.0, 1.0, 1.0), -HUGE_VAL);
}

// A spin about z at 90 degrees per check sample: at every sample the square body is
// axis-aligned, 0.1 m inside the box; between samples its corners sweep 0.1 m outside.
TEST(Certificate, ASpinThatSweepsAVertexAcrossAPlaneBetweenSamplesIsRefused) {
  const ProblemSpec spec = box_problem(Vec3(0.6, 0.6, 2.0), 1.0, false, "euler_zyx");
  Planner planner(spec);
  const ProblemModel& m = planner.model();
  // Euler ZYX: which sigma component is yaw? The one whose rate turns R about z.
  int yaw = -1;
  for (int k = 0; k < 3; ++k) {
    Vec3 s = Vec3::Zero();
    s[k] = 0.3;
    AttitudeState st;
    m.attitude->forward(SigmaJet{s, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()},
                        AttitudeOrder::second, st, nullptr);
    const Mat3& R = st.R;
    if (std::abs(R(2, 2) - 1.0) < 1e-12) yaw = k;
  }
  ASSERT_GE(yaw, 0);
  const double rate = (kPi / 2) / 0.01;
  Eigen::Matrix<double, Eigen::Dynamic, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  c(0, 2) = 1.0;            // z = 1 m
  c(1, 3 + yaw) = rate;     // yaw = rate t
  const Trajectory t = make_trajectory(m, 3, {c}, {0.04});
  const CheckReport check = check_trajectory(m, t, 0.01);
  EXPECT_TRUE(check.body_inside) << "the samples should not see it: " << check.body_outside;
  const Brute fine = brute_force(m, t, 1e-5);
  EXPECT_GT(fine.outside, 0.09) << "a corner leaves the box between samples";
  const Certificate cert = certify(m, t);
  EXPECT_FALSE(cert.certified);
  EXPECT_GT(cert.refuted_at, 0.0);
  EXPECT_NE(cert.reason.find("corridor"), std::string::npos) << cert.reason;
  // The mutation "the centre's motion instead of the vertices'" certifies it.
  CertificateOptions centre;
  centre.rotation = false;
  EXPECT_TRUE(certify(m, t, {}, centre).certified) << "the mutation should be fooled here";
}

// A 5 cm cube at 10 m/s across a 2 cm wall: at the check's samples 0.01 s (10 cm) apart it is
// before the wall and after it, never in it.
TEST(Certificate, AFastCrossingOfAThinWallPassesTheSampledCheckAndIsRefused) {
  ProblemSpec spec = box_problem(Vec3(5, 5, 3), 1.0, false, "stereographic");
  spec.vehicle.shape.clear();
  for (int k = 0; k < 8; ++k)
    spec.vehicle.shape.push_back(
        Vec3((k & 1) ? 0.025 : -0.025, (k & 2) ? 0.025 : -0.025, (k & 4) ? 0.025 : -0.025));
  Planner planner(spec);
  const ProblemModel& m = planner.model();
  ObstacleMap map;
  map.lo = Vec3(-5, -5, 0);
  map.hi = Vec3(5, 5, 3);
  map.boxes.push_back(Box{Vec3(0.53, -2, 0), Vec3(0.55, 2, 3)});
  Eigen::Matrix<double, Eigen::Dynamic, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  c(0, 2) = 1.0;   // z = 1 m
  c(1, 0) = 10.0;  // x = 10 t
  const Trajectory t = make_trajectory(m, 3, {c}, {0.1});
  const MapChecker checker(map, spec.vehicle.shape, MapCheckOptions{});
  const MapCheckReport sampled = checker.check(t);
  EXPECT_TRUE(sampled.collision_free) << "the samples should not see the wall";
  // Sampled at 1e-5 s, the body passes through the wall.
  bool hit = false;
  for (double s = 0.0; s <= 0.1; s += 1e-5) hit |= checker.clearance(t.sample(s).p, Mat3::Identity()) < 0.0;
  EXPECT_TRUE(hit);
  const Certificate cert = certify_against_map(checker, m, t);
  EXPECT_FALSE(cert.certified);
  EXPECT_NE(cert.reason.find("map"), std::string::npos) << cert.reason;
  EXPECT_GT(cert.refuted_at, 0.05);
  EXPECT_LT(cert.refuted_at, 0.058);
  // Moved to y = 3 (past the wall's end) the same flight is certified, with its clearance.
  Eigen::Matrix<double, Eigen::Dynamic, 6> beside = c;
  beside(0, 1) = 3.0;
  const Trajectory clear = make_trajectory(m, 3, {beside}, {0.1});
  const Certificate ok = certify_against_map(checker, m, clear);
  EXPECT_TRUE(ok.certified) << ok.reason;
  ASSERT_EQ(ok.claims.size(), 1u);
  EXPECT_GT(ok.claims[0].min_clearance, 0.0);
  EXPECT_LE(ok.claims[0].min_clearance, 3.0 - 2.0 - 0.025 + 1e-9);
}

// Random trajectories of 2 pieces of order 3 in a box. Slow ones against the corridor and the
// velocity and angular velocity limits; fast-turning ones (the attitude parameter's rate
// about 30 per second) against the corridor alone, where the body's corners may leave the
// box between the certificate's first intervals (0.05 s).
Trajectory random_trajectory(const ProblemModel& m, std::mt19937& rng, double sigma_rate) {
  std::normal_distribution<double> coef(0.0, 1.0);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6>> pieces;
  for (int i = 0; i < 2; ++i) {
    Eigen::Matrix<double, Eigen::Dynamic, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k < 3; ++k) c(0, k) = (k == 2 ? 1.2 : 0.0) + 0.25 * coef(rng);
    for (int k = 3; k < 6; ++k) c(0, k) = 0.4 * coef(rng);
    for (int r = 1; r < 6; ++r)
      for (int k = 0; k < 6; ++k) c(r, k) = 0.6 * coef(rng) / r;
    for (int k = 3; k < 6; ++k) c(1, k) += sigma_rate * coef(rng);
    pieces.push_back(c);
  }
  return make_trajectory(m, 3, pieces, {0.5, 0.5});
}

TEST(Certificate, NeverCertifiesWhatSamplingAt1e5SecondsRejects) {
#ifdef OMNITRAJ_SANITIZED_BUILD
  const int per_set = 4;  // under the sanitizers: the soundness check on a share of the cases
#else
  const int per_set = 40;
#endif
  std::mt19937 rng(2026);
  int certified = 0, refused = 0, violating = 0, cases = 0;
  int fooled_half = 0, fooled_centre = 0;
  CertificateOptions o;
  o.dt = 0.05;
  CertificateOptions half = o, centre = o;
  half.motion_scale = 0.5;
  centre.rotation = false;
  for (const std::string map : {"stereographic", "euler_zyx", "lie_algebra"}) {
    for (const bool fast : {false, true}) {
      Planner planner(box_problem(Vec3(1.2, 1.2, 2.4), 1.0, !fast, map));
      const ProblemModel& m = planner.model();
      const double tol = m.spec.settings.check_corridor_tolerance;
      for (int trial = 0; trial < per_set; ++trial, ++cases) {
        const Trajectory t = random_trajectory(m, rng, fast ? 30.0 : 0.0);
        const Brute fine = brute_force(m, t, 1e-5);
        const bool outside = fine.outside > tol;
        const bool bad = outside || (!fast && (fine.speed > 2.0 * 1.05 || fine.spin > 3.0 * 1.05));
        violating += bad;
        const Certificate cert = certify(m, t, {}, o);
        if (cert.certified) {
          ++certified;
          EXPECT_FALSE(bad) << map << (fast ? " fast" : " slow") << " trial " << trial
                            << ": certified, but at 1e-5 s outside " << fine.outside
                            << " m, speed " << fine.speed << ", spin " << fine.spin;
        } else {
          ++refused;
        }
        if (fast && outside) {
          fooled_half += certify(m, t, {}, half).certified;
          fooled_centre += certify(m, t, {}, centre).certified;
        }
      }
    }
  }
  std::printf("%d trajectories: certified %d, refused %d, violating at 1e-5 s %d; certified "
              "while violating by the mutations: half the bound %d, the centre's motion %d\n",
              cases, certified, refused, violating, fooled_half, fooled_centre);
#ifndef OMNITRAJ_SANITIZED_BUILD
  EXPECT_GE(cases, 100);
  EXPECT_GE(certified, 10) << "the cases should not all be refused";
  EXPECT_GE(violating, 10) << "the cases should not all be clear";
  EXPECT_GE(fooled_centre, 1) << "the centre's bound should certify a violating trajectory";
#endif
}

// A rod 1 m long turned half a turn about z within one interval of 0.05 s: at both ends it
// lies along y, well inside the wall x <= 0.45; in the middle it lies along x and its end is
// 5 cm beyond the wall. The bound is tight here (a constant rate about a fixed axis), so half of
// it certifies the interval, and the mutation is caught.
TEST(Certificate, HalfTheBoundCertifiesARodThatCrossesAWallBetweenSamples) {
  ProblemSpec spec = box_problem(Vec3(2, 2, 2), 1.0, false, "lie_algebra");
  spec.corridor[0].b = (VecX(6) << 0.45, 2, 2, 2, 2, 0).finished();
  spec.vehicle.shape.clear();
  for (int k = 0; k < 8; ++k)
    spec.vehicle.shape.push_back(
        Vec3((k & 1) ? 0.01 : -0.01, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.01 : -0.01));
  spec.start.position = Vec3(0, 0, 1);
  spec.goal.position = Vec3(0.1, 0, 1);
  Planner planner(spec);
  const ProblemModel& m = planner.model();
  Eigen::Matrix<double, Eigen::Dynamic, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  c(0, 2) = 1.0;              // z = 1 m
  c(1, 5) = kPi / 0.05;       // sigma_z = (pi / 0.05 s) t: half a turn
  const Trajectory t = make_trajectory(m, 3, {c}, {0.05});
  EXPECT_GT(brute_force(m, t, 1e-5).outside, 0.045);
  CertificateOptions o;
  o.dt = 0.05;
  const Certificate sound = certify(m, t, {}, o);
  EXPECT_FALSE(sound.certified);
  EXPECT_NEAR(sound.refuted_at, 0.025, 1e-9) << "refuted at the halving's midpoint";
  CertificateOptions half = o;
  half.motion_scale = 0.5;
  EXPECT_TRUE(certify(m, t, {}, half).certified) << "the mutation should be fooled here";
}

// A planned trajectory: verified and certified, and the written report says so.
TEST(Certificate, APlannedSlotIsCertifiedAndATermWithoutABoundIsNamed) {
  Planner planner(slot_problem());
  const PlanResult r = planner.plan();
  ASSERT_TRUE(r.usable());
  ASSERT_TRUE(r.certificate.computed);
  EXPECT_TRUE(r.certified()) << r.certificate.reason;
  EXPECT_GT(r.certificate.corridor_clearance(), -planner.model().spec.settings.check_corridor_tolerance);
  EXPECT_LE(r.certificate.corridor_clearance(), -r.check.body_outside + 1e-12)
      << "the certified least depth cannot exceed the sampled one";
  for (const TermCertificate& t : r.certificate.terms) EXPECT_TRUE(t.certified) << t.name;

  ProblemSpec spec = slot_problem();
  spec.add_term("angular_acceleration", 1.0, {{"max", 50.0}});
  Planner with(spec);
  const PlanResult w = with.plan();
  if (w.usable()) {
    EXPECT_FALSE(w.certified());
    EXPECT_NE(w.certificate.reason.find("angular_acceleration"), std::string::npos)
        << w.certificate.reason;
  }
}

}  // namespace
}  // namespace omnitraj
