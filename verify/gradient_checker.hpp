// Finite-difference checks of penalty terms, for `omnitraj check` and for a plugin's own tests
// (installed as <prefix>/include/omnitraj/verify/gradient_checker.hpp; no test framework
// needed). A term is checked where the planner uses it, on "flat points" (position, attitude
// parameter and their derivatives, as the core samples them):
//  - its state gradient, field by field (p, v, a, j, R as a free 3x3 matrix, omega,
//    omega_dot, omega_ddot), against central differences of its value;
//  - the same gradient pushed through the chosen attitude map's backward() (at the third order
//    for a term that reads omega_ddot), against central differences in sigma, sigma', sigma''
//    (and sigma''') (this also catches a term that reads q, which has no gradient);
//  - its residual rows (the hard-constrained form), if it has residuals;
//  - the rest of the contract: f finite and >= 0; f independent of `scale`; the gradient
//    ADDED to grad, not written over it; zero gradient where f = 0; no state field read that
//    needs() does not declare; the penalty and the residuals agreeing on where the constraint
//    holds.
// Errors are relative: |analytic - numeric| / max(|analytic|, |numeric|, 1e-3 G, 1e-6 |f|),
// with G the largest derivative at that point and f the value there, so that the check does
// not depend on a term's units and ignores what differences cannot resolve.
// Central differences whose stencil crosses the constraint's boundary (where f becomes 0)
// are retried with smaller steps and skipped if they still cross.
//
//   omnitraj::Planner planner(omnitraj::read_problem_file("problem.json"));
//   const auto report = omnitraj::testing::check_problem(planner);
//   std::cout << report.describe();   // one line per term
//   return report.ok() ? 0 : 1;
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "attitude/attitude_map.hpp"
#include "plugins/builtins.hpp"
#include "planner/planner.hpp"
#include "math/polytope.hpp"
#include "problem/scenarios.hpp"
#include "problem/trajectory.hpp"
#include "penalties/penalty.hpp"

namespace omnitraj::testing {

// One instant of the flat outputs z = [p; sigma] and their derivatives.
struct FlatPoint {
  std::string label;  // where it came from, for reports
  double t = 0.0;
  int piece = 0, polytope = 0;
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero(), j = Vec3::Zero();
  Vec3 sigma = Vec3::Zero(), dsigma = Vec3::Zero(), ddsigma = Vec3::Zero();
  Vec3 dddsigma = Vec3::Zero();  // for omega_ddot
};

struct GradientCheckOptions {
  double tolerance = 1e-5;  // worst relative error accepted
  double step = 1e-4;       // central-difference step, relative to max(1, |x|)
  double scale = 0.7;       // passed to evaluate(); the gradient must be scale * df/dstate
};

struct TermCheck {
  std::string term;
  double tolerance = 1e-5;
  int points = 0;    // states tried
  int active = 0;    // of them, where f > 0 (the gradient is compared there)
  int compared = 0;  // derivatives compared (penalty gradient and residual rows)
  int skipped = 0;   // derivatives whose stencil kept crossing the constraint's boundary
  double worst_error = 0.0;
  std::string worst_where;  // e.g. "guess t = 2.10 s, d/dR[2][1]"
  double worst_analytic = 0.0, worst_numeric = 0.0;
  std::vector<std::string> faults;  // contract violations other than a wrong derivative

  bool ok() const { return faults.empty() && worst_error <= tolerance; }
  // False when the term was never active and has no residuals: its gradient was not tested.
  bool exercised() const { return active > 0 || has_residuals; }
  bool has_residuals = false;

