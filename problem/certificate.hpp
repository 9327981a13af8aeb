// The certificate between samples (docs/method.md, "The certificate"): what the dense check
// shows at samples 0.01 s apart, shown for every instant, or refused.
//
// Each piece is cut into intervals of at most `dt` (0.04 s). Over an interval [a, b] the polynomial
// gives bounds on |v| and, through the attitude map, on |omega| (problem/piece_bounds.hpp,
// AttitudeMap::angular_speed_bound_over); a body point at distance r from the centre then
// moves at most (|v|max + |omega|max r) per second. A clearance g >= 0 at a and b of a
// quantity that changes at most L per second stays >= 0 on [a, b] when g(a) + g(b) >= L (b - a)
// (the two cones from the ends meet above 0). Where that fails the interval is halved (its
// bounds tighten), until it holds, a sample violates (refuted), or max_depth halvings
// leave it undecided. Limit terms are bounded the same way from the interval's bounds on
// the state (Penalty::violation_bound). Certified means every interval of every claim and
// every enabled term holds; a term that gives no bound is checked on samples only, and a plan
// with one enabled is not certified (the report names it).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "problem/problem_model.hpp"
#include "problem/trajectory.hpp"

namespace omnitraj {

struct CertificateOptions {
  // s: the first intervals, each piece cut into ceil(T / dt) equal ones. Four of the check's
  // samples: most intervals hold at once, the others are halved (measured on the demo's
  // 81 pieces: 1.2 ms at 0.04 s against 4.5 ms at 0.01 s, every interval held either way).
  double dt = 0.04;
  int max_depth = 16; // halvings of a first interval before it is left undecided
  // For the mutation tests (tests/certificate_test.cpp) only, each of which makes the
  // certificate unsound: a factor on the motion bound, and leaving the rotation out of it
  // (the centre's motion instead of the vertices').
  double motion_scale = 1.0;
  bool rotation = true;
  // Whether the model's own claims are certified: the body in the corridor and the enabled
  // terms. Off, only the extra claims passed to certify() are (e.g. a map's obstacles).
  bool model_claims = true;
};

// A geometric claim "g_k(t) >= 0 at every t, for every k": the body inside the corridor
// (within its tolerance), clear of a map's obstacles. A claim gives its values at a sample
// and a bound on how fast each may change given the body's motion bounds.
class ClearanceClaim {
 public:
  virtual ~ClearanceClaim() = default;
  virtual std::string name() const = 0;
  // How many values the claim has at samples of s's piece (at most max_count()).
  virtual int count(const SampleState& s) const = 0;
  virtual int max_count() const = 0;
  virtual void values(const SampleState& s, double* g) const = 0;
  // A bound of |dg_k/dt| over an interval of s's piece when the centre moves at most `speed`
  // (m/s) and the body turns at most `spin` (rad/s).
  virtual double rate(const SampleState& s, int k, double speed, double spin) const = 0;
  // g = clearance + offset (a tolerance): the clearance reported is g - offset.
  virtual double offset() const { return 0.0; }
};

// The body's vertices inside the piece's polytope of the given corridor, within
// settings.check_corridor_tolerance: g = tolerance + b_p - n_p . (p + R v) per vertex v and
// plane p; its rate is |v|max + |omega|max |v|.
std::unique_ptr<ClearanceClaim> corridor_claim(const ProblemModel& model);

struct ClaimCertificate {
  std::string name;
  bool certified = false;
  // m: the least clearance the certificate shows over the whole trajectory (a lower bound of
  // the true least; for the corridor the body's depth inside it, negative when it is outside
  // by at most that, within the tolerance). Meaningful when certified.
  double min_clearance = 0.0;
};

struct TermCertificate {
  std::string name;
  bool enabled = true;
  bool bounded = false;    // the term gives a bound between samples (else: sampled only)
  bool certified = false;  // within its tolerance at every instant
};

struct Certificate {
  bool computed = false;   // false: not run (the plan was not verified, or it was not asked)
  bool certified = false;  // every claim and every enabled term certified
  std::vector<ClaimCertificate> claims;
  std::vector<TermCertificate> terms;  // one per ProblemModel::terms entry, in order
  // Why not certified, one line ("" when certified): the first refutation (a violation
  // between the check's samples), an undecided interval, or the terms checked on samples only.
  std::string reason;
  double refuted_at = -1.0;  // s: where a sample between the check's violates (-1: none)
  // What it violates there: the piece, the term (index into ProblemModel::terms, -1 for a
  // claim) or the claim's name, and by how much in the term's unit (for a claim, how far the
  // body is outside, in m): for the feasibility loop to press there.
  int refuted_piece = -1, refuted_term = -1;
  std::string refuted_claim;
  double refuted_violation = 0.0;
  int intervals = 0;         // intervals decided, halvings included
  int halvings = 0;
  double time_ms = 0.0;
  // The certificate's least clearance of the body inside the corridor (NaN when none).
  double corridor_clearance() const;
};

// Certifies `trajectory` against the model's claims (options.model_claims) and `extra`.
Certificate certify(const ProblemModel& model, const Trajectory& trajectory,
                    const std::vector<const ClearanceClaim*>& extra = {},
                    const CertificateOptions& options = {});

// The lower bound over [0, h] of a quantity with values ga, gb at the ends that changes at
// most L per unit of time: max(ga - L tau, gb - L (h - tau)) at its least.
double lower_bound_between(double ga, double gb, double L, double h);

}  // namespace omnitraj
