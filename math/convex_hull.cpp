#include "math/convex_hull.hpp"

#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>
#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullVertexSet.h>

namespace omnitraj {

ConvexHull convex_hull(const std::vector<Vec3>& points, const std::string& what) {
  if (points.size() < 4)
    throw std::invalid_argument(fmt::format("{}: a hull needs 4 points or more (got {})", what,
                                            points.size()));
  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  orgQhull::Qhull qh;
  try {
    // Qt: triangulated facets. Qhull's own messages go to its error stream, not ours.
    qh.setErrorStream(nullptr);
    qh.setOutputStream(nullptr);
    qh.runQhull("", 3, static_cast<int>(points.size()), coords.data(), "Qt");
  } catch (const orgQhull::QhullError& e) {
    throw std::invalid_argument(fmt::format(
        "{}: no convex hull (are the points all in one plane?): {}", what, e.what()));
  }
  ConvexHull hull;
  std::unordered_map<int, int> id;  // point index -> hull vertex index
  const auto vertex = [&](int point) {
    auto [it, added] = id.emplace(point, static_cast<int>(hull.vertices.size()));
    if (added) hull.vertices.push_back(points[static_cast<std::size_t>(point)]);
    return it->second;
  };
  for (auto f = qh.beginFacet(); f != qh.endFacet(); f = f.next()) {
    const orgQhull::QhullVertexSet vs = f.vertices();
    if (vs.count() != 3) continue;  // "Qt" triangulates every facet
    std::array<int, 3> t{};
    int k = 0;
    for (const orgQhull::QhullVertex& v : vs) t[k++] = vertex(v.point().id());
    // Qhull's vertex order carries no orientation: turn each triangle to face outward, along
    // its facet's hyperplane normal.
    const Vec3 &a = hull.vertices[t[0]], &b = hull.vertices[t[1]], &c = hull.vertices[t[2]];
    const double* n = f.hyperplane().coordinates();
    if ((b - a).cross(c - a).dot(Vec3(n[0], n[1], n[2])) < 0.0) std::swap(t[1], t[2]);
    hull.triangles.push_back(t);
  }
  if (hull.triangles.size() < 4)
    throw std::invalid_argument(fmt::format("{}: the points span no volume", what));
  return hull;
}

}  // namespace omnitraj
