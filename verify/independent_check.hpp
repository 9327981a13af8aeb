// An independent check of a written trajectory (omnitraj-trajectory/1) against its problem.
//
// It shares no evaluation code with the planner: no Trajectory, no plan_check, no attitude maps,
// no penalties. Everything is recomputed from the file's samples and pieces with formulas
// written here: rotations from the sample quaternions, derivatives by central differences of
// the samples, force and torque from the flatness map, positions from the polynomial pieces.
// So a mistake anywhere between the planner's maths and the file shows up here.
//
// Tolerances: geometry and limits as the user is promised (1 cm into the corridor, 5 % over a
// limit); difference checks relative to the peak of the quantity (the O(h^2) truncation error
// of 3-point differences at h = 0.01 s is 1e-5..3e-4 of the peak for these trajectories, the
// limit is 1e-3 scaled by (h / 0.01 s)^2); exact identities (force, torque, polynomial) to
// rounding.
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "problem/problem_spec.hpp"
#include "io/problem_reader.hpp"

namespace omnitraj::testing {

struct CheckItem {
  std::string name;
  double worst = 0.0;  // the largest value seen (same unit as limit)
  double limit = 0.0;  // passes when worst <= limit
  double at_time = 0.0;
  bool ok = true;
};

struct IndependentReport {
  std::vector<CheckItem> items;
  std::vector<std::string> failures;  // one human-readable line each
  int samples = 0;
  double dt = 0.0;
  double duration = 0.0;

