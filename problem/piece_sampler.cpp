#include "problem/piece_sampler.hpp"

#include <stdexcept>
#include <type_traits>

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
  z_.assign(block_offset(highest + 1), 0.0);
  gz_.assign(block_offset(highest + 1), 0.0);
  for (LineVector<int>& a : active_) a.clear(), a.reserve(static_cast<std::size_t>(kappa + 1));
}

namespace {

using Row6 = PieceSampler::Row6;
using Rows = Eigen::Map<PieceSampler::BlockMatrix>;

// Calls f(std::integral_constant<int, N>) for N = 2s coefficients (orders 2 .. 8), so that
// the kernels below are compiled for each.
template <typename F>
void with_coefficients(int n, F&& f) {
  switch (n) {
    case 4: return f(std::integral_constant<int, 4>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 8: return f(std::integral_constant<int, 8>{});
    case 10: return f(std::integral_constant<int, 10>{});
    case 12: return f(std::integral_constant<int, 12>{});
    case 14: return f(std::integral_constant<int, 14>{});
    default: return f(std::integral_constant<int, 16>{});
  }
}

// z^(K) at the S samples: with d_n = T^(n-K) c_n, row j is sum_{n >= K} B_K(j, n) d_n, summed
// from n = K upwards. N (2s coefficients) and K are compile-time here, so every loop has a
// known length and unrolls; the operations and their order are those of the general loop.
template <int N, int K>
void sample_derivative(const double* c, const double* powers, const double* table, int S,
                       double* z) {
  Rows Z(z, S, 6);
  Row6 d[N];
  for (int n = K; n < N; ++n) d[n] = powers[n - K] * Eigen::Map<const Row6>(c + 6 * n);
  for (int j = 0; j < S; ++j) {
    const double* b = table + (static_cast<std::size_t>(K) * S + j) * N;
    Row6 acc = b[K] * d[K];
    for (int n = K + 1; n < N; ++n) acc += b[n] * d[n];
    Z.row(j) = acc;
  }
}

template <int N, int K = 0>
void sample_up_to(int highest, const double* c, const double* powers, const double* table,
                  int S, double* z, std::size_t block) {
  if constexpr (K <= PieceSampler::kMaxDerivative && K < N) {
    if (K > highest) return;
    sample_derivative<N, K>(c, powers, table, S, z + K * block);
    sample_up_to<N, K + 1>(highest, c, powers, table, S, z, block);
  }
}

}  // namespace

void PieceSampler::sample(const double* c, double T) {
  c_ = c;
  powers_[0] = 1.0;
  for (int e = 1; e < n_; ++e) powers_[e] = powers_[e - 1] * T;
  const int S = kappa_ + 1;
  with_coefficients(n_, [&](auto N) {
    sample_up_to<decltype(N)::value>(highest_, c, powers_, table_.data(), S, z_.data(),
                                     block_offset(1));
  });
}

// A zero row adds nothing to any sum below, so only the nonzero ones are kept: a sample where
// one limit is active has a nonzero adjoint in one or two derivatives only.
void PieceSampler::set_adjoint(int j, const Row6* gz) {
  for (int k = 0; k <= highest_; ++k) {
    if ((gz[k].array() == 0.0).all()) continue;
    Eigen::Map<Row6>(gz_.data() + block_offset(k) + 6 * static_cast<std::size_t>(j)) = gz[k];
    active_[static_cast<std::size_t>(k)].push_back(j);
  }
}

namespace {

// add_adjoint's sums for derivative K, with N and K compile-time as in sample_derivative.
// With D_Kn = sum_j B_K(j, n) gz_K(j), dL/dc_n = sum_K T^(n-K) D_Kn. The sample times move
// with T: d z^(K)(alpha_j T) / dT = sum_n (n-K) B_K(j, n) T^(n-K-1) c_n, so that part of dL/dT
// is sum_K sum_n (n-K) T^(n-K-1) c_n . D_Kn, from the sums dL/dc needs anyway (no z^(K+1)).
// dT is added to in place, term after term, so that it sums in the general loop's order.
template <int N, int K>
void add_derivative_adjoint(const LineVector<int>& active, const double* gz, const double* table,
                            int S, const double* c, const double* powers, double* gc, double& dT) {
  const Eigen::Map<const PieceSampler::BlockMatrix> G(gz, S, 6);
  Row6 d[N];
  for (int n = K; n < N; ++n) d[n].setZero();
  for (int j : active) {
    const Row6 g = G.row(j);
    const double* b = table + (static_cast<std::size_t>(K) * S + j) * N;
    for (int n = K; n < N; ++n) d[n] += b[n] * g;
  }
  for (int n = K + 1; n < N; ++n)
    dT += (n - K) * powers[n - K - 1] * d[n].dot(Eigen::Map<const Row6>(c + 6 * n));
  for (int n = K; n < N; ++n) Eigen::Map<Row6>(gc + 6 * n) += powers[n - K] * d[n];
}

template <int N, int K = 0>
void add_adjoint_up_to(int highest, const LineVector<int>* active, const double* gz,
                       std::size_t block, const double* table, int S, const double* c,
                       const double* powers, double* gc, double& dT) {
  if constexpr (K <= PieceSampler::kMaxDerivative && K < N) {
    if (K > highest) return;
    if (!active[K].empty())
      add_derivative_adjoint<N, K>(active[K], gz + K * block, table, S, c, powers, gc, dT);
    add_adjoint_up_to<N, K + 1>(highest, active, gz, block, table, S, c, powers, gc, dT);
  }
}

}  // namespace

double PieceSampler::add_adjoint(double* gc) {
  double dT = 0.0;
  const int S = kappa_ + 1;
  with_coefficients(n_, [&](auto N) {
    add_adjoint_up_to<decltype(N)::value>(highest_, active_, gz_.data(), block_offset(1),
                                          table_.data(), S, c_, powers_, gc, dT);
  });
  // Forget the recorded samples (also of a derivative no coefficient reaches, K >= 2s).
  for (int k = 0; k <= highest_; ++k) active_[static_cast<std::size_t>(k)].clear();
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
