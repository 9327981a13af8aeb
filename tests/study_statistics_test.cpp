// Tests of study/statistics: every expected value is worked out by hand in the comment beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "study/statistics.hpp"

namespace st = omnitraj::study;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Independent reference for the exact test: with untied ranks 1..n, enumerate all 2^n sign
// assignments and count those whose W+ is at least as far from n(n+1)/4 as the observed one.
double brute_force_p(int n, double w_plus) {
  const double mean = n * (n + 1) / 4.0;
  std::uint64_t extreme = 0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
    double w = 0;
    for (int r = 1; r <= n; ++r)
      if (mask & (std::uint64_t{1} << (r - 1))) w += r;
    if (std::fabs(w - mean) >= std::fabs(w_plus - mean)) ++extreme;
  }
  return static_cast<double>(extreme) / std::ldexp(1.0, n);
}

std::vector<double> plus(const std::vector<double>& b, const std::vector<double>& d) {
  std::vector<double> a(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) a[i] = b[i] + d[i];
  return a;
}

}  // namespace

// ---- Wilson -------------------------------------------------------------------------------

TEST(Wilson, EightOfTen) {
  // z^2 = 3.841459, z^2/n = 0.3841459, denom = 1.3841459.
  // centre = (0.8 + 0.1920730) / 1.3841459 = 0.716738
  // half = z sqrt(0.16/10 + 3.841459/400) / denom = 1.959964 * 0.160011 / 1.3841459 = 0.226577
  const st::Interval ci = st::wilson_interval(8, 10);
  EXPECT_NEAR(ci.lo, 0.490161, 1e-5);
  EXPECT_NEAR(ci.hi, 0.943315, 1e-5);
}

TEST(Wilson, NoneAndAll) {
  // 0 of 10: centre = half = (z^2/20) / denom, so lo = 0 and hi = (z^2/10) / (1 + z^2/10)
  // = 0.3841459 / 1.3841459 = 0.277533. 10 of 10 mirrors it: [1 - 0.277533, 1].
  const double edge = 0.3841459 / 1.3841459;
  const st::Interval none = st::wilson_interval(0, 10);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, edge, 1e-6);
  const st::Interval all = st::wilson_interval(10, 10);
  EXPECT_NEAR(all.lo, 1 - edge, 1e-6);
  EXPECT_EQ(all.hi, 1.0);
}

TEST(Wilson, EmptyAndBadInput) {
  const st::Interval ci = st::wilson_interval(0, 0);
  EXPECT_EQ(ci.lo, 0.0);
  EXPECT_EQ(ci.hi, 1.0);
  EXPECT_THROW(st::wilson_interval(11, 10), std::invalid_argument);
  EXPECT_THROW(st::wilson_interval(-1, 10), std::invalid_argument);
}

TEST(Wilson, WiderForHigherConfidence) {
  // z = 1 (about 68 %): 5 of 10 gives centre 0.5, half = sqrt(0.025 + 0.0025) / 1.1 = 0.150756.
  const st::Interval narrow = st::wilson_interval(5, 10, 1.0);
  EXPECT_NEAR(narrow.lo, 0.5 - 0.150756, 1e-6);
  EXPECT_NEAR(narrow.hi, 0.5 + 0.150756, 1e-6);
  const st::Interval wide = st::wilson_interval(5, 10);
  EXPECT_LT(wide.lo, narrow.lo);
  EXPECT_GT(wide.hi, narrow.hi);
}

// ---- Quartiles ----------------------------------------------------------------------------

TEST(Quartiles, EvenSize) {
  // n = 4: h = 3q -> 0.75, 1.5, 2.25 -> 1 + 0.75, 2 + 0.5, 3 + 0.25.
  const st::Quartiles q = st::quartiles({4, 1, 3, 2});
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 3.25);
}

TEST(Quartiles, OddSize) {
  // Sorted 1 2 3 4 5 7 9, h = 6q -> 1.5, 3, 4.5: 2 + 0.5(3 - 2) = 2.5; 4; 5 + 0.5(7 - 5) = 6.
  const st::Quartiles q = st::quartiles({7, 1, 5, 2, 9, 4, 3});
  EXPECT_DOUBLE_EQ(q.q1, 2.5);
  EXPECT_DOUBLE_EQ(q.median, 4.0);
  EXPECT_DOUBLE_EQ(q.q3, 6.0);
}