  bool ok() const { return failures.empty(); }
  // The item's worst value; NaN when there is no such item.
  double worst(const std::string& name) const {
    for (const auto& i : items)
      if (i.name == name) return i.worst;
    return std::numeric_limits<double>::quiet_NaN();
  }
  const CheckItem* item(const std::string& name) const {
    for (const auto& i : items)
      if (i.name == name) return &i;
    return nullptr;
  }
  std::string describe() const {
    std::ostringstream s;
    s << fmt::format("{} samples, dt {:.4g} s, duration {:.4f} s\n", samples, dt, duration);
    for (const auto& i : items)
      s << fmt::format("  {:<28} worst {:>+12.4e}  limit {:>11.4e}  at t = {:7.3f}  {}\n", i.name,
                       i.worst, i.limit, i.at_time, i.ok ? "ok" : "FAIL");
    for (const auto& f : failures) s << "  FAILURE: " << f << "\n";
    return s.str();
  }
};

namespace independent_detail {

using V3 = Eigen::Vector3d;
using V4 = Eigen::Vector4d;
using M3 = Eigen::Matrix3d;

struct Sample {
  double t = 0.0;
  V3 p, v, a, j, w, dw, f, tau;
  V4 q;  // [w, x, y, z]
};

// Running maximum with the time it was reached.
struct Worst {
  double value = -std::numeric_limits<double>::infinity();
  double t = 0.0;
  void see(double x, double time) {
    if (std::isnan(x)) x = std::numeric_limits<double>::infinity();  // NaN never passes
    if (x > value) value = x, t = time;
  }
};

// R(q) of a unit Hamilton quaternion [w, x, y, z]: body -> world.
inline M3 rotation(const V4& qin) {
  const V4 q = qin / qin.norm();
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  M3 R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),    //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

// Hamilton product a (x) b.
inline V4 qmul(const V4& a, const V4& b) {
  return V4(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}
inline V4 conj(const V4& q) { return V4(q[0], -q[1], -q[2], -q[3]); }

// Angle between two attitudes (q and -q are the same one).
inline double attitude_angle(const V4& a, const V4& b) {
  const double d = std::abs(a.normalized().dot(b.normalized()));
  return 2.0 * std::acos(std::min(1.0, d));
}

// Weights of the first derivative at sample k from the (up to) five samples nearest it, two
// on each side where there are (else more on the other): exact for quartics at any spacing
// (the short last interval, the first and last samples too), so the truncation error is
// ~h^4 |f^(5)|. Three points (error ~h^2/6 |f'''|) are not enough: a 0.2 s first piece
// leaving rest has a jerk whose 3-point estimate from the accelerations is off by 3 times the
// tolerance below.
struct Stencil {
  int size = 0;
  int node[5] = {0, 0, 0, 0, 0};  // sample indices
  double w[5] = {0, 0, 0, 0, 0};
};

inline Stencil derivative_stencil(const std::vector<double>& t, int k) {
  const int n = static_cast<int>(t.size());
  Stencil st;
  // The nearest samples on both sides, skipping one closer than `tiny` to a node already
  // taken: the file's last interval can be 1e-11 s, and two nearly equal nodes would make the
  // weights huge and the estimate noise.
  const double typical = n > 1 ? std::abs(t[n - 1] - t[0]) / (n - 1) : 1.0;
  const double tiny = 1e-3 * typical;
  st.node[st.size++] = k;
  int left = k - 1, right = k + 1, on_left = 0, on_right = 0;
  double left_t = t[k], right_t = t[k];
  while (st.size < std::min(5, n) && (left >= 0 || right < n)) {
    const bool take_left = left >= 0 && (right >= n || on_left <= on_right);
    if (take_left) {
      if (left_t - t[left] >= tiny) st.node[st.size++] = left, left_t = t[left], ++on_left;
      --left;
    } else {
      if (t[right] - right_t >= tiny) st.node[st.size++] = right, right_t = t[right], ++on_right;
      ++right;
    }
  }
  // Solve sum_j w_j s_j^m = [m == 1] for m < size, s_j = (t_j - t_k) / h (scaled for
  // conditioning), by Gaussian elimination with partial pivoting.
  double h = 0.0;
  for (int j = 0; j < st.size; ++j) h = std::max(h, std::abs(t[st.node[j]] - t[k]));
  h = std::max(h, 1e-300);
  double A[5][6];
  for (int m = 0; m < st.size; ++m) {
    for (int j = 0; j < st.size; ++j) A[m][j] = std::pow((t[st.node[j]] - t[k]) / h, m);
    A[m][st.size] = m == 1 ? 1.0 : 0.0;
  }
  for (int c = 0; c < st.size; ++c) {
    int piv = c;
    for (int r = c + 1; r < st.size; ++r)
      if (std::abs(A[r][c]) > std::abs(A[piv][c])) piv = r;
    for (int x = 0; x <= st.size; ++x) std::swap(A[c][x], A[piv][x]);
    for (int r = 0; r < st.size; ++r)
      if (r != c) {
        const double f = A[r][c] / A[c][c];
        for (int x = c; x <= st.size; ++x) A[r][x] -= f * A[c][x];
      }
  }
  for (int j = 0; j < st.size; ++j) st.w[j] = A[j][st.size] / A[j][j] / h;
  return st;
}

template <class T, class F>
T derivative(const Stencil& st, F value_at) {
  T d = st.w[0] * value_at(st.node[0]);
  for (int j = 1; j < st.size; ++j) d += st.w[j] * value_at(st.node[j]);
  return d;
}

inline bool read_vec(const nlohmann::json& j, const char* key, int n, double* out) {
  if (!j.contains(key) || !j[key].is_array() || static_cast<int>(j[key].size()) != n) return false;
  for (int i = 0; i < n; ++i) {
    if (!j[key][i].is_number()) return false;
    out[i] = j[key][i].get<double>();
  }
  return true;
}

struct Limits {
  double speed = std::numeric_limits<double>::infinity();
  double acceleration = std::numeric_limits<double>::infinity();
  double angular_speed = std::numeric_limits<double>::infinity();
};

// The limits the problem's terms impose: absent penalties = the paper's defaults; a term
// without "max" has its type's default; disabled terms impose nothing.
inline Limits limits_of(const ProblemSpec& spec) {
  Limits L;
  if (spec.penalties.empty()) {
    L.speed = 0.8, L.acceleration = 5.0, L.angular_speed = 0.8;
    return L;
  }
  for (const TermSpec& t : spec.penalties) {
    if (!t.enabled) continue;
    auto max_or = [&](double d) {
      return t.params.contains("max") && t.params["max"].is_number() ? t.params["max"].get<double>()
                                                                     : d;
    };
    if (t.type == "velocity") L.speed = std::min(L.speed, max_or(0.8));
    if (t.type == "acceleration") L.acceleration = std::min(L.acceleration, max_or(5.0));
    if (t.type == "angular_velocity") L.angular_speed = std::min(L.angular_speed, max_or(0.8));
  }
  return L;
}

struct Piece {
  double t0 = 0.0, duration = 0.0;
  Eigen::MatrixXd c;  // 2s x 6, ascending powers of local time
};

// Position (columns 0-2) of a piece and its first three derivatives at local time tau.
inline void eval_piece(const Piece& pc, double tau, V3& p, V3& v, V3& a, V3& j) {
  p.setZero(), v.setZero(), a.setZero(), j.setZero();
  const int n = static_cast<int>(pc.c.rows());
  for (int k = 0; k < n; ++k) {
    const V3 ck = pc.c.row(k).head<3>().transpose();
    p += ck * std::pow(tau, k);
    if (k >= 1) v += ck * (k * std::pow(tau, k - 1));
    if (k >= 2) a += ck * (k * (k - 1) * std::pow(tau, k - 2));
    if (k >= 3) j += ck * (k * (k - 1) * (k - 2) * std::pow(tau, k - 3));
  }
}

}  // namespace independent_detail

// Checks `traj` (a parsed omnitraj-trajectory/1 document) against `problem`. `expected_dt` is
// the sample spacing asked for (--sample-dt).
inline IndependentReport independent_check(const nlohmann::json& traj, const ProblemSpec& problem,
                                           double expected_dt = 0.01) {
  using namespace independent_detail;
  IndependentReport rep;
  auto add = [&](const std::string& name, const Worst& w, double limit) {
    CheckItem it{name, w.value, limit, w.t, w.value <= limit};
    if (!it.ok)
      rep.failures.push_back(fmt::format("{}: worst {:.6g} at t = {:.3f} s exceeds {:.6g}", name,
                                         w.value, w.t, limit));
    rep.items.push_back(it);
  };
  auto fail = [&](const std::string& what) {
    rep.failures.push_back(what);
    return rep;
  };

  if (!traj.is_object()) return fail("trajectory is not a JSON object");
  if (traj.value("format", std::string()) != "omnitraj-trajectory/1")
    return fail("format is not omnitraj-trajectory/1");
  if (!traj.contains("samples") || !traj["samples"].is_array() || traj["samples"].size() < 2)
    return fail("samples: missing or fewer than 2");
  if (!traj.contains("duration") || !traj["duration"].is_number()) return fail("duration missing");
  const double T = traj["duration"].get<double>();
  rep.duration = T;

  // --- parse the samples
  std::vector<Sample> S;
  S.reserve(traj["samples"].size());
  for (size_t k = 0; k < traj["samples"].size(); ++k) {
    const auto& js = traj["samples"][k];
    Sample s;
    if (!js.is_object() || !js.contains("t") || !js["t"].is_number())
      return fail(fmt::format("samples[{}].t missing", k));
    s.t = js["t"].get<double>();
    const std::pair<const char*, double*> fields[] = {
        {"position", s.p.data()}, {"velocity", s.v.data()}, {"acceleration", s.a.data()},
        {"jerk", s.j.data()}, {"angular_velocity", s.w.data()},
        {"angular_acceleration", s.dw.data()}, {"force", s.f.data()}, {"torque", s.tau.data()}};
    for (const auto& [key, dst] : fields)
      if (!read_vec(js, key, 3, dst)) return fail(fmt::format("samples[{}].{} missing or not 3 numbers", k, key));
    if (!read_vec(js, "attitude", 4, s.q.data()))
      return fail(fmt::format("samples[{}].attitude missing or not 4 numbers", k));
    S.push_back(s);
  }
  const int n = static_cast<int>(S.size());
  rep.samples = n;

  // --- time grid: t_k = k dt, last = duration, last interval in (0, dt]
  const double dt = S[1].t - S[0].t;
  rep.dt = dt;
  {
    Worst grid;
    grid.see(std::abs(S[0].t), S[0].t);
    grid.see(std::abs(dt - expected_dt), S[1].t);
    for (int k = 1; k + 1 < n; ++k) grid.see(std::abs(S[k].t - k * expected_dt), S[k].t);
    grid.see(std::abs(S[n - 1].t - T), S[n - 1].t);
    const double last = S[n - 1].t - S[n - 2].t;
    if (!(last > 0.0 && last <= expected_dt * (1 + 1e-9)))
      rep.failures.push_back(fmt::format("last sample interval {:.3g} s not in (0, dt]", last));
    add("time_grid_s", grid, 1e-9 * std::max(1.0, T));
  }

  // --- boundary states
  {
    const BoundaryState* ends[2] = {&problem.start, &problem.goal};
    const Sample* es[2] = {&S.front(), &S.back()};
    const char* names[2] = {"start", "goal"};
    for (int e = 0; e < 2; ++e) {
      Worst pos, att, der;
      pos.see((es[e]->p - ends[e]->position).norm(), es[e]->t);
      att.see(attitude_angle(es[e]->q, ends[e]->attitude), es[e]->t);
      der.see((es[e]->v - ends[e]->velocity).norm(), es[e]->t);
      der.see((es[e]->a - ends[e]->acceleration).norm(), es[e]->t);
      der.see((es[e]->j - ends[e]->jerk).norm(), es[e]->t);
      der.see((es[e]->w - ends[e]->angular_velocity).norm(), es[e]->t);
      add(std::string(names[e]) + "_position_m", pos, 1e-6);
      add(std::string(names[e]) + "_attitude_rad", att, 1e-6);
      add(std::string(names[e]) + "_derivatives", der, 1e-6);
    }
  }

  // --- unit quaternions
  {
    Worst unit;
    for (const Sample& s : S) unit.see(std::abs(s.q.norm() - 1.0), s.t);
    add("quaternion_norm_error", unit, 1e-9);
  }

  // --- corridor: the whole body (all vertices) inside one polytope of the given corridor
  {
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, 3>> An;
    std::vector<Eigen::VectorXd> bn;
    for (const PolytopeSpec& P : problem.corridor) {
      Eigen::Matrix<double, Eigen::Dynamic, 3> A = P.A;
      Eigen::VectorXd b = P.b;
      for (int r = 0; r < A.rows(); ++r) {
        const double l = A.row(r).norm();
        if (l > 0) A.row(r) /= l, b[r] /= l;
      }
      An.push_back(A), bn.push_back(b);
    }
    // A problem without a shape is a point vehicle.
    const std::vector<Vec3> body =
        problem.vehicle.shape.empty() ? std::vector<Vec3>{Vec3::Zero()} : problem.vehicle.shape;
    Worst pen;
    for (const Sample& s : S) {
      const M3 R = rotation(s.q);
      double best = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < An.size(); ++i) {
        double worst_here = -std::numeric_limits<double>::infinity();
        for (const Vec3& vl : body) {
          const V3 x = s.p + R * vl;
          worst_here = std::max(worst_here, (An[i] * x - bn[i]).maxCoeff());
        }
        best = std::min(best, worst_here);
      }
      pen.see(best, s.t);
    }
    add("corridor_penetration_m", pen, 0.01);
  }

