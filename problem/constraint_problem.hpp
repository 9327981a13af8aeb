// The hard-constrained form of the paper's problem, for solvers that take inequality
// constraints: the same decision vector x = [xi | sigma | tau], the cost without penalties
//   f(x) = J(c) + k_rho * sum(T) + waypoint regulariser,
// and every enabled term's residuals at the samples as constraints r(state(t_ij)) <= 0
// (Penalty::residuals: |v|^2-type limits, one row per vertex-plane pair of the corridor, ...).
// A term without residuals is absent from this form (neither constraint nor penalty).
//
// Samples: t_ij = (j / kappa) T_i for j = 1..kappa on every piece, plus j = 0 where piece i
// changes polytope (the joint is then checked against both polytopes) and on the first
// piece; a sample whose state the boundary conditions fix (the first and the last one when
// order - 1 >= the highest derivative a term reads) is left out: it does not depend on x.
//
// Jacobian: a residual depends on one piece's coefficients c_i and duration T_i; the chain
// through MINCO (c depends on every q and T) is d(c, T)/dx, built once per evaluation from
// one adjoint MINCO solve per coefficient (per column, one-column systems), then every row is
// sum_k dr/dz^(k) . dz^(k)(t_ij)/dx. The pattern leaves out the sigma columns for terms that
// read no attitude (position and sigma are separate MINCO columns, so those entries are 0).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "math/minco.hpp"
#include "problem/piece_sampler.hpp"
#include "problem/problem_model.hpp"
#include "solvers/solver.hpp"

namespace omnitraj {

class ConstraintProblem final : public ConstrainedObjective {
 public:
  // Where one constraint row comes from.
  struct Row {
    int term;     // index into ProblemModel::terms
    int piece;
    int sample;   // j of t_ij = (j / kappa) T_i
    int residual; // index among the term's residuals at that sample
  };

  explicit ConstraintProblem(const ProblemModel& model);

  int dimension() const override { return n_; }
  double evaluate(const VecX& x, VecX& g) override;  // energy + time + regulariser

  int constraint_count() const override { return static_cast<int>(rows_.size()); }
  const std::vector<int>& jacobian_row_start() const override { return row_start_; }
  const std::vector<int>& jacobian_columns() const override { return columns_; }
  bool constraints(const VecX& x, VecX& c, double* jacobian) override;
  double constraint_tolerance() const override { return tolerance_; }
  void set_constraint_tolerance(double tolerance) { tolerance_ = tolerance; }

  const std::vector<Row>& rows() const { return rows_; }
  // For every term of the model, the largest c_k among its rows (-inf when it has none).
  std::vector<double> worst_by_term(const VecX& c) const;
  // Enabled terms that offer no residuals and so are not part of this form.
  std::vector<std::string> absent_terms() const;

 private:
  void build_structure();
  void build_coefficient_jacobian();

  const ProblemModel& model_;
  int n_ = 0, order_ = 0, pieces_ = 0, kappa_ = 0;
  int deriv_ = 2;            // highest state derivative the constraint terms read
  bool attitude_ = false;    // some constraint term reads R / omega / omega_dot
  bool angular_jerk_ = false;  // some constraint term reads omega_ddot (the third order)
  std::vector<int> terms_;   // enabled terms with residuals
  std::vector<bool> term_attitude_;  // per model term: its rows have sigma columns
  std::vector<int> max_residuals_;   // per model term: largest residual count at one sample
  // The samples, in row order: (piece, j).
  std::vector<std::pair<int, int>> samples_;
  std::vector<Row> rows_;
  std::vector<int> row_start_, columns_;
  double tolerance_;  // settings.constraint_tolerance unless set_constraint_tolerance

  // Scratch, sized once.
  Minco minco_;
  PieceSampler sampler_;
  AttitudeCache cache_;  // the attitude map's forward pass at the current sample
  Minco::RowMat points_, gc_, gq_;
  Minco::RowMat dc_dq_, dc_dT_;  // Minco::coefficient_jacobian
  VecX T_, gT_;
  Minco::RowMat dcdx_;     // (2 s M * 6) x n, row (2 s i + k) * 6 + col
  Minco::RowMat hull_jac_; // 3 x n: dq_j/dxi_j in joint j's xi columns
  Minco::RowMat Z_;        // rows 6k .. 6k+5: dz^(k)(t_ij) / dx for one sample
  Eigen::Matrix<double, 1, Eigen::Dynamic> row_;  // one dense Jacobian row
  VecX dT_dtau_;
  std::vector<double> regulariser_;  // per joint, of the last evaluate()
  std::vector<double> t_start_;
  std::vector<double> r_buf_;
  std::vector<StateGradient> g_buf_;
};

}  // namespace omnitraj
