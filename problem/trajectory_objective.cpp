#include "problem/trajectory_objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "problem/sample_chain.hpp"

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

// A refinement level is made only while its samples stay within the reader's largest
// samples_per_piece: a sampler's tables grow with its samples.
constexpr int kMaxSamples = 1024;

bool reads_attitude(unsigned needs) {
  return (needs & (kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration |
                   kNeedAngularJerk)) != 0;
}

}  // namespace

TrajectoryObjective::TrajectoryObjective(const ProblemModel& model)
    : model_(model), pool_(model.spec.settings.threads), balance_(pool_) {
  const int s = model.spec.settings.order, M = model.layout.pieces;
  data_.minco.configure(s, M, 6);
  data_.minco.set_boundary(model.head, model.tail);
  data_.points.resize(M - 1, 6);
  data_.gc.resize(2 * s * M, 6);
  data_.gq.resize(M - 1, 6);
  data_.T.resize(M);
  data_.gT.resize(M);
  data_.parts.terms.assign(model.terms.size(), 0.0);
  data_.piece_terms.assign(model.terms.size() * static_cast<std::size_t>(M), 0.0);
  data_.piece_energy.resize(M);
  data_.joint_regulariser.assign(static_cast<std::size_t>(std::max(M - 1, 0)), 0.0);
  data_.start.resize(M);
  // Terms may be enabled after construction (Planner::set_enabled), so what is fixed here
  // covers every term, enabled or not; each evaluation asks which are enabled.
  fixed_.deriv = 2;
  fixed_.term_reads_attitude.assign(model.terms.size(), false);
  for (std::size_t k = 0; k < model.terms.size(); ++k) {
    const unsigned needs = model.terms[k].penalty->needs();
    if (needs & (kNeedJerk | kNeedAngularJerk)) fixed_.deriv = 3;  // omega_ddot reads sigma'''
    if (!reads_attitude(needs)) continue;
    fixed_.term_reads_attitude[k] = true;
    carry_.culling.push_back(k);
  }
  // One sampler and scratch per thread; z up to the highest derivative the terms read.
  // Each Scratch, and each sampler's buffers, sit on cache lines of their own
  // (core/cache_line.hpp): a thread never writes to a line that another one uses.
  data_.scratch.resize(static_cast<std::size_t>(pool_.threads()));
  const int kappa = model.spec.settings.samples_per_piece;
  fixed_.max_level = 0;
  while (fixed_.max_level < kMaxRefinement && (kappa << (fixed_.max_level + 1)) <= kMaxSamples)
    ++fixed_.max_level;
  for (Scratch& sc : data_.scratch) {
    for (int l = 0; l <= fixed_.max_level; ++l)
      sc.samplers[static_cast<std::size_t>(l)].configure(s, kappa << l, fixed_.deriv);
    sc.state.j.setZero();  // stays 0 when no term reads the jerk (it is not sampled then)
    sc.refused.fill(0);
    sc.terms.assign(model.terms.size(), 0.0);
  }
  carry_.refused.assign(model.terms.size(), 0);
  reset_multipliers();
  reset_refinement();
}

void TrajectoryObjective::set_refinement(int piece, int level) {
  if (piece < 0 || piece >= model_.layout.pieces || level < 0 || level > fixed_.max_level)
    throw std::invalid_argument(fmt::format(
        "set_refinement({}, {}): needs a piece < {} and a level in [0, {}]", piece, level,
        model_.layout.pieces, fixed_.max_level));
  carry_.levels[static_cast<std::size_t>(piece)] = level;
}

void TrajectoryObjective::reset_refinement() {
  carry_.levels.assign(static_cast<std::size_t>(model_.layout.pieces), 0);
}

void TrajectoryObjective::set_multiplier(std::size_t term, int piece, double factor) {
  if (term >= model_.terms.size() || piece < 0 || piece >= model_.layout.pieces ||
      !(factor > 0.0) || !std::isfinite(factor))
    throw std::invalid_argument(fmt::format(
        "set_multiplier({}, {}, {}): needs a term < {}, a piece < {} and a positive factor", term,
        piece, factor, model_.terms.size(), model_.layout.pieces));
  carry_.multipliers[term * static_cast<std::size_t>(model_.layout.pieces) + piece] = factor;
}

void TrajectoryObjective::reset_multipliers() {
  carry_.multipliers.assign(
      model_.terms.size() * static_cast<std::size_t>(model_.layout.pieces), 1.0);
}

void TrajectoryObjective::decode(const VecX& x, Minco::RowMat& points, VecX& durations) const {
  model_.layout.decode(x, points, durations);
}

const Minco& TrajectoryObjective::trajectory_of(const VecX& x) {
  Data& d = data_;
  decode(x, d.points, d.T);
  d.minco.generate(d.points, d.T);
  return d.minco;
}