TEST(Quartiles, NaNIgnored) {
  // The same as {1, 2, 3, 4}.
  const st::Quartiles q = st::quartiles({kNaN, 4, 1, kNaN, 3, 2});
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 3.25);
}

TEST(Quartiles, SingleEmptyAndAllNaN) {
  const st::Quartiles one = st::quartiles({5});
  EXPECT_EQ(one.q1, 5.0);
  EXPECT_EQ(one.median, 5.0);
  EXPECT_EQ(one.q3, 5.0);
  for (const auto& v : {std::vector<double>{}, std::vector<double>{kNaN, kNaN}}) {
    const st::Quartiles q = st::quartiles(v);
    EXPECT_TRUE(std::isnan(q.q1));
    EXPECT_TRUE(std::isnan(q.median));
    EXPECT_TRUE(std::isnan(q.q3));
  }
}

TEST(Quartiles, InfiniteValueOnlyWhereItLies) {
  // Sorted 1 2 3 4 inf, h = 1, 2, 3 lands on order statistics: 2, 3, 4 (no inf - inf).
  const st::Quartiles q = st::quartiles({kInf, 1, 2, 3, 4});
  EXPECT_EQ(q.q1, 2.0);
  EXPECT_EQ(q.median, 3.0);
  EXPECT_EQ(q.q3, 4.0);
}

// ---- Wilcoxon -----------------------------------------------------------------------------

TEST(Wilcoxon, ExactFiveByHand) {
  // d = {1, 2, -3, 4, 5}: ranks 1..5, W+ = 1 + 2 + 4 + 5 = 12, W- = 3.
  // Subsets of {1..5} with sum <= 3: {}, {1}, {2}, {3}, {1,2} = 5 of 32, so p = 2 * 5/32 = 0.3125.
  // Effect = (3 - 12) / 15 = -0.6 (b tends lower). wins_a counts d < 0: 1; wins_b: 4.
  const std::vector<double> b = {10, 10, 10, 10, 10};
  const st::WilcoxonResult r = st::wilcoxon_signed_rank(plus(b, {1, 2, -3, 4, 5}), b);
  EXPECT_EQ(r.pairs, 5);
  EXPECT_EQ(r.n, 5);
  EXPECT_EQ(r.wins_a, 1);
  EXPECT_EQ(r.wins_b, 4);
  EXPECT_EQ(r.ties, 0);
  EXPECT_DOUBLE_EQ(r.w_plus, 12);
  EXPECT_DOUBLE_EQ(r.w_minus, 3);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_value, 0.3125);
  EXPECT_DOUBLE_EQ(r.p_value, brute_force_p(5, 12));
  EXPECT_DOUBLE_EQ(r.effect_size, -0.6);
}

TEST(Wilcoxon, ExactSixAllA) {
  // a lower on all 6: W- = 21, W+ = 0; only the empty subset has sum 0, so p = 2/64 = 0.03125;
  // effect = 21/21 = 1.
  const std::vector<double> b = {1, 2, 3, 4, 5, 6};
  const st::WilcoxonResult r = st::wilcoxon_signed_rank(plus(b, {-0.1, -0.2, -0.3, -0.4, -0.5, -0.6}), b);
  EXPECT_EQ(r.wins_a, 6);
  EXPECT_EQ(r.wins_b, 0);
  EXPECT_DOUBLE_EQ(r.w_minus, 21);
  EXPECT_DOUBLE_EQ(r.w_plus, 0);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_value, 0.03125);
  EXPECT_DOUBLE_EQ(r.effect_size, 1.0);
}

