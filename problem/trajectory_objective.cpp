#include "problem/trajectory_objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace omnitraj {
namespace {

// AttitudeBounds' lazy bound: the map's angular_speed_bound at this sample.
struct BoundInput {
  const AttitudeMap* map;
  const Vec3 *s, *ds;
};
double angular_speed_of(const void* p) {
  const auto* in = static_cast<const BoundInput*>(p);
  return in->map->angular_speed_bound(*in->s, *in->ds);
}

bool reads_attitude(unsigned needs) {
  return (needs & (kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration |
                   kNeedAngularJerk)) != 0;
}

}  // namespace

TrajectoryObjective::TrajectoryObjective(const ProblemModel& model)
    : model_(model), pool_(model.spec.settings.threads), balance_(pool_) {
  const int s = model.spec.settings.order, M = model.layout.pieces;
  minco_.configure(s, M, 6);
  minco_.set_boundary(model.head, model.tail);
  points_.resize(M - 1, 6);
  gc_.resize(2 * s * M, 6);
  gq_.resize(M - 1, 6);
  T_.resize(M);
  gT_.resize(M);
  parts_.terms.assign(model.terms.size(), 0.0);
  piece_terms_.assign(model.terms.size() * static_cast<std::size_t>(M), 0.0);
  piece_energy_.resize(M);
  joint_regulariser_.assign(static_cast<std::size_t>(std::max(M - 1, 0)), 0.0);
  start_.resize(M);
  // Terms may be enabled after construction (Planner::set_enabled), so what is fixed here
  // covers every term, enabled or not; each evaluation asks which are enabled.
  deriv_ = 2;
  term_reads_attitude_.assign(model.terms.size(), false);
  for (std::size_t k = 0; k < model.terms.size(); ++k) {
    const unsigned needs = model.terms[k].penalty->needs();
    if (needs & (kNeedJerk | kNeedAngularJerk)) deriv_ = 3;  // omega_ddot reads sigma'''
    if (!reads_attitude(needs)) continue;
    term_reads_attitude_[k] = true;
    attitude_terms_.push_back(k);
  }
  // One sampler and scratch per thread; z up to the highest derivative the terms read.
  // Each Scratch, and each sampler's buffers, sit on cache lines of their own
  // (core/cache_line.hpp): a thread never writes to a line that another one uses.
  scratch_.resize(static_cast<std::size_t>(pool_.threads()));
  for (Scratch& sc : scratch_) {
    sc.sampler.configure(s, model.spec.settings.samples_per_piece, deriv_);
    sc.state.j.setZero();  // stays 0 when no term reads the jerk (it is not sampled then)
    sc.refused.fill(0);
    sc.terms.assign(model.terms.size(), 0.0);
  }
  refused_.assign(model.terms.size(), 0);
  reset_multipliers();
}

void TrajectoryObjective::set_multiplier(std::size_t term, int piece, double factor) {
  if (term >= model_.terms.size() || piece < 0 || piece >= model_.layout.pieces ||
      !(factor > 0.0) || !std::isfinite(factor))
    throw std::invalid_argument(fmt::format(
        "set_multiplier({}, {}, {}): needs a term < {}, a piece < {} and a positive factor", term,
        piece, factor, model_.terms.size(), model_.layout.pieces));
  multipliers_[term * static_cast<std::size_t>(model_.layout.pieces) + piece] = factor;
}

void TrajectoryObjective::reset_multipliers() {
  multipliers_.assign(model_.terms.size() * static_cast<std::size_t>(model_.layout.pieces), 1.0);
}

void TrajectoryObjective::decode(const VecX& x, Minco::RowMat& points, VecX& durations) const {
  model_.layout.decode(x, points, durations);
}

const Minco& TrajectoryObjective::trajectory_of(const VecX& x) {
  decode(x, points_, T_);
  minco_.generate(points_, T_);
  return minco_;
}

double TrajectoryObjective::evaluate(const VecX& x, VecX& g) {
  const DecisionLayout& L = model_.layout;
  const Settings& S = model_.spec.settings;
  const int M = L.pieces;
  L.decode(x, points_, T_);
  // MINCO stays on this thread. Its six columns could be solved three on each thread (the
  // same bits), but that measured slower with 2 threads: in place the two threads write
  // the same cache lines on every row, and in a buffer of their own each half still cost
  // more than half of the six-column sweep (bench/README.md, "The pool on a virtual
  // machine").
  minco_.generate(points_, T_);

  parts_.time = S.time_weight * T_.sum();
  gT_.setConstant(S.time_weight);
  add_pieces();  // the energy and the terms (each piece zeroes its rows of gc_ first)
  minco_.begin_propagate(gc_);
  minco_.propagate_columns(0, static_cast<int>(gc_.cols()));
  minco_.joint_gradient(gq_);

  // The durations' and the joints' gradients, by pieces (joint j is the end of piece j).
  g.setZero();
  pool_.run(M, [&](int begin, int end) {
    minco_.propagate_durations(begin, end, gT_);
    L.pull_back(x, gq_, gT_, S.waypoint_norm_weight, g, joint_regulariser_.data(), begin, end);
  });
  parts_.regulariser = 0.0;  // in joint order: the same bits for any thread count
  for (int j = 0; j + 1 < M; ++j) parts_.regulariser += joint_regulariser_[j];

  parts_.total = parts_.energy + parts_.time + parts_.regulariser;
  for (double t : parts_.terms) parts_.total += t;
  return parts_.total;
}

