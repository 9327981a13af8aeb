// Jump point search for find_path's move model. How it works, and why it keeps the cost of the
// shortest path (docs/frontend.md has the same in prose):
//
// Sub-moves. A move's sub-moves keep some of its components and zero the others. Without
// corner cutting a legal move's box holds the boxes of all its sub-moves, so a legal move can
// be replaced by its sub-moves in any order.
//
// Which turns a shortest path needs. Take, among the shortest paths from the start to a cell,
// the one whose sequence of move sizes (1 straight, 2 face diagonal, 3 space diagonal) is
// lexicographically largest. Where it enters x by d from p and leaves by m to n, either m is a
// sub-move of d, or the "preferred route" from p to n is blocked. That route goes sign(d + m)
// first, then the rest (the components where d + m is +-2). It is never longer than d then m,
// and when it is as long it is m then d with m the bigger move (the test
// JumpPointSearch.ThePreferredRouteIsNeverLonger checks all pairs), so an open route would give
// a shorter path or an equally short one with a larger sequence. Hence from x reached by d only
// the sub-moves of d ("natural") and the moves whose preferred route is blocked ("forced") need
// following. All of a route's cells lie in x's 3 x 3 x 3 block.
//
// Jumps. Between two turns the path runs as a space diagonal, then one of its face diagonals,
// then one of that one's straights (any of them may be absent). A straight run stops at a
// blocked cell (nothing found) or at a cell with a forced move or the goal (a jump point, put
// on the open list). A face diagonal runs its two straights from each cell and stops where one
// of them found a jump point (the cell goes on the open list too, to go on along the diagonal
// later), or at a forced move or the goal; a space diagonal runs its three face diagonals and
// three straights likewise. (After a space diagonal no move is ever forced.) Every cell the
// open list holds records the cell it was reached from; the cells between them are the run,
// which moves by sign(to - from) at each step.
//
// Costs and ties. Which moves a cell needs depends on how it was reached, so a cell reached
// again at the same cost adds the new arrival's moves (and is expanded again for them), and a
// lower cost replaces them. Costs are counts of the three kinds of move: 1, sqrt 2 and sqrt 3
// are linearly independent over the rationals, so equal costs are equal counts, without
// rounding. The heuristic is the larger of the 26-connected distance without obstacles and
// the distance between the grid's columns in the plane (frontend/column_distance.hpp), both
// admissible and consistent, so the cost returned is the shortest path's. Where obstacles span
// the grid's height the second is much the larger, and few cells have f below the path's cost:
// on the paper's maps the search expands a median of 135 jump points, against 15 000 with the
// first alone.
//
// Speed. Straight runs are tested 64 cells at a time on bit rows of the free cells along each
// axis (built per search from the grid). The cells beside a run decide whether a move is
// forced: one is exactly when some move q across the run (one of the 8 in the plane across
// it) is legal within that plane at the cell and was not at the one before. Diagonal runs
// leave notes in the cells they pass and stop where an earlier run already did their work at
// no higher cost (Search::seen). The open list is a radix heap (frontend/radix_heap.hpp): it
// pops in the same order as one heap of all entries, for less per pop.
#include "frontend/jump_point_search.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "frontend/column_distance.hpp"
#include "frontend/radix_heap.hpp"

