#include "problem/constraint_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/waypoint_map.hpp"
#include "problem/sample_chain.hpp"

namespace omnitraj {
namespace {

constexpr int kMaxDeriv = 5;    // z .. z''' plus one more for d/dT

bool reads_attitude(unsigned needs) {
  return (needs & (kNeedAttitude | kNeedAngularVelocity | kNeedAngularAcceleration |
                   kNeedAngularJerk)) != 0;
}

}  // namespace

ConstraintProblem::ConstraintProblem(const ProblemModel& model)
    : model_(model), tolerance_(model.spec.settings.constraint_tolerance) {
  const DecisionLayout& L = model.layout;
  n_ = L.dimension;
  order_ = model.spec.settings.order;
  pieces_ = L.pieces;
  kappa_ = model.spec.settings.samples_per_piece;
  term_attitude_.assign(model.terms.size(), false);
  max_residuals_.assign(model.terms.size(), 0);
  for (size_t k = 0; k < model.terms.size(); ++k) {
    const Term& t = model.terms[k];
    if (!t.enabled) continue;
    int most = 0;
    for (int i = 0; i < pieces_; ++i)
      most = std::max(most, t.penalty->residual_count(L.piece_polytope[i]));
    if (most == 0) continue;
    terms_.push_back(static_cast<int>(k));
    max_residuals_[k] = most;
    unsigned needs = t.penalty->needs();
    term_attitude_[k] = reads_attitude(needs);
    attitude_ = attitude_ || term_attitude_[k];
    if (needs & (kNeedJerk | kNeedAngularJerk)) deriv_ = 3;  // omega_ddot reads sigma'''
    angular_jerk_ = angular_jerk_ || (needs & kNeedAngularJerk) != 0;
  }
  if (attitude_) deriv_ = std::max(deriv_, 2);  // omega_dot reads sigma''

  sampler_.configure(order_, kappa_, deriv_ + 1);  // one derivative more, for d/dT
  minco_.configure(order_, pieces_, 6);
  minco_.set_boundary(model.head, model.tail);
  points_.resize(pieces_ - 1, 6);
  gc_.resize(2 * order_ * pieces_, 6);
  gq_.resize(pieces_ - 1, 6);
  T_.resize(pieces_);
  gT_.resize(pieces_);
  dcdx_ = Minco::RowMat::Zero(2 * order_ * pieces_ * 6, n_);
  hull_jac_ = Minco::RowMat::Zero(3, n_);
  Z_ = Minco::RowMat::Zero(6 * kMaxDeriv, n_);
  row_.setZero(n_);
  dT_dtau_.resize(pieces_);
  regulariser_.assign(static_cast<size_t>(std::max(pieces_ - 1, 0)), 0.0);
  t_start_.assign(static_cast<size_t>(pieces_), 0.0);
  int most = 0;
  for (int k : terms_) most = std::max(most, max_residuals_[k]);
  r_buf_.assign(static_cast<size_t>(most), 0.0);
  g_buf_.resize(static_cast<size_t>(most));
  build_structure();
}

void ConstraintProblem::build_structure() {
  const DecisionLayout& L = model_.layout;
  // A boundary sample is fixed when MINCO's boundary conditions pin every derivative the
  // terms read (order s fixes z .. z^(s-1)).
  const bool ends_fixed = order_ - 1 >= deriv_;
  for (int i = 0; i < pieces_; ++i) {
    const bool first_here = i == 0 ? !ends_fixed
                                   : L.piece_polytope[i] != L.piece_polytope[i - 1];
    for (int j = first_here ? 0 : 1; j <= kappa_; ++j) {
      if (i == pieces_ - 1 && j == kappa_ && ends_fixed) continue;
      samples_.emplace_back(i, j);
    }
  }

  // Column patterns: every column, or all but sigma's for terms that read no attitude.
  std::vector<int> all(static_cast<size_t>(n_)), position;
  for (int c = 0; c < n_; ++c) all[static_cast<size_t>(c)] = c;
  for (int c = 0; c < n_; ++c)
    if (c < L.sigma_offset || c >= L.tau_offset) position.push_back(c);

  row_start_.assign(1, 0);
  for (const auto& [i, j] : samples_) {
    const int polytope = L.piece_polytope[i];
    for (int k : terms_) {
      const int count = model_.terms[k].penalty->residual_count(polytope);
      const std::vector<int>& cols = term_attitude_[k] ? all : position;
      for (int r = 0; r < count; ++r) {
        rows_.push_back({k, i, j, r});
        columns_.insert(columns_.end(), cols.begin(), cols.end());
        row_start_.push_back(static_cast<int>(columns_.size()));
      }
    }
  }
}

double ConstraintProblem::evaluate(const VecX& x, VecX& g) {
  const DecisionLayout& L = model_.layout;
  const Settings& S = model_.spec.settings;
  L.decode(x, points_, T_);
  minco_.generate(points_, T_);

  gc_.setZero();
  gT_.setZero();
  double f = minco_.energy();
  minco_.add_energy_gradient(gc_, gT_);
  f += S.time_weight * T_.sum();
  gT_.array() += S.time_weight;
  minco_.propagate(gc_, gT_, gq_);

  g.setZero();
  L.pull_back(x, gq_, gT_, S.waypoint_norm_weight, g, regulariser_.data(), 0, pieces_);
  for (int j = 0; j + 1 < pieces_; ++j) f += regulariser_[j];  // in joint order
  return f;
}

// d c / dx, one row per coefficient entry: Minco gives dc/dq (the same for every column of z,
// since A depends on T only) and dc/dT from two multi-right-hand-side solves on the one
// factorisation of generate(); the diffeomorphisms' Jacobians then take q and T to x.
void ConstraintProblem::build_coefficient_jacobian() {
  const DecisionLayout& L = model_.layout;
  const int rows = 2 * order_ * pieces_;
  minco_.coefficient_jacobian(dc_dq_, dc_dT_);
  dcdx_.setZero();
  for (int r = 0; r < rows; ++r)
    for (int col = 0; col < 6; ++col) {
      auto out = dcdx_.row(r * 6 + col);
      for (int j = 0; j + 1 < pieces_; ++j) {
        const double d = dc_dq_(r, j);
        if (col < 3) {
          const int off = L.xi_offset[j], dim = L.hulls[j].dimension();
          out.segment(off, dim) += d * hull_jac_.block(col, off, 1, dim);
        } else {
          out[L.sigma_offset + 3 * j + (col - 3)] += d;
        }
      }
      for (int i = 0; i < pieces_; ++i)
        out[L.tau_offset + i] += dc_dT_(r, i * 6 + col) * dT_dtau_[i];
    }
}

bool ConstraintProblem::constraints(const VecX& x, VecX& c, double* jacobian) {
  const DecisionLayout& L = model_.layout;
  L.decode(x, points_, T_);
  minco_.generate(points_, T_);
  if (jacobian) {
    for (int i = 0; i < pieces_; ++i) dT_dtau_[i] = time_map::derivative(x[L.tau_offset + i]);
    hull_jac_.setZero();
    for (int j = 0; j + 1 < pieces_; ++j)
      for (int a = 0; a < 3; ++a)
        L.hulls[j].backward(x.data() + L.xi_offset[j], Vec3::Unit(a),
                            hull_jac_.row(a).data() + L.xi_offset[j]);
    build_coefficient_jacobian();
  }

  const int n = 2 * order_;
  const int K = deriv_;  // Z_ holds dz^(k)/dx for k = 0..K
  const double* coeffs = minco_.coefficients().data();
  SampleState st;
  for (int i = 1; i < pieces_; ++i) t_start_[i] = t_start_[i - 1] + T_[i - 1];

  size_t row = 0;
  double* jac = jacobian;
  int sampled = -1;  // the piece the sampler holds
  for (const auto& [i, j] : samples_) {
    if (i != sampled) {
      sampler_.sample(coeffs + static_cast<size_t>(n) * 6 * i, T_[i]);
      sampled = i;
    }
    const double alpha = sampler_.alpha(j);
    const double t = alpha * T_[i];
    PieceSampler::Row6 z[PieceSampler::kMaxDerivative + 1];
    for (int k = 0; k <= K + 1; ++k) z[k] = sampler_.z(k).row(j);
    st.t = t_start_[i] + t;
    st.piece = i;
    st.polytope = L.piece_polytope[i];
    const SampleRows rows = {z[0].data(), z[1].data(), z[2].data(), z[3].data()};
    const SigmaJet jet = assemble_state(rows, st);
    const AttitudeOrder order = angular_jerk_ ? AttitudeOrder::third : AttitudeOrder::second;
    if (attitude_) assemble_attitude(*model_.attitude, jet, order, &cache_, st);
    if (jacobian) {
      // dz^(k)(t_ij)/dx = sum_c beta_c^(k)(t) dc_ic/dx + alpha z^(k+1) dT_i/dx.
      Z_.topRows(6 * (K + 1)).setZero();
      for (int k = 0; k <= K; ++k) {
        auto Zk = Z_.middleRows(6 * k, 6);
        for (int c2 = k; c2 < n; ++c2)
          Zk.noalias() += sampler_.basis(k, j, c2) * dcdx_.middleRows((n * i + c2) * 6, 6);
        Zk.col(L.tau_offset + i) += (alpha * dT_dtau_[i]) * z[k + 1].transpose();
      }
    }

    for (int k : terms_) {
      const Penalty& term = *model_.terms[k].penalty;
      const int count = term.residual_count(st.polytope);
      if (jacobian)
        for (int r = 0; r < count; ++r) g_buf_[r].setZero();
      term.residuals(st, r_buf_.data(), jacobian ? g_buf_.data() : nullptr);
      for (int r = 0; r < count; ++r, ++row) {
        c[static_cast<Eigen::Index>(row)] = r_buf_[r];
        if (!jacobian) continue;
        PieceSampler::Row6 gz[4];
        pull_back_state(g_buf_[r], term_attitude_[k] ? model_.attitude.get() : nullptr, jet, order,
                        &cache_, gz);
        row_.setZero();
        for (int d = 0; d <= K && d < 4; ++d)
          if (!gz[d].isZero(0.0)) row_.noalias() += gz[d] * Z_.middleRows(6 * d, 6);
        for (int e = row_start_[row]; e < row_start_[row + 1]; ++e) *jac++ = row_[columns_[e]];
      }
    }
  }
  return c.allFinite() && (!jacobian || std::all_of(jacobian, jac, [](double v) {
                             return std::isfinite(v);
                           }));
}

std::vector<double> ConstraintProblem::worst_by_term(const VecX& c) const {
  std::vector<double> worst(model_.terms.size(), -std::numeric_limits<double>::infinity());
  for (size_t r = 0; r < rows_.size(); ++r) {
    double& w = worst[static_cast<size_t>(rows_[r].term)];
    w = std::max(w, c[static_cast<Eigen::Index>(r)]);
  }
  return worst;
}

std::vector<std::string> ConstraintProblem::absent_terms() const {
  std::vector<std::string> out;
  for (size_t k = 0; k < model_.terms.size(); ++k)
    if (model_.terms[k].enabled && max_residuals_[k] == 0) out.push_back(model_.terms[k].type);
  return out;
}

}  // namespace omnitraj