double TrajectoryObjective::evaluate(const VecX& x, VecX& g) {
  Data& d = data_;
  const DecisionLayout& L = model_.layout;
  const Settings& S = model_.spec.settings;
  const int M = L.pieces;
  L.decode(x, d.points, d.T);
  // MINCO stays on this thread. Its six columns could be solved three on each thread (the
  // same bits), but that measured slower with 2 threads: in place the two threads write
  // the same cache lines on every row, and in a buffer of their own each half still cost
  // more than half of the six-column sweep (bench/README.md, "The pool on a virtual
  // machine").
  d.minco.generate(d.points, d.T);

  d.parts.time = S.time_weight * d.T.sum();
  d.gT.setConstant(S.time_weight);
  add_pieces();  // the energy and the terms (each piece zeroes its rows of gc first)
  d.minco.begin_propagate(d.gc);
  d.minco.propagate_columns(0, static_cast<int>(d.gc.cols()));
  d.minco.joint_gradient(d.gq);

  // The durations' and the joints' gradients, by pieces (joint j is the end of piece j).
  g.setZero();
  pool_.run(M, [&](int begin, int end) {
    d.minco.propagate_durations(begin, end, d.gT);
    L.pull_back(x, d.gq, d.gT, S.waypoint_norm_weight, g, d.joint_regulariser.data(), begin, end);
  });
  d.parts.regulariser = 0.0;  // in joint order: the same bits for any thread count
  for (int j = 0; j + 1 < M; ++j) d.parts.regulariser += d.joint_regulariser[j];

  d.parts.total = d.parts.energy + d.parts.time + d.parts.regulariser;
  for (double t : d.parts.terms) d.parts.total += t;
  return d.parts.total;
}

std::size_t TrajectoryObjective::samples_without_attitude() const {
  std::size_t n = 0;
  for (const Scratch& sc : data_.scratch) n += sc.without_attitude;
  return n;
}

// The culling stops at the first term that cannot rule itself out, so the term that did so
// most often in the last evaluation is asked first (an insertion sort: no allocation). The
// order changes only how soon a sample gives up culling, never a result.
void TrajectoryObjective::order_culling_tests() {
  const std::size_t K = model_.terms.size();
  for (std::size_t k = 0; k < K; ++k) {
    carry_.refused[k] = 0;
    if (k < Scratch::kCounted)
      for (Scratch& sc : data_.scratch) carry_.refused[k] += sc.refused[k], sc.refused[k] = 0;
  }
  std::vector<std::size_t>& order = carry_.culling;
  for (std::size_t a = 1; a < order.size(); ++a)
    for (std::size_t b = a; b > 0 && carry_.refused[order[b]] > carry_.refused[order[b - 1]]; --b)
      std::swap(order[b], order[b - 1]);
}

void TrajectoryObjective::add_pieces() {
  Data& d = data_;
  const int M = model_.layout.pieces;
  // Piece start times in order, as one loop would add them, so that every thread count
  // sees the same t.
  double t0 = 0.0;
  for (int i = 0; i < M; ++i) d.start[i] = t0, t0 += d.T[i];
  order_culling_tests();
  for (Scratch& sc : d.scratch) sc.without_attitude = 0;
  const Eigen::Index rows = 2 * model_.spec.settings.order;
  pool_.run(M, balance_, [&](int begin, int end, int worker) {
    d.gc.middleRows(rows * begin, rows * (end - begin)).setZero();
    for (int i = begin; i < end; ++i) d.piece_energy[i] = d.minco.add_piece_energy(i, d.gc, d.gT);
    add_penalties(begin, end, worker);
  });
  // The reductions in piece order: the same bits for any thread count.
  const std::size_t K = model_.terms.size();
  d.parts.energy = 0.0;
  std::fill(d.parts.terms.begin(), d.parts.terms.end(), 0.0);
  for (int i = 0; i < M; ++i) {
    d.parts.energy += d.piece_energy[i];
    for (std::size_t k = 0; k < K; ++k) d.parts.terms[k] += d.piece_terms[i * K + k];
  }
}