  std::string describe() const {
    std::string s = fmt::format("{}: {}", term, ok() ? "ok" : "WRONG");
    if (compared > 0) {
      s += fmt::format(", worst relative error {:.2e}", worst_error);
      if (!worst_where.empty())
        s += fmt::format(" at {} (analytic {:.6g}, numeric {:.6g})", worst_where,
                         worst_analytic, worst_numeric);
    }
    s += fmt::format("; active at {} of {} states", active, points);
    if (!exercised()) s += " (never active: its gradient was not exercised)";
    for (const auto& f : faults) s += "\n    " + f;
    return s;
  }
};

namespace gradient_check_detail {

constexpr int kStateFields = 30;

inline const char* state_field_name(int k, char* buf, std::size_t n) {
  static const char* vec[] = {"p", "v", "a", "j"};
  if (k < 12) std::snprintf(buf, n, "%s[%d]", vec[k / 3], k % 3);
  else if (k < 21) std::snprintf(buf, n, "R[%d][%d]", (k - 12) / 3, (k - 12) % 3);
  else if (k < 24) std::snprintf(buf, n, "omega[%d]", k - 21);
  else if (k < 27) std::snprintf(buf, n, "omega_dot[%d]", k - 24);
  else std::snprintf(buf, n, "omega_ddot[%d]", k - 27);
  return buf;
}
inline std::string state_field(int k) {
  char buf[32];
  return state_field_name(k, buf, sizeof buf);
}
inline double& field(SampleState& s, int k) {
  if (k < 3) return s.p[k];
  if (k < 6) return s.v[k - 3];
  if (k < 9) return s.a[k - 6];
  if (k < 12) return s.j[k - 9];
  if (k < 21) return s.R((k - 12) / 3, (k - 12) % 3);
  if (k < 24) return s.omega[k - 21];
  if (k < 27) return s.omega_dot[k - 24];
  return s.omega_ddot[k - 27];
}
inline double field(const StateGradient& g, int k) {
  if (k < 3) return g.p[k];
  if (k < 6) return g.v[k - 3];
  if (k < 9) return g.a[k - 6];
  if (k < 12) return g.j[k - 9];
  if (k < 21) return g.R((k - 12) / 3, (k - 12) % 3);
  if (k < 24) return g.omega[k - 21];
  if (k < 27) return g.omega_dot[k - 24];
  return g.omega_ddot[k - 27];
}
inline double& field(StateGradient& g, int k) {
  if (k < 3) return g.p[k];
  if (k < 6) return g.v[k - 3];
  if (k < 9) return g.a[k - 6];
  if (k < 12) return g.j[k - 9];
  if (k < 21) return g.R((k - 12) / 3, (k - 12) % 3);
  if (k < 24) return g.omega[k - 21];
  if (k < 27) return g.omega_dot[k - 24];
  return g.omega_ddot[k - 27];
}
inline std::string sigma_field(int k) {
  static const char* name[] = {"sigma", "sigma'", "sigma''", "sigma'''"};
  return fmt::format("{}[{}]", name[k / 3], k % 3);
}
inline double& sigma_input(FlatPoint& x, int k) {
  Vec3& v = k < 3 ? x.sigma : k < 6 ? x.dsigma : k < 9 ? x.ddsigma : x.dddsigma;
  return v[k % 3];
}

inline unsigned closure(unsigned needs) {
  if (needs & kNeedAngularJerk) needs |= kNeedAngularAcceleration;
  if (needs & kNeedAngularAcceleration) needs |= kNeedAngularVelocity;
  if (needs & kNeedAngularVelocity) needs |= kNeedAttitude;
  return needs;
}

// Central differences of fun at x with step h: the five-point rule, or nothing when a stencil
// point has fun == 0 while fun(x) != 0 (the stencil crosses the constraint's boundary, where a
// cubic penalty's third derivative jumps). `guard` = false for smooth functions (residuals).
inline std::optional<double> five_point(const std::function<double(double)>& fun, double x,
                                        double h, bool guard) {
  const double f1 = fun(x + h), f_1 = fun(x - h), f2 = fun(x + 2 * h), f_2 = fun(x - 2 * h);
  if (guard && (f1 == 0.0 || f_1 == 0.0 || f2 == 0.0 || f_2 == 0.0)) return std::nullopt;
  return (8.0 * (f1 - f_1) - (f2 - f_2)) / (12.0 * h);
}

// The difference estimate closest to `analytic` among a few steps and a Richardson
// extrapolation (a right derivative agrees with all of them; a wrong one with none), or
// nothing when every stencil crosses the boundary.
inline std::optional<double> closest_estimate(const std::function<double(double)>& fun, double x,
                                              double step, double analytic, bool guard) {
  const double h = step * std::max(1.0, std::abs(x));
  std::optional<double> best;
  auto consider = [&](std::optional<double> e) {
    if (e && std::isfinite(*e) && (!best || std::abs(*e - analytic) < std::abs(*best - analytic)))
      best = e;
  };
  const auto base = five_point(fun, x, h, guard);
  consider(base);
  if (base && std::abs(*base - analytic) <= 1e-9 * std::max(1.0, std::abs(analytic))) return best;
  const auto half = five_point(fun, x, h / 2, guard);
  consider(half);
  if (base && half) consider((16.0 * *half - *base) / 15.0);
  consider(five_point(fun, x, h / 4, guard));
  consider(five_point(fun, x, 4 * h, guard));
  for (double shrink = 1e-2; !best && shrink >= 1e-4; shrink *= 1e-2)
    consider(five_point(fun, x, h * shrink, guard));
  return best;
}

inline double relative_error(double analytic, double numeric, double floor) {
  const double denominator = std::max({std::abs(analytic), std::abs(numeric), floor});
  return denominator > 0.0 ? std::abs(analytic - numeric) / denominator : 0.0;
}

// Records the comparisons of one gradient vector (analytic[k] against numeric[k]).
struct Comparison {
  TermCheck& out;
  // `value` is the function's value at the point: rounding limits central differences to
  // about 1e-12 |value| (step 1e-4), so derivatives are compared with at least 1e-6 |value|
  // (a tolerance of 1e-5 then still resolves 1e-11 |value|).
  void compare(const std::vector<double>& analytic, const std::vector<std::optional<double>>& numeric,
               double value, const std::function<std::string(int)>& where) {
    double G = 0.0;
    for (std::size_t k = 0; k < analytic.size(); ++k) {
      G = std::max(G, std::abs(analytic[k]));
      if (numeric[k]) G = std::max(G, std::abs(*numeric[k]));
    }
    for (std::size_t k = 0; k < analytic.size(); ++k) {
      if (!numeric[k]) {
        ++out.skipped;
        continue;
      }
      ++out.compared;
      double e = relative_error(analytic[k], *numeric[k],
                                std::max(1e-3 * G, 1e-6 * std::abs(value)));
      if (!std::isfinite(analytic[k])) e = std::numeric_limits<double>::infinity();
      if (e > out.worst_error || (std::isinf(e) && out.worst_where.empty())) {
        out.worst_error = e;
        out.worst_where = where(static_cast<int>(k));
        out.worst_analytic = analytic[k];
        out.worst_numeric = *numeric[k];
      }
    }
  }
};

inline void add_fault(TermCheck& out, const std::string& text) {
  // One line per kind of fault is enough: keep the first place each one was seen.
  const std::string kind = text.substr(0, text.find(" at "));
  for (const auto& f : out.faults)
    if (f.substr(0, f.find(" at ")) == kind) return;
  out.faults.push_back(text);
}

}  // namespace gradient_check_detail

// The state the core would compute at x.
inline SampleState state_at(const FlatPoint& x, const AttitudeMap& map) {
  SampleState s;
  s.t = x.t;
  s.piece = x.piece;
  s.polytope = x.polytope;
  s.p = x.p;
  s.v = x.v;
  s.a = x.a;
  s.j = x.j;
  AttitudeState att;
  const SigmaJet jet{x.sigma, x.dsigma, x.ddsigma, x.dddsigma};
  map.forward(jet, AttitudeOrder::second, att, nullptr);
  s.q = att.q;
  s.R = att.R;
  s.omega = att.omega;
  s.omega_dot = att.omega_dot;
  if (map.has_angular_jerk()) {
    AttitudeState third;
    map.forward(jet, AttitudeOrder::third, third, nullptr);
    s.omega_ddot = third.omega_ddot;
  } else {
    s.omega_ddot.setConstant(std::numeric_limits<double>::quiet_NaN());  // the map lacks it
  }
  return s;
}

// n points evenly spaced in time over a trajectory, both ends included.
inline std::vector<FlatPoint> points_along(const Trajectory& traj, int n,
                                           const std::string& label = "guess") {
  const int s = traj.order(), rows = 2 * s;
  const Minco::RowMat& c = traj.coefficients();
  std::vector<FlatPoint> out;
  for (int k = 0; k < n; ++k) {
    const double t = n == 1 ? 0.5 * traj.duration() : traj.duration() * k / (n - 1);
    double local = 0.0;
    const int piece = traj.locate(t, &local);
    Eigen::Matrix<double, 6, 1> z[4];
    for (int d = 0; d < 4; ++d) {
      z[d].setZero();
      double tp = 1.0;
      for (int m = d; m < rows; ++m) {
        double f = 1.0;
        for (int r = 0; r < d; ++r) f *= m - r;
        z[d] += f * tp * c.row(rows * piece + m).transpose();
        tp *= local;
      }
    }
    FlatPoint x;
    x.label = fmt::format("{} t = {:.3f} s", label, t);
    x.t = t;
    x.piece = piece;
    x.polytope = traj.piece_polytope()[piece];
    x.p = z[0].head<3>();
    x.v = z[1].head<3>();
    x.a = z[2].head<3>();
    x.j = z[3].head<3>();
    x.sigma = z[0].tail<3>();
    x.dsigma = z[1].tail<3>();
    x.ddsigma = z[2].tail<3>();
    x.dddsigma = z[3].tail<3>();
    out.push_back(x);
  }
  return out;
}

// n random points, each near one of `around` (chosen at random; its position moved by
// N(0, (lambda / 2)^2) per axis, its piece and polytope kept), with lambda cycling through
// 0.3, 1 and 3: velocity N(0, lambda^2), acceleration N(0, (3 lambda)^2), jerk
// N(0, (10 lambda)^2) per axis, a uniformly random attitude (sigma from the map's
// from_quaternion, nearest the point's own sigma), sigma' N(0, lambda^2), sigma''
// N(0, (3 lambda)^2).
inline std::vector<FlatPoint> random_points(const std::vector<FlatPoint>& around,
                                            const AttitudeMap& map, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto gauss = [&](double sd) -> Vec3 { return Vec3(normal(rng), normal(rng), normal(rng)) * sd; };
  const double levels[] = {0.3, 1.0, 3.0};
  std::vector<FlatPoint> out;
  if (around.empty()) return out;
  std::uniform_int_distribution<std::size_t> pick(0, around.size() - 1);
  for (int k = 0; k < n; ++k) {
    const double lambda = levels[k % 3];
    FlatPoint x = around[pick(rng)];
    x.label = fmt::format("random #{} (scale {})", k, lambda);
    x.p += gauss(lambda / 2);
    x.v = gauss(lambda);
    x.a = gauss(3 * lambda);
    x.j = gauss(10 * lambda);
    Vec4 q(normal(rng), normal(rng), normal(rng), normal(rng));
    q.normalize();
    x.sigma = map.from_quaternion(q, x.sigma);
    x.dsigma = gauss(lambda);
    x.ddsigma = gauss(3 * lambda);
    x.dddsigma = gauss(10 * lambda);
    out.push_back(x);
  }
  return out;
}

// Checks one term on the given points with the given attitude map.
inline TermCheck check_term(const std::string& name, const Penalty& term, const AttitudeMap& map,
                            const std::vector<FlatPoint>& points,
                            const GradientCheckOptions& options = {}) {
  namespace d = gradient_check_detail;
  TermCheck out;
  out.term = name;
  out.tolerance = options.tolerance;
  d::Comparison cmp{out};
  const unsigned needs = d::closure(term.needs());
  const double scale = options.scale;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);

