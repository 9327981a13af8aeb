#include "problem/certificate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/stopwatch.hpp"
#include "problem/piece_bounds.hpp"

namespace omnitraj {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxClaims = 8;  // the corridor, a map, and room for a caller's

// Whether a term bounds its violation between samples: finite for a state known at rest.
bool gives_bound(const Penalty& p) {
  StateBounds rest;
  rest.speed = rest.acceleration = rest.jerk = rest.angular_speed = 0.0;
  return std::isfinite(p.violation_bound(rest));
}

class CorridorClaim final : public ClearanceClaim {
 public:
  explicit CorridorClaim(const ProblemModel& model)
      : corridor_(model.corridor.given),
        shape_(model.spec.vehicle.shape),
        tolerance_(model.spec.settings.check_corridor_tolerance) {
    for (const ConvexPolytope& P : corridor_) max_planes_ = std::max(max_planes_, P.size());
    for (const Vec3& v : shape_) radius_.push_back(v.norm());
  }
  std::string name() const override { return "corridor"; }
  int count(const SampleState& s) const override {
    return static_cast<int>(shape_.size()) * corridor_[s.polytope].size();
  }
  int max_count() const override { return static_cast<int>(shape_.size()) * max_planes_; }
  void values(const SampleState& s, double* g) const override {
    const ConvexPolytope& P = corridor_[s.polytope];
    for (std::size_t v = 0; v < shape_.size(); ++v) {
      const Vec3 x = s.p + s.R * shape_[v];
      for (int p = 0; p < P.size(); ++p)
        *g++ = tolerance_ + P.offsets[p] - P.normals.row(p).dot(x);
    }
  }
  // A vertex at body position b moves at |p'| + |omega x R b| <= speed + spin |b|, and a
  // unit normal's component of it by no more.
  double rate(const SampleState& s, int k, double speed, double spin) const override {
    const int planes = corridor_[s.polytope].size();
    return speed + spin * radius_[static_cast<std::size_t>(k / planes)];
  }
  double offset() const override { return tolerance_; }

 private:
  const std::vector<ConvexPolytope>& corridor_;
  const std::vector<Vec3>& shape_;
  std::vector<double> radius_;
  double tolerance_;
  int max_planes_ = 0;
};

// One sample of the recursion: the state and every claim's and term's value there.
struct Point {
  double t = 0.0;  // local time in the piece
  SampleState s;
  std::vector<std::vector<double>> g;  // per claim
  std::vector<double> violation;       // per term (bounded, enabled terms only)
};

class Certifier {
 public:
  Certifier(const ProblemModel& model, const Trajectory& trajectory,
            std::vector<const ClearanceClaim*> claims, const CertificateOptions& options,
            Certificate& out)
      : model_(model), traj_(trajectory), claims_(std::move(claims)), o_(options), out_(out) {
    for (const Term& t : model.terms) {
      const bool use = options.model_claims && t.enabled &&
                       !t.penalty->measures_body_in_corridor() && gives_bound(*t.penalty);
      bounded_.push_back(use);
      const double limit = t.penalty->limit();
      allowed_.push_back(limit > 0.0 ? model.spec.settings.check_limit_tolerance * limit
                                     : model.spec.settings.check_corridor_tolerance);
    }
    least_.assign(claims_.size(), kInf);
    // Buffers for each depth of the recursion: its midpoints, made once.
    points_.resize(static_cast<std::size_t>(o_.max_depth) + 3);
    for (Point& p : points_) {
      p.g.resize(claims_.size());
      for (std::size_t c = 0; c < claims_.size(); ++c)
        p.g[c].resize(static_cast<std::size_t>(claims_[c]->max_count()));
      p.violation.assign(model.terms.size(), 0.0);
    }
  }

  // False once a refutation or an undecided interval ends the certificate.
  bool piece(int i) {
    const double T = traj_.durations()[i];
    const int n = std::max(1, static_cast<int>(std::ceil(T / o_.dt - 1e-9)));
    Point* a = &points_[0];
    Point* b = &points_[1];
    if (!evaluate(i, 0.0, *a)) return false;
    for (int k = 1; k <= n; ++k) {
      if (!evaluate(i, T * k / n, *b)) return false;
      if (!interval(i, *a, *b, 0)) return false;
      std::swap(a, b);
    }
    return true;
  }