  // --- limits of the problem's terms, +5 %
  const Limits L = limits_of(problem);
  {
    Worst sp, ac, om;
    for (const Sample& s : S) sp.see(s.v.norm(), s.t), ac.see(s.a.norm(), s.t), om.see(s.w.norm(), s.t);
    add("speed_m_s", sp, 1.05 * L.speed);
    add("acceleration_m_s2", ac, 1.05 * L.acceleration);
    add("angular_speed_rad_s", om, 1.05 * L.angular_speed);
  }

  // --- derivatives by central differences of the samples, relative to each quantity's peak
  {
    double peak_v = 0, peak_a = 0, peak_j = 0, peak_w = 0, peak_dw = 0;
    for (const Sample& s : S) {
      peak_v = std::max(peak_v, s.v.norm()), peak_a = std::max(peak_a, s.a.norm());
      peak_j = std::max(peak_j, s.j.norm()), peak_w = std::max(peak_w, s.w.norm());
      peak_dw = std::max(peak_dw, s.dw.norm());
    }
    Worst ev, ea, ej, ew, edw;
    std::vector<double> times(n);
    for (int k = 0; k < n; ++k) times[k] = S[k].t;
    for (int k = 1; k + 1 < n; ++k) {
      const Sample& c = S[k];
      const Stencil st = derivative_stencil(times, k);
      const auto d = [&](V3 Sample::*member) {
        return derivative<V3>(st, [&](int i) { return S[i].*member; });
      };
      ev.see((c.v - d(&Sample::p)).norm(), c.t);
      ea.see((c.a - d(&Sample::v)).norm(), c.t);
      ej.see((c.j - d(&Sample::a)).norm(), c.t);
      // Neighbours on the same sheet as q_k, so the difference is of one smooth curve.
      const V4 qc = c.q.normalized();
      const V4 dq = derivative<V4>(st, [&](int i) {
        const V4 q = S[i].q.normalized();
        return q.dot(qc) < 0 ? V4(-q) : q;
      });
      const V3 w = 2.0 * qmul(dq, conj(qc)).tail<3>();
      ew.see((c.w - w).norm(), c.t);
      edw.see((c.dw - d(&Sample::w)).norm(), c.t);
    }
    // 1e-3 of the peak at h = 0.01 s, growing with h^2 (kept from a 3-point stencil): far
    // above the 5-point truncation error, far below what a wrong derivative gives.
    const double rel = 1e-3 * std::max(1.0, std::pow(expected_dt / 0.01, 2)), floor = 1e-6;
    add("velocity_vs_dp_dt", ev, rel * peak_v + floor);
    add("acceleration_vs_dv_dt", ea, rel * peak_a + floor);
    add("jerk_vs_da_dt", ej, rel * peak_j + floor);
    add("omega_vs_quaternion_rate", ew, rel * peak_w + floor);
    add("angular_acc_vs_domega_dt", edw, rel * peak_dw + floor);
  }