  auto value = [&](const SampleState& s) {
    StateGradient scratch;
    scratch.setZero();
    return term.evaluate(s, 1.0, scratch);
  };

  for (const FlatPoint& x : points) {
    const SampleState s = state_at(x, map);
    ++out.points;
    StateGradient g;
    g.setZero();
    const double f = term.evaluate(s, scale, g);
    if (!std::isfinite(f) || f < 0.0) {
      d::add_fault(out, fmt::format("returned f = {} (must be finite and >= 0) at {}", f, x.label));
      continue;
    }
    if (std::abs(value(s) - f) > 1e-12 * std::max(1.0, f))
      d::add_fault(out, fmt::format("returned a value that depends on scale (evaluate must return "
                                    "f and add scale * df/dstate) at {}", x.label));
    {  // the gradient is added to grad, not written over it
      StateGradient pre;
      for (int k = 0; k < d::kStateFields; ++k) d::field(pre, k) = normal(rng);
      StateGradient after = pre;
      term.evaluate(s, scale, after);
      double worst = 0.0, size = 1.0;
      for (int k = 0; k < d::kStateFields; ++k) {
        worst = std::max(worst, std::abs((d::field(after, k) - d::field(pre, k)) - d::field(g, k)));
        size = std::max(size, std::abs(d::field(g, k)));
      }
      if (!(worst <= 1e-9 * size))
        d::add_fault(out, "does not ADD its gradient to grad (it overwrites or reads what is "
                          "there) at " + x.label);
    }
    {  // nothing read beyond needs(): fields the core would not compute are NaN here
      struct Hidden { unsigned need; const char* what; };
      const Hidden hidden[] = {{kNeedJerk, "j (kNeedJerk)"},
                               {kNeedAttitude, "q or R (kNeedAttitude)"},
                               {kNeedAngularVelocity, "omega (kNeedAngularVelocity)"},
                               {kNeedAngularAcceleration, "omega_dot (kNeedAngularAcceleration)"},
                               {kNeedAngularJerk, "omega_ddot (kNeedAngularJerk)"}};
      for (const auto& h : hidden) {
        if (needs & h.need) continue;
        SampleState t = s;
        if (h.need == kNeedJerk) t.j.setConstant(nan);
        if (h.need == kNeedAttitude) t.q.setConstant(nan), t.R.setConstant(nan);
        if (h.need == kNeedAngularVelocity) t.omega.setConstant(nan);
        if (h.need == kNeedAngularAcceleration) t.omega_dot.setConstant(nan);
        if (h.need == kNeedAngularJerk) t.omega_ddot.setConstant(nan);
        if (!(value(t) == f))
          d::add_fault(out, std::string("reads ") + h.what + ", which needs() does not declare, at " +
                                x.label);
      }
    }

    // The residuals (the hard-constrained form), smooth everywhere: checked at every point.
    const int m = term.residual_count(s.polytope);
    if (m > 0) {
      out.has_residuals = true;
      std::vector<double> r(m);
      std::vector<StateGradient> rows(m);
      for (auto& row : rows) row.setZero();
      term.residuals(s, r.data(), rows.data());
      const double rmax = *std::max_element(r.begin(), r.end());
      if (!std::isfinite(rmax)) {
        d::add_fault(out, "returned a non-finite residual at " + x.label);
      } else {
        const double slack = 1e-9 * (1.0 + std::abs(rmax));
        if (f > 0.0 && rmax < -slack)
          d::add_fault(out, "has f > 0 although every residual is <= 0 at " + x.label);
        if (f == 0.0 && rmax > slack)
          d::add_fault(out, "has f = 0 although a residual is > 0 at " + x.label);
        std::vector<double> rr(m);
        auto residual_at = [&](SampleState t, int i) {
          term.residuals(t, rr.data(), nullptr);
          return rr[i];
        };
        for (int i = 0; i < m; ++i) {
          std::vector<double> analytic(d::kStateFields);
          std::vector<std::optional<double>> numeric(d::kStateFields);
          for (int k = 0; k < d::kStateFields; ++k) {
            analytic[k] = d::field(rows[i], k);
            SampleState t = s;
            numeric[k] = d::closest_estimate(
                [&](double u) { d::field(t, k) = u; return residual_at(t, i); }, d::field(t, k),
                options.step, analytic[k], false);
          }
          cmp.compare(analytic, numeric, r[i], [&](int k) {
            return fmt::format("{}, residual {}, d/d{}", x.label, i, d::state_field(k));
          });
        }
      }
    }

    if (f == 0.0) {
      double size = 0.0;
      for (int k = 0; k < d::kStateFields; ++k) size = std::max(size, std::abs(d::field(g, k)));
      if (size != 0.0)
        d::add_fault(out, "has f = 0 but a non-zero gradient (the core skips such samples) at " +
                              x.label);
      continue;
    }
    ++out.active;

    // The state gradient, field by field.
    std::vector<double> analytic(d::kStateFields);
    std::vector<std::optional<double>> numeric(d::kStateFields);
    for (int k = 0; k < d::kStateFields; ++k) {
      analytic[k] = d::field(g, k) / scale;
      SampleState t = s;
      numeric[k] = d::closest_estimate([&](double u) { d::field(t, k) = u; return value(t); },
                                       d::field(t, k), options.step, analytic[k], true);
    }
    cmp.compare(analytic, numeric, f,
                [&](int k) { return fmt::format("{}, d/d{}", x.label, d::state_field(k)); });

    // Through the attitude map: what the planner actually differentiates.
    if (needs & kNeedAttitude) {
      const bool third = (needs & kNeedAngularJerk) != 0;  // the planner refuses it otherwise
      AttitudeAdjoint adjoint;
      adjoint.R = g.R / scale;
      adjoint.omega = g.omega / scale;
      adjoint.omega_dot = g.omega_dot / scale;
      if (third) adjoint.omega_ddot = g.omega_ddot / scale;
      SigmaJet back;
      map.backward({x.sigma, x.dsigma, x.ddsigma, x.dddsigma},
                   third ? AttitudeOrder::third : AttitudeOrder::second, adjoint, nullptr, back);
      const Vec3 &gs = back.s, &gds = back.ds, &gdds = back.dds, &gddds = back.ddds;
      std::vector<double> a9 = {gs[0], gs[1], gs[2], gds[0], gds[1], gds[2], gdds[0], gdds[1], gdds[2]};
      if (third) a9.insert(a9.end(), {gddds[0], gddds[1], gddds[2]});
      const int inputs = static_cast<int>(a9.size());
      std::vector<std::optional<double>> n9(inputs);
      for (int k = 0; k < inputs; ++k) {
        FlatPoint y = x;
        n9[k] = d::closest_estimate(
            [&](double u) { d::sigma_input(y, k) = u; return value(state_at(y, map)); },
            d::sigma_input(y, k), options.step, a9[k], true);
      }
      cmp.compare(a9, n9, f, [&](int k) {
        return fmt::format("{}, d/d{} through {}", x.label, d::sigma_field(k), map.name());
      });
    }
  }
  return out;
}