  double least(std::size_t claim) const { return least_[claim]; }

 private:
  // The sample at local time t into p; false (refuted) when a claim or a bounded term is
  // violated there.
  bool evaluate(int piece, double t, Point& p) {
    p.t = t;
    p.s = traj_.sample_piece(piece, t);
    for (std::size_t c = 0; c < claims_.size(); ++c) {
      claims_[c]->values(p.s, p.g[c].data());
      const int n = claims_[c]->count(p.s);
      double least = kInf;
      for (int k = 0; k < n; ++k) least = std::min(least, p.g[c][static_cast<std::size_t>(k)]);
      if (!(least >= 0.0)) {
        out_.refuted_claim = claims_[c]->name();
        out_.refuted_violation = claims_[c]->offset() - least;
        return refute(piece, p.s.t,
                      fmt::format("{} at t = {:.6f} s ({:.4g} m beyond the tolerance)",
                                  claims_[c]->name(), p.s.t, -least));
      }
    }
    for (std::size_t k = 0; k < bounded_.size(); ++k) {
      if (!bounded_[k]) continue;
      p.violation[k] = model_.terms[k].penalty->violation(p.s);
      if (!(p.violation[k] <= allowed_[k])) {
        out_.refuted_term = static_cast<int>(k);
        out_.refuted_violation = p.violation[k];
        return refute(piece, p.s.t, fmt::format("{} at t = {:.6f} s ({:.4g} {} over the limit)",
                                         model_.terms[k].name, p.s.t, p.violation[k],
                                         model_.terms[k].penalty->unit()));
      }
    }
    return true;
  }

  bool refute(int piece, double t, std::string what) {
    out_.refuted_at = t;
    out_.refuted_piece = piece;
    out_.reason = "refuted: a violation between the check's samples, " + what;
    return false;
  }

  bool interval(int piece, const Point& a, const Point& b, int depth) {
    ++out_.intervals;
    const int s = traj_.order();
    const double* c = traj_.coefficients().row(2 * s * piece).data();
    const PieceBounds pb(c, s, a.t, b.t);
    const double speed = pb.position(1);
    const double spin = pb.angular_speed(traj_.attitude_map());
    const double h = b.t - a.t;
    bool holds = true;
    std::string pending;  // the claim or term that does not hold yet
    // What each claim's values hold to over the interval, recorded only once it holds.
    double lows[kMaxClaims];
    const std::size_t nclaims = claims_.size();  // <= kMaxClaims (certify checks)
    for (std::size_t ci = 0; ci < nclaims && holds; ++ci) {
      const ClearanceClaim& claim = *claims_[ci];
      const int n = claim.count(a.s);
      double low = kInf;
      for (int k = 0; k < n; ++k) {
        const double L = o_.motion_scale *
                         claim.rate(a.s, k, speed, o_.rotation ? spin : 0.0);
        const double lb = lower_bound_between(a.g[ci][static_cast<std::size_t>(k)],
                                              b.g[ci][static_cast<std::size_t>(k)], L, h);
        low = std::min(low, lb);
        if (!(lb >= 0.0)) {
          holds = false;
          pending = claim.name();
          break;
        }
      }
      lows[ci] = low;
    }
    if (holds) {
      StateBounds bounds;
      bounds.t0 = a.s.t, bounds.t1 = b.s.t;
      bounds.piece = piece, bounds.polytope = a.s.polytope;
      bounds.speed = speed;
      bounds.acceleration = pb.position(2);
      bounds.jerk = s >= 2 ? pb.position(3) : kInf;
      bounds.angular_speed = spin;
      for (std::size_t k = 0; k < bounded_.size() && holds; ++k)
        if (bounded_[k] && !(model_.terms[k].penalty->violation_bound(bounds) <= allowed_[k])) {
          holds = false;
          pending = model_.terms[k].name;
        }
    }
    if (holds) {
      for (std::size_t ci = 0; ci < nclaims; ++ci)
        least_[ci] = std::min(least_[ci], lows[ci] - claims_[ci]->offset());
      return true;
    }
    if (depth >= o_.max_depth) {
      out_.reason = fmt::format(
          "undecided: the bound of {} does not hold between t = {:.6f} and {:.6f} s after {} "
          "halvings", pending, a.s.t, b.s.t, depth);
      return false;
    }
    ++out_.halvings;
    Point& m = points_[static_cast<std::size_t>(depth) + 2];
    if (!evaluate(piece, 0.5 * (a.t + b.t), m)) return false;
    return interval(piece, a, m, depth + 1) && interval(piece, m, b, depth + 1);
  }