namespace omnitraj {
namespace {

// Moves and neighbours are numbered as in path_search.cpp: n = (dz+1)*9 + (dy+1)*3 + (dx+1),
// less one above the cell itself (13), so 0..25.
int number(int dx, int dy, int dz) {
  const int n = (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1);
  return n < 13 ? n : n - 1;
}
int number(const std::array<int, 3>& d) { return number(d[0], d[1], d[2]); }

constexpr double kSqrt2 = 1.4142135623730951, kSqrt3 = 1.7320508075688772;

// (1, 0, 1) and (0, 0, 1) are sub-moves of (1, -1, 1).
bool is_sub_move(const std::array<int, 3>& m, const std::array<int, 3>& d) {
  for (int i = 0; i < 3; ++i)
    if (m[i] != 0 && m[i] != d[i]) return false;
  return true;
}

struct ForcedCandidate {
  int move;
  std::uint32_t need;   // neighbours of x the move needs free (it is legal)
  std::uint32_t route;  // neighbours of x the preferred route from the parent needs free
};

struct MoveInfo {
  std::array<int, 3> d{};
  int kind = 0;               // nonzero components: 1 straight, 2 face diagonal, 3 space diagonal
  std::uint32_t need = 0;     // the cells of its box, as neighbours of the cell it leaves
  std::uint32_t natural = 0;  // its sub-moves, itself included
  std::array<int, 6> subs{};  // its sub-moves other than itself: face diagonals first
  int n_subs = 0;
  std::array<ForcedCandidate, 26> forced{};
  int n_forced = 0;
};

std::array<MoveInfo, 26> make_moves() {
  std::array<MoveInfo, 26> moves{};
  std::array<std::array<int, 3>, 26> delta{};
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) delta[number(dx, dy, dz)] = {dx, dy, dz};
  // The cells of the box a move `a` spans from the cell at offset `from` (relative to x), as
  // neighbours of x; x itself (offset 0) is left out: it is free.
  auto box = [](const std::array<int, 3>& from, const std::array<int, 3>& a) {
    std::uint32_t mask = 0;
    for (int i = 0; i <= std::abs(a[0]); ++i)
      for (int j = 0; j <= std::abs(a[1]); ++j)
        for (int k = 0; k <= std::abs(a[2]); ++k) {
          if (!i && !j && !k) continue;
          const std::array<int, 3> c{from[0] + i * a[0], from[1] + j * a[1], from[2] + k * a[2]};
          if (c[0] || c[1] || c[2]) mask |= 1u << number(c);
        }
    return mask;
  };
  for (int n = 0; n < 26; ++n) {
    MoveInfo& mi = moves[n];
    mi.d = delta[n];
    mi.kind = std::abs(mi.d[0]) + std::abs(mi.d[1]) + std::abs(mi.d[2]);
    mi.need = box({0, 0, 0}, mi.d);
    for (int kind = 2; kind >= 1; --kind)
      for (int m = 0; m < 26; ++m) {
        const int mk = std::abs(delta[m][0]) + std::abs(delta[m][1]) + std::abs(delta[m][2]);
        if (mk == kind && mk < mi.kind && is_sub_move(delta[m], mi.d)) mi.subs[mi.n_subs++] = m;
      }
    for (int m = 0; m < 26; ++m)
      if (is_sub_move(delta[m], mi.d)) mi.natural |= 1u << m;
  }
  // Forced candidates of arriving at x by move d (from the parent p = x - d) and leaving by a
  // move m that is not a sub-move of d: m is forced when it is legal and its preferred route
  // from p (sign(d + m), then the rest) is blocked.
  for (int dn = 0; dn < 26; ++dn) {
    MoveInfo& mi = moves[dn];
    const auto& d = mi.d;
    for (int m = 0; m < 26; ++m) {
      if (mi.natural >> m & 1u) continue;
      std::array<int, 3> D{}, a{}, b{};
      for (int i = 0; i < 3; ++i) {
        D[i] = d[i] + delta[m][i];
        a[i] = (D[i] > 0) - (D[i] < 0);
        b[i] = D[i] - a[i];
      }
      if (!D[0] && !D[1] && !D[2]) continue;  // back to p
      const std::array<int, 3> p{-d[0], -d[1], -d[2]};
      std::uint32_t route = box(p, a);
      if (b[0] || b[1] || b[2]) route |= box({p[0] + a[0], p[1] + a[1], p[2] + a[2]}, b);
      mi.forced[mi.n_forced++] = {m, moves[m].need, route};
    }
  }
  return moves;
}

const std::array<MoveInfo, 26>& moves() {
  static const std::array<MoveInfo, 26> table = make_moves();
  return table;
}

// A path cost as counts of straight, face-diagonal and space-diagonal moves. 1, sqrt 2 and
// sqrt 3 are linearly independent over the rationals, so two costs are equal exactly when
// their counts are: ties between paths are recognised without rounding.
struct Cost {
  std::uint32_t n[3] = {0, 0, 0};
  double value() const { return n[0] + kSqrt2 * n[1] + kSqrt3 * n[2]; }
  bool operator==(const Cost& o) const {
    return n[0] == o.n[0] && n[1] == o.n[1] && n[2] == o.n[2];
  }
  Cost plus(int kind, std::uint32_t k) const {
    Cost c = *this;
    c.n[kind - 1] += k;
    return c;
  }
};

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct Node {
  std::uint32_t cell;    // storage index
  std::uint32_t parent;  // storage index of the cell it was reached from (kNone: the start)
  Cost g;
  std::uint32_t mask;  // moves queued from this cell at cost g (scanned or still to scan)
  std::uint32_t todo;  // moves still to scan
  bool queued;         // on the open list (its entry there has f = g.value() + h)
  double h;
};

// A map from storage index to a value, by open addressing (at most half full, linear probes
// from a multiplicative hash): the nodes' ids, and the diagonal runs' notes. Both are keyed by
// the few cells a search touches; an array over every grid cell would have to be cleared (the
// notes' dense array cost the first search of a process 40 ms of page faults on the paper's
// maps, against 1.5 ms for the search).
template <class Value, Value kAbsent>
class CellTable {
 public:
  // Empties the table, sized for `expected` entries.
  void reset(std::size_t expected) {
    int log_size = 12;
    while ((std::size_t{1} << log_size) < 2 * (expected + 1)) ++log_size;
    slots_.assign(std::size_t{1} << log_size, Slot{kNone, kAbsent});
    shift_ = 64 - log_size;
    count_ = 0;
  }
  std::size_t size() const { return count_; }
  // The value of `cell`, kAbsent if it has none yet (its slot is then kept for it).
  Value& at(std::uint32_t cell) {
    if (2 * (count_ + 1) > slots_.size()) grow();
    Slot& slot = slots_[probe(cell)];
    if (slot.cell == kNone) slot.cell = cell, ++count_;
    return slot.value;
  }
  Value find(std::uint32_t cell) const { return slots_[probe(cell)].value; }
  void prefetch(std::uint32_t cell) const { __builtin_prefetch(&slots_[home(cell)]); }

