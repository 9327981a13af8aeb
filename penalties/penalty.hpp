// Penalty: one integral term of the objective, seen as a function of ONE sampled physical
// state. A term never sees polynomial coefficients, durations or sigma: the core samples the
// trajectory, computes the state, calls the term, and chains its state gradient back.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "core/registry.hpp"
#include "core/types.hpp"
#include "math/polytope.hpp"
#include "state/sample_state.hpp"
#include "state/state_bounds.hpp"
#include "state/vehicle.hpp"

namespace omnitraj {

// What a term may know of the problem besides its own parameters. Fixed for the term's
// lifetime: a term may keep references, or copies laid out for its own loops.
struct PenaltyContext {
  const Vehicle& vehicle;
  double gravity;                                  // magnitude, along -z
  const std::vector<ConvexPolytope>& corridor;     // as given, unit normals
  const std::vector<ConvexPolytope>& shrunk;       // shrunk by the safety margin
  double safety_margin;
};

// What the core knows of a sample's attitude before it computes it: |omega| <=
// angular_speed() (AttitudeMap::angular_speed_bound). The bound is computed on first use,
// since it costs a square root and a division and most terms never ask for it.
class AttitudeBounds {
 public:
  using Compute = double (*)(const void* context);
  AttitudeBounds(Compute compute, const void* context) : compute_(compute), context_(context) {}
  explicit AttitudeBounds(double angular_speed) : value_(angular_speed), known_(true) {}

  double angular_speed() const {
    if (!known_) value_ = compute_(context_), known_ = true;
    return value_;
  }

 private:
  Compute compute_ = nullptr;
  const void* context_ = nullptr;
  mutable double value_ = 0.0;
  mutable bool known_ = false;
};

class Penalty {
 public:
  virtual ~Penalty() = default;

  // Bitmask of StateNeeds.
  virtual unsigned needs() const = 0;

  // The integrand f(state) >= 0, zero (with zero gradient) where the constraint holds. Adds
  // scale * df/dstate to grad and returns f. Must not allocate: it runs in the hot loop.
  virtual double evaluate(const SampleState& s, double scale, StateGradient& grad) const = 0;

  // For a term that reads the attitude: true only when evaluate() returns 0 at s for EVERY
  // attitude with |omega| <= bounds.angular_speed(). s then holds t, piece, polytope, p, v, a
  // and j; q, R, omega and omega_dot are not computed yet. When every such term says so, the
  // core skips the attitude map at the sample. false, the default, is always correct.
  virtual bool inactive_for_any_attitude(const SampleState& /*s*/,
                                         const AttitudeBounds& /*bounds*/) const {
    return false;
  }

  // The worst violation at s in physical units (<= 0 when satisfied) and that unit.
  virtual double violation(const SampleState& s) const = 0;
  virtual std::string unit() const = 0;

  // An upper bound on violation() over every state within `bounds` (state/state_bounds.hpp:
  // bounds on |v|, |a|, |j|, |omega| over an interval), for the certificate between samples
  // (problem/certificate.hpp). It must hold for every such state. Infinity, the default,
  // means the term gives none: it is then checked on samples only, and a plan with it
  // enabled is not certified.
  virtual double violation_bound(const StateBounds& /*bounds*/) const {
    return std::numeric_limits<double>::infinity();
  }
  // True for a term whose violation() is the body's distance outside the given corridor
  // (the corridor term): the certificate's geometric part bounds it between samples.
  virtual bool measures_body_in_corridor() const { return false; }

  // The limit a violation is compared with when judging "within tolerance" as a fraction
  // (for norm limits), or 0 when violations are absolute (corridor, metres).
  virtual double limit() const { return 0.0; }

  // --- The hard-constrained form (optional) ---------------------------------------------
  // For solvers that take inequality constraints instead of penalties
  // (problem/constraint_problem.hpp), a term may state itself as residuals r_k(state) <= 0 at
  // every sample. A term that keeps the default (no residuals) is simply ABSENT from the
  // constrained form: its penalty is not added either, so say so in its docs.
  //
  // How many residuals one sample has. It may depend on the polytope of the sample's piece
  // (the corridor has one per vertex-plane pair) but never on the state's values: the
  // constraint structure stays fixed during a solve.
  virtual int residual_count(int /*polytope*/) const { return 0; }

  // Writes the residual_count(s.polytope) residuals at s into r: <= 0 where the constraint
  // holds, smooth (C1) in the state, and best in physical units near the boundary (the
  // solver's feasibility tolerance applies to them). When rows is not null, rows[k] receives
  // dr_k/dstate for the fields the term reads (the caller zeroes every row first). Runs in
  // the hot loop: must not allocate.
  virtual void residuals(const SampleState& /*s*/, double* /*r*/,
                         StateGradient* /*rows*/) const {}
};

using PenaltyRegistry = Registry<Penalty, const Params&, const PenaltyContext&>;

// Older name, kept so that plugin sources written against 0.1 still build.
using PenaltyFactory [[deprecated("use PenaltyRegistry")]] = PenaltyRegistry;

// The process-wide registry, holding the built-ins from its first use on.
PenaltyRegistry& penalties();

// Adds the built-in terms (penalties() calls it once; for a registry of one's own).
void register_builtin_penalties(PenaltyRegistry& registry);

}  // namespace omnitraj