  // --- the flatness map to force and torque, from the samples
  {
    const double m = problem.vehicle.mass;
    const M3 J = problem.vehicle.inertia;
    const V3 g(0.0, 0.0, -problem.gravity);
    Worst ef, et;
    double peak_f = 0, peak_t = 0;
    for (const Sample& s : S) {
      const M3 R = rotation(s.q);
      const V3 f = m * R.transpose() * (s.a - g);
      const V3 wb = R.transpose() * s.w, dwb = R.transpose() * s.dw;
      const V3 tau = wb.cross(J * wb) + J * dwb;
      ef.see((s.f - f).norm(), s.t), et.see((s.tau - tau).norm(), s.t);
      peak_f = std::max(peak_f, f.norm()), peak_t = std::max(peak_t, tau.norm());
    }
    add("force_N", ef, 1e-9 * peak_f + 1e-12);
    add("torque_Nm", et, 1e-9 * peak_t + 1e-12);
  }

  // --- the polynomial pieces reproduce the samples
  if (!traj.contains("pieces") || !traj["pieces"].is_array() || traj["pieces"].empty()) {
    rep.failures.push_back("pieces: missing or empty");
  } else {
    std::vector<Piece> P;
    double t0 = 0.0;
    int rows = -1;
    for (size_t i = 0; i < traj["pieces"].size(); ++i) {
      const auto& jp = traj["pieces"][i];
      Piece pc;
      pc.t0 = t0;
      pc.duration = jp.value("duration", -1.0);
      const auto& c = jp.value("coefficients", nlohmann::json::array());
      const int r = static_cast<int>(c.size());
      if (!(pc.duration > 0.0) || r < 2 || r % 2 != 0 || (rows >= 0 && r != rows)) {
        rep.failures.push_back(fmt::format("pieces[{}]: bad duration or coefficient rows", i));
        return rep;
      }
      rows = r;
      pc.c.resize(r, 6);
      for (int k = 0; k < r; ++k) {
        if (!c[k].is_array() || c[k].size() != 6) {
          rep.failures.push_back(fmt::format("pieces[{}].coefficients[{}]: not 6 numbers", i, k));
          return rep;
        }
        for (int col = 0; col < 6; ++col) pc.c(k, col) = c[k][col].get<double>();
      }
      t0 += pc.duration;
      P.push_back(pc);
    }
    Worst total;
    total.see(std::abs(t0 - T), T);
    add("piece_durations_sum_s", total, 1e-9 * std::max(1.0, T));
    Worst ep, ed;
    double peak = 1.0;
    for (const Sample& s : S) peak = std::max({peak, s.v.norm(), s.a.norm(), s.j.norm()});
    size_t i = 0;
    for (const Sample& s : S) {
      while (i + 1 < P.size() && s.t > P[i].t0 + P[i].duration) ++i;
      V3 p, v, a, j;
      eval_piece(P[i], s.t - P[i].t0, p, v, a, j);
      ep.see((p - s.p).norm(), s.t);
      ed.see(std::max({(v - s.v).norm(), (a - s.a).norm(), (j - s.j).norm()}), s.t);
    }
    add("polynomial_position_m", ep, 1e-8);
    add("polynomial_derivatives", ed, 1e-8 * peak);
  }