struct ProblemCheckOptions : GradientCheckOptions {
  int along = 48;      // points along the initial guess
  int random = 48;     // random points near them
  unsigned seed = 1;
};

struct ProblemCheck {
  std::string attitude_map;
  int along = 0, random = 0;
  std::vector<TermCheck> terms;
  bool ok() const {
    return std::all_of(terms.begin(), terms.end(), [](const TermCheck& t) { return t.ok(); });
  }
  std::string describe() const {
    std::string s;
    for (const auto& t : terms) s += t.describe() + "\n";
    return s;
  }
};

// Every term of the planner's problem (enabled or not), with its attitude map, on points along
// its initial guess and random points near them.
inline ProblemCheck check_problem(Planner& planner, const ProblemCheckOptions& options = {}) {
  const ProblemModel& model = planner.model();
  ProblemCheck report;
  report.attitude_map = model.attitude->name();
  const Trajectory guess = planner.trajectory_of(planner.initial_guess());
  std::vector<FlatPoint> points = points_along(guess, options.along);
  const std::vector<FlatPoint> extra = random_points(points, *model.attitude, options.random,
                                                     options.seed);
  report.along = static_cast<int>(points.size());
  report.random = static_cast<int>(extra.size());
  points.insert(points.end(), extra.begin(), extra.end());
  for (const Term& term : model.terms)
    report.terms.push_back(check_term(term.type, *term.penalty, *model.attitude, points, options));
  return report;
}

