#include "math/minco.hpp"

#include <cassert>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace omnitraj {
namespace {

// Calls f(row, d + 1) for every row of A that reads derivative d of piece i at its end
// (the rows as fill_matrix writes them): the T_i-derivative of such a row times c is
// derivative d + 1 there.
template <class F>
void for_each_end_row(int s, int pieces, int i, F&& f) {
  const int two_s = 2 * s, base = two_s * i;
  if (i + 1 < pieces) {
    for (int d = s; d <= two_s - 2; ++d) f(base + d, d + 1);
    f(base + two_s - 1, 1);
    for (int d = 0; d < s; ++d) f(base + two_s + d, d + 1);
  } else {
    for (int d = 0; d < s; ++d) f(base + s + d, d + 1);
  }
}

// Where the sweeps go in a row or column: Count is a run of the band (b .. e-1), Span a
// pattern's list of indices. Both ascending, so the sums are formed in the same order.
struct Count {
  int b, e;
  template <class F>
  void each(F&& f) const {
    for (int j = b; j < e; ++j) f(j);
  }
};
struct Span {
  const int *b, *e;
  template <class F>
  void each(F&& f) const {
    for (const int* p = b; p != e; ++p) f(*p);
  }
};

// The whole band (Sweep::band).
struct BandShape {
  int n, band;
  Count lower_row(int i) const { return {std::max(0, i - band), i}; }
  Count upper_row(int i) const { return {i + 1, std::min(n - 1, i + band) + 1}; }
  Count lower_col(int k) const { return {k + 1, std::min(n - 1, k + band) + 1}; }
  Count upper_col(int i) const { return {std::max(0, i - band), i}; }
};

// Only where L and U can be non-zero (Sweep::pattern).
struct Lists {
  const int *off, *idx;
  Span operator()(int r) const { return {idx + off[r], idx + off[r + 1]}; }
};
template <class P>
Lists lists(const P& p) {
  return {p.off.data(), p.idx.data()};
}
struct PatternShape {
  Lists lr, lc, ur, uc;
  Span lower_row(int i) const { return lr(i); }
  Span upper_row(int i) const { return ur(i); }
  Span lower_col(int k) const { return lc(k); }
  Span upper_col(int i) const { return uc(i); }
};

// B is the banded LU (row r, column c at B[r * w + c - r + band]), in place, no pivoting.
// An entry the shape leaves out is 0 and stays 0, so leaving it out changes no value.
template <class Shape>
void factorise_on(double* B, int n, int band, const Shape& shape) {
  const int w = 2 * band + 1;
  for (int k = 0; k < n; ++k) {
    const double* rk = B + static_cast<size_t>(k) * w + band - k;  // rk[j] = A(k, j)
    const double inv_pivot = 1.0 / rk[k];
    shape.lower_col(k).each([&](int i) {
      double* ri = B + static_cast<size_t>(i) * w + band - i;  // ri[j] = A(i, j)
      if (ri[k] == 0.0) return;  // most of the band below the diagonal is structurally zero
      const double l = ri[k] * inv_pivot;
      ri[k] = l;
      shape.upper_row(k).each([&](int j) { ri[j] -= l * rk[j]; });
    });
  }
}

// The four triangular sweeps of the solves, on `cols` columns of X whose rows lie `stride`
// apart (all of a right-hand side, or some of its columns: each column's terms are the same
// either way). With C > 0 columns (and stride St) fixed at compile time row i lives in
// registers for the whole sum (the rows of X alias one another, so otherwise it is stored
// after every term); C = 0 takes any count at run time (the constrained form's wide
// Jacobians) and updates row i in memory. The terms and their order are the same.
template <int C, int St, class Shape>
void solve_on(const double* B, int n, int band, const Shape& shape, int cols_run,
              int stride_run, double* X) {
  const int w = 2 * band + 1, cols = C > 0 ? C : cols_run, stride = St > 0 ? St : stride_run;
  for (int i = 0; i < n; ++i) {  // L (unit lower)
    const double* li = B + static_cast<size_t>(i) * w + band - i;
    double* xi = X + static_cast<size_t>(i) * stride;
    if constexpr (C > 0) {
      double acc[C];
      for (int c = 0; c < C; ++c) acc[c] = xi[c];
      shape.lower_row(i).each([&](int j) {
        for (int c = 0; c < C; ++c) acc[c] -= li[j] * X[j * stride + c];
      });
      for (int c = 0; c < C; ++c) xi[c] = acc[c];
    } else {
      shape.lower_row(i).each([&](int j) {
        const double l = li[j];
        const double* xj = X + static_cast<size_t>(j) * stride;
        for (int c = 0; c < cols; ++c) xi[c] -= l * xj[c];
      });
    }
  }
  for (int i = n - 1; i >= 0; --i) {  // U
    const double* ui = B + static_cast<size_t>(i) * w + band - i;
    double* xi = X + static_cast<size_t>(i) * stride;
    const double inv = 1.0 / ui[i];
    if constexpr (C > 0) {
      double acc[C];
      for (int c = 0; c < C; ++c) acc[c] = xi[c];
      shape.upper_row(i).each([&](int j) {
        for (int c = 0; c < C; ++c) acc[c] -= ui[j] * X[j * stride + c];
      });
      for (int c = 0; c < C; ++c) xi[c] = acc[c] * inv;
    } else {
      shape.upper_row(i).each([&](int j) {
        const double u = ui[j];
        const double* xj = X + static_cast<size_t>(j) * stride;
        for (int c = 0; c < cols; ++c) xi[c] -= u * xj[c];
      });
      for (int c = 0; c < cols; ++c) xi[c] *= inv;
    }
  }
}

template <int C, int St, class Shape>
void solve_transposed_on(const double* B, int n, int band, const Shape& shape, int cols_run,
                         int stride_run, double* X) {
  const int w = 2 * band + 1, cols = C > 0 ? C : cols_run, stride = St > 0 ? St : stride_run;
  const auto at = [&](int r, int col) { return B[static_cast<size_t>(r) * w + col - r + band]; };
  // One row: xi -= sum over the range's j of entry(j) * x_j, then times inv if `scale`.
  const auto sweep_row = [&](int i, auto range, auto entry, bool scale, double inv) {
    double* xi = X + static_cast<size_t>(i) * stride;
    if constexpr (C > 0) {
      double acc[C];
      for (int c = 0; c < C; ++c) acc[c] = xi[c];
      range.each([&](int j) {
        const double e = entry(j);
        for (int c = 0; c < C; ++c) acc[c] -= e * X[j * stride + c];
      });
      if (scale)
        for (int c = 0; c < C; ++c) xi[c] = acc[c] * inv;
      else
        for (int c = 0; c < C; ++c) xi[c] = acc[c];
    } else {
      range.each([&](int j) {
        const double e = entry(j);
        const double* xj = X + static_cast<size_t>(j) * stride;
        for (int c = 0; c < cols; ++c) xi[c] -= e * xj[c];
      });
      if (scale)
        for (int c = 0; c < cols; ++c) xi[c] *= inv;
    }
  };
  for (int i = 0; i < n; ++i)  // U^T (lower)
    sweep_row(i, shape.upper_col(i), [&](int j) { return at(j, i); }, true, 1.0 / at(i, i));
  for (int i = n - 1; i >= 0; --i)  // L^T (unit upper)
    sweep_row(i, shape.lower_col(i), [&](int j) { return at(j, i); }, false, 1.0);
}

// Every entry of A(T) in the row order below (see Minco::fill_matrix): put(row, column, value).
template <class Put>
void for_each_entry(int s, int M, const double* T, const double (*falling)[16], Put&& put) {
  const int two_s = 2 * s;
  for (int d = 0; d < s; ++d) put(d, d, falling_factorial(d, d));
  double pw[16];
  for (int i = 0; i < M; ++i) {
    const int base = two_s * i;
    pw[0] = 1.0;
    for (int k = 1; k < two_s; ++k) pw[k] = pw[k - 1] * T[i];
    // Row of the d-th derivative of piece i at its end.
    auto end_derivative_row = [&](int r, int d) {
      for (int n = d; n < two_s; ++n) put(r, base + n, falling[d][n] * pw[n - d]);
    };
    if (i + 1 < M) {
      for (int d = s; d <= two_s - 2; ++d) {
        const int r = base + d;
        end_derivative_row(r, d);
        put(r, base + two_s + d, -falling_factorial(d, d));
      }
      end_derivative_row(base + two_s - 1, 0);
      for (int d = 0; d < s; ++d) {
        const int r = base + two_s + d;
        end_derivative_row(r, d);
        put(r, base + two_s + d, -falling_factorial(d, d));
      }
    } else {
      for (int d = 0; d < s; ++d) end_derivative_row(base + s + d, d);
    }
  }
}

}  // namespace