  // --- the file's own report is truthful: same samples (dt 0.01) give the same limit
  // violations; its corridor figure (per the piece's polytope) cannot be better than ours.
  if (traj.contains("max_violation") && traj["max_violation"].is_object() &&
      std::abs(dt - 0.01) < 1e-12) {
    const auto& mv = traj["max_violation"];
    Worst mismatch;
    const std::pair<const char*, const char*> pairs[] = {{"velocity", "speed_m_s"},
                                                         {"acceleration", "acceleration_m_s2"},
                                                         {"angular_velocity", "angular_speed_rad_s"}};
    const double lims[] = {L.speed, L.acceleration, L.angular_speed};
    for (int k = 0; k < 3; ++k) {
      if (!mv.contains(pairs[k].first) || !std::isfinite(lims[k])) continue;
      const double mine = rep.worst(pairs[k].second) - lims[k];
      const double theirs = mv[pairs[k].first].is_number()
                                ? mv[pairs[k].first].get<double>()
                                : std::numeric_limits<double>::infinity();
      mismatch.see(std::abs(mine - theirs), rep.item(pairs[k].second)->at_time);
    }
    if (mv.contains("corridor")) {
      const double mine = rep.worst("corridor_penetration_m");
      const double theirs = mv["corridor"].is_number() ? mv["corridor"].get<double>()
                                                       : std::numeric_limits<double>::infinity();
      mismatch.see(std::max(0.0, mine - theirs), rep.item("corridor_penetration_m")->at_time);
    }
    if (mismatch.value > -std::numeric_limits<double>::infinity())
      add("reported_violation_mismatch", mismatch, 1e-6);
  }
  return rep;
}

// From files: the trajectory JSON and the problem (read by the project's reader, which only
// parses; no evaluation code is involved).
inline IndependentReport independent_check_files(const std::string& trajectory_path,
                                                 const std::string& problem_path,
                                                 double expected_dt = 0.01) {
  nlohmann::json traj;
  try {
    std::ifstream in(trajectory_path);
    traj = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    IndependentReport rep;
    rep.failures.push_back(trajectory_path + ": cannot be read: " + e.what());
    return rep;
  }
  return independent_check(traj, read_problem_file(problem_path), expected_dt);
}

}  // namespace omnitraj::testing
