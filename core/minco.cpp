#include "core/minco.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>

namespace omnitraj {
namespace {

// n! / (n - k)!: the k-th derivative of t^n is falling(n, k) t^(n-k).
double falling(int n, int k) {
  double r = 1.0;
  for (int i = 0; i < k; ++i) r *= static_cast<double>(n - i);
  return r;
}

}  // namespace

void Minco::configure(int order, int pieces, int columns) {
  if (order < 2 || pieces < 1 || columns < 1)
    throw std::invalid_argument("Minco: order >= 2, pieces >= 1 and columns >= 1 required");
  s_ = order;
  M_ = pieces;
  cols_ = columns;
  n_ = 2 * s_ * M_;
  band_ = 2 * s_;
  head_ = RowMat::Zero(s_, cols_);
  tail_ = RowMat::Zero(s_, cols_);
  c_ = RowMat::Zero(n_, cols_);
  adj_ = RowMat::Zero(n_, cols_);
  T_ = VecX::Ones(M_);
  lu_ = RowMat::Zero(n_, 2 * band_ + 1);
}

void Minco::set_boundary(const RowMat& head, const RowMat& tail) {
  if (head.rows() != s_ || head.cols() != cols_ || tail.rows() != s_ || tail.cols() != cols_)
    throw std::invalid_argument("Minco: boundary conditions must be s x columns");
  head_ = head;
  tail_ = tail;
}

// Row order (see minco.hpp): start rows 0..s-1 hold z^(d)(0) = head_d; joint i holds, from row
// 2si+s: continuity of derivatives s..2s-2, the point z_i(T_i) = q_i, continuity of
// derivatives 0..s-1; the last s rows hold z^(d)(T_M) = tail_d. This keeps every diagonal
// entry non-zero, so the banded LU needs no pivoting.
void Minco::fill_matrix() {
  lu_.setZero();
  const int s = s_, two_s = 2 * s_;
  auto put = [&](int r, int c, double v) { lu_(r, c - r + band_) = v; };
  for (int d = 0; d < s; ++d) put(d, d, falling(d, d));
  double pw[16];
  for (int i = 0; i < M_; ++i) {
    const int base = two_s * i;
    pw[0] = 1.0;
    for (int k = 1; k < two_s; ++k) pw[k] = pw[k - 1] * T_[i];
    // Row of the d-th derivative of piece i at its end.
    auto end_derivative_row = [&](int r, int d) {
      for (int n = d; n < two_s; ++n) put(r, base + n, falling(n, d) * pw[n - d]);
    };
    if (i + 1 < M_) {
      for (int d = s; d <= two_s - 2; ++d) {
        const int r = base + d;
        end_derivative_row(r, d);
        put(r, base + two_s + d, -falling(d, d));
      }
      end_derivative_row(base + two_s - 1, 0);
      for (int d = 0; d < s; ++d) {
        const int r = base + two_s + d;
        end_derivative_row(r, d);
        put(r, base + two_s + d, -falling(d, d));
      }
    } else {
      for (int d = 0; d < s; ++d) end_derivative_row(base + s + d, d);
    }
  }
}

void Minco::factorise() {
  for (int k = 0; k < n_; ++k) {
    const double pivot = lu_(k, band_);
    const int last = std::min(n_ - 1, k + band_);
    for (int i = k + 1; i <= last; ++i) {
      double& lik = lu_(i, k - i + band_);
      if (lik == 0.0) continue;
      lik /= pivot;
      const double l = lik;
      for (int j = k + 1; j <= last; ++j) lu_(i, j - i + band_) -= l * lu_(k, j - k + band_);
    }
  }
}

void Minco::solve_in_place(RowMat& x) const {
  for (int i = 0; i < n_; ++i) {
    const int first = std::max(0, i - band_);
    for (int j = first; j < i; ++j) {
      const double l = lu_(i, j - i + band_);
      if (l != 0.0) x.row(i) -= l * x.row(j);
    }
  }
  for (int i = n_ - 1; i >= 0; --i) {
    const int last = std::min(n_ - 1, i + band_);
    for (int j = i + 1; j <= last; ++j) {
      const double u = lu_(i, j - i + band_);
      if (u != 0.0) x.row(i) -= u * x.row(j);
    }
    x.row(i) /= lu_(i, band_);
  }
}

void Minco::solve_transposed_in_place(RowMat& x) const {
  // A^T = U^T L^T: forward with U^T (lower), then backward with L^T (unit upper).
  for (int i = 0; i < n_; ++i) {
    const int first = std::max(0, i - band_);
    for (int j = first; j < i; ++j) {
      const double u = lu_(j, i - j + band_);
      if (u != 0.0) x.row(i) -= u * x.row(j);
    }
    x.row(i) /= lu_(i, band_);
  }
  for (int i = n_ - 1; i >= 0; --i) {
    const int last = std::min(n_ - 1, i + band_);
    for (int j = i + 1; j <= last; ++j) {
      const double l = lu_(j, i - j + band_);
      if (l != 0.0) x.row(i) -= l * x.row(j);
    }
  }
}

void Minco::generate(const RowMat& points, const VecX& durations) {
  assert(points.rows() == M_ - 1 && points.cols() == cols_ && durations.size() == M_);
  T_ = durations;
  fill_matrix();
  factorise();
  c_.setZero();
  const int two_s = 2 * s_;
  c_.topRows(s_) = head_;
  for (int i = 0; i + 1 < M_; ++i) c_.row(two_s * i + two_s - 1) = points.row(i);
  c_.bottomRows(s_) = tail_;
  solve_in_place(c_);
}

double Minco::energy() const {
  const int s = s_, two_s = 2 * s_;
  double J = 0.0;
  for (int i = 0; i < M_; ++i) {
    const auto ci = c_.middleRows(two_s * i, two_s);
    for (int a = s; a < two_s; ++a)
      for (int b = s; b < two_s; ++b) {
        const int e = a + b - two_s + 1;
        const double q = falling(a, s) * falling(b, s) * std::pow(T_[i], e) / e;
        J += q * ci.row(a).dot(ci.row(b));
      }
  }
  return J;
}

void Minco::add_energy_gradient(RowMat& gc, VecX& gT) const {
  const int s = s_, two_s = 2 * s_;
  for (int i = 0; i < M_; ++i) {
    const auto ci = c_.middleRows(two_s * i, two_s);
    const double T = T_[i];
    for (int a = s; a < two_s; ++a)
      for (int b = s; b < two_s; ++b) {
        const int e = a + b - two_s + 1;
        const double q = falling(a, s) * falling(b, s) * std::pow(T, e) / e;
        gc.row(two_s * i + a) += 2.0 * q * ci.row(b);
      }
    // d/dT of int_0^T |z^(s)|^2 = |z^(s)(T)|^2.
    gT[i] += evaluate(i, T, s).squaredNorm();
  }
}

void Minco::propagate(const RowMat& gc, VecX& gT, RowMat& gq) {
  const int s = s_, two_s = 2 * s_;
  adj_ = gc;
  solve_transposed_in_place(adj_);
  if (gq.rows() != M_ - 1 || gq.cols() != cols_) gq.resize(M_ - 1, cols_);
  for (int i = 0; i + 1 < M_; ++i) gq.row(i) = adj_.row(two_s * i + two_s - 1);
  // dL/dT_i -= adj_r . (dA_r/dT_i c) for every row r that involves piece i's end; the T-
  // derivative of "derivative d of piece i at T_i" is derivative d + 1 there.
  for (int i = 0; i < M_; ++i) {
    const int base = two_s * i;
    double acc = 0.0;
    if (i + 1 < M_) {
      for (int d = s; d <= two_s - 2; ++d) acc += adj_.row(base + d).dot(evaluate(i, T_[i], d + 1));
      acc += adj_.row(base + two_s - 1).dot(evaluate(i, T_[i], 1));
      for (int d = 0; d < s; ++d) acc += adj_.row(base + two_s + d).dot(evaluate(i, T_[i], d + 1));
    } else {
      for (int d = 0; d < s; ++d) acc += adj_.row(base + s + d).dot(evaluate(i, T_[i], d + 1));
    }
    gT[i] -= acc;
  }
}

Minco::Row Minco::evaluate(int piece, double t, int derivative) const {
  const int two_s = 2 * s_;
  Row out = Row::Zero(cols_);
  double tp = 1.0;
  for (int n = derivative; n < two_s; ++n) {
    out += falling(n, derivative) * tp * c_.row(two_s * piece + n);
    tp *= t;
  }
  return out;
}

}  // namespace omnitraj