// All end derivatives 1 .. 2s-1 of piece i in one pass: der[d][column].
void Minco::end_derivatives(int i, double (*der)[16]) const {
  const int two_s = 2 * s_;
  double pw[kMaxTerms];
  pw[0] = 1.0;
  for (int e = 1; e < two_s; ++e) pw[e] = pw[e - 1] * T_[i];
  const double* ci = c_.data() + static_cast<size_t>(two_s * i) * cols_;
  const auto sums = [&](auto columns) {
    const int cols = decltype(columns)::value > 0 ? decltype(columns)::value : cols_;
    for (int d = 1; d < two_s; ++d) {
      double acc[16];  // in registers: der may alias c as far as the compiler knows
      for (int k = 0; k < cols; ++k) acc[k] = 0.0;
      for (int n = d; n < two_s; ++n) {
        const double f = falling_[d][n] * pw[n - d];
        for (int k = 0; k < cols; ++k) acc[k] += f * ci[n * cols + k];
      }
      for (int k = 0; k < cols; ++k) der[d][k] = acc[k];
    }
  };
  if (cols_ == 6)
    sums(std::integral_constant<int, 6>{});
  else
    sums(std::integral_constant<int, 0>{});
}

void Minco::configure(int order, int pieces, int columns, Sweep sweep) {
  if (order < 2 || order > 8 || pieces < 1 || columns < 1 || columns > 16)
    throw std::invalid_argument(
        "Minco: 2 <= order <= 8, pieces >= 1 and 1 <= columns <= 16 required");
  for (int k = 0; k <= kMaxTerms; ++k)
    for (int n = 0; n < kMaxTerms; ++n) falling_[k][n] = n >= k ? falling_factorial(n, k) : 0.0;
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
  sweep_ = sweep;
  if (sweep_ == Sweep::pattern) find_pattern();  // the whole band needs no lists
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
  const int w = 2 * band_ + 1;
  double* B = lu_.data();
  const auto at = [&](int r, int c) -> double& { return B[static_cast<size_t>(r) * w + c - r + band_]; };
  if (sweep_ == Sweep::band) {
    lu_.setZero();
  } else {
    // Only the entries the last factorisation filled in: A's own are all written below, and
    // the rest of the band is 0 and stays 0.
    for (const int offset : fill_in_) B[offset] = 0.0;
  }
  for_each_entry(s_, M_, T_.data(), falling_, [&](int r, int c, double v) { at(r, c) = v; });
}