  const ProblemModel& model_;
  const Trajectory& traj_;
  std::vector<const ClearanceClaim*> claims_;
  const CertificateOptions& o_;
  Certificate& out_;
  std::vector<bool> bounded_;
  std::vector<double> allowed_;
  std::vector<double> least_;
  std::vector<Point> points_;
};

}  // namespace

std::unique_ptr<ClearanceClaim> corridor_claim(const ProblemModel& model) {
  return std::make_unique<CorridorClaim>(model);
}

double lower_bound_between(double ga, double gb, double L, double h) {
  const double reach = L * h;
  if (std::isnan(ga) || std::isnan(gb) || std::isnan(reach)) return -kInf;
  // The cones from the ends meet inside the interval unless one end is that far above the
  // other; then the lower end is the least.
  if (reach <= std::abs(ga - gb)) return std::min(ga, gb);
  return 0.5 * (ga + gb - reach);
}

double Certificate::corridor_clearance() const {
  for (const ClaimCertificate& c : claims)
    if (c.name == "corridor") return c.min_clearance;
  return std::numeric_limits<double>::quiet_NaN();
}

Certificate certify(const ProblemModel& model, const Trajectory& trajectory,
                    const std::vector<const ClearanceClaim*>& extra,
                    const CertificateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Certificate out;
  out.computed = true;
  std::unique_ptr<ClearanceClaim> corridor;
  std::vector<const ClearanceClaim*> claims;
  if (options.model_claims) {
    corridor = corridor_claim(model);
    claims.push_back(corridor.get());
  }
  claims.insert(claims.end(), extra.begin(), extra.end());
  if (claims.size() > kMaxClaims)
    throw std::invalid_argument(fmt::format("certify: at most {} claims", kMaxClaims));
  for (const ClearanceClaim* c : claims) out.claims.push_back({c->name(), false, 0.0});

  // Terms: bounded ones are certified with the geometry; the others are sampled only.
  std::vector<std::string> sampled;
  for (const Term& t : model.terms) {
    TermCertificate tc;
    tc.name = t.name;
    tc.enabled = t.enabled;
    tc.bounded = t.penalty->measures_body_in_corridor() || gives_bound(*t.penalty);
    if (options.model_claims && t.enabled && !tc.bounded) sampled.push_back(t.name);
    out.terms.push_back(tc);
  }
  const double T = trajectory.duration();
  const AttitudeMap& map = trajectory.attitude_map();
  bool ok = std::isfinite(T) && T / options.dt <= 1e8;
  if (!ok) out.reason = fmt::format("the trajectory's duration {:.4g} s is not certified", T);
  if (ok && !std::isfinite(map.angular_speed_bound_over(Vec3::Zero(), 0.0, Vec3::Ones()))) {
    ok = false;
    out.reason = fmt::format("the attitude map '{}' gives no bound on |omega| "
                             "(AttitudeMap::angular_speed_bound_over)", map.name());
  }
  if (ok) {
    Certifier certifier(model, trajectory, claims, options, out);
    for (int i = 0; i < trajectory.pieces() && ok; ++i) ok = certifier.piece(i);
    if (ok)
      for (std::size_t c = 0; c < claims.size(); ++c) {
        out.claims[c].certified = true;
        out.claims[c].min_clearance = certifier.least(c);
      }
  }
  bool all = ok;
  for (TermCertificate& tc : out.terms) {
    tc.certified = ok && tc.bounded && options.model_claims;
    if (tc.enabled && !tc.certified) all = false;
  }
  if (!options.model_claims) all = ok;
  if (ok && !sampled.empty()) {
    std::string names;
    for (const std::string& n : sampled) names += (names.empty() ? "" : ", ") + n;
    out.reason = "checked on samples only (no bound between samples): " + names;
  }
  out.certified = all;
  out.time_ms = ms_since(start);
  return out;
}

}  // namespace omnitraj
