// PieceSampler: the tabulated block sampling equals direct evaluation, and its adjoint (into
// the coefficients and, through the sample times, the duration) matches central differences.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "problem/piece_sampler.hpp"

namespace omnitraj {
namespace {

using Row6 = PieceSampler::Row6;

struct Case {
  int order, kappa, highest;
};

class PieceSamplerTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const Case k = GetParam();
    std::mt19937 rng(3 + k.order * 7 + k.kappa);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    c.resize(static_cast<std::size_t>(12 * k.order));
    for (double& v : c) v = u(rng);
    W.resize(static_cast<std::size_t>((k.highest + 1) * (k.kappa + 1)));
    for (Row6& w : W) w = Row6::Random();
    // Some rows zero, as where one limit alone is active: the sampler skips those.
    for (std::size_t r = 0; r < W.size(); r += 4) W[r].setZero();
  }

  // L = sum over the samples j with j % 3 != 1 and k <= highest of W(k, j) . z^(k)(alpha_j T).
  double cost(const std::vector<double>& coeffs, double T) const {
    const Case k = GetParam();
    double L = 0.0;
    for (int j = 0; j <= k.kappa; ++j) {
      if (j % 3 == 1) continue;
      for (int d = 0; d <= k.highest; ++d)
        L += W[d * (k.kappa + 1) + j].dot(
            piece_derivative(coeffs.data(), k.order, (static_cast<double>(j) / k.kappa) * T, d));
    }
    return L;
  }

  std::vector<double> c;
  std::vector<Row6> W;
  const double T = 0.83;
};

TEST_P(PieceSamplerTest, SamplesEqualDirectEvaluation) {
  const Case k = GetParam();
  PieceSampler sampler(k.order, k.kappa, k.highest);
  ASSERT_EQ(sampler.samples(), k.kappa + 1);
  sampler.sample(c.data(), T);
  for (int d = 0; d <= k.highest; ++d)
    for (int j = 0; j <= k.kappa; ++j) {
      const Row6 want = piece_derivative(c.data(), k.order, sampler.alpha(j) * T, d);
      const Row6 got = sampler.z(d).row(j);
      EXPECT_LE((got - want).norm(), 1e-12 * (1.0 + want.norm())) << "k " << d << " j " << j;
      // basis(d, j, n) is dz^(d)/dc_n: z^(d) is their sum over the coefficient rows.
      Row6 sum = Row6::Zero();
      for (int n = 0; n < 2 * k.order; ++n)
        sum += sampler.basis(d, j, n) * Eigen::Map<const Row6>(c.data() + 6 * n);
      EXPECT_LE((sum - want).norm(), 1e-12 * (1.0 + want.norm()));
    }
}

TEST_P(PieceSamplerTest, AllDerivativesAtOnceEqualEachAlone) {
  // Trajectory evaluates z .. z''' in one pass; it must round exactly like one at a time.
  const Case k = GetParam();
  Row6 all[4];
  for (double t : {0.0, 0.37 * T, T, 2.5 * T}) {
    piece_derivatives(c.data(), k.order, t, 3, all);
    for (int d = 0; d <= 3; ++d) {
      const Row6 one = piece_derivative(c.data(), k.order, t, d);
      for (int col = 0; col < 6; ++col)
        EXPECT_EQ(all[d][col], one[col]) << "t " << t << " k " << d << " column " << col;
    }
  }
}

TEST_P(PieceSamplerTest, AdjointMatchesCentralDifferences) {
  const Case k = GetParam();
  PieceSampler sampler(k.order, k.kappa, k.highest);
  std::vector<double> gc(c.size(), 0.0);
  double dT = 0.0;
  for (int round = 0; round < 2; ++round) {  // the second piece must not see the first's rows
    std::fill(gc.begin(), gc.end(), 0.0);
    sampler.sample(c.data(), T);
    for (int j = 0; j <= k.kappa; ++j) {
      if (j % 3 == 1) continue;
      Row6 gz[PieceSampler::kMaxDerivative + 1];
      for (int d = 0; d <= k.highest; ++d) gz[d] = W[d * (k.kappa + 1) + j];
      sampler.set_adjoint(j, gz);
    }
    dT = sampler.add_adjoint(gc.data());
  }
  const double h = 1e-6;
  for (std::size_t e = 0; e < c.size(); ++e) {
    std::vector<double> cp = c, cm = c;
    cp[e] += h;
    cm[e] -= h;
    const double fd = (cost(cp, T) - cost(cm, T)) / (2 * h);
    EXPECT_NEAR(gc[e], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "c[" << e << "]";
  }
  const double fd = (cost(c, T + h) - cost(c, T - h)) / (2 * h);
  EXPECT_NEAR(dT, fd, 1e-6 * std::max(1.0, std::abs(fd)));
}

INSTANTIATE_TEST_SUITE_P(Orders, PieceSamplerTest,
                         // Every order the sampler has a fixed-size kernel for (2 .. 8), and
                         // s = 2 up to the fourth derivative (a cubic: 0, no coefficient reaches it).
                         ::testing::Values(Case{2, 4, 2}, Case{2, 4, 4}, Case{3, 8, 3},
                                           Case{4, 16, 3}, Case{4, 16, 4}, Case{5, 1, 4},
                                           Case{6, 5, 2}, Case{7, 3, 3}, Case{8, 2, 4}),
                         [](const auto& info) {
                           return "s" + std::to_string(info.param.order) + "_kappa" +
                                  std::to_string(info.param.kappa) + "_k" +
                                  std::to_string(info.param.highest);
                         });

TEST(PieceSampler, RefusesBadConfiguration) {
  EXPECT_THROW(PieceSampler(1, 16, 3), std::invalid_argument);
  EXPECT_THROW(PieceSampler(4, 0, 3), std::invalid_argument);
  EXPECT_THROW(PieceSampler(4, 16, PieceSampler::kMaxDerivative + 1), std::invalid_argument);
}

}  // namespace
}  // namespace omnitraj