// The elimination of factorise() on the band's non-zero pattern: an entry of L or U can be
// non-zero only if A's is, or if it is filled in by a product of two that can be.
void Minco::find_pattern() {
  const int w = 2 * band_ + 1;
  std::vector<char> nz(static_cast<size_t>(n_) * w, 0);
  const auto at = [&](int r, int c) -> char& { return nz[static_cast<size_t>(r) * w + c - r + band_]; };
  for_each_entry(s_, M_, T_.data(), falling_, [&](int r, int c, double) { at(r, c) = 1; });
  const std::vector<char> of_a = nz;
  const BandShape band{n_, band_};
  for (int k = 0; k < n_; ++k)
    band.lower_col(k).each([&](int i) {
      if (at(i, k)) band.upper_row(k).each([&](int j) { at(i, j) = at(i, j) || at(k, j); });
    });
  const auto compress = [&](Pattern& p, auto range, auto entry) {
    p.off.assign(1, 0);
    p.idx.clear();
    for (int r = 0; r < n_; ++r) {
      range(r).each([&](int j) {
        if (entry(r, j)) p.idx.push_back(j);
      });
      p.off.push_back(static_cast<int>(p.idx.size()));
    }
  };
  const auto by_row = [&](int r, int j) { return at(r, j) != 0; };
  const auto by_col = [&](int r, int j) { return at(j, r) != 0; };
  compress(lower_row_, [&](int r) { return band.lower_row(r); }, by_row);
  compress(upper_row_, [&](int r) { return band.upper_row(r); }, by_row);
  compress(lower_col_, [&](int r) { return band.lower_col(r); }, by_col);
  compress(upper_col_, [&](int r) { return band.upper_col(r); }, by_col);
  fill_in_.clear();
  for (std::size_t k = 0; k < nz.size(); ++k)
    if (nz[k] && !of_a[k]) fill_in_.push_back(static_cast<int>(k));
}