 private:
  struct Slot {
    std::uint32_t cell;  // kNone: empty
    Value value;
  };
  std::size_t home(std::uint32_t cell) const {
    return (cell * std::uint64_t{0x9E3779B97F4A7C15u}) >> shift_;
  }
  std::size_t probe(std::uint32_t cell) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = home(cell);; i = (i + 1) & mask)
      if (slots_[i].cell == kNone || slots_[i].cell == cell) return i;
  }
  void grow() {
    std::vector<Slot> old(2 * slots_.size(), Slot{kNone, kAbsent});
    old.swap(slots_);
    --shift_;
    for (const Slot& slot : old)
      if (slot.cell != kNone) slots_[probe(slot.cell)] = slot;
  }

  std::vector<Slot> slots_;
  int shift_ = 52;
  std::size_t count_ = 0;
};
using NodeIds = CellTable<std::uint32_t, kNone>;
using CellNotes = CellTable<std::uint64_t, 0>;  // 0: no note (a note's lowest bit is 1)

// 64 x 64 bit matrix transposed in place: bit j of a[i] goes to bit i of a[j]. Stage j swaps
// the j x j blocks off the diagonal of every 2j x 2j block. The stages are written out with
// their shifts constant so that the compiler runs each one's inner loop on vector registers.
template <int J>
inline void transpose_stage(std::uint64_t* a, std::uint64_t m) {
  for (int k0 = 0; k0 < 64; k0 += 2 * J)
    for (int k = k0; k < k0 + J; ++k) {
      const std::uint64_t t = ((a[k] >> J) ^ a[k + J]) & m;
      a[k] ^= t << J;
      a[k + J] ^= t;
    }
}
void transpose64(std::uint64_t* a) {
  transpose_stage<32>(a, 0x00000000FFFFFFFFull);
  transpose_stage<16>(a, 0x0000FFFF0000FFFFull);
  transpose_stage<8>(a, 0x00FF00FF00FF00FFull);
  transpose_stage<4>(a, 0x0F0F0F0F0F0F0F0Full);
  transpose_stage<2>(a, 0x3333333333333333ull);
  transpose_stage<1>(a, 0x5555555555555555ull);
}

// The free cells of the storage (border included) as bits, in rows along one axis: row (u, v)
// holds the cells (t, u, v) for axis x, with (u, v) = (y, z); (x, z) for axis y; (x, y) for
// axis z. Bit t of a row is 1 when cell t of the row is free; the bits past the row's end are 0.
struct AxisBits {
  std::vector<std::uint64_t> words;
  int per_row = 0;          // words per row
  std::ptrdiff_t du = 0;    // words from row (u, v) to (u + 1, v)
  std::ptrdiff_t dv = 0;    // and to (u, v + 1)
};

// Builds the three: x by packing the storage's bytes, y and z by transposing 64 x 64 blocks of x.
void build_bits(const OccupancyGrid& grid, std::array<AxisBits, 3>& bits) {
  const auto& dims = grid.dims();
  const int X = dims[0] + 2, Y = dims[1] + 2, Z = dims[2] + 2;
  const std::uint8_t* cells = grid.cells();
  AxisBits& bx = bits[0];
  AxisBits& by = bits[1];
  AxisBits& bz = bits[2];
  bx.per_row = (X + 63) / 64, by.per_row = (Y + 63) / 64, bz.per_row = (Z + 63) / 64;
  bx.du = bx.per_row, bx.dv = std::ptrdiff_t{Y} * bx.per_row;
  by.du = by.per_row, by.dv = std::ptrdiff_t{X} * by.per_row;
  bz.du = bz.per_row, bz.dv = std::ptrdiff_t{X} * bz.per_row;
  bx.words.resize(std::size_t{1} * Y * Z * bx.per_row);
  by.words.resize(std::size_t{1} * X * Z * by.per_row);
  bz.words.resize(std::size_t{1} * X * Y * bz.per_row);
  for (std::size_t row = 0; row < std::size_t{1} * Y * Z; ++row) {
    const std::uint8_t* src = cells + row * X;
    std::uint64_t* dst = bx.words.data() + row * bx.per_row;
    for (int w = 0; w < bx.per_row; ++w) {
      const int begin = 64 * w, end = std::min(X, begin + 64);
      std::uint64_t word = 0;
      int t = begin;
#if defined(__SSE2__)
      const __m128i zero = _mm_setzero_si128();
      for (; t + 16 <= end; t += 16) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + t));
        const auto free16 = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero)));
        word |= std::uint64_t{free16} << (t - begin);
      }
      // The row's last cells: the 16 bytes that end with them (the row before supplies the
      // rest, except at the storage's start), shifted to drop the bytes that are not its.
      if (t < end && row * X + end >= 16) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + end - 16));
        const auto free16 = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero)));
        word |= std::uint64_t{free16 >> (16 - (end - t))} << (t - begin);
        t = end;
      }