TEST(Wilcoxon, ExactMatchesBruteForce) {
  // Random untied magnitudes with random signs, n = 1..12: the DP must agree with enumeration.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> mag(0.5, 1.5);
  for (int n = 1; n <= 12; ++n)
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<double> a(n), b(n, 0.0);
      for (int i = 0; i < n; ++i) a[i] = (i + mag(rng)) * (rng() % 2 ? 1 : -1);  // |a| untied
      const st::WilcoxonResult r = st::wilcoxon_signed_rank(a, b);
      ASSERT_TRUE(r.exact);
      EXPECT_DOUBLE_EQ(r.w_plus + r.w_minus, n * (n + 1) / 2.0);
      EXPECT_DOUBLE_EQ(r.p_value, brute_force_p(n, r.w_plus)) << "n = " << n;
    }
}

TEST(Wilcoxon, ZerosDroppedAndNonFiniteSkipped) {
  // d = {0, -1, 0, -2, 3, -4} plus two pairs with a non-finite value (skipped).
  // Nonzero |d| 1 2 3 4 -> ranks 1..4: W+ = 3, W- = 1 + 2 + 4 = 7; n = 4, ties = 2.
  // Sums <= 3 in {1..4}: {}, {1}, {2}, {3}, {1,2} = 5 of 16, p = 10/16 = 0.625.
  // Effect = (7 - 3) / 10 = 0.4.
  const std::vector<double> a = {5, 3, 7, 2, 9, 4, kNaN, 1};
  const std::vector<double> b = {5, 4, 7, 4, 6, 8, 1, -kInf};
  const st::WilcoxonResult r = st::wilcoxon_signed_rank(a, b);
  EXPECT_EQ(r.pairs, 6);
  EXPECT_EQ(r.n, 4);
  EXPECT_EQ(r.ties, 2);
  EXPECT_EQ(r.wins_a, 3);
  EXPECT_EQ(r.wins_b, 1);
  EXPECT_DOUBLE_EQ(r.w_plus, 3);
  EXPECT_DOUBLE_EQ(r.w_minus, 7);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_value, 0.625);
  EXPECT_DOUBLE_EQ(r.effect_size, 0.4);
}

TEST(Wilcoxon, TiedUsesNormalApproximation) {
  // d = {1, -1, 2, 3, 3, -3, 4}: |d| 1 1 | 2 | 3 3 3 | 4 -> ranks 1.5 1.5 | 3 | 5 5 5 | 7.
  // W+ = 1.5 + 3 + 5 + 5 + 7 = 21.5, W- = 1.5 + 5 = 6.5 (sum 28 = 7*8/2).
  // mean = 14; var = 7*8*15/24 - ((8-2) + (27-3))/48 = 35 - 0.625 = 34.375, sd = 5.863020.
  // z = (|21.5 - 14| - 0.5) / 5.863020 = 7 / 5.863020 = 1.193924.
  // p = 2 (1 - Phi(1.1939)); Phi(1.19) = 0.88298, Phi(1.20) = 0.88493, interpolated 0.88374,
  // so p ~ 0.2325. Effect = (6.5 - 21.5) / 28 = -15/28.
  const std::vector<double> b(7, 10.0);
  const st::WilcoxonResult r = st::wilcoxon_signed_rank(plus(b, {1, -1, 2, 3, 3, -3, 4}), b);
  EXPECT_EQ(r.n, 7);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 21.5);
  EXPECT_DOUBLE_EQ(r.w_minus, 6.5);
  EXPECT_NEAR(r.p_value, 0.2325, 5e-4);
  EXPECT_NEAR(r.p_value, std::erfc(7 / std::sqrt(34.375) / std::sqrt(2.0)), 1e-12);
  EXPECT_DOUBLE_EQ(r.effect_size, -15.0 / 28.0);
}

TEST(Wilcoxon, ContinuityCorrectionNeverNegative) {
  // d = {1, 1, -1, -1}: all tied, W+ = W- = 5 = mean -> z clamps at 0, p = 1.
  const std::vector<double> b(4, 0.0);
  const st::WilcoxonResult r = st::wilcoxon_signed_rank({1, 1, -1, -1}, b);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_value, 1.0);
  EXPECT_DOUBLE_EQ(r.effect_size, 0.0);
}