template <class F>
void Minco::with_shape(F&& f) const {
  if (sweep_ == Sweep::band)
    f(BandShape{n_, band_});
  else
    f(PatternShape{lists(lower_row_), lists(lower_col_), lists(upper_row_), lists(upper_col_)});
}

void Minco::factorise() {
  with_shape([&](const auto& shape) { factorise_on(lu_.data(), n_, band_, shape); });
}

// The solves run over contiguous rows of the row-major right-hand side (one row = all columns),
// so the inner loops are short and vectorise. Sweep::band with other than 6 columns keeps the
// loops the yardstick has always run (each term stored as it is formed).
void Minco::solve_in_place(RowMat& x) const {
  const int m = static_cast<int>(x.cols()), w = 2 * band_ + 1;
  if (m == 6 || sweep_ == Sweep::pattern)
    return with_shape([&](const auto& shape) {
      if (m == 6)
        solve_on<6, 6>(lu_.data(), n_, band_, shape, 6, 6, x.data());  // z = [p; sigma]
      else
        solve_on<0, 0>(lu_.data(), n_, band_, shape, m, m, x.data());
    });
  // Sweep::band, not 6 columns: the yardstick's loops as they always were.
  double* X = x.data();
  const double* B = lu_.data();
  for (int i = 0; i < n_; ++i) {
    double* xi = X + static_cast<size_t>(i) * m;
    const double* li = B + static_cast<size_t>(i) * w + band_ - i;  // li[j] = L(i, j)
    for (int j = std::max(0, i - band_); j < i; ++j) {
      const double l = li[j];
      const double* xj = X + static_cast<size_t>(j) * m;
      for (int c = 0; c < m; ++c) xi[c] -= l * xj[c];
    }
  }
  for (int i = n_ - 1; i >= 0; --i) {
    double* xi = X + static_cast<size_t>(i) * m;
    const double* ui = B + static_cast<size_t>(i) * w + band_ - i;  // ui[j] = U(i, j)
    const int last = std::min(n_ - 1, i + band_);
    for (int j = i + 1; j <= last; ++j) {
      const double u = ui[j];
      const double* xj = X + static_cast<size_t>(j) * m;
      for (int c = 0; c < m; ++c) xi[c] -= u * xj[c];
    }
    const double inv = 1.0 / ui[i];
    for (int c = 0; c < m; ++c) xi[c] *= inv;
  }
}

void Minco::solve_transposed_in_place(RowMat& x) const {
  // A^T = U^T L^T: forward with U^T (lower), then backward with L^T (unit upper).
  const int m = static_cast<int>(x.cols()), w = 2 * band_ + 1;
  if (m == 6 || sweep_ == Sweep::pattern)
    return with_shape([&](const auto& shape) {
      if (m == 6)
        solve_transposed_on<6, 6>(lu_.data(), n_, band_, shape, 6, 6, x.data());
      else
        solve_transposed_on<0, 0>(lu_.data(), n_, band_, shape, m, m, x.data());
    });
  // Sweep::band, not 6 columns: the yardstick's loops as they always were.
  double* X = x.data();
  const double* B = lu_.data();
  auto at = [&](int r, int col) { return B[static_cast<size_t>(r) * w + col - r + band_]; };
  for (int i = 0; i < n_; ++i) {
    double* xi = X + static_cast<size_t>(i) * m;
    for (int j = std::max(0, i - band_); j < i; ++j) {
      const double u = at(j, i);
      const double* xj = X + static_cast<size_t>(j) * m;
      for (int c = 0; c < m; ++c) xi[c] -= u * xj[c];
    }
    const double inv = 1.0 / at(i, i);
    for (int c = 0; c < m; ++c) xi[c] *= inv;
  }
  for (int i = n_ - 1; i >= 0; --i) {
    double* xi = X + static_cast<size_t>(i) * m;
    const int last = std::min(n_ - 1, i + band_);
    for (int j = i + 1; j <= last; ++j) {
      const double l = at(j, i);
      const double* xj = X + static_cast<size_t>(j) * m;
      for (int c = 0; c < m; ++c) xi[c] -= l * xj[c];
    }
  }
}

void Minco::generate(const RowMat& points, const VecX& durations) {
  prepare(points, durations);
  solve_in_place(c_);
}