#endif
      for (; t < end; ++t) word |= std::uint64_t{src[t] == 0} << (t - begin);
      dst[w] = word;
    }
  }
  std::uint64_t a[64];
  for (int z = 0; z < Z; ++z)  // layer z: rows y of x-bits -> rows x of y-bits
    for (int wy = 0; wy < by.per_row; ++wy)
      for (int wx = 0; wx < bx.per_row; ++wx) {
        for (int i = 0; i < 64; ++i) {
          const int y = 64 * wy + i;
          a[i] = y < Y ? bx.words[(std::size_t{1} * z * Y + y) * bx.per_row + wx] : 0;
        }
        transpose64(a);
        for (int i = 0; i < 64 && 64 * wx + i < X; ++i)
          by.words[(std::size_t{1} * z * X + 64 * wx + i) * by.per_row + wy] = a[i];
      }
  if (Z <= 32) {
    // Half a transpose's rows would be zero: two x-words go through one, the second in rows
    // 32 to 63, so that the high halves of the results are the z-bits of its cells.
    for (int y = 0; y < Y; ++y)
      for (int wx = 0; wx < bx.per_row; wx += 2) {
        for (int i = 0; i < 32; ++i) {
          const std::size_t src = (std::size_t{1} * i * Y + y) * bx.per_row + wx;
          a[i] = i < Z ? bx.words[src] : 0;
          a[32 + i] = i < Z && wx + 1 < bx.per_row ? bx.words[src + 1] : 0;
        }
        transpose64(a);
        for (int i = 0; i < 64; ++i) {
          const int x0 = 64 * wx + i, x1 = x0 + 64;
          if (x0 < X) bz.words[std::size_t{1} * y * X + x0] = a[i] & 0xFFFFFFFFull;
          if (x1 < X) bz.words[std::size_t{1} * y * X + x1] = a[i] >> 32;
        }
      }
    return;
  }
  for (int y = 0; y < Y; ++y)  // plane y: rows z of x-bits -> rows x of z-bits
    for (int wz = 0; wz < bz.per_row; ++wz)
      for (int wx = 0; wx < bx.per_row; ++wx) {
        for (int i = 0; i < 64; ++i) {
          const int z = 64 * wz + i;
          a[i] = z < Z ? bx.words[(std::size_t{1} * z * Y + y) * bx.per_row + wx] : 0;
        }
        transpose64(a);
        for (int i = 0; i < 64 && 64 * wx + i < X; ++i)
          bz.words[(std::size_t{1} * y * X + 64 * wx + i) * bz.per_row + wz] = a[i];
      }
}

// open[c] = 1 where column c (x + X y, storage coordinates) has a free cell: its row of z
// bits is not all zero. Returns how many do.
std::size_t mark_open_columns(const AxisBits& bz, std::vector<std::uint8_t>& open) {
  open.assign(bz.words.size() / bz.per_row, 0);
  std::size_t count = 0;
  for (std::size_t c = 0; c < open.size(); ++c) {
    std::uint64_t any = 0;
    for (int w = 0; w < bz.per_row; ++w) any |= bz.words[c * bz.per_row + w];
    open[c] = any != 0;
    count += any != 0;
  }
  return count;
}

