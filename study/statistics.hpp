// Statistics for comparing solvers and variants across a study: confidence intervals for
// success rates, quartiles, the paired Wilcoxon signed-rank test with Holm's correction, and
// Dolan-More performance profiles. Pure functions on the standard library only.
#pragma once

#include <cstddef>
#include <vector>

namespace omnitraj::study {

struct Interval {
  double lo = 0, hi = 0;
};
// 95 % (default z) Wilson score interval of a binomial proportion; n == 0 gives {0, 1}.
// Throws std::invalid_argument unless 0 <= successes <= n.
Interval wilson_interval(int successes, int n, double z = 1.959963984540054);

struct Quartiles {
  double q1, median, q3;  // NaN for all three when empty
};
// Linear interpolation between order statistics (numpy's default, "type 7"). NaN values are ignored.
Quartiles quartiles(std::vector<double> values);

struct WilcoxonResult {
  int pairs = 0;                         // pairs given (both values finite)
  int n = 0;                             // nonzero differences used
  int wins_a = 0, wins_b = 0, ties = 0;  // a < b counts as a win for a (lower is better)
  double w_plus = 0, w_minus = 0;        // rank sums of positive / negative differences d = a - b
  double p_value = 1;                    // two-sided; 1 when n == 0
  bool exact = false;                    // exact null distribution used
  double effect_size = 0;  // rank-biserial (w_minus - w_plus) / (n(n+1)/2): > 0 when a tends lower
};
// Wilcoxon signed-rank test on paired samples a[i], b[i] (pairs with a non-finite value are
// skipped). Zero differences are dropped; tied |d| get average ranks. Exact p-value when n <= 30
// and no |d| are tied, else the normal approximation with tie-corrected variance and a 0.5
// continuity correction. p is capped at 1. Throws std::invalid_argument when sizes differ.
WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& a, const std::vector<double>& b);

// Holm's step-down adjustment of p-values (same order as given; monotone; capped at 1).
// Throws std::invalid_argument for a NaN p-value.
std::vector<double> holm_adjust(const std::vector<double>& p);

// Dolan-More performance profile. cost[p][s]: the measure of variant s on problem p; lower is
// better; NaN or +inf = failed. ratio[p][s] = cost[p][s] / min_s cost[p][s] (+inf for a failure,
// or for every variant when all failed on p). Throws std::invalid_argument for a value <= 0
// (the caller shifts a measure that can be <= 0) or for rows of different lengths.
struct Profile {
  std::vector<std::vector<double>> ratio;  // [problem][variant]
  std::vector<double> taus;                // sorted distinct finite ratios, starting with 1
  std::vector<std::vector<double>> rho;    // rho[variant][k]: share of problems with ratio <= taus[k]
  // Share of problems with a finite ratio <= tau for variant s (failures never count, even at
  // tau = +inf). Throws std::out_of_range for a bad s.
  double at(std::size_t s, double tau) const;
};
Profile performance_profile(const std::vector<std::vector<double>>& cost);

// Share of runs that succeeded within each budget: success[i] && time[i] <= budget (time NaN =
// never). 0 for every budget when there are no runs. Throws std::invalid_argument when the sizes
// of time and success differ.
std::vector<double> success_within(const std::vector<double>& time, const std::vector<bool>& success,
                                   const std::vector<double>& budgets);

}  // namespace omnitraj::study