// Trapezoidal quadrature of every term over every piece at kappa_i + 1 samples
// t_ij = (j / kappa_i) T_i (kappa_i = samples_per_piece << the piece's refinement level), with the chain rule into c_i and T_i:
//   cost_ij = W f(state(c_i, t_ij)) w_j T_i / kappa   (W = weight * multiplier(term, i)),
//   d/dc_i  = sum_k beta^(k)(t_ij) (df/dz^(k))^T * W w_j T_i / kappa,
//   d/dT_i  = W f w_j / kappa + sum_k (df/dz^(k)) . z^(k+1)(t_ij) * (j / kappa).
// The sampler (piece_sampler.hpp) does the sums over the basis, sample_chain.hpp the step
// between z and the state. Pieces [begin, end): writes only their rows of gc, their gT and
// their piece_terms.
void TrajectoryObjective::add_penalties(int begin, int end, int worker) {
  Data& d = data_;
  const int n = 2 * model_.spec.settings.order;
  const std::size_t nterms = model_.terms.size();
  Scratch& sc = d.scratch[static_cast<std::size_t>(worker)];
  // Of the terms enabled now, once for the block.
  sc.needs_attitude = reads_attitude(model_.needs);
  sc.order = (model_.needs & kNeedAngularJerk) ? AttitudeOrder::third : AttitudeOrder::second;
  for (int i = begin; i < end; ++i) {
    // The piece's integrals sum in this thread's own memory and are stored once at the end:
    // piece_terms is shared with the other threads' pieces.
    std::fill(sc.terms.begin(), sc.terms.end(), 0.0);
    sc.state.piece = i;
    sc.state.polytope = model_.layout.piece_polytope[i];
    const int level = carry_.levels[static_cast<std::size_t>(i)];
    const int kappa = model_.spec.settings.samples_per_piece << level;
    sc.sampler = &sc.samplers[static_cast<std::size_t>(level)];
    sc.sampler->sample(d.minco.coefficients().data() + static_cast<size_t>(n) * 6 * i, d.T[i]);
    double gTi = 0.0;
    for (int j = 0; j <= kappa; ++j) gTi += add_sample(i, j, kappa, sc);
    gTi += sc.sampler->add_adjoint(d.gc.data() + static_cast<size_t>(n) * 6 * i);
    d.gT[i] += gTi;
    std::copy(sc.terms.begin(), sc.terms.end(), d.piece_terms.data() + i * nterms);
  }
}

// Sample j of piece i (sampled into sc.sampler): the terms' weighted values into sc.terms,
// the adjoint into the sampler; returns the sample's part of d/dT_i through its weight.
double TrajectoryObjective::add_sample(int i, int j, int kappa, Scratch& sc) {
  const double T = data_.T[i];
  const double w = ((j == 0 || j == kappa) ? 0.5 : 1.0) * T / kappa;
  SampleState& st = sc.state;
  const PieceSampler& sampler = *sc.sampler;
  st.t = data_.start[i] + sampler.alpha(j) * T;
  const SampleRows z = {sampler.z(0).row(j).data(), sampler.z(1).row(j).data(),
                        sampler.z(2).row(j).data(),
                        fixed_.deriv >= 3 ? sampler.z(3).row(j).data() : nullptr};
  const SigmaJet jet = assemble_state(z, st);
  const bool attitude = attitude_here(jet, sc);
  if (attitude) assemble_attitude(*model_.attitude, jet, sc.order, &sc.cache, st);

  sc.grad.setZero();
  double F = 0.0;
  const double* mult = carry_.multipliers.data() + i;  // mult[k * pieces]: term k on this piece
  const std::size_t stride = static_cast<std::size_t>(model_.layout.pieces);
  for (std::size_t k = 0; k < model_.terms.size(); ++k) {
    const Term& term = model_.terms[k];
    // Without the attitude, the terms that read it are known to be 0 here.
    if (!term.enabled || (!attitude && fixed_.term_reads_attitude[k])) continue;
    // weight * 1.0 == weight exactly: unit multipliers leave every bit as it was.
    const double W = term.weight * mult[k * stride];
    const double f = term.penalty->evaluate(st, W * w, sc.grad);
    if (f == 0.0) continue;
    F += W * f;
    sc.terms[k] += W * w * f;
  }
  if (F == 0.0) return 0.0;
  PieceSampler::Row6 gz[PieceSampler::kMaxDerivative];
  pull_back_state(sc.grad, attitude ? model_.attitude.get() : nullptr, jet, sc.order, &sc.cache,
                  gz);
  sc.sampler->set_adjoint(j, gz);
  return F * w / T;
}

// Whether this sample needs the attitude: some enabled term reads it, and the map's bound on
// |omega| with the position does not show every such term inactive (they would return 0
// there, so skipping the map changes no result).
bool TrajectoryObjective::attitude_here(const SigmaJet& jet, Scratch& sc) {
  if (!sc.needs_attitude) return false;
  const BoundInput in{model_.attitude.get(), &jet.s, &jet.ds};
  const AttitudeBounds bounds(&angular_speed_of, &in);
  for (std::size_t k : carry_.culling)
    if (model_.terms[k].enabled &&
        !model_.terms[k].penalty->inactive_for_any_attitude(sc.state, bounds)) {
      if (k < Scratch::kCounted) ++sc.refused[k];
      return true;
    }
  ++sc.without_attitude;
  return false;
}

}  // namespace omnitraj
