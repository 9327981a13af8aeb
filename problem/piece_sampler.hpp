// The one place that turns a piece's polynomial coefficients into sampled derivatives of z and
// chains a gradient on those samples back into the coefficients and the duration. The penalty
// form (trajectory_objective.cpp), the constrained form (constraint_problem.cpp) and
// Trajectory use it.
//
// Samples sit at the fractions alpha_j = j / kappa of the duration T, so
//   z^(k)(alpha_j T) = sum_{n >= k} B_k(j, n) T^(n-k) c_n,   B_k(j, n) = n!/(n-k)! alpha_j^(n-k),
// and B is tabulated once per (order, kappa): per piece only the powers of T change, and all
// kappa + 1 samples of a derivative are one block product over samples and the 6 columns.
#pragma once

#include <vector>

#include "core/cache_line.hpp"
#include "core/types.hpp"

namespace omnitraj {

class PieceSampler {
 public:
  using Row6 = Eigen::Matrix<double, 1, 6>;
  using BlockMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;
  using Block = Eigen::Map<const BlockMatrix>;  // samples x 6, a view of the sampler's memory

  static constexpr int kMaxDerivative = 4;  // up to z'''' (the constrained form's d/dT)

  // order s (2s coefficients per column), kappa >= 1 intervals (kappa + 1 samples), and the
  // highest derivative sample() computes (<= kMaxDerivative).
  PieceSampler(int order, int kappa, int highest) { configure(order, kappa, highest); }
  PieceSampler() = default;  // configure() before use
  void configure(int order, int kappa, int highest);

  int samples() const { return kappa_ + 1; }
  int highest() const { return highest_; }
  double alpha(int j) const { return static_cast<double>(j) / kappa_; }

  // z^(k) at every sample of the piece with coefficients c (2s rows of 6, ascending powers of
  // local time, row-major as Minco stores them) and duration T, for k = 0 .. highest.
  void sample(const double* c, double T);
  Block z(int k) const { return Block(z_.data() + block_offset(k), samples(), 6); }
  // d z^(k)(alpha_j T) / d c_n of the last sample(): B_k(j, n) T^(n-k) (0 for n < k).
  double basis(int k, int j, int n) const {
    return n < k ? 0.0 : table_[index(k, j, n)] * powers_[n - k];
  }

  // The adjoint of the last sample(): set_adjoint(j, gz) records dL/dz^(k) at sample j for
  // k = 0 .. highest (gz[k]); a sample may be set once per piece. add_adjoint() then ADDS
  // dL/dc into gc (2s rows of 6), returns the part of dL/dT that comes through the sample
  // times, sum_j alpha_j sum_k gz_k(j) . z^(k+1)(j), and forgets the recorded samples. (It
  // takes that from the coefficients, so no derivative beyond those the terms read is sampled.)
  void set_adjoint(int j, const Row6* gz);
  double add_adjoint(double* gc);

 private:
  std::size_t index(int k, int j, int n) const {
    return (static_cast<std::size_t>(k) * (kappa_ + 1) + j) * n_ + n;
  }
  // Where block k (z^(k) or its adjoint, samples x 6, row-major) starts in z_ and gz_.
  std::size_t block_offset(int k) const { return static_cast<std::size_t>(k) * samples() * 6; }

  // Each thread of an objective has its own sampler: its buffers are on cache lines of their
  // own (core/cache_line.hpp), as it writes them at every sample.
  int n_ = 0, kappa_ = 1, highest_ = 0;
  LineVector<double> table_;   // B_k(j, n), k-major, then j, then n
  const double* c_ = nullptr;  // the coefficients of the last sample()
  double powers_[16] = {};     // T^0 .. T^(2s-1) of the last sample()
  LineVector<double> z_;       // highest + 1 row-major samples x 6 blocks
  LineVector<double> gz_;      // the same for the adjoints of z .. z^(highest)
  // Per derivative, the samples with a nonzero recorded adjoint, in the order set.
  LineVector<int> active_[kMaxDerivative + 1];
};

// z^(k) of one piece at local time t (any t, not only the sample fractions): for Trajectory
// and the dense checks. c as in PieceSampler::sample().
PieceSampler::Row6 piece_derivative(const double* c, int order, double t, int k);
// z, z', ..., z^(highest) at once into out[0 .. highest]: the powers of t are formed once.
// Each out[k] is bit-identical to piece_derivative(c, order, t, k).
void piece_derivatives(const double* c, int order, double t, int highest,
                       PieceSampler::Row6* out);

}  // namespace omnitraj
