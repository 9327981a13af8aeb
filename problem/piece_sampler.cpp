#include "problem/piece_sampler.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "math/minco.hpp"

namespace omnitraj {

void PieceSampler::configure(int order, int kappa, int highest) {
  if (order < 2 || order > 8 || kappa < 1 || highest < 0 || highest > kMaxDerivative)
    throw std::invalid_argument(fmt::format(
        "PieceSampler: needs 2 <= order <= 8, kappa >= 1 and 0 <= highest <= {} (got {}, {}, {})",
        kMaxDerivative, order, kappa, highest));
  n_ = 2 * order;
  kappa_ = kappa;
  highest_ = highest;
  table_.assign(static_cast<std::size_t>(highest + 1) * (kappa + 1) * n_, 0.0);
  for (int k = 0; k <= highest; ++k)
    for (int j = 0; j <= kappa; ++j) {
      const double a = alpha(j);
      double ap = 1.0;  // alpha^(n-k)
      for (int n = k; n < n_; ++n, ap *= a)
        table_[index(k, j, n)] = falling_factorial(n, k) * ap;
    }
  z_.assign(static_cast<std::size_t>(highest + 1), Block::Zero(kappa + 1, 6));
  gz_.assign(static_cast<std::size_t>(highest) + 1, Block::Zero(kappa + 1, 6));
  for (std::vector<int>& a : active_) a.clear(), a.reserve(static_cast<std::size_t>(kappa + 1));
}

void PieceSampler::sample(const double* c, double T) {
  c_ = c;
  powers_[0] = 1.0;
  for (int e = 1; e < n_; ++e) powers_[e] = powers_[e - 1] * T;
  const int S = kappa_ + 1;
  for (int k = 0; k <= highest_; ++k) {
    // Rows of c scaled by T^(n-k) once per piece; then every sample is a row of B_k times them.
    Row6 d[16];
    for (int n = k; n < n_; ++n) d[n] = powers_[n - k] * Eigen::Map<const Row6>(c + 6 * n);
    Block& Z = z_[static_cast<std::size_t>(k)];
    for (int j = 0; j < S; ++j) {
      const double* b = table_.data() + index(k, j, 0);
      Row6 acc = b[k] * d[k];
      for (int n = k + 1; n < n_; ++n) acc += b[n] * d[n];
      Z.row(j) = acc;
    }
  }
}

// A zero row adds nothing to any sum below, so only the nonzero ones are kept: a sample where
// one limit is active has a nonzero adjoint in one or two derivatives only.
void PieceSampler::set_adjoint(int j, const Row6* gz) {
  for (int k = 0; k <= highest_; ++k) {
    if ((gz[k].array() == 0.0).all()) continue;
    gz_[static_cast<std::size_t>(k)].row(j) = gz[k];
    active_[static_cast<std::size_t>(k)].push_back(j);
  }
}

// With D_kn = sum_j B_k(j, n) gz_k(j), dL/dc_n = sum_k T^(n-k) D_kn. The sample times move
// with T: d z^(k)(alpha_j T) / dT = sum_n (n-k) B_k(j, n) T^(n-k-1) c_n, so that part of dL/dT
// is sum_k sum_n (n-k) T^(n-k-1) c_n . D_kn, from the sums dL/dc needs anyway (no z^(k+1)).
double PieceSampler::add_adjoint(double* gc) {
  double dT = 0.0;
  for (int k = 0; k <= highest_; ++k) {
    std::vector<int>& active = active_[static_cast<std::size_t>(k)];
    if (active.empty()) continue;
    const Block& G = gz_[static_cast<std::size_t>(k)];
    Row6 d[16];
    for (int n = k; n < n_; ++n) d[n].setZero();
    for (int j : active) {
      const Row6 g = G.row(j);
      const double* b = table_.data() + index(k, j, 0);
      for (int n = k; n < n_; ++n) d[n] += b[n] * g;
    }
    for (int n = k + 1; n < n_; ++n)
      dT += (n - k) * powers_[n - k - 1] * d[n].dot(Eigen::Map<const Row6>(c_ + 6 * n));
    for (int n = k; n < n_; ++n) Eigen::Map<Row6>(gc + 6 * n) += powers_[n - k] * d[n];
    active.clear();
  }
  return dT;
}

PieceSampler::Row6 piece_derivative(const double* c, int order, double t, int k) {
  PieceSampler::Row6 out = PieceSampler::Row6::Zero();
  double tp = 1.0;
  for (int n = k; n < 2 * order; ++n) {
    out += falling_factorial(n, k) * tp * Eigen::Map<const PieceSampler::Row6>(c + 6 * n);
    tp *= t;
  }
  return out;
}

void piece_derivatives(const double* c, int order, double t, int highest,
                       PieceSampler::Row6* out) {
  // Same terms in the same order as piece_derivative, so the sums round alike.
  double tp[16];
  tp[0] = 1.0;
  for (int m = 1; m < 2 * order; ++m) tp[m] = tp[m - 1] * t;
  for (int k = 0; k <= highest; ++k) {
    out[k].setZero();
    for (int n = k; n < 2 * order; ++n)
      out[k] += falling_factorial(n, k) * tp[n - k] * Eigen::Map<const PieceSampler::Row6>(c + 6 * n);
  }
}

}  // namespace omnitraj
