#include "frontend/map_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "problem/plan_check.hpp"
#include "frontend/gjk.hpp"

namespace omnitraj {

MapChecker::MapChecker(const ObstacleMap& map, std::vector<Vec3> shape,
                       const MapCheckOptions& options)
    : map_(map), shape_(std::move(shape)), options_(options), penetration_(shape_) {
  for (const Vec3& v : shape_) body_radius_ = std::max(body_radius_, v.norm());
  world_.resize(shape_.size());
  solids_ = convex_cover(map, options.ring_segments);
  // The mesh's triangles go to FCL's hierarchy, not to the columns' lists.
  solids_.erase(std::remove_if(solids_.begin(), solids_.end(),
                               [](const ConvexObstacle& o) { return o.kind == ConvexObstacle::Kind::triangle; }),
                solids_.end());
  if (!map.mesh.empty()) {
    mesh_.emplace(map.mesh, shape_);
    mesh_first_ = map.obstacle_count() - static_cast<int>(map.mesh.faces.size());
  }
  const Vec3 size = map.hi - map.lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell_)));
  // Each cell's solids, in solid order, in one array: counted first, then placed.
  const double reach = body_radius_ + options.exact_within;
  const auto cells_of = [&](const ConvexObstacle& o, auto&& f) {
    auto cell = [&](double x, double lo, int n) {
      return std::clamp(static_cast<int>(std::floor((x - lo) / cell_)), 0, n - 1);
    };
    const int i0 = cell(o.lo.x() - reach, map.lo.x(), nx_), i1 = cell(o.hi.x() + reach, map.lo.x(), nx_);
    const int j0 = cell(o.lo.y() - reach, map.lo.y(), ny_), j1 = cell(o.hi.y() + reach, map.lo.y(), ny_);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) f(static_cast<std::size_t>(j) * nx_ + i);
  };
  bucket_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (const ConvexObstacle& o : solids_) cells_of(o, [&](std::size_t c) { ++bucket_start_[c + 1]; });
  for (std::size_t c = 1; c < bucket_start_.size(); ++c) bucket_start_[c] += bucket_start_[c - 1];
  bucket_solids_.resize(static_cast<std::size_t>(bucket_start_.back()));
  std::vector<int> fill(bucket_start_.begin(), bucket_start_.end() - 1);
  for (int s = 0; s < static_cast<int>(solids_.size()); ++s)
    cells_of(solids_[s], [&](std::size_t c) { bucket_solids_[static_cast<std::size_t>(fill[c]++)] = s; });
}

std::pair<const int*, const int*> MapChecker::bucket(const Vec3& p) const {
  const int i = std::clamp(static_cast<int>(std::floor((p.x() - map_.lo.x()) / cell_)), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>(std::floor((p.y() - map_.lo.y()) / cell_)), 0, ny_ - 1);
  const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
  return {bucket_solids_.data() + bucket_start_[c], bucket_solids_.data() + bucket_start_[c + 1]};
}

void MapChecker::place(const Vec3& p, const Mat3& R, std::vector<Vec3>& world) const {
  world.resize(shape_.size());
  for (std::size_t l = 0; l < shape_.size(); ++l) world[l] = p + R * shape_[l];
}

double MapChecker::clearance(const Vec3& p, const Mat3& R, int* nearest) const {
  double best = options_.exact_within;
  int who = -2;  // nothing within exact_within
  place(p, R, world_);
  for (std::size_t l = 0; l < shape_.size(); ++l) {
    const double inner = std::min((world_[l] - map_.lo).minCoeff(), (map_.hi - world_[l]).minCoeff());
    if (inner < best) best = inner, who = -1;
  }
  auto body_support = [this](const Vec3& d) {
    std::size_t arg = 0;
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t l = 0; l < world_.size(); ++l) {
      const double s = d.dot(world_[l]);
      if (s > top) top = s, arg = l;
    }
    return world_[arg];
  };
  const auto [first, last] = bucket(p);
  for (const int* s = first; s != last; ++s) {
    const ConvexObstacle& o = solids_[static_cast<std::size_t>(*s)];
    // Cheap bound first: centre's distance less the body's radius.
    const double rough = (o.project(p) - p).norm() - body_radius_;
    if (rough >= best) continue;
    // Only a distance below `best` matters: GJK may stop once its lower bound reaches it.
    const GjkResult g = gjk_distance(body_support, [&o](const Vec3& d) { return o.support(d); },
                                     1e-7, 200, best);
    // In contact, how deep (FCL's EPA; contacts are rare, so its cost does not matter).
    const double value = g.intersecting ? -penetration_.depth(o, p, R) : g.lower;
    if (value < best) best = value, who = o.source;
  }
  if (mesh_) {
    int face = -1;
    const double d = mesh_->signed_distance(p, R, &face);
    if (d < best) best = d, who = face >= 0 ? mesh_first_ + face : mesh_first_;
  }
  if (nearest) *nearest = who;
  return best;
}