TEST(Wilcoxon, ExactAtThirtyNormalAtThirtyOne) {
  // n = 30 all positive, untied: only the empty subset has W- = 0, p = 2 / 2^30 = 2^-29.
  std::vector<double> a, b;
  for (int k = 1; k <= 30; ++k) a.push_back(k), b.push_back(0);
  st::WilcoxonResult r = st::wilcoxon_signed_rank(a, b);
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.p_value, std::ldexp(1.0, -29));
  // n = 31: W+ = 496, mean 248, var = 31*32*63/24 = 2604; z = 247.5 / sqrt(2604) = 4.85.
  a.push_back(31), b.push_back(0);
  r = st::wilcoxon_signed_rank(a, b);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.p_value, std::erfc(247.5 / std::sqrt(2604.0) / std::sqrt(2.0)), 1e-15);
  EXPECT_LT(r.p_value, 2e-6);
  EXPECT_GT(r.p_value, 1e-6);
}

TEST(Wilcoxon, EmptyAllZeroAndMismatch) {
  const st::WilcoxonResult empty = st::wilcoxon_signed_rank({}, {});
  EXPECT_EQ(empty.pairs, 0);
  EXPECT_EQ(empty.n, 0);
  EXPECT_DOUBLE_EQ(empty.p_value, 1.0);
  const st::WilcoxonResult zero = st::wilcoxon_signed_rank({1, 2, 3}, {1, 2, 3});
  EXPECT_EQ(zero.pairs, 3);
  EXPECT_EQ(zero.ties, 3);
  EXPECT_EQ(zero.n, 0);
  EXPECT_DOUBLE_EQ(zero.p_value, 1.0);
  EXPECT_DOUBLE_EQ(zero.effect_size, 0.0);
  EXPECT_THROW(st::wilcoxon_signed_rank({1, 2}, {1}), std::invalid_argument);
}

// ---- Holm ---------------------------------------------------------------------------------

TEST(Holm, HandExample) {
  // Sorted 0.005 0.01 0.03 0.04, times 4 3 2 1: 0.02 0.03 0.06 0.04 -> running max 0.02 0.03 0.06 0.06.
  const std::vector<double> adj = st::holm_adjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_NEAR(adj[0], 0.03, 1e-15);
  EXPECT_NEAR(adj[1], 0.06, 1e-15);
  EXPECT_NEAR(adj[2], 0.06, 1e-15);
  EXPECT_NEAR(adj[3], 0.02, 1e-15);
}

TEST(Holm, MonotoneAndCapped) {
  // {0.2, 0.5, 0.01}: 0.01*3 = 0.03, 0.2*2 = 0.4, 0.5*1 = 0.5. {0.4, 0.6}: 0.8, then max(0.8, 0.6).
  EXPECT_EQ(st::holm_adjust({0.2, 0.5, 0.01}), (std::vector<double>{0.4, 0.5, 0.03}));
  EXPECT_EQ(st::holm_adjust({0.4, 0.6}), (std::vector<double>{0.8, 0.8}));
  // 0.5*3 and 0.6*2 exceed 1: capped.
  EXPECT_EQ(st::holm_adjust({0.5, 0.6, 0.9}), (std::vector<double>{1, 1, 1}));

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 0.3);
  std::vector<double> p(20);
  for (double& v : p) v = u(rng);
  const std::vector<double> adj = st::holm_adjust(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(adj[i], p[i]);
    EXPECT_LE(adj[i], 1.0);
    for (std::size_t j = 0; j < p.size(); ++j)
      if (p[i] < p[j]) {
        EXPECT_LE(adj[i], adj[j]);
      }
  }
}

TEST(Holm, EmptyAndNaN) {
  EXPECT_TRUE(st::holm_adjust({}).empty());
  EXPECT_THROW(st::holm_adjust({0.1, kNaN}), std::invalid_argument);
}

// ---- Performance profile ------------------------------------------------------------------