class Search {
 public:
  Search(const OccupancyGrid& grid, std::size_t start, std::size_t goal,
         const std::array<AxisBits, 3>& bits, std::vector<Node>& nodes,
         const ColumnDistance* columns, RadixHeap& open, NodeIds& ids,
         CellNotes& notes)
      : grid_(grid), blk_(grid.cells()), goal_(goal), mv_(moves()), bits_(bits), columns_(columns),
        nodes_(nodes), open_(open), ids_(ids), notes_(notes) {
    const auto& dims = grid.dims();
    size_ = {dims[0] + 2, dims[1] + 2, dims[2] + 2};
    goal_at_ = at(goal);
    for (int n = 0; n < 26; ++n) step_[n] = grid.offset(mv_[n].d[0], mv_[n].d[1], mv_[n].d[2]);
    for (int n = 0; n < 26; ++n) {
      const MoveInfo& mi = mv_[n];
      int j = 0;
      for (int q = 0; q < 26; ++q)
        if (mi.need >> q & 1u) box_[n][j++] = step_[q];
      if (mi.kind == 1) {
        // The 8 moves q across the run, in the order of `legal` in straight(): +u, -u, +v, -v,
        // (+u, +v), (+u, -v), (-u, +v), (-u, -v); as moves of their own and with this one.
        const int a = mi.d[0] ? 0 : mi.d[1] ? 1 : 2;
        const int ua = a == 0 ? 1 : 0, va = a == 2 ? 1 : 2;
        axis_[n] = a;
        const int qs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
        for (int i = 0; i < 8; ++i) {
          std::array<int, 3> q{0, 0, 0};
          q[ua] = qs[i][0], q[va] = qs[i][1];
          across_[n][i][0] = number(q);
          q[a] = mi.d[a];
          across_[n][i][1] = number(q);
        }
      }
      if (mi.kind == 2) {
        // The forced test of a face diagonal looks at the two layers beside its plane.
        int axis = 0;
        while (mi.d[axis]) ++axis;
        const MoveInfo& u = mv_[mi.subs[0]];
        const MoveInfo& v = mv_[mi.subs[1]];
        for (int s = 0; s < 2; ++s) {
          std::array<int, 3> e{0, 0, 0};
          e[axis] = s ? 1 : -1;
          auto off = [&](const std::array<int, 3>& back) {
            return grid.offset(e[0] - back[0], e[1] - back[1], e[2] - back[2]);
          };
          side_[n][s][0] = grid.offset(e[0], e[1], e[2]);
          side_[n][s][1] = off(mi.d);
          side_[n][s][2] = off(u.d);
          side_[n][s][3] = off(v.d);
        }
      }
    }
    // The tables start large enough for as many entries as the thread's last search made
    // (searches on one map size make about as many): each doubling rehashes every entry.
    ids_.reset(nodes_.size());
    notes_.reset(notes_.size());
    nodes_.clear();
    open_.reset(heuristic(at(start)));
    reach(start, at(start), Cost{}, kNone, (1u << 26) - 1, 0);
  }

  JumpPointResult run() {
    JumpPointResult r;
    while (!open_.empty()) {
      const RadixHeap::Entry e = open_.pop();
      const std::uint32_t id = e.id;
      // The next node is fetched from memory while this one is expanded.
      if (const RadixHeap::Entry* next = open_.peek()) __builtin_prefetch(&nodes_[next->id]);
      if (!nodes_[id].queued || e.f != nodes_[id].g.value() + nodes_[id].h) continue;  // stale
      nodes_[id].queued = false;
      ++r.expanded;
      if (nodes_[id].cell == goal_) {
        r.found = true;
        break;
      }
      const std::size_t cell = nodes_[id].cell;
      const Cost g = nodes_[id].g;
      const std::array<int, 3> p = at(cell);
      std::uint32_t todo = nodes_[id].todo;
      nodes_[id].todo = 0;
      while (todo) {
        const int m = __builtin_ctz(todo);
        todo &= todo - 1;
        scan(cell, p, g, m);
      }
    }
    r.scanned = scanned_;
    if (r.found) r.cells = cells_to(goal_);
    return r;
  }

 private:
  // Storage coordinates (0 .. dims + 1) of a storage index.
  std::array<int, 3> at(std::size_t idx) const {
    const std::size_t xy = std::size_t{1} * size_[0] * size_[1];
    const auto z = static_cast<int>(idx / xy);
    const std::size_t r = idx - xy * z;
    return {static_cast<int>(r % size_[0]), static_cast<int>(r / size_[0]), z};
  }

  bool scan(std::size_t from, const std::array<int, 3>& p, const Cost& g, int m) {
    switch (mv_[m].kind) {
      case 1: return straight(from, p, g, m);
      case 2: return face_diagonal(from, p, g, m);
      default: return space_diagonal(from, p, g, m);
    }
  }

  // The moves forced at free cell c reached by move d (see make_moves).
  std::uint32_t forced_moves(std::size_t c, int d) const {
    std::uint32_t free_cells = 0;
    for (int n = 0; n < 26; ++n) free_cells |= std::uint32_t{!blk_[c + step_[n]]} << n;
    std::uint32_t out = 0;
    const MoveInfo& mi = mv_[d];
    for (int k = 0; k < mi.n_forced; ++k) {
      const ForcedCandidate& fc = mi.forced[k];
      if (!(fc.need & ~free_cells) && (fc.route & ~free_cells)) out |= 1u << fc.move;
    }
    return out;
  }

