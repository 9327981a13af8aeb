// MINCO: boundary conditions, interpolation, continuity up to 2s-2, and the gradients of a
// cost through c(q, T) against central differences, for s = 2, 3, 4.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "math/minco.hpp"

namespace omnitraj {
namespace {

using RowMat = Minco::RowMat;

struct Case {
  int s;
  int M;
};

class MincoTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const auto [s, M] = GetParam();
    std::mt19937 rng(7 + 13 * s + M);
    std::uniform_real_distribution<double> u(-1.0, 1.0), ut(0.4, 2.5);
    head = RowMat(s, 6);
    tail = RowMat(s, 6);
    for (int i = 0; i < head.size(); ++i) head.data()[i] = u(rng);
    for (int i = 0; i < tail.size(); ++i) tail.data()[i] = u(rng);
    points = RowMat(M - 1, 6);
    for (int i = 0; i < points.size(); ++i) points.data()[i] = 3.0 * u(rng);
    T = VecX(M);
    for (int i = 0; i < M; ++i) T[i] = ut(rng);
    W = RowMat(2 * s * M, 6);
    for (int i = 0; i < W.size(); ++i) W.data()[i] = u(rng);
    minco.configure(s, M, 6);
    minco.set_boundary(head, tail);
  }

  // L(c, T) = J + <W, c> + sum_i i * T_i, a cost with explicit dependence on c and T.
  double cost(const RowMat& q, const VecX& durations) {
    minco.generate(q, durations);
    double tsum = 0.0;
    for (int i = 0; i < durations.size(); ++i) tsum += (i + 1) * durations[i];
    return minco.energy() + (W.array() * minco.coefficients().array()).sum() + tsum;
  }

  Minco minco;
  RowMat head, tail, points, W;
  VecX T;
};

TEST_P(MincoTest, MeetsBoundaryConditionsAndPoints) {
  const auto [s, M] = GetParam();
  minco.generate(points, T);
  for (int d = 0; d < s; ++d) {
    EXPECT_LT((minco.evaluate(0, 0.0, d) - head.row(d)).norm(), 1e-9) << "start d=" << d;
    EXPECT_LT((minco.evaluate(M - 1, T[M - 1], d) - tail.row(d)).norm(), 1e-8) << "end d=" << d;
  }
  for (int i = 0; i + 1 < M; ++i)
    EXPECT_LT((minco.evaluate(i, T[i], 0) - points.row(i)).norm(), 1e-9) << "point " << i;
}

TEST_P(MincoTest, ContinuousUpToDerivative2sMinus2) {
  const auto [s, M] = GetParam();
  minco.generate(points, T);
  for (int i = 0; i + 1 < M; ++i)
    for (int d = 0; d <= 2 * s - 2; ++d) {
      const auto left = minco.evaluate(i, T[i], d);
      const auto right = minco.evaluate(i + 1, 0.0, d);
      EXPECT_LT((left - right).norm(), 1e-8 * (1.0 + left.norm())) << "joint " << i << " d=" << d;
    }
}

TEST_P(MincoTest, EnergyMatchesQuadrature) {
  const auto [s, M] = GetParam();
  minco.generate(points, T);
  double J = 0.0;
  const int n = 4000;  // composite Simpson per piece
  for (int i = 0; i < M; ++i) {
    const double h = T[i] / n;
    for (int k = 0; k <= n; ++k) {
      const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      J += w * h / 3.0 * minco.evaluate(i, k * h, s).squaredNorm();
    }
  }
  EXPECT_NEAR(minco.energy(), J, 1e-8 * std::max(1.0, J));
}

