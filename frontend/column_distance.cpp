#include "frontend/column_distance.hpp"

#include <limits>

namespace omnitraj {

// Dijkstra's algorithm with one first-in-first-out queue per step cost. Columns are taken in
// order of distance, so each queue receives its keys (distance + its step's cost) in order,
// and the least key waiting is at the head of one of the two: no heap. An entry whose column
// was taken already (by a shorter entry, which came out first) is skipped.
void ColumnDistance::compute(const std::uint8_t* open, int X, int Y, std::size_t goal_column) {
  constexpr double kSqrt2 = 1.4142135623730951;
  const std::size_t n = std::size_t{1} * X * Y;
  bound_.assign(n, std::numeric_limits<double>::infinity());  // the distances, until the end
  done_.assign(n, 0);
  for (auto& q : queue_) q.clear();
  // The four straight neighbours are looked at once: a diagonal step needs the two beside it
  // open, which they are among.
  const std::ptrdiff_t side[4] = {1, -1, X, -X};        // +x, -x, +y, -y
  const int pair[4][2] = {{0, 2}, {0, 3}, {1, 2}, {1, 3}};  // the diagonals, by their sides
  bound_[goal_column] = 0.0;
  queue_[0].push_back({0.0, static_cast<std::uint32_t>(goal_column)});
  std::size_t head[2] = {0, 0};
  for (;;) {
    for (int k = 0; k < 2; ++k)
      while (head[k] < queue_[k].size() && done_[queue_[k][head[k]].second]) ++head[k];
    const bool any0 = head[0] < queue_[0].size(), any1 = head[1] < queue_[1].size();
    if (!any0 && !any1) break;
    const int k = any0 && (!any1 || queue_[0][head[0]].first <= queue_[1][head[1]].first) ? 0 : 1;
    const auto [d, c] = queue_[k][head[k]++];
    done_[c] = 1;
    bool beside[4];
    const double d1 = d + 1.0, d2 = d + kSqrt2;
    for (int i = 0; i < 4; ++i) {
      const std::size_t t = c + side[i];  // the edge columns are closed: no bounds test
      beside[i] = open[t] != 0;
      if (beside[i] && !done_[t] && d1 < bound_[t]) {
        bound_[t] = d1;
        queue_[0].push_back({d1, static_cast<std::uint32_t>(t)});
      }
    }
    for (const auto& pr : pair) {
      if (!beside[pr[0]] || !beside[pr[1]]) continue;
      const std::size_t t = c + side[pr[0]] + side[pr[1]];
      if (open[t] && !done_[t] && d2 < bound_[t]) {
        bound_[t] = d2;
        queue_[1].push_back({d2, static_cast<std::uint32_t>(t)});
      }
    }
  }
  // A sum of k steps is within k ulps of its exact value; 1e-12 of it is far more.
  for (std::size_t i = 0; i < n; ++i) bound_[i] = done_[i] ? bound_[i] * (1.0 - 1e-12) : kFar;
}

}  // namespace omnitraj