// Most samples need no distance computation. Between two poses every point of the body moves
// by at most the largest move of a vertex (a point of the hull is the same convex combination
// of the vertices in both), and a distance to a fixed set moves by no more than the set it is
// measured from, so clearance(k) >= clearance(j) - move(j, k); a reported clearance is a lower
// bound, so the reported one at j may stand in for clearance(j). A sample whose bound exceeds
// 0 and the least clearance reported so far by more than GJK's tolerance can then be neither
// the least nor a collision, and is counted without its distances. The samples every kStride-th
// are computed first, so that the least clearance is known early and each skipped sample
// has a computed one on either side.
namespace {
constexpr std::size_t kStride = 16;
constexpr double kMargin = 1e-6;  // above GJK's tolerance (1e-7): a skipped sample would
                                  // have reported more than the least clearance
}  // namespace


MapCheckReport MapChecker::check(const std::vector<double>& t, const std::vector<Vec3>& p,
                                 const std::vector<Vec4>& q) const {
  const std::size_t n = t.size();
  std::vector<double> value(n, 0.0);
  std::vector<int> who(n, -2);
  std::vector<char> computed(n, 0);
  double least = std::numeric_limits<double>::infinity();
  const auto compute = [&](std::size_t k) {
    value[k] = clearance(p[k], rotation_matrix(q[k]), &who[k]);
    computed[k] = 1;
    least = std::min(least, value[k]);
  };
  for (std::size_t k = 0; k < n; k += kStride) compute(k);
  // The largest move of a vertex between the poses `a` and `b` (vertices in the world).
  const auto move = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double m = 0.0;
    for (std::size_t l = 0; l < a.size(); ++l) m = std::max(m, (a[l] - b[l]).norm());
    return m;
  };
  std::vector<Vec3> here, before, after;
  std::size_t prev = 0, next = 0;  // computed samples on either side of k
  if (n > 0) place(p[0], rotation_matrix(q[0]), before);
  for (std::size_t k = 1; k < n; ++k) {
    if (k % kStride == 0) {  // computed in the first pass
      prev = k;
      place(p[k], rotation_matrix(q[k]), before);
      continue;
    }
    if (next <= k) {
      next = std::min(n, (k / kStride + 1) * kStride);
      if (next < n) place(p[next], rotation_matrix(q[next]), after);
    }
    place(p[k], rotation_matrix(q[k]), here);
    double bound = value[prev] - move(before, here);
    if (next < n) bound = std::max(bound, value[next] - move(after, here));
    if (bound > least + kMargin && bound > kMargin) continue;
    compute(k);
    prev = k;
    before.swap(here);
  }
  // The report in time order, as if every sample had been computed: a skipped one is above
  // the least clearance and above 0.
  MapCheckReport r;
  r.min_clearance = std::numeric_limits<double>::infinity();
  int nearest = -2;
  for (std::size_t k = 0; k < n; ++k) {
    ++r.samples;
    if (!computed[k]) continue;
    const double c = value[k];
    if (c <= 0.0) {
      ++r.colliding_samples;
      if (r.first_collision < 0.0) r.first_collision = t[k];
    }
    if (c < r.min_clearance) r.min_clearance = c, r.at_time = t[k], nearest = who[k];
  }
  r.collision_free = r.colliding_samples == 0;
  r.nearest = nearest == -1 ? "bounds" : nearest >= 0 ? map_.obstacle_name(nearest) : "";
  return r;
}

MapCheckReport MapChecker::check(const Trajectory& trajectory) const {
  const double T = trajectory.duration();
  const double steps = std::floor(T / options_.dt + 1e-9);
  if (!std::isfinite(T) || !(steps <= kMaxCheckSamples)) {
    // Too long to sample (or not finite): never reported collision-free.
    MapCheckReport r;
    r.collision_free = false;
    r.min_clearance = -std::numeric_limits<double>::infinity();
    r.nearest = fmt::format("not checked: a flight of {:.4g} s is too long to sample", T);
    return r;
  }
  const int n = static_cast<int>(steps);
  std::vector<double> t;
  std::vector<Vec3> p;
  std::vector<Vec4> q;
  t.reserve(n + 2), p.reserve(n + 2), q.reserve(n + 2);
  for (int k = 0; k <= n + 1; ++k) {
    const double tk = k <= n ? std::min(T, k * options_.dt) : T;
    if (k == n + 1 && (t.empty() || t.back() >= T - 1e-12)) break;
    const FlatState s = trajectory.state(tk);
    t.push_back(tk), p.push_back(s.position), q.push_back(s.attitude);
  }
  return check(t, p, q);
}

std::string MapCheckReport::describe() const {
  if (samples == 0) return nearest;  // not checked, and why
  if (!collision_free)
    return fmt::format("COLLISION at {} of {} samples (first at t = {:.2f} s); nearest {} at "
                       "t = {:.2f} s",
                       colliding_samples, samples, first_collision, nearest, at_time);
  if (nearest.empty())
    return fmt::format("collision-free on {} samples; clearance >= {:.3f} m everywhere", samples,
                       min_clearance);
  return fmt::format("collision-free on {} samples; min clearance {:.3f} m to {} at t = {:.2f} s",
                     samples, min_clearance, nearest, at_time);
}

}  // namespace omnitraj