TEST_P(MincoTest, GradientsMatchCentralDifferences) {
  const auto [s, M] = GetParam();
  cost(points, T);
  RowMat gc = W;
  VecX gT(M);
  for (int i = 0; i < M; ++i) gT[i] = i + 1;
  minco.add_energy_gradient(gc, gT);
  RowMat gq;
  minco.propagate(gc, gT, gq);

  const double h = 1e-6;
  for (int i = 0; i + 1 < M; ++i)
    for (int k = 0; k < 6; ++k) {
      RowMat qp = points, qm = points;
      qp(i, k) += h;
      qm(i, k) -= h;
      const double fd = (cost(qp, T) - cost(qm, T)) / (2 * h);
      EXPECT_NEAR(gq(i, k), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "q(" << i << "," << k << ")";
    }
  for (int i = 0; i < M; ++i) {
    VecX tp = T, tm = T;
    tp[i] += h;
    tm[i] -= h;
    const double fd = (cost(points, tp) - cost(points, tm)) / (2 * h);
    EXPECT_NEAR(gT[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "T(" << i << ")";
  }
}

// coefficient_jacobian() against central differences of generate() in every q and T entry,
// and against the adjoint (propagate) of a linear cost <W, c>.
TEST_P(MincoTest, CoefficientJacobianMatchesDifferencesAndAdjoint) {
  const auto [s, M] = GetParam();
  minco.generate(points, T);
  RowMat dc_dq, dc_dT;
  minco.coefficient_jacobian(dc_dq, dc_dT);
  const int n = 2 * s * M;
  ASSERT_EQ(dc_dq.rows(), n);
  ASSERT_EQ(dc_dq.cols(), M - 1);
  ASSERT_EQ(dc_dT.rows(), n);
  ASSERT_EQ(dc_dT.cols(), 6 * M);
  const double h = 1e-6;
  auto coefficients = [&](const RowMat& q, const VecX& d) {
    minco.generate(q, d);
    return RowMat(minco.coefficients());
  };
  for (int j = 0; j + 1 < M; ++j)
    for (int k = 0; k < 6; ++k) {
      RowMat qp = points, qm = points;
      qp(j, k) += h;
      qm(j, k) -= h;
      const RowMat fd = (coefficients(qp, T) - coefficients(qm, T)) / (2 * h);
      for (int r = 0; r < n; ++r)
        for (int col = 0; col < 6; ++col) {
          const double want = col == k ? dc_dq(r, j) : 0.0;
          EXPECT_NEAR(fd(r, col), want, 1e-6 * std::max(1.0, std::abs(want)))
              << "dc(" << r << "," << col << ")/dq(" << j << "," << k << ")";
        }
    }
  for (int i = 0; i < M; ++i) {
    VecX tp = T, tm = T;
    tp[i] += h;
    tm[i] -= h;
    const RowMat fd = (coefficients(points, tp) - coefficients(points, tm)) / (2 * h);
    for (int r = 0; r < n; ++r)
      for (int col = 0; col < 6; ++col)
        EXPECT_NEAR(fd(r, col), dc_dT(r, 6 * i + col), 1e-5 * std::max(1.0, std::abs(fd(r, col))))
            << "dc(" << r << "," << col << ")/dT(" << i << ")";
  }
  // The adjoint of <W, c>: dL/dq = dc_dq^T W per column, dL/dT_i = sum_k dc_dT(:, 6i+k) . W(:, k).
  minco.generate(points, T);
  VecX gT = VecX::Zero(M);
  RowMat gq;
  minco.propagate(W, gT, gq);
  for (int j = 0; j + 1 < M; ++j)
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(gq(j, k), dc_dq.col(j).dot(W.col(k)), 1e-9 * std::max(1.0, std::abs(gq(j, k))));
  for (int i = 0; i < M; ++i) {
    double want = 0.0;
    for (int k = 0; k < 6; ++k) want += dc_dT.col(6 * i + k).dot(W.col(k));
    EXPECT_NEAR(gT[i], want, 1e-9 * std::max(1.0, std::abs(want))) << "T(" << i << ")";
  }
}

TEST_P(MincoTest, ExplicitEnergyGradientMatchesDifferencesInCoefficients) {
  // dJ/dc at fixed T: J is a quadratic form in c, so perturb c directly through W = 0.
  // Plain locals, not structured bindings: lambdas may not capture those before C++20 (clang).
  const int s = GetParam().s, M = GetParam().M;
  minco.generate(points, T);
  RowMat gc = RowMat::Zero(2 * s * M, 6);
  VecX gT = VecX::Zero(M);
  minco.add_energy_gradient(gc, gT);
  // J(c + h e) for a coefficient of the highest power of the last piece.
  const int r = 2 * s * M - 1;
  const RowMat c0 = minco.coefficients();
  // J(c) = sum_i integral of |c_i^(s)(t)|^2 over [0, T_i], written out in the monomials.
  auto energy_of = [&](const RowMat& c) {
    double J = 0.0;
    for (int i = 0; i < M; ++i)
      for (int a = s; a < 2 * s; ++a)
        for (int b = s; b < 2 * s; ++b) {
          double fa = 1, fb = 1;
          for (int k = 0; k < s; ++k) fa *= (a - k), fb *= (b - k);
          const int e = a + b - 2 * s + 1;
          J += fa * fb * std::pow(T[i], e) / e * c.row(2 * s * i + a).dot(c.row(2 * s * i + b));
        }
    return J;
  };
  EXPECT_NEAR(energy_of(c0), minco.energy(), 1e-9 * std::max(1.0, minco.energy()));
  const double h = 1e-2;  // J is quadratic in c: central differences are exact up to roundoff
  for (int k = 0; k < 6; ++k) {
    RowMat cp = c0, cm = c0;
    cp(r, k) += h;
    cm(r, k) -= h;
    const double fd = (energy_of(cp) - energy_of(cm)) / (2 * h);
    EXPECT_NEAR(gc(r, k), fd, 1e-5 * std::max(1.0, std::abs(fd)));
  }
}

TEST_P(MincoTest, ColumnCountsGiveTheSameColumns) {
  // Six columns take compile-time-width solves, other counts the generic loops: the first
  // three columns of a six-column problem must be those of the same three-column problem,
  // coefficients and the gradient through c(q, T) alike, to the last bit (same operations).
  const auto [s, M] = GetParam();
  minco.generate(points, T);
  RowMat gc = W, gq;
  VecX gT = VecX::Zero(M);
  minco.propagate(gc, gT, gq);
  Minco three;
  three.configure(s, M, 3);
  three.set_boundary(head.leftCols(3), tail.leftCols(3));
  three.generate(points.leftCols(3), T);
  RowMat gc3 = W.leftCols(3), gq3;
  VecX gT3 = VecX::Zero(M);
  three.propagate(gc3, gT3, gq3);
  EXPECT_EQ(three.coefficients(), minco.coefficients().leftCols(3));
  EXPECT_EQ(gq3, gq.leftCols(3));
}

TEST_P(MincoTest, PatternSweepsEqualTheWholeBand) {
  // The pattern leaves out only entries of the band that are 0 and stay 0, so it must give
  // the values of the whole band's sweeps: coefficients, the gradient through c(q, T) and the
  // coefficient Jacobian, with 6 columns and with 3. (== treats -0 and +0 as equal: a term
  // left out can flip the sign of an exact zero, nothing else.)
  const auto [s, M] = GetParam();
  for (int cols : {6, 3}) {
    RowMat c[2], gq[2], dq[2], dT[2];
    VecX gT[2];
    for (int k = 0; k < 2; ++k) {
      Minco m;
      m.configure(s, M, cols, k == 0 ? Minco::Sweep::pattern : Minco::Sweep::band);
      m.set_boundary(head.leftCols(cols), tail.leftCols(cols));
      m.generate(points.leftCols(cols), T);
      c[k] = m.coefficients();
      RowMat gc = W.leftCols(cols);
      gT[k] = VecX::LinSpaced(M, 1.0, 2.0);
      m.propagate(gc, gT[k], gq[k]);
      m.coefficient_jacobian(dq[k], dT[k]);
    }
    EXPECT_TRUE(c[0] == c[1]) << cols << " columns";
    EXPECT_TRUE(gq[0] == gq[1]) << cols << " columns";
    EXPECT_TRUE(gT[0] == gT[1]) << cols << " columns";
    EXPECT_TRUE(dq[0] == dq[1]) << cols << " columns";
    EXPECT_TRUE(dT[0] == dT[1]) << cols << " columns";
  }
}

TEST_P(MincoTest, StagesOverAnySplitEqualGenerateAndPropagate) {
  // The staged calls, with the columns and the pieces split as threads would take them, must
  // give generate's coefficients and propagate's gradients to the last bit: each column and
  // each piece's duration goes through the same operations in any split. Both sweeps.
  const auto [s, M] = GetParam();
  for (Minco::Sweep sweep : {Minco::Sweep::pattern, Minco::Sweep::band}) {
    Minco whole;
    whole.configure(s, M, 6, sweep);
    whole.set_boundary(head, tail);
    whole.generate(points, T);
    RowMat gq;
    VecX gT = VecX::LinSpaced(M, 1.0, 2.0);
    whole.propagate(W, gT, gq);
    const std::vector<std::vector<int>> splits = {{6}, {3, 3}, {1, 5}, {2, 2, 2}, {4, 1, 1}};
    for (const std::vector<int>& split : splits) {
      Minco staged;
      staged.configure(s, M, 6, sweep);
      staged.set_boundary(head, tail);
      staged.prepare(points, T);
      for (int first = 0, k = 0; k < static_cast<int>(split.size()); first += split[k++])
        staged.solve_columns(first, split[k]);
      EXPECT_TRUE(staged.coefficients() == whole.coefficients()) << split.size() << " parts";
      staged.begin_propagate(W);
      for (int first = 0, k = 0; k < static_cast<int>(split.size()); first += split[k++])
        staged.propagate_columns(first, split[k]);
      RowMat gq2;
      VecX gT2 = VecX::LinSpaced(M, 1.0, 2.0);
      staged.joint_gradient(gq2);
      const int half = M / 2;  // pieces [0, half) and [half, M), the second part first
      staged.propagate_durations(half, M, gT2);
      staged.propagate_durations(0, half, gT2);
      EXPECT_TRUE(gq2 == gq) << split.size() << " parts";
      EXPECT_TRUE(gT2 == gT) << split.size() << " parts";
    }
  }
}

TEST(Minco, StagesRefuseColumnsOrPiecesOutOfRange) {
  Minco m;
  m.configure(3, 4, 6);
  m.prepare(RowMat::Zero(3, 6), VecX::Ones(4));
  EXPECT_THROW(m.solve_columns(4, 3), std::invalid_argument);
  EXPECT_THROW(m.solve_columns(-1, 2), std::invalid_argument);
  EXPECT_THROW(m.solve_columns(0, 0), std::invalid_argument);
  m.solve_columns(0, 6);
  m.begin_propagate(RowMat::Zero(24, 6));
  EXPECT_THROW(m.propagate_columns(5, 2), std::invalid_argument);
  m.propagate_columns(0, 6);
  VecX gT = VecX::Zero(4), short_gT = VecX::Zero(3);
  EXPECT_THROW(m.propagate_durations(0, 5, gT), std::invalid_argument);
  EXPECT_THROW(m.propagate_durations(0, 4, short_gT), std::invalid_argument);
  m.propagate_durations(0, 4, gT);
}

INSTANTIATE_TEST_SUITE_P(Orders, MincoTest,
                         ::testing::Values(Case{2, 1}, Case{2, 4}, Case{3, 1}, Case{3, 3},
                                           Case{3, 7}, Case{4, 1}, Case{4, 2}, Case{4, 6}),
                         [](const auto& info) {
                           return "s" + std::to_string(info.param.s) + "_M" +
                                  std::to_string(info.param.M);
                         });

TEST(Minco, WideRangeOfDurationsStaysAccurate) {
  // Durations from 0.05 s to 20 s in one trajectory: the unpivoted banded LU must still
  // interpolate the points. (Evaluating a degree-7 piece at t = 20 s in monomials loses about
  // nine digits to cancellation, hence the micrometre tolerance.)
  Minco m;
  const int M = 6;
  m.configure(4, M, 6);
  RowMat head = RowMat::Zero(4, 6), tail = RowMat::Zero(4, 6);
  tail.row(0).setConstant(1.0);
  m.set_boundary(head, tail);
  RowMat q(M - 1, 6);
  for (int i = 0; i < M - 1; ++i) q.row(i).setConstant(0.2 * (i + 1));
  VecX T(M);
  T << 0.05, 20.0, 0.3, 5.0, 0.1, 1.0;
  m.generate(q, T);
  for (int i = 0; i + 1 < M; ++i)
    EXPECT_LT((m.evaluate(i, T[i], 0) - q.row(i)).norm(), 2e-6) << i;
  EXPECT_LT((m.evaluate(M - 1, T[M - 1], 0) - tail.row(0)).norm(), 2e-6);
}

}  // namespace
}  // namespace omnitraj