void Minco::prepare(const RowMat& points, const VecX& durations) {
  assert(points.rows() == M_ - 1 && points.cols() == cols_ && durations.size() == M_);
  T_ = durations;
  fill_matrix();
  factorise();
  c_.setZero();
  const int two_s = 2 * s_;
  c_.topRows(s_) = head_;
  for (int i = 0; i + 1 < M_; ++i) c_.row(two_s * i + two_s - 1) = points.row(i);
  c_.bottomRows(s_) = tail_;
}

void Minco::solve_columns(int first, int count) { solve_some_in_place(c_, first, count, false); }

// Columns [first, first + count) of x: all of them as solve_in_place does; half of six with
// their own fixed-size kernel; any other split with the run-time one. Every column's terms
// are the same in each, so a split changes no bit.
void Minco::solve_some_in_place(RowMat& x, int first, int count, bool transposed) const {
  if (first < 0 || count < 1 || first + count > x.cols())
    throw std::invalid_argument("Minco: columns [first, first + count) must lie in 0 .. columns");
  if (first == 0 && count == x.cols()) {
    if (transposed)
      solve_transposed_in_place(x);
    else
      solve_in_place(x);
    return;
  }
  const int stride = static_cast<int>(x.cols());
  double* X = x.data() + first;
  with_shape([&](const auto& shape) {
    if (stride == 6 && count == 3) {
      if (transposed)
        solve_transposed_on<3, 6>(lu_.data(), n_, band_, shape, 3, 6, X);
      else
        solve_on<3, 6>(lu_.data(), n_, band_, shape, 3, 6, X);
    } else if (transposed) {
      solve_transposed_on<0, 0>(lu_.data(), n_, band_, shape, count, stride, X);
    } else {
      solve_on<0, 0>(lu_.data(), n_, band_, shape, count, stride, X);
    }
  });
}

namespace {

// int_0^T beta_a^(s) beta_b^(s) dt = f_a f_b T^e / e with f = falling_factorial(., s),
// e = a + b - 2s + 1.
// Piece i's energy; with gi and gTi, also ADDS its gradient (its rows of gc, gT[i]), from the
// same powers and quadrature weights. `cols` is fixed at compile time when C > 0: gc's rows
// may alias c's as far as the compiler knows, so with a run-time count every gradient update
// went through memory. The operations and their order are the same for any C.
template <int C>
double piece_energy_impl(int s, int cols_run, const double (*falling)[16], double T,
                         const double* ci, double* gi, double* gTi) {
  const int cols = C > 0 ? C : cols_run, two_s = 2 * s;
  double pw[32];
  pw[0] = 1.0;
  for (int e = 1; e < two_s; ++e) pw[e] = pw[e - 1] * T;
  double J = 0.0;
  for (int a = s; a < two_s; ++a) {
    const double* ca = ci + a * cols;
    double ga[16];  // read only when gi is set; zeroed otherwise so that gcc sees it set
    for (int k = 0; k < cols; ++k) ga[k] = gi ? gi[a * cols + k] : 0.0;
    for (int b = s; b < two_s; ++b) {
      const int e = a + b - two_s + 1;
      const double q = falling[s][a] * falling[s][b] * pw[e] / e;
      const double* cb = ci + b * cols;
      double dot = 0.0;
      for (int k = 0; k < cols; ++k) dot += ca[k] * cb[k];
      J += q * dot;
      if (gi) {
        const double q2 = 2.0 * falling[s][a] * falling[s][b] * pw[e] / e;
        for (int k = 0; k < cols; ++k) ga[k] += q2 * cb[k];
      }
    }
    if (gi)
      for (int k = 0; k < cols; ++k) gi[a * cols + k] = ga[k];
  }
  if (gTi) {
    // d/dT of int_0^T |z^(s)|^2 = |z^(s)(T)|^2.
    double z[16] = {0.0};
    for (int n = s; n < two_s; ++n) {
      const double f = falling[s][n] * pw[n - s];
      for (int k = 0; k < cols; ++k) z[k] += f * ci[n * cols + k];
    }
    double sq = 0.0;
    for (int k = 0; k < cols; ++k) sq += z[k] * z[k];
    *gTi += sq;
  }
  return J;
}

}  // namespace