std::size_t TrajectoryObjective::samples_without_attitude() const {
  std::size_t n = 0;
  for (const Scratch& sc : scratch_) n += sc.without_attitude;
  return n;
}

// The culling stops at the first term that cannot rule itself out, so the term that did so
// most often in the last evaluation is asked first (an insertion sort: no allocation). The
// order changes only how soon a sample gives up culling, never a result.
void TrajectoryObjective::order_culling_tests() {
  const std::size_t K = model_.terms.size();
  for (std::size_t k = 0; k < K; ++k) {
    refused_[k] = 0;
    if (k < Scratch::kCounted)
      for (Scratch& sc : scratch_) refused_[k] += sc.refused[k], sc.refused[k] = 0;
  }
  for (std::size_t a = 1; a < attitude_terms_.size(); ++a)
    for (std::size_t b = a; b > 0 && refused_[attitude_terms_[b]] > refused_[attitude_terms_[b - 1]];
         --b)
      std::swap(attitude_terms_[b], attitude_terms_[b - 1]);
}

void TrajectoryObjective::add_pieces() {
  const int M = model_.layout.pieces;
  // Piece start times in order, as one loop would add them, so that every thread count
  // sees the same t.
  double t0 = 0.0;
  for (int i = 0; i < M; ++i) start_[i] = t0, t0 += T_[i];
  order_culling_tests();
  for (Scratch& sc : scratch_) sc.without_attitude = 0;
  const Eigen::Index rows = 2 * model_.spec.settings.order;
  pool_.run(M, balance_, [&](int begin, int end, int worker) {
    gc_.middleRows(rows * begin, rows * (end - begin)).setZero();
    for (int i = begin; i < end; ++i) piece_energy_[i] = minco_.add_piece_energy(i, gc_, gT_);
    add_penalties(begin, end, worker);
  });
  // The reductions in piece order: the same bits for any thread count.
  const std::size_t K = model_.terms.size();
  parts_.energy = 0.0;
  std::fill(parts_.terms.begin(), parts_.terms.end(), 0.0);
  for (int i = 0; i < M; ++i) {
    parts_.energy += piece_energy_[i];
    for (std::size_t k = 0; k < K; ++k) parts_.terms[k] += piece_terms_[i * K + k];
  }
}

