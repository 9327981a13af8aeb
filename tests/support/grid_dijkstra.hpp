// Reference shortest distances for the path search's tests, written independently of
// frontend/: Dijkstra's algorithm with a binary heap over any graph given by its edges, and
// on an occupancy grid's 26-connected cells (costs 1, sqrt 2, sqrt 3; a diagonal move needs
// every cell of its box free).
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "frontend/occupancy_grid.hpp"

namespace omnitraj::testing {

// Distances from `source` to every one of the n nodes (infinity where unreachable);
// edges(u, relax) calls relax(v, cost) for each edge u -> v.
inline std::vector<double> dijkstra_all(
    std::size_t n, std::size_t source,
    const std::function<void(std::size_t, const std::function<void(std::size_t, double)>&)>&
        edges) {
  using Item = std::pair<double, std::size_t>;
  std::vector<double> dist(n, INFINITY);
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  dist[source] = 0.0;
  q.push({0.0, source});
  while (!q.empty()) {
    const double du = q.top().first;  // not a structured binding: the lambda below uses it
    const std::size_t u = q.top().second;
    q.pop();
    if (du > dist[u]) continue;
    edges(u, [&](std::size_t v, double cost) {
      if (du + cost < dist[v]) dist[v] = du + cost, q.push({du + cost, v});
    });
  }
  return dist;
}

// Every storage index's 26-connected distance from storage index `source`.
inline std::vector<double> grid_distances(const OccupancyGrid& g, std::size_t source) {
  return dijkstra_all(g.storage_size(), source, [&](std::size_t u, const auto& relax) {
    const auto [i, j, k] = g.cell_at(u);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          bool ok = true;
          for (int a = std::min(0, dx); a <= std::max(0, dx); ++a)
            for (int b = std::min(0, dy); b <= std::max(0, dy); ++b)
              for (int c = std::min(0, dz); c <= std::max(0, dz); ++c)
                ok = ok && !g.blocked(i + a, j + b, k + c);
          if (ok)
            relax(g.index(i + dx, j + dy, k + dz), std::sqrt(double(dx * dx + dy * dy + dz * dz)));
        }
  });
}

}  // namespace omnitraj::testing