TEST(Profile, ThreeByTwoWithFailure) {
  // p0 {2, 4} -> {1, 2};  p1 {6, 4} -> {1.5, 1};  p2 {5, NaN} -> {1, inf}.
  // taus = {1, 1.5, 2}.
  // Variant 0 ratios 1 1.5 1: <=1 2/3, <=1.5 3/3, <=2 3/3.
  // Variant 1 ratios 2 1 inf: <=1 1/3, <=1.5 1/3, <=2 2/3.
  const st::Profile prof = st::performance_profile({{2, 4}, {6, 4}, {5, kNaN}});
  ASSERT_EQ(prof.ratio.size(), 3u);
  EXPECT_EQ(prof.ratio[0], (std::vector<double>{1, 2}));
  EXPECT_EQ(prof.ratio[1], (std::vector<double>{1.5, 1}));
  EXPECT_EQ(prof.ratio[2][0], 1.0);
  EXPECT_EQ(prof.ratio[2][1], kInf);
  EXPECT_EQ(prof.taus, (std::vector<double>{1, 1.5, 2}));
  ASSERT_EQ(prof.rho.size(), 2u);
  EXPECT_EQ(prof.rho[0], (std::vector<double>{2.0 / 3, 1, 1}));
  EXPECT_EQ(prof.rho[1], (std::vector<double>{1.0 / 3, 1.0 / 3, 2.0 / 3}));
  EXPECT_DOUBLE_EQ(prof.at(0, 1.2), 2.0 / 3);  // between steps: the lower step
  EXPECT_DOUBLE_EQ(prof.at(1, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(prof.at(1, 100), 2.0 / 3);
  EXPECT_DOUBLE_EQ(prof.at(1, kInf), 2.0 / 3);  // the failure never counts
  EXPECT_THROW(prof.at(2, 1), std::out_of_range);
}

TEST(Profile, AllFailOnOneProblem) {
  // p0 {NaN, inf}: both fail -> {inf, inf}; p1 {1, 2} -> {1, 2}. taus {1, 2}.
  // Variant 0: 1/2 at both taus. Variant 1: 0 at tau 1, 1/2 at tau 2.
  const st::Profile prof = st::performance_profile({{kNaN, kInf}, {1, 2}});
  EXPECT_EQ(prof.ratio[0][0], kInf);
  EXPECT_EQ(prof.ratio[0][1], kInf);
  EXPECT_EQ(prof.taus, (std::vector<double>{1, 2}));
  EXPECT_EQ(prof.rho[0], (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(prof.rho[1], (std::vector<double>{0.0, 0.5}));
}

TEST(Profile, BadInputAndEmpty) {
  EXPECT_THROW(st::performance_profile({{1, 0}}), std::invalid_argument);
  EXPECT_THROW(st::performance_profile({{-2, 1}}), std::invalid_argument);
  EXPECT_THROW(st::performance_profile({{-kInf, 1}}), std::invalid_argument);
  EXPECT_THROW(st::performance_profile({{1, 2}, {1}}), std::invalid_argument);
  const st::Profile empty = st::performance_profile({});
  EXPECT_TRUE(empty.ratio.empty());
  EXPECT_TRUE(empty.rho.empty());
  EXPECT_EQ(empty.taus, (std::vector<double>{1}));
  EXPECT_EQ(empty.at(0, 2), 0.0);
}

// ---- success_within -----------------------------------------------------------------------

TEST(SuccessWithin, NaNTimesNeverCount) {
  // Runs (time, success): (1, y) (2, y) (NaN, y) (5, y) (3, n).
  // Budget 0.5: none; 2: runs 0, 1 -> 2/5; 4: still 2/5 (run 4 failed); 10: runs 0, 1, 3 -> 3/5.
  // Run 2 never counts, even at an infinite budget.
  const std::vector<double> share = st::success_within({1, 2, kNaN, 5, 3}, {true, true, true, true, false},
                                                       {0.5, 2, 4, 10, kInf});
  EXPECT_EQ(share, (std::vector<double>{0, 0.4, 0.4, 0.6, 0.6}));
}

TEST(SuccessWithin, EmptyAndMismatch) {
  EXPECT_EQ(st::success_within({}, {}, {1, 2}), (std::vector<double>{0, 0}));
  EXPECT_TRUE(st::success_within({1}, {true}, {}).empty());
  EXPECT_THROW(st::success_within({1, 2}, {true}, {1}), std::invalid_argument);
}