  // Straight: along m until a blocked cell (nothing found) or a cell where a move is forced or
  // the goal (a jump point, reached), 64 cells at a time: a move is forced at a cell of the run
  // exactly when some move q across it is legal there within the plane across the run and was
  // not at the cell before (as "q legal" is a row of bits, that is its rising edges).
  bool straight(std::size_t from, const std::array<int, 3>& p, const Cost& g0, int m) {
    const int a = axis_[m];
    const bool forward = mv_[m].d[a] > 0;
    const AxisBits& bits = bits_[a];
    const int ua = a == 0 ? 1 : 0, va = a == 2 ? 1 : 2;
    const std::uint64_t* row =
        bits.words.data() + (std::size_t{1} * p[va] * size_[ua] + p[ua]) * bits.per_row;
    const std::ptrdiff_t du = bits.du, dv = bits.dv;
    const int t0 = p[a];
    const int goal_t = goal_at_[ua] == p[ua] && goal_at_[va] == p[va] ? goal_at_[a] : -1;
    // Legal in-plane moves at the 64 cells of word w: 4 straight, 4 diagonal (their boxes).
    auto legal = [&](int w, std::uint64_t* L) {
      const std::uint64_t* r = row + w;
      const std::uint64_t up = r[du], un = r[-du], vp = r[dv], vn = r[-dv];
      L[0] = up, L[1] = un, L[2] = vp, L[3] = vn;
      L[4] = up & vp & r[du + dv];
      L[5] = up & vn & r[du - dv];
      L[6] = un & vp & r[-du + dv];
      L[7] = un & vn & r[-du - dv];
    };
    // The first word needs no carry from the one before: its cells up to t0 are not looked at.
    std::uint64_t before[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    int w = t0 >> 6;
    std::uint64_t ahead = forward ? (~std::uint64_t{0} << (t0 & 63)) << 1
                                  : (std::uint64_t{1} << (t0 & 63)) - 1;
    const std::ptrdiff_t st = step_[m];
    const auto& across = across_[m];
    for (;; w += forward ? 1 : -1, ahead = ~std::uint64_t{0}) {
      std::uint64_t L[8], rise[8];
      legal(w, L);
      std::uint64_t forced = 0;
      for (int i = 0; i < 8; ++i) {
        const std::uint64_t prev =
            forward ? (L[i] << 1) | (before[i] >> 63) : (L[i] >> 1) | (before[i] << 63);
        rise[i] = L[i] & ~prev;
        forced |= rise[i];
        before[i] = L[i];
      }
      const std::uint64_t own = row[w];
      std::uint64_t stop = (~own | forced) & ahead;
      if (goal_t >= 0 && goal_t >> 6 == w) stop |= std::uint64_t{1} << (goal_t & 63) & ahead;
      if (!stop) continue;
      const int b = forward ? __builtin_ctzll(stop) : 63 - __builtin_clzll(stop);
      const auto k = static_cast<std::uint32_t>(forward ? 64 * w + b - t0 : t0 - 64 * w - b);
      if (!(own >> b & 1)) {
        scanned_ += k - 1;
        return false;
      }
      scanned_ += k;
      const std::size_t c = from + st * static_cast<std::ptrdiff_t>(k);
      ids_.prefetch(static_cast<std::uint32_t>(c));  // for reach() below
      // The forced moves (the same as forced_moves(c, m)): across by each q that became legal
      // here; and on along the run and across by q, where that move is legal (the next cell
      // and its q-box free). Moving back and across is never forced.
      std::uint32_t f = 0;
      int nb = b + (forward ? 1 : -1);
      std::uint64_t next_L[8], next_own;
      if (nb >= 0 && nb < 64) {
        std::copy(L, L + 8, next_L);
        next_own = own;
      } else {
        const int nw = w + (forward ? 1 : -1);
        legal(nw, next_L);
        next_own = row[nw];
        nb &= 63;
      }
      const bool next_free = next_own >> nb & 1;
      for (int i = 0; i < 8; ++i)
        if (rise[i] >> b & 1) {
          f |= 1u << across[i][0];
          if (next_free && (next_L[i] >> nb & 1)) f |= 1u << across[i][1];
        }
      assert(c == goal_ || f == forced_moves(c, m));
      std::array<int, 3> pc = p;
      pc[a] += forward ? static_cast<int>(k) : -static_cast<int>(k);
      reach(c, pc, g0.plus(1, k), static_cast<std::uint32_t>(from), mv_[m].natural | f, 0);
      return true;
    }
  }

  // Face diagonal: along m while its box is free; at each cell the two straight runs of its
  // components. The cell is a jump point when one of them reached one (they are put on the
  // open list with this cell as parent, and the cell keeps only m itself to scan), or when a
  // move out of the plane is forced, or it is the goal.
  bool face_diagonal(std::size_t from, std::array<int, 3> p, const Cost& g0, int m) {
    const MoveInfo& mi = mv_[m];
    const int u = mi.subs[0], v = mi.subs[1];
    const std::ptrdiff_t st = step_[m], su = step_[u], sv = step_[v];
    const auto& side = side_[m];
    const auto parent = static_cast<std::uint32_t>(from);
    std::size_t c = from;
    for (std::uint32_t k = 1;; ++k) {
      if (blk_[c + su] | blk_[c + sv] | blk_[c + st]) return false;
      c += st;
      for (int i = 0; i < 3; ++i) p[i] += mi.d[i];
      ++scanned_;
      const Cost g = g0.plus(2, k);
      if (c == goal_) {
        reach(c, p, g, parent, 0, 0);
        return true;
      }
      // A forced move leaves the plane to a side whose cell next to c is free while one of the
      // three cells next to the parent's part of the box is blocked.
      bool maybe = false;
      for (int s = 0; s < 2; ++s)
        maybe |= !blk_[c + side[s][0]] &&
                 (blk_[c + side[s][1]] | blk_[c + side[s][2]] | blk_[c + side[s][3]]);
      if (maybe) {
        const std::uint32_t f = forced_moves(c, m);
        if (f) {
          reach(c, p, g, parent, mi.natural | f, 0);
          return true;
        }
      }
      if (seen(c, g, m)) return false;
      notes_.prefetch(static_cast<std::uint32_t>(c + st));
      // A straight run whose first cell is blocked finds nothing (about one in eight here).
      bool found = false;
      if (!blk_[c + su]) found |= straight(c, p, g, u);
      if (!blk_[c + sv]) found |= straight(c, p, g, v);
      if (found) {
        reach(c, p, g, parent, mi.natural, mi.natural & ~(1u << m));
        return true;
      }
    }
  }

  // Space diagonal: along m while its box is free; at each cell the three face-diagonal and
  // three straight runs of its sub-moves. No move is ever forced after a space diagonal (its
  // preferred routes run inside boxes already known free).
  bool space_diagonal(std::size_t from, std::array<int, 3> p, const Cost& g0, int m) {
    const MoveInfo& mi = mv_[m];
    const auto& bx = box_[m];
    const std::ptrdiff_t st = step_[m];
    const auto parent = static_cast<std::uint32_t>(from);
    std::size_t c = from;
    for (std::uint32_t k = 1;; ++k) {
      if (blk_[c + bx[0]] | blk_[c + bx[1]] | blk_[c + bx[2]] | blk_[c + bx[3]] |
          blk_[c + bx[4]] | blk_[c + bx[5]] | blk_[c + bx[6]])
        return false;
      c += st;
      for (int i = 0; i < 3; ++i) p[i] += mi.d[i];
      ++scanned_;
      const Cost g = g0.plus(3, k);
      if (c == goal_) {
        reach(c, p, g, parent, 0, 0);
        return true;
      }
      if (seen(c, g, m)) return false;
      notes_.prefetch(static_cast<std::uint32_t>(c + st));
      bool found = false;
      for (int j = 0; j < mi.n_subs; ++j) found |= scan(c, p, g, mi.subs[j]);
      if (found) {
        reach(c, p, g, parent, mi.natural, mi.natural & ~(1u << m));
        return true;
      }
    }
  }

  // Diagonal runs leave a note at each cell they pass, before its sub-runs: the cost they
  // reached it at (the three counts, 18 bits each) and their move, above a bit that is 1.
  // A later run into the cell at a higher cost, or at the same cost by a move whose sub-moves
  // are among the noted move's, would only repeat that work (or do it more expensively, off
  // every shortest path): it stops there. A cell that is a jump point has been dealt with
  // before (its forced moves, the goal), so the note covers all that a run does there.
  bool seen(std::size_t c, const Cost& g, int m) {
    constexpr std::uint32_t kMax = (1u << 18) - 1;
    if (g.n[0] > kMax || g.n[1] > kMax || g.n[2] > kMax) return false;  // too long to note
    const std::uint64_t note = (std::uint64_t{g.n[0]} | std::uint64_t{g.n[1]} << 18 |
                                std::uint64_t{g.n[2]} << 36) << 10 |
                               std::uint64_t(m) << 5 | 1;
    std::uint64_t& old = notes_.at(static_cast<std::uint32_t>(c));
    if (old) {
      const std::uint64_t counts = old >> 10;
      const Cost o{{static_cast<std::uint32_t>(counts & kMax),
                    static_cast<std::uint32_t>(counts >> 18 & kMax),
                    static_cast<std::uint32_t>(counts >> 36)}};
      if (o == g) return !(mv_[m].natural & ~mv_[old >> 5 & 31].natural);
      if (o.value() < g.value()) return true;
    }
    old = note;
    return false;
  }

  double heuristic(const std::array<int, 3>& c) const {
    const int x = std::abs(c[0] - goal_at_[0]), y = std::abs(c[1] - goal_at_[1]),
              z = std::abs(c[2] - goal_at_[2]);
    const int hi = std::max({x, y, z}), lo = std::min({x, y, z}), mid = x + y + z - hi - lo;
    const double free_space = hi + (kSqrt2 - 1.0) * mid + (kSqrt3 - kSqrt2) * lo;
    if (!columns_) return free_space;
    return std::max(free_space, (*columns_)[std::size_t{1} * c[1] * size_[0] + c[0]]);
  }

  // Records that `cell` (at storage coordinates c) is reached at cost g from `parent`, to scan
  // the moves `succ` from it of which `done` were scanned already. A lower cost replaces the
  // record (and reopens a cell already expanded); an equal cost adds its moves, since which
  // moves a cell needs depends on how it was reached.
  void reach(std::size_t cell, const std::array<int, 3>& c, const Cost& g, std::uint32_t parent,
             std::uint32_t succ, std::uint32_t done) {
    std::uint32_t& cell_id = ids_.at(static_cast<std::uint32_t>(cell));  // kNone: a new node
    if (cell_id == kNone) {
      cell_id = static_cast<std::uint32_t>(nodes_.size());
      const std::uint32_t todo = succ & ~done;
      nodes_.push_back({static_cast<std::uint32_t>(cell), parent, g, succ, todo, false,
                        heuristic(c)});
      // With no move left to scan only the goal is queued: popping it ends the search.
      if (todo || cell == goal_) push(cell_id);
      return;
    }
    const std::uint32_t id = cell_id;
    Node& nd = nodes_[id];
    if (g == nd.g) {
      const std::uint32_t add = succ & ~nd.mask;
      nd.mask |= succ;
      nd.todo |= add & ~done;
      if (nd.todo && !nd.queued) push(id);
      return;
    }
    if (!(g.value() < nd.g.value())) return;
    nd.g = g;
    nd.parent = parent;
    nd.mask = succ;
    nd.todo = succ & ~done;
    if (nd.queued || nd.todo || cell == goal_) push(id);  // a queued node's old entry goes stale
  }

  void push(std::uint32_t id) {
    Node& nd = nodes_[id];
    nd.queued = true;
    open_.push({nd.g.value() + nd.h, static_cast<float>(nd.h), id});
  }

  // The cells from the start to `cell`: the jump points by their parents, and between two of
  // them the run the scan took, which is the one that moves along sign(to - from) at each step
  // (a scan goes along a move, then one of its sub-moves, then one of that one's).
  std::vector<std::size_t> cells_to(std::size_t cell) const {
    std::vector<std::size_t> jumps;
    for (std::uint32_t c = static_cast<std::uint32_t>(cell); c != kNone;) {
      jumps.push_back(c);
      c = nodes_[ids_.find(c)].parent;
    }
    std::reverse(jumps.begin(), jumps.end());
    std::vector<std::size_t> out{jumps.front()};
    for (std::size_t j = 1; j < jumps.size(); ++j) {
      auto a = grid_.cell_at(jumps[j - 1]);
      const auto b = grid_.cell_at(jumps[j]);
      std::size_t idx = jumps[j - 1];
      while (a != b) {
        int d[3];
        for (int i = 0; i < 3; ++i) {
          d[i] = (b[i] > a[i]) - (b[i] < a[i]);
          a[i] += d[i];
        }
        idx += grid_.offset(d[0], d[1], d[2]);
        out.push_back(idx);
      }
    }
    return out;
  }

  const OccupancyGrid& grid_;
  const std::uint8_t* blk_;
  std::size_t goal_;
  const std::array<MoveInfo, 26>& mv_;
  const std::array<AxisBits, 3>& bits_;
  const ColumnDistance* columns_;  // null: no column is closed, the bound would add nothing
  std::array<int, 3> size_{};     // of the storage
  std::array<int, 3> goal_at_{};  // storage coordinates
  std::array<std::ptrdiff_t, 26> step_{};
  std::array<int, 26> axis_{};                           // straight moves: their axis
  std::array<std::array<std::array<int, 2>, 8>, 26> across_{};  // and the moves across
  std::array<std::array<std::ptrdiff_t, 7>, 26> box_{};  // the cells of each move's box
  std::array<std::array<std::array<std::ptrdiff_t, 4>, 2>, 26> side_{};  // face diagonals
  std::size_t scanned_ = 0;
  std::vector<Node>& nodes_;
  RadixHeap& open_;
  NodeIds& ids_;
  CellNotes& notes_;
};

}  // namespace

JumpPointResult jump_point_search(const OccupancyGrid& grid, std::size_t start,
                                  std::size_t goal) {
  thread_local std::array<AxisBits, 3> bits;
  thread_local std::vector<Node> nodes;
  thread_local RadixHeap open;
  thread_local NodeIds ids;
  build_bits(grid, bits);
  // The columns' distance bound, unless every column inside the border has a free cell (then
  // it is the straight line's in the plane, never above the 26-connected one).
  thread_local std::vector<std::uint8_t> open_columns;
  thread_local ColumnDistance columns;
  const auto& dims = grid.dims();
  const int X = dims[0] + 2, Y = dims[1] + 2;
  const std::size_t inner_columns = std::size_t{1} * dims[0] * dims[1];
  const bool bounded = mark_open_columns(bits[2], open_columns) < inner_columns;
  if (bounded) columns.compute(open_columns.data(), X, Y, goal % open_columns.size());
  thread_local CellNotes notes;
  Search search(grid, start, goal, bits, nodes, bounded ? &columns : nullptr, open, ids, notes);
  return search.run();
}

}  // namespace omnitraj