// One registered term built from its JSON parameters (without "type"), checked on random
// points in a 4 x 4 x 3 m box with the paper's vehicle: for a term's unit test.
inline TermCheck check_penalty(const std::string& type, nlohmann::json params,
                               const std::string& attitude_map = "stereographic",
                               const GradientCheckOptions& options = {}, int count = 96,
                               unsigned seed = 1) {
  register_builtins();
  params["type"] = type;
  const Vehicle vehicle = paper_vehicle();
  const PolytopeSpec box_spec = box(Vec3(-2, -2, 0), Vec3(2, 2, 3));
  const std::vector<ConvexPolytope> given{*make_polytope(box_spec.A, box_spec.b).polytope};
  const std::vector<ConvexPolytope> shrunk{*shrink(given[0], 0.03).polytope};
  const PenaltyContext context{vehicle, 9.81, given, shrunk, 0.03};
  const std::unique_ptr<Penalty> term =
      penalties().create(type, Params(params, "test", "penalty"), context);
  const std::shared_ptr<const AttitudeMap> map = attitude_maps().create(attitude_map);
  FlatPoint centre;
  centre.p = Vec3(0.0, 0.0, 1.5);
  const std::vector<FlatPoint> points = random_points({centre}, *map, count, seed);
  return check_term(type, *term, *map, points, options);
}

}  // namespace omnitraj::testing
