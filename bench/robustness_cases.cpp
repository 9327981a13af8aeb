#include "bench/robustness_cases.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "math/polytope.hpp"
#include "problem/scenarios.hpp"
#include "frontend/body_fit.hpp"
#include "frontend/corridor_generator.hpp"
#include "frontend/path_search.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"

namespace omnitraj::cli {
namespace {

// Doubles from the standardised mt19937_64 by our own conversion (std::uniform_real_
// distribution is not specified bit for bit), so a seed names the same case everywhere.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(engine_() >> 11) * 0x1.0p-53);
  }
  double log_uniform(double lo, double hi) {
    return std::exp(uniform(std::log(lo), std::log(hi)));
  }
  // Shoemake's uniform random rotation.
  Vec4 attitude() {
    const double u1 = uniform(0, 1), u2 = uniform(0, 2 * M_PI), u3 = uniform(0, 2 * M_PI);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    return Vec4(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
  }
  Vec3 in_box(const Vec3& lo, const Vec3& hi) {
    const double x = uniform(lo.x(), hi.x()), y = uniform(lo.y(), hi.y()),
                 z = uniform(lo.z(), hi.z());
    return Vec3(x, y, z);
  }

 private:
  std::mt19937_64 engine_;
};

std::string v3(const Vec3& v) { return fmt::format("[{:.2f}, {:.2f}, {:.2f}]", v.x(), v.y(), v.z()); }

// A random attitude with which the body fits in the polytope at p with 5 cm to spare, else
// level (the front end's corridors and the slot boxes always hold the level body).
Vec4 fitting_attitude(Draw& draw, const PolytopeSpec& spec, const std::vector<Vec3>& shape,
                      const Vec3& p) {
  const PolytopeResult P = make_polytope(spec.A, spec.b);
  for (int attempt = 0; attempt < 20 && P.polytope; ++attempt) {
    const Vec4 q = draw.attitude();
    if (body_protrusion(*P.polytope, shape, p, q) <= -0.05) return q;
  }
  return Vec4(1, 0, 0, 0);
}

RobustnessCase map_case(std::uint64_t seed, const Settings& settings) {
  RobustnessCase c;
  c.family = "map";
  c.seed = seed;
  Draw draw(seed);
  RandomMapOptions ro;
  ro.size = Vec3(draw.uniform(12, 20), draw.uniform(12, 20), draw.uniform(3.5, 5.0));
  const double area = ro.size.x() * ro.size.y();
  // Densities from a sparse to the paper's (300 cylinders and 30 rings on 2500 m^2).
  const double density = draw.uniform(0.3, 1.0);
  ro.cylinders = static_cast<int>(std::round(density * 300 * area / 2500));
  ro.rings = static_cast<int>(std::round(density * 30 * area / 2500));
  ro.seed = seed;
  ro.free_radius = 1.5;
  ObstacleMap map = random_map(ro);

  // Start and goal: random points well clear of the obstacles, at least 6 m apart; the map's
  // own corners when none is found.
  const double clear = 1.3;
  const Vec3 lo(1.5, 1.5, 1.0), hi(ro.size.x() - 1.5, ro.size.y() - 1.5, ro.size.z() - 1.0);
  Vec3 start = *map.start, goal = *map.goal;
  for (int attempt = 0; attempt < 400; ++attempt) {
    const Vec3 a = draw.in_box(lo, hi), b = draw.in_box(lo, hi);
    if ((a - b).norm() < 6.0) continue;
    if (distance_to_obstacles(map, a) < clear || distance_to_obstacles(map, b) < clear) continue;
    start = a, goal = b;
    break;
  }
  c.description = fmt::format("map {:.1f} x {:.1f} x {:.1f} m, {} cylinders, {} rings; {} -> {}",
                              ro.size.x(), ro.size.y(), ro.size.z(), ro.cylinders, ro.rings,
                              v3(start), v3(goal));
  const Vehicle vehicle = paper_vehicle();
  try {
    FrontendResult fr = run_frontend(map, start, goal, FrontendOptions{}, vehicle, settings);
    c.problem = std::move(fr.problem);
  } catch (const PathNotFound& e) {
    c.error = std::string("no path: ") + e.what();
  } catch (const CorridorError& e) {
    c.error = std::string("no corridor: ") + e.what();
  }
  if (c.error.empty()) {
    ProblemSpec& p = c.problem;
    p.source = fmt::format("<robustness map {}>", seed);
    p.start.attitude = fitting_attitude(draw, p.corridor.front(), vehicle.shape, p.start.position);
    p.goal.attitude = fitting_attitude(draw, p.corridor.back(), vehicle.shape, p.goal.position);
  }
  c.map = std::move(map);
  return c;
}

// A slot through the wall x in [4, 4 + depth]: `width` across (0, cos a, sin a), `length`
// along the orthogonal direction in the wall plane, reaching `reach` out on both sides.
PolytopeSpec slot_polytope(double depth, double width, double length, double angle,
                           double reach, double height) {
  const Vec3 across(0, std::cos(angle), std::sin(angle)), along(0, -std::sin(angle), std::cos(angle));
  const Vec3 c(0, 0, height);
  PolytopeSpec s;
  s.A.resize(6, 3);
  s.b.resize(6);
  s.A.row(0) = Vec3(1, 0, 0).transpose(), s.b[0] = 4 + depth + reach;
  s.A.row(1) = Vec3(-1, 0, 0).transpose(), s.b[1] = -(4 - reach);
  s.A.row(2) = across.transpose(), s.b[2] = across.dot(c) + width / 2;
  s.A.row(3) = -across.transpose(), s.b[3] = -across.dot(c) + width / 2;
  s.A.row(4) = along.transpose(), s.b[4] = along.dot(c) + length / 2;
  s.A.row(5) = -along.transpose(), s.b[5] = -along.dot(c) + length / 2;
  return s;
}

RobustnessCase slot_case(std::uint64_t seed, const Settings& settings) {
  RobustnessCase c;
  c.family = "slot";
  c.seed = seed;
  Draw draw(seed);
  ProblemSpec& p = c.problem;
  p.source = fmt::format("<robustness slot {}>", seed);
  p.settings = settings;
  // A box vehicle, 0.4..1.0 m across and 0.16..0.4 m thick.
  const Vec3 half(draw.uniform(0.2, 0.5), draw.uniform(0.2, 0.5), draw.uniform(0.08, 0.2));
  p.vehicle.mass = draw.uniform(1.0, 4.0);
  const double m = p.vehicle.mass;
  p.vehicle.inertia = Vec3(m / 3 * (half.y() * half.y() + half.z() * half.z()),
                           m / 3 * (half.x() * half.x() + half.z() * half.z()),
                           m / 3 * (half.x() * half.x() + half.y() * half.y()))
                          .asDiagonal();
  for (double x : {-1.0, 1.0})
    for (double y : {-1.0, 1.0})
      for (double z : {-1.0, 1.0}) p.vehicle.shape.emplace_back(x * half.x(), y * half.y(), z * half.z());

  const double depth = draw.uniform(0.2, 1.2);
  const double width = draw.uniform(0.15, 1.4);  // below the body's thickness: infeasible
  const double length = draw.uniform(1.3, 2.6);
  const double angle = draw.uniform(-M_PI / 2, M_PI / 2);
  const double reach = draw.uniform(1.2, 2.0);
  const double height = 1.5;
  p.corridor = {box(Vec3(-1, -2, 0), Vec3(4, 2, 3)),
                slot_polytope(depth, width, length, angle, reach, height),
                box(Vec3(4 + depth, -2, 0), Vec3(9 + depth, 2, 3))};
  p.start.position = draw.in_box(Vec3(0.0, -1.1, 0.8), Vec3(1.5, 1.1, 2.2));
  p.goal.position = draw.in_box(Vec3(6.5 + depth, -1.1, 0.8), Vec3(8.0 + depth, 1.1, 2.2));
  p.start.attitude = fitting_attitude(draw, p.corridor.front(), p.vehicle.shape, p.start.position);
  p.goal.attitude = fitting_attitude(draw, p.corridor.back(), p.vehicle.shape, p.goal.position);

  p.penalties = default_penalties();
  const double speed = draw.uniform(0.3, 2.0), accel = draw.uniform(1.0, 8.0),
               turn = draw.log_uniform(0.05, 2.0);
  for (TermSpec& t : p.penalties) {
    if (t.type == "velocity") t.params["max"] = speed;
    if (t.type == "acceleration") t.params["max"] = accel;
    if (t.type == "angular_velocity") t.params["max"] = turn;
  }
  c.description = fmt::format(
      "slot {:.2f} m wide at {:.0f} deg, {:.2f} m deep; body {:.2f} x {:.2f} x {:.2f} m; limits "
      "{:.2f} m/s, {:.2f} m/s^2, {:.2f} rad/s",
      width, angle * 180 / M_PI, depth, 2 * half.x(), 2 * half.y(), 2 * half.z(), speed, accel,
      turn);
  return c;
}

}  // namespace

RobustnessCase make_robustness_case(const std::string& family, std::uint64_t seed,
                                    const Settings& settings) {
  if (family == "map") return map_case(seed, settings);
  if (family == "slot") return slot_case(seed, settings);
  throw std::invalid_argument("unknown family '" + family + "' (known: map, slot)");
}

}  // namespace omnitraj::cli
