#include "study/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace omnitraj::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Type-7 quantile of sorted, non-empty x.
double quantile_sorted(const std::vector<double>& x, double q) {
  const double h = static_cast<double>(x.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const double frac = h - static_cast<double>(lo);
  // Skip the interpolation on an exact order statistic so an infinite neighbour cannot give NaN.
  if (frac == 0 || lo + 1 >= x.size()) return x[lo];
  return x[lo] + frac * (x[lo + 1] - x[lo]);
}

// P(W+ <= w) under the null for n untied ranks 1..n. Counts of rank subsets by sum are at most
// 2^30 here, exact in a double.
double exact_lower_tail(int n, int w) {
  const int max_sum = n * (n + 1) / 2;
  std::vector<double> count(static_cast<std::size_t>(max_sum) + 1, 0.0);
  count[0] = 1;
  for (int r = 1; r <= n; ++r)
    for (int s = max_sum; s >= r; --s) count[s] += count[s - r];
  double below = 0;
  for (int s = 0; s <= std::min(w, max_sum); ++s) below += count[s];
  return below / std::ldexp(1.0, n);
}

}  // namespace

Interval wilson_interval(int successes, int n, double z) {
  if (n < 0 || successes < 0 || successes > n)
    throw std::invalid_argument("wilson_interval: need 0 <= successes <= n");
  if (n == 0) return {0, 1};
  const double nn = n, p = successes / nn, z2 = z * z;
  const double denom = 1 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / denom;
  // At 0 (or n) successes the lower (upper) bound is exactly 0 (1); set it, as rounding misses it.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == n ? 1.0 : std::min(1.0, centre + half)};
}

Quartiles quartiles(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return {kNaN, kNaN, kNaN};
  std::sort(values.begin(), values.end());
  return {quantile_sorted(values, 0.25), quantile_sorted(values, 0.5), quantile_sorted(values, 0.75)};
}

WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("wilcoxon_signed_rank: a and b differ in size");
  WilcoxonResult r;
  std::vector<double> d;  // nonzero differences
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) continue;
    ++r.pairs;
    // Sign from comparing a and b directly: a - b can overflow to inf but never flips sign.
    if (a[i] < b[i]) ++r.wins_a;
    else if (a[i] > b[i]) ++r.wins_b;
    else { ++r.ties; continue; }
    d.push_back(a[i] - b[i]);
  }
  r.n = static_cast<int>(d.size());
  if (r.n == 0) return r;

  // Average ranks of |d|; note each tie group's size t for the variance correction.
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return std::fabs(d[i]) < std::fabs(d[j]); });
  double tie_term = 0;  // sum of t^3 - t over tie groups
  for (std::size_t lo = 0; lo < order.size();) {
    std::size_t hi = lo + 1;
    while (hi < order.size() && std::fabs(d[order[hi]]) == std::fabs(d[order[lo]])) ++hi;
    const double rank = (lo + 1 + hi) / 2.0;  // mean of ranks lo+1 .. hi
    const double t = static_cast<double>(hi - lo);
    tie_term += t * t * t - t;
    for (std::size_t k = lo; k < hi; ++k) (d[order[k]] > 0 ? r.w_plus : r.w_minus) += rank;
    lo = hi;
  }

  const double n = r.n, total = n * (n + 1) / 2;
  r.effect_size = (r.w_minus - r.w_plus) / total;
  if (r.n <= 30 && tie_term == 0) {
    // Untied ranks are integers, so the rank sums are exact. The null is symmetric about total/2,
    // so the two-sided p is twice the lower tail at the smaller rank sum.
    r.exact = true;
    const int w = static_cast<int>(std::lround(std::min(r.w_plus, r.w_minus)));
    r.p_value = std::min(1.0, 2 * exact_lower_tail(r.n, w));
  } else {
    const double mean = total / 2;
    const double var = n * (n + 1) * (2 * n + 1) / 24 - tie_term / 48;  // > 0 for n >= 1
    const double z = std::max(0.0, std::fabs(r.w_plus - mean) - 0.5) / std::sqrt(var);
    r.p_value = std::min(1.0, std::erfc(z / std::sqrt(2.0)));  // 2 (1 - Phi(z))
  }
  return r;
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  for (double v : p)
    if (std::isnan(v)) throw std::invalid_argument("holm_adjust: NaN p-value");
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return p[i] < p[j]; });
  std::vector<double> adj(m);
  double running = 0;  // running maximum keeps the adjusted values monotone in p
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    adj[order[k]] = running;
  }
  return adj;
}

double Profile::at(std::size_t s, double tau) const {
  if (!ratio.empty() && s >= ratio.front().size()) throw std::out_of_range("Profile::at: bad variant");
  if (ratio.empty()) return 0;
  std::size_t hits = 0;
  for (const auto& row : ratio)
    if (std::isfinite(row[s]) && row[s] <= tau) ++hits;
  return static_cast<double>(hits) / static_cast<double>(ratio.size());
}

Profile performance_profile(const std::vector<std::vector<double>>& cost) {
  Profile prof;
  const std::size_t variants = cost.empty() ? 0 : cost.front().size();
  prof.taus.push_back(1);  // a step point even when nothing succeeded
  for (const auto& row : cost) {
    if (row.size() != variants) throw std::invalid_argument("performance_profile: rows differ in length");
    double best = kInf;
    for (double c : row) {
      if (c <= 0) throw std::invalid_argument("performance_profile: cost <= 0 (shift it first)");
      if (std::isfinite(c)) best = std::min(best, c);
    }
    std::vector<double> ratios(variants, kInf);
    for (std::size_t s = 0; s < variants; ++s)
      if (std::isfinite(row[s])) {
        ratios[s] = row[s] / best;  // exactly 1 for the best
        prof.taus.push_back(ratios[s]);
      }
    prof.ratio.push_back(std::move(ratios));
  }
  std::sort(prof.taus.begin(), prof.taus.end());
  prof.taus.erase(std::unique(prof.taus.begin(), prof.taus.end()), prof.taus.end());

  prof.rho.assign(variants, std::vector<double>(prof.taus.size(), 0.0));
  for (std::size_t s = 0; s < variants; ++s)
    for (std::size_t k = 0; k < prof.taus.size(); ++k) prof.rho[s][k] = prof.at(s, prof.taus[k]);
  return prof;
}

std::vector<double> success_within(const std::vector<double>& time, const std::vector<bool>& success,
                                   const std::vector<double>& budgets) {
  if (time.size() != success.size())
    throw std::invalid_argument("success_within: time and success differ in size");
  std::vector<double> share(budgets.size(), 0.0);
  if (time.empty()) return share;
  for (std::size_t k = 0; k < budgets.size(); ++k) {
    std::size_t hits = 0;
    for (std::size_t i = 0; i < time.size(); ++i)
      if (success[i] && time[i] <= budgets[k]) ++hits;  // NaN time compares false: never
    share[k] = static_cast<double>(hits) / static_cast<double>(time.size());
  }
  return share;
}

}  // namespace omnitraj::study