// Trapezoidal quadrature of every term over every piece at kappa + 1 samples
// t_ij = (j / kappa) T_i, with the chain rule into c_i and T_i:
//   cost_ij = W f(state(c_i, t_ij)) w_j T_i / kappa   (W = weight * multiplier(term, i)),
//   d/dc_i  = sum_k beta^(k)(t_ij) (df/dz^(k))^T * W w_j T_i / kappa,
//   d/dT_i  = W f w_j / kappa + sum_k (df/dz^(k)) . z^(k+1)(t_ij) * (j / kappa).
// The sampler (piece_sampler.hpp) does the sums over the basis. A sample where the attitude
// map's bound on |omega| and the position show every attitude-reading term inactive skips
// the attitude map: those terms would return 0 there, so the result is the same.
// Pieces [begin, end): writes only their rows of gc_, their gT_ and their piece_terms_.
void TrajectoryObjective::add_penalties(int begin, int end, int worker) {
  const ProblemModel& m = model_;
  const int n = 2 * m.spec.settings.order, kappa = m.spec.settings.samples_per_piece;
  Scratch& scratch = scratch_[static_cast<std::size_t>(worker)];
  PieceSampler& sampler = scratch.sampler;
  SampleState& st = scratch.state;
  StateGradient& grad = scratch.grad;
  AttitudeState& att = scratch.attitude;
  AttitudeCache& cache = scratch.cache;
  const double* coeffs = minco_.coefficients().data();
  const std::size_t nterms = m.terms.size();
  const std::size_t stride = static_cast<std::size_t>(m.layout.pieces);
  const bool needs_attitude = reads_attitude(m.needs);  // of the terms enabled now
  // The third order (no cache: only terms on rates of the torque read it).
  const bool angular_jerk = (m.needs & kNeedAngularJerk) != 0;
  for (int i = begin; i < end; ++i) {
    const double T = T_[i], t0 = start_[i];
    // The piece's integrals sum in this thread's own memory and are stored once at the end:
    // piece_terms_ is shared with the other threads' pieces.
    double* piece_terms = scratch.terms.data();
    std::fill(piece_terms, piece_terms + nterms, 0.0);
    double* gc = gc_.data() + static_cast<size_t>(n) * 6 * i;
    st.piece = i;
    st.polytope = m.layout.piece_polytope[i];
    const double* mult = multipliers_.data() + i;  // mult[k * pieces]: term k on this piece
    sampler.sample(coeffs + static_cast<size_t>(n) * 6 * i, T);
    const auto z0 = sampler.z(0);  // views of the sampler's blocks
    const auto z1 = sampler.z(1);
    const auto z2 = sampler.z(2);
    const auto z3 = sampler.z(deriv_);  // z''' when a term reads it (deriv_ = 3)
    double gTi = 0.0;
    for (int j = 0; j <= kappa; ++j) {
      const double w = ((j == 0 || j == kappa) ? 0.5 : 1.0) * T / kappa;
      st.t = t0 + sampler.alpha(j) * T;
      st.p = z0.row(j).head<3>().transpose();
      st.v = z1.row(j).head<3>().transpose();
      st.a = z2.row(j).head<3>().transpose();
      if (deriv_ >= 3) st.j = z3.row(j).head<3>().transpose();
      const Vec3 s = z0.row(j).tail<3>().transpose(), ds = z1.row(j).tail<3>().transpose(),
                 dds = z2.row(j).tail<3>().transpose();
      bool attitude = needs_attitude;
      if (attitude) {  // unless the bounds rule every attitude-reading term out
        const BoundInput in{m.attitude.get(), &s, &ds};
        const AttitudeBounds bounds(&angular_speed_of, &in);
        attitude = false;
        for (std::size_t k : attitude_terms_)
          if (m.terms[k].enabled && !m.terms[k].penalty->inactive_for_any_attitude(st, bounds)) {
            attitude = true;
            if (k < Scratch::kCounted) ++scratch.refused[k];
            break;
          }
      }
      if (needs_attitude && !attitude) ++scratch.without_attitude;
      const Vec3 ddds = angular_jerk ? Vec3(z3.row(j).tail<3>().transpose()) : Vec3::Zero();
      if (attitude) {
        if (angular_jerk)
          m.attitude->forward_jerk(s, ds, dds, ddds, att, st.omega_ddot);
        else
          m.attitude->forward_cached(s, ds, dds, att, cache);
        st.q = att.q;
        st.R = att.R;
        st.omega = att.omega;
        st.omega_dot = att.omega_dot;
      }
      grad.setZero();
      double F = 0.0;
      for (size_t k = 0; k < nterms; ++k) {
        const Term& term = m.terms[k];
        // Without the attitude, the terms that read it are known to be 0 here.
        if (!term.enabled || (!attitude && term_reads_attitude_[k])) continue;
        // weight * 1.0 == weight exactly: unit multipliers leave every bit as it was.
        const double W = term.weight * mult[k * stride];
        const double f = term.penalty->evaluate(st, W * w, grad);
        if (f == 0.0) continue;
        F += W * f;
        piece_terms[k] += W * w * f;
      }
      if (F == 0.0) continue;

      PieceSampler::Row6 gz[PieceSampler::kMaxDerivative];
      gz[0] << grad.p.transpose(), 0.0, 0.0, 0.0;
      gz[1] << grad.v.transpose(), 0.0, 0.0, 0.0;
      gz[2] << grad.a.transpose(), 0.0, 0.0, 0.0;
      gz[3] << grad.j.transpose(), 0.0, 0.0, 0.0;
      // The map's backward is linear in these adjoints: where every one is 0 (a sample at
      // which only terms on p, v, a or j are active) it would add only zeros.
      if (attitude && ((grad.R.array() != 0.0).any() || (grad.omega.array() != 0.0).any() ||
                       (grad.omega_dot.array() != 0.0).any() ||
                       (angular_jerk && (grad.omega_ddot.array() != 0.0).any()))) {
        Vec3 gs = Vec3::Zero(), gds = Vec3::Zero(), gdds = Vec3::Zero();
        if (angular_jerk) {
          Vec3 gddds = Vec3::Zero();
          m.attitude->backward_jerk(s, ds, dds, ddds, grad.R, grad.omega, grad.omega_dot,
                                    grad.omega_ddot, gs, gds, gdds, gddds);
          gz[3].tail<3>() = gddds.transpose();
        } else {
          m.attitude->backward_cached(cache, s, ds, dds, grad.R, grad.omega, grad.omega_dot, gs,
                                      gds, gdds);
        }
        gz[0].tail<3>() = gs.transpose();
        gz[1].tail<3>() = gds.transpose();
        gz[2].tail<3>() = gdds.transpose();
      }
      sampler.set_adjoint(j, gz);
      gTi += F * w / T;
    }
    gTi += sampler.add_adjoint(gc);
    gT_[i] += gTi;
    std::copy(piece_terms, piece_terms + nterms, piece_terms_.data() + i * nterms);
  }
}

}  // namespace omnitraj