double Minco::piece_energy(int i, RowMat* gc, VecX* gT) const {
  const int two_s = 2 * s_;
  const double* ci = c_.data() + static_cast<size_t>(two_s * i) * cols_;
  double* gi = gc ? gc->data() + static_cast<size_t>(two_s * i) * cols_ : nullptr;
  double* gTi = gT ? gT->data() + i : nullptr;
  if (cols_ == 6) return piece_energy_impl<6>(s_, 6, falling_, T_[i], ci, gi, gTi);
  return piece_energy_impl<0>(s_, cols_, falling_, T_[i], ci, gi, gTi);
}

// In piece order, as callers that split the pieces sum them.
double Minco::energy() const {
  double J = 0.0;
  for (int i = 0; i < M_; ++i) J += piece_energy(i, nullptr, nullptr);
  return J;
}

double Minco::add_piece_energy(int i, RowMat& gc, VecX& gT) const {
  return piece_energy(i, &gc, &gT);
}

void Minco::add_energy_gradient(RowMat& gc, VecX& gT) const {
  for (int i = 0; i < M_; ++i) piece_energy(i, &gc, &gT);
}

void Minco::propagate(const RowMat& gc, VecX& gT, RowMat& gq) {
  begin_propagate(gc);
  solve_transposed_in_place(adj_);
  joint_gradient(gq);
  propagate_durations(0, M_, gT);
}

void Minco::begin_propagate(const RowMat& gc) { adj_ = gc; }

void Minco::propagate_columns(int first, int count) {
  solve_some_in_place(adj_, first, count, true);
}

void Minco::joint_gradient(RowMat& gq) const {
  const int two_s = 2 * s_;
  if (gq.rows() != M_ - 1 || gq.cols() != cols_) gq.resize(M_ - 1, cols_);
  for (int i = 0; i + 1 < M_; ++i) gq.row(i) = adj_.row(two_s * i + two_s - 1);
}

// dL/dT_i -= adj_r . (dA_r/dT_i c) for every row r that involves piece i's end; the T-
// derivative of "derivative d of piece i at T_i" is derivative d + 1 there.
void Minco::propagate_durations(int begin, int end, VecX& gT) const {
  if (begin < 0 || end > M_ || gT.size() != M_)
    throw std::invalid_argument("Minco: propagate_durations needs 0 <= begin, end <= pieces "
                                "and gT of one entry per piece");
  double der[kMaxTerms + 1][16];
  for (int i = begin; i < end; ++i) {
    end_derivatives(i, der);
    double acc = 0.0;
    for_each_end_row(s_, M_, i, [&](int row, int d) {
      const double* a2 = adj_.data() + static_cast<size_t>(row) * cols_;
      double dot = 0.0;
      for (int k = 0; k < cols_; ++k) dot += a2[k] * der[d][k];
      acc += dot;
    });
    gT[i] -= acc;
  }
}

void Minco::coefficient_jacobian(RowMat& dc_dq, RowMat& dc_dT) const {
  const int s = s_, two_s = 2 * s_;
  // c = A(T)^-1 b(q) with b linear in q (a 1 at row 2si + 2s - 1 for joint i).
  dc_dq.setZero(n_, std::max(M_ - 1, 0));
  for (int i = 0; i + 1 < M_; ++i) dc_dq(two_s * i + two_s - 1, i) = 1.0;
  if (M_ > 1) solve_in_place(dc_dq);
  // dc/dT_i = -A^-1 (dA/dT_i c): dA/dT_i c is, in every row that reads derivative d of piece i
  // at its end, derivative d + 1 there (the rows as in fill_matrix and propagate).
  dc_dT.setZero(n_, static_cast<Eigen::Index>(M_) * cols_);
  double der[kMaxTerms + 1][16];
  for (int i = 0; i < M_; ++i) {
    end_derivatives(i, der);
    for_each_end_row(s, M_, i, [&](int row, int d) {
      for (int k = 0; k < cols_; ++k) dc_dT(row, i * cols_ + k) = -der[d][k];
    });
  }
  solve_in_place(dc_dT);
}

Minco::Row Minco::evaluate(int piece, double t, int derivative) const {
  const int two_s = 2 * s_;
  Row out = Row::Zero(cols_);
  double tp = 1.0;
  for (int n = derivative; n < two_s; ++n) {
    out += falling_[derivative][n] * tp * c_.row(two_s * piece + n);
    tp *= t;
  }
  return out;
}

}  // namespace omnitraj
