// MINCO for s-integrator chains with any number of columns (6 here: position and sigma).
// The coefficients c of the M pieces follow from the intermediate points q, the durations T
// and the boundary conditions through one banded linear system A(T) c = b(q) of size
// 2sM x 2sM and bandwidth 2s, factorised once per evaluation and shared by all columns; the
// factorisation and the solves visit only the entries that can be non-zero (Sweep).
#pragma once

#include <vector>

#include "core/types.hpp"

namespace omnitraj {

// n! / (n - k)!: the k-th derivative of t^n is falling_factorial(n, k) t^(n-k).
inline double falling_factorial(int n, int k) {
  double r = 1.0;
  for (int i = 0; i < k; ++i) r *= static_cast<double>(n - i);
  return r;
}

class Minco {
 public:
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // One row of z or a derivative; at most 16 columns, no heap allocation.
  using Row = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, 16>;

  // Which entries of the band the LU and its sweeps visit. `pattern`: only those that can be
  // non-zero in L and U, found once per configure by eliminating on the band's non-zero
  // pattern (at s = 4 about 0.4 of the band's multiply-adds in the factorisation and U sweeps,
  // 0.5 in the L sweeps). `band`: every entry of the band, as GCOPTER's banded solver does;
  // the microbench's yardstick keeps it, so that G stays the same workload while the pattern
  // sweeps get faster. Both give the same values (tests/minco_test.cpp compares them).
  enum class Sweep { pattern, band };

  // order s >= 2, pieces M >= 1, columns (dimension of z) >= 1.
  void configure(int order, int pieces, int columns = 6, Sweep sweep = Sweep::pattern);

  // head / tail: s x columns, row k = k-th derivative at the start / end.
  void set_boundary(const RowMat& head, const RowMat& tail);

  // points: (M-1) x columns (z at the joints); durations: M, all > 0.
  void generate(const RowMat& points, const VecX& durations);

  int order() const { return s_; }
  int pieces() const { return M_; }
  int columns() const { return cols_; }
  const VecX& durations() const { return T_; }
  // 2sM x columns; rows 2s*i .. 2s*i+2s-1 are piece i, ascending powers of local time.
  const RowMat& coefficients() const { return c_; }

  // J = sum_i int_0^{T_i} |z^(s)(t)|^2 dt.
  double energy() const;
  // ADDS dJ/dc (holding T) to gc and the explicit dJ/dT_i (holding c) to gT.
  void add_energy_gradient(RowMat& gc, VecX& gT) const;
  // One piece in one pass: returns its energy (energy() is their sum in piece order) and
  // adds its part of add_energy_gradient (its rows of gc and gT[piece] only).
  double add_piece_energy(int piece, RowMat& gc, VecX& gT) const;

  // Chains a cost L(c, T) through c = c(q, T): given gc = dL/dc and gT = explicit dL/dT, writes
  // the total dL/dq into gq ((M-1) x columns) and turns gT into the total dL/dT.
  void propagate(const RowMat& gc, VecX& gT, RowMat& gq);

  // The Jacobian of the coefficients of the last generate(): dc/dq, 2sM x (M-1), the same for
  // every column (A depends on T only; column j: joint j), and dc/dT, 2sM x (M * columns)
  // (column i * columns + k: d c(:, k) / d T_i). Two multi-right-hand-side solves on the one
  // factorisation: for the constrained form's Jacobian.
  void coefficient_jacobian(RowMat& dc_dq, RowMat& dc_dT) const;

  // The two solves in stages, for a caller that splits their columns (independent once A(T)
  // is factorised) and the pieces' durations between threads; the bits are those of
  // generate() and propagate() for any split.
  //   generate(q, T)       = prepare(q, T); solve_columns over a cover of the columns.
  //   propagate(gc, gT, gq) = begin_propagate(gc); propagate_columns over a cover of the
  //                          columns; joint_gradient(gq); propagate_durations over a cover
  //                          of the pieces [0, M).
  // Calls on disjoint columns, or disjoint pieces, may run at the same time.
  void prepare(const RowMat& points, const VecX& durations);  // A(T) factorised, c = b(q)
  void solve_columns(int first, int count);                   // c's columns: A c = b
  void begin_propagate(const RowMat& gc);
  void propagate_columns(int first, int count);
  void joint_gradient(RowMat& gq) const;                       // needs every column solved
  void propagate_durations(int begin, int end, VecX& gT) const;  // pieces [begin, end)
  // k-th derivative of piece i at local time t (0 <= t <= T_i), a row of `columns` values.
  Row evaluate(int piece, double t, int derivative) const;

 private:
  double piece_energy(int piece, RowMat* gc, VecX* gT) const;
  void end_derivatives(int piece, double (*der)[16]) const;
  void fill_matrix();
  void find_pattern();
  template <class F>
  void with_shape(F&& f) const;  // f(the band's or the pattern's shape), by sweep_
  void factorise();
  void solve_in_place(RowMat& rhs) const;            // A x = rhs
  void solve_transposed_in_place(RowMat& rhs) const;  // A^T x = rhs
  void solve_some_in_place(RowMat& x, int first, int count, bool transposed) const;

  // Indices per row (or column) r in idx[off[r] .. off[r + 1]), ascending.
  struct Pattern {
    std::vector<int> off, idx;
  };

  static constexpr int kMaxTerms = 16;  // 2s for s <= 8
  int s_ = 0, M_ = 0, cols_ = 0, n_ = 0, band_ = 0;
  double falling_[kMaxTerms + 1][kMaxTerms] = {};  // falling_[k][n] = n! / (n - k)!
  RowMat head_, tail_, c_, adj_;
  VecX T_;
  // Banded storage: band_(r, c - r + band) for |c - r| <= band, LU in place (no pivoting;
  // the row order in fill_matrix keeps the diagonal non-zero).
  RowMat lu_;
  Sweep sweep_ = Sweep::pattern;
  // Where L and U can be non-zero (Sweep::pattern): L's entries left of the diagonal by row
  // and below it by column, U's right of it by row and above it by column.
  Pattern lower_row_, lower_col_, upper_row_, upper_col_;
  std::vector<int> fill_in_;  // offsets in lu_ of the entries of L and U that A lacks
};

}  // namespace omnitraj
