#include "bench/hard_suite.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <utility>

#include <fmt/format.h>

#include "math/polytope.hpp"
#include "problem/scenarios.hpp"
#include "frontend/corridor_generator.hpp"
#include "frontend/obstacle_map.hpp"
#include "frontend/path_search.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/random_map.hpp"

namespace omnitraj {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kStep = 0.01;     // m between the checked points of a witness segment
constexpr double kTurnRoom = 0.02; // m the witness's turning points keep beyond the sphere's fit
constexpr int kMaxAttempts = 25;

// ---------------------------------------------------------------- deterministic draws

// splitmix64's finaliser: spreads (family, seed, index) over the engine's whole seed space.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t problem_key(const std::string& family, std::uint64_t seed, int index) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the family's name
  for (unsigned char c : family) h = (h ^ c) * 1099511628211ull;
  return mix(mix(h ^ mix(seed)) ^ static_cast<std::uint64_t>(index));
}

// mt19937_64 is specified bit for bit; std::uniform_real_distribution is not, so the
// conversion to doubles is ours.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  // Rounded to `step`, so that descriptions and files show the value the check used.
  double uniform(double lo, double hi, double step) {
    return std::round(uniform(lo, hi) / step) * step;
  }
  int integer(int lo, int hi) {  // [lo, hi]; the modulo bias is below 1e-17
    return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  double sign() { return (engine_() >> 63) ? 1.0 : -1.0; }
  std::uint64_t bits() { return engine_(); }
  // Shoemake's uniformly distributed rotation.
  Vec4 rotation() {
    const double u1 = unit(), u2 = 2 * M_PI * unit(), u3 = 2 * M_PI * unit();
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    return Vec4(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
  }

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------- rotations

Vec4 quat_of(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one sign, so files repeat
  return Vec4(q.w(), q.x(), q.y(), q.z());
}

Mat3 about(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

std::string v3(const Vec3& v) { return fmt::format("({:.2f}, {:.2f}, {:.2f})", v.x(), v.y(), v.z()); }

// ZYX Euler angles as "roll R, pitch P, yaw Y deg" (what euler_zyx sees).
std::string euler_text(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2)), yaw = std::atan2(R(1, 0), R(0, 0));
  return fmt::format("roll {:.1f}, pitch {:.1f}, yaw {:.1f} deg", roll / kDeg, pitch / kDeg,
                     yaw / kDeg);
}

std::string quat_text(const Vec4& q) {
  return fmt::format("[{:.4f}, {:.4f}, {:.4f}, {:.4f}]", q[0], q[1], q[2], q[3]);
}

// ---------------------------------------------------------------- bodies and levels

struct Body {
  std::string name;
  Vehicle vehicle;
  Vec3 extent;    // full box size along body x, y, z (x >= y >= z: z is the thin axis)
  double radius;  // circumscribed sphere
};

Body make_body(int which) {
  Body b;
  if (which == 0) {
    b.name = "paper";
    b.vehicle = paper_vehicle();
    b.extent = Vec3(1.0, 1.0, 0.35);
  } else {
    b.name = which == 1 ? "long" : "compact";
    b.extent = which == 1 ? Vec3(1.2, 0.7, 0.3) : Vec3(0.8, 0.6, 0.25);
    const double m = which == 1 ? 2.2 : 1.5;
    const Vec3& e = b.extent;
    b.vehicle.mass = m;
    b.vehicle.inertia = Vec3(m / 12 * (e.y() * e.y() + e.z() * e.z()),
                             m / 12 * (e.x() * e.x() + e.z() * e.z()),
                             m / 12 * (e.x() * e.x() + e.y() * e.y()))
                            .asDiagonal();
    for (double x : {-0.5, 0.5})
      for (double y : {-0.5, 0.5})
        for (double z : {-0.5, 0.5}) b.vehicle.shape.emplace_back(x * e.x(), y * e.y(), z * e.z());
  }
  b.radius = 0.0;
  for (const Vec3& v : b.vehicle.shape) b.radius = std::max(b.radius, v.norm());
  return b;
}

// What a label means, in m beyond the body's extent plus 2 x safety_margin (`spare` across
// the opening, `along` its length) and of room around the turning sphere (`room`).
struct Level {
  const char* name;
  double spare_lo, spare_hi, along_lo, along_hi, room_lo, room_hi;
};
constexpr Level kLevels[3] = {{"generous", 0.12, 0.50, 0.30, 0.90, 0.40, 1.00},
                              {"tight", 0.04, 0.12, 0.10, 0.30, 0.15, 0.40},
                              {"very_tight", 0.02, 0.04, 0.03, 0.10, 0.03, 0.15}};
const Level& level_of(int index) { return kLevels[index % 3]; }

// ---------------------------------------------------------------- wall layouts

// One opening through a wall normal to the local x axis: x in [x_near, x_near + depth],
// `width` across u = (0, cos a, sin a), `length` along w = u x e_x, centred at (y, z) =
// centre.
struct Opening {
  double x_near = 0, depth = 0.3, width = 0, length = 0, angle = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Vec3 across() const { return Vec3(0, std::cos(angle), std::sin(angle)); }
  Vec3 along() const { return across().cross(Vec3::UnitX()); }
  Vec3 centre3(double x) const { return Vec3(x, centre.x(), centre.y()); }
};

// A wall problem in a local frame whose x axis is the flight direction; world = Q local + o.
// Free boxes B_0 .. B_n (lateral half sizes half_y, half_z) alternate with the openings'
// polytopes O_1 .. O_n: B_0, O_1, B_1, ..., O_n, B_n.
struct Layout {
  Body body;
  double margin = Settings{}.safety_margin;
  std::vector<Opening> openings;
  double half_y = 1.5, half_z = 1.5, lead = 2.5, tail = 2.5;
  Mat3 Q = Mat3::Identity();
  Vec3 origin = Vec3::Zero();
  Vec3 start_local = Vec3::Zero(), goal_local = Vec3::Zero();
  double start_yaw = 0, goal_yaw = 0;  // rad, of the level attitudes
};

double check_margin(const Layout& L) { return L.margin + 0.005; }
// How far the opening's polytope reaches out of the wall on both sides: the body's diameter
// and 10 cm, so that its overlap with each free box holds the whole body.
double reach(const Layout& L) { return 2 * L.body.radius + 0.1; }
// How far a turning point keeps from a box face.
double turn_clearance(const Layout& L) { return L.body.radius + check_margin(L) + kTurnRoom; }
double x_far(const Opening& o) { return o.x_near + o.depth; }
double x_end(const Layout& L) { return x_far(L.openings.back()) + L.tail; }

// Lateral half sizes the free boxes need: the opening's cross-section inside them (5 cm to
// spare), and the turning sphere around the points on its axis.
void size_boxes(Layout& L, double room) {
  double hy = 0, hz = 0;
  for (const Opening& o : L.openings) {
    const Vec3 u = o.across(), w = o.along();
    hy = std::max({hy, std::abs(o.centre.x()) + std::abs(u.y()) * o.width / 2 +
                           std::abs(w.y()) * o.length / 2 + 0.05,
                   std::abs(o.centre.x()) + turn_clearance(L)});
    hz = std::max({hz, std::abs(o.centre.y()) + std::abs(u.z()) * o.width / 2 +
                           std::abs(w.z()) * o.length / 2 + 0.05,
                   std::abs(o.centre.y()) + turn_clearance(L)});
  }
  L.half_y = hy + room;
  L.half_z = hz + room;
}

// Puts the lowest corner of the whole layout at z = 0 (the ground).
void stand_on_ground(Layout& L) {
  double lowest = std::numeric_limits<double>::infinity();
  for (double x : {L.openings.front().x_near - L.lead, x_end(L)})
    for (double y : {-L.half_y, L.half_y})
      for (double z : {-L.half_z, L.half_z}) lowest = std::min(lowest, (L.Q * Vec3(x, y, z)).z());
  L.origin = Vec3(0, 0, -lowest);
}

// Random start in the first box and goal in the last, where the body can turn.
void place_ends(Layout& L, Rng& rng) {
  const double s = turn_clearance(L);
  const double x0 = L.openings.front().x_near - L.lead, x1 = x_end(L);
  const double sy = L.half_y - s, sz = L.half_z - s;
  L.start_local = Vec3(x0 + s + rng.uniform(0, std::min(0.4, L.lead - 2 * s), 0.01),
                       rng.uniform(-sy, sy, 0.01), rng.uniform(-sz, sz, 0.01));
  L.goal_local = Vec3(x1 - s - rng.uniform(0, std::min(0.4, L.tail - 2 * s), 0.01),
                      rng.uniform(-sy, sy, 0.01), rng.uniform(-sz, sz, 0.01));
  L.start_yaw = rng.uniform(-45, 45, 0.1) * kDeg;
  L.goal_yaw = rng.uniform(-90, 90, 0.1) * kDeg;
}

PolytopeSpec to_world(const PolytopeSpec& local, const Layout& L) {
  PolytopeSpec w;
  w.A = local.A * L.Q.transpose();
  w.b = local.b + w.A * L.origin;
  return w;
}

PolytopeSpec opening_polytope(const Opening& o, double ext) {
  const Vec3 u = o.across(), w = o.along(), c = o.centre3(0);
  PolytopeSpec s;
  s.A.resize(6, 3);
  s.b.resize(6);
  s.A.row(0) = Vec3::UnitX().transpose(), s.b[0] = x_far(o) + ext;
  s.A.row(1) = -Vec3::UnitX().transpose(), s.b[1] = -(o.x_near - ext);
  s.A.row(2) = u.transpose(), s.b[2] = u.dot(c) + o.width / 2;
  s.A.row(3) = -u.transpose(), s.b[3] = -u.dot(c) + o.width / 2;
  s.A.row(4) = w.transpose(), s.b[4] = w.dot(c) + o.length / 2;
  s.A.row(5) = -w.transpose(), s.b[5] = -w.dot(c) + o.length / 2;
  return s;
}

// The attitude that fits opening o: body x along the flight axis, y along the opening's
// length, z (the thin axis) across its width. World frame.
Mat3 passage_attitude(const Opening& o, const Layout& L) {
  Mat3 R;
  R.col(0) = Vec3::UnitX();
  R.col(1) = o.along();
  R.col(2) = o.across();
  return L.Q * R;
}

// Level at `yaw`, unless the passage's thin axis is within 45 degrees of vertical (a level
// body would nearly fit): then rolled by 90 degrees about the flight direction first, so the
// planner always has to turn by at least 45 degrees.
Mat3 end_attitude(const Mat3& passage, const Vec3& flight, double yaw) {
  const Mat3 level = about(Vec3::UnitZ(), yaw);
  if (std::abs(passage.col(2).z()) > std::cos(45 * kDeg)) return level * about(flight, M_PI / 2);
  return level;
}

double turn_degrees(const Mat3& a, const Mat3& b) {  // between the thin axes, as lines
  return std::acos(std::min(1.0, std::abs(a.col(2).dot(b.col(2))))) / kDeg;
}

struct Built {
  ProblemSpec problem;
  Witness witness;
  Mat3 start_R, goal_R;
};

Built build(const Layout& L, const std::string& source) {
  Built out;
  ProblemSpec& p = out.problem;
  p.source = source;
  p.vehicle = L.body.vehicle;
  p.penalties = default_penalties();
  const double ext = reach(L);
  const int n = static_cast<int>(L.openings.size());
  auto box_between = [&](double x0, double x1) {
    return to_world(box(Vec3(x0, -L.half_y, -L.half_z), Vec3(x1, L.half_y, L.half_z)), L);
  };
  p.corridor.push_back(box_between(L.openings.front().x_near - L.lead, L.openings.front().x_near));
  for (int k = 0; k < n; ++k) {
    const Opening& o = L.openings[k];
    p.corridor.push_back(to_world(opening_polytope(o, ext), L));
    const double next = k + 1 < n ? L.openings[k + 1].x_near : x_end(L);
    p.corridor.push_back(box_between(x_far(o), next));
  }
  auto world = [&](const Vec3& local) -> Vec3 { return L.Q * local + L.origin; };
  const Vec3 flight = L.Q * Vec3::UnitX();
  const Mat3 first = passage_attitude(L.openings.front(), L);
  const Mat3 last = passage_attitude(L.openings.back(), L);
  out.start_R = end_attitude(first, flight, L.start_yaw);
  out.goal_R = end_attitude(last, flight, L.goal_yaw);
  p.start.position = world(L.start_local);
  p.start.attitude = quat_of(out.start_R);
  p.goal.position = world(L.goal_local);
  p.goal.attitude = quat_of(out.goal_R);

  // Start; to the first opening's axis; turn; through; (to the next axis; turn; through)...;
  // to the goal; turn to the goal attitude.
  auto& W = out.witness.poses;
  const double s = turn_clearance(L);
  W.push_back({p.start.position, p.start.attitude, 0});
  Vec4 held = p.start.attitude;
  for (int k = 0; k < n; ++k) {
    const Opening& o = L.openings[k];
    const Vec3 before = world(o.centre3(o.x_near - s)), after = world(o.centre3(x_far(o) + s));
    const Vec4 q = quat_of(passage_attitude(o, L));
    W.push_back({before, held, 2 * k});
    W.push_back({before, q, 2 * k});
    W.push_back({after, q, 2 * k + 2});
    held = q;
  }
  W.push_back({p.goal.position, held, 2 * n});
  W.push_back({p.goal.position, p.goal.attitude, 2 * n});

  std::string through;
  for (int k = 0; k < n; ++k) {
    const Mat3 R = passage_attitude(L.openings[k], L);
    through += fmt::format("{}turn at {} to {} ({}), straight through opening {} to {}",
                           k ? "; " : "", v3(W[3 * k + 1].position), quat_text(quat_of(R)),
                           euler_text(R), k + 1, v3(W[3 * k + 3].position));
  }
  out.witness.summary = "from the start " + through + "; on to the goal and turn there";
  return out;
}

std::string body_text(const Body& b) {
  return fmt::format("body {:g} x {:g} x {:g} m ({}, circumscribed radius {:.3f} m)",
                     b.extent.x(), b.extent.y(), b.extent.z(), b.name, b.radius);
}

std::string opening_text(const Opening& o, const Layout& L) {
  const double thin = L.body.extent.z(), mid = L.body.extent.y();
  return fmt::format(
      "{:.3f} m wide (spare {:.3f} m beyond {:g} m + 2 x {:g} m) and {:.3f} m long (spare {:.3f} "
      "m beyond {:g} m + 2 x {:g} m), across direction at {:.1f} deg, {:.2f} m deep",
      o.width, o.width - thin - 2 * L.margin, thin, L.margin, o.length,
      o.length - mid - 2 * L.margin, mid, L.margin, o.angle / kDeg, o.depth);
}

// The opening's size for a level: width and length from the body's extents, the margin and
// the level's spares (the length's spare capped by `along_cap`).
void size_opening(Opening& o, const Layout& L, const Level& lv, Rng& rng,
                  double along_cap = std::numeric_limits<double>::infinity()) {
  const double thin = L.body.extent.z(), mid = L.body.extent.y();
  // Generous openings stay 5 cm narrower than the body's middle extent: no level passage.
  const double spare_hi = std::min(lv.spare_hi, mid - 0.05 - thin - 2 * L.margin);
  o.width = thin + 2 * L.margin + rng.uniform(lv.spare_lo, std::max(lv.spare_lo, spare_hi), 0.001);
  const double a_lo = std::min(lv.along_lo, along_cap), a_hi = std::min(lv.along_hi, along_cap);
  o.length = mid + 2 * L.margin + rng.uniform(a_lo, a_hi, 0.001);
}

std::string end_text(const Built& b) {
  return fmt::format("start {} at {}, goal {} at {} (at rest; thin axis {:.0f} and {:.0f} deg "
                     "from the passage's)",
                     euler_text(b.start_R), v3(b.problem.start.position), euler_text(b.goal_R),
                     v3(b.problem.goal.position),
                     turn_degrees(b.start_R, rotation_matrix(b.witness.poses[2].attitude)),
                     turn_degrees(b.goal_R, rotation_matrix(b.witness.poses[b.witness.poses.size() - 2].attitude)));
}

// ---------------------------------------------------------------- the families

struct Draft {
  Built built;
  std::string label, text;  // text: the family's parameters for the description
};

double start_room(const Level& lv, Rng& rng) { return rng.uniform(lv.room_lo, lv.room_hi, 0.01); }

Body draw_body(Rng& rng) {
  const int k = rng.integer(0, 3);  // the paper's body half of the time
  return make_body(k <= 1 ? 0 : k - 1);
}

double box_length(const Layout& L, const Level& lv, Rng& rng) {
  return std::max(reach(L), 2 * turn_clearance(L)) + rng.uniform(lv.room_lo, lv.room_hi + 0.4, 0.01);
}

Draft draw_slot(Rng& rng, int index, const std::string& source) {
  const Level& lv = level_of(index);
  Layout L;
  L.body = draw_body(rng);
  Opening o;
  o.angle = rng.uniform(0, 90, 0.1) * kDeg;
  size_opening(o, L, lv, rng);
  o.depth = rng.uniform(0.1, 0.8, 0.01);
  o.centre = Eigen::Vector2d(rng.uniform(-0.2, 0.2, 0.01), 0.0);
  L.openings = {o};
  size_boxes(L, start_room(lv, rng));
  L.lead = box_length(L, lv, rng);
  L.tail = box_length(L, lv, rng);
  stand_on_ground(L);
  place_ends(L, rng);
  Draft d{build(L, source), lv.name, ""};
  d.text = fmt::format("a wall {:.2f} m deep across the flight (+x) with a slot tilted {:.1f} deg "
                       "from vertical: {}; free boxes {:.2f} x {:.2f} m across; {}; {}",
                       o.depth, o.angle / kDeg, opening_text(o, L), 2 * L.half_y, 2 * L.half_z,
                       body_text(L.body), end_text(d.built));
  return d;
}

Draft draw_walls(Rng& rng, int index, const std::string& source) {
  const Level& lv = level_of(index);
  Layout L;
  L.body = draw_body(rng);
  const int n = rng.integer(2, 4);
  double angle = rng.uniform(0, 180, 0.1);
  double x = 0;
  std::vector<double> gaps;
  for (int k = 0; k < n; ++k) {
    Opening o;
    if (k) angle = std::fmod(angle + rng.uniform(35, 145, 0.1), 180.0);  // a new orientation
    o.angle = angle * kDeg;
    size_opening(o, L, lv, rng);
    o.depth = rng.uniform(0.1, 0.5, 0.01);
    o.centre = Eigen::Vector2d(rng.uniform(-0.3, 0.3, 0.01), rng.uniform(-0.3, 0.3, 0.01));
    o.x_near = x;
    // The gap holds the reach of both openings' polytopes and room to turn.
    const double gap = std::max(reach(L), 2 * turn_clearance(L)) +
                       rng.uniform(lv.room_lo, lv.room_hi, 0.01);
    x = x_far(o) + gap;
    if (k + 1 < n) gaps.push_back(gap);
    L.openings.push_back(o);
  }
  size_boxes(L, start_room(lv, rng));
  L.lead = box_length(L, lv, rng);
  L.tail = box_length(L, lv, rng);
  stand_on_ground(L);
  place_ends(L, rng);
  Draft d{build(L, source), lv.name, ""};
  std::string walls;
  for (int k = 0; k < n; ++k)
    walls += fmt::format("{}opening {} at x = {:.2f} m: {}{}", k ? "; " : "", k + 1,
                         L.openings[k].x_near, opening_text(L.openings[k], L),
                         k + 1 < n ? fmt::format(", then a gap of {:.2f} m", gaps[k]) : "");
  d.text = fmt::format("{} walls in succession across the flight (+x): {}; free boxes {:.2f} x "
                       "{:.2f} m across; {}; {}",
                       n, walls, 2 * L.half_y, 2 * L.half_z, body_text(L.body), end_text(d.built));
  return d;
}

Draft draw_floor_hole(Rng& rng, int index, const std::string& source) {
  const Level& lv = level_of(index);
  Layout L;
  // Alternately the paper's body and a long one (1.2 x 0.7 x 0.3 m) whose length fits the
  // hole only standing up: body x vertical, pitch exactly 90 degrees.
  const bool long_body = (index / 3) % 2 == 1;
  const bool climb = (index / 6) % 2 == 0;
  L.body = make_body(long_body ? 1 : 0);
  Opening o;
  o.angle = rng.uniform(0, 180, 0.1) * kDeg;
  const double cap = long_body ? L.body.extent.x() - 0.05 - L.body.extent.y() - 2 * L.margin
                               : std::numeric_limits<double>::infinity();
  size_opening(o, L, lv, rng, cap);
  o.depth = rng.uniform(0.1, 0.4, 0.01);
  o.centre = Eigen::Vector2d(rng.uniform(-0.2, 0.2, 0.01), rng.uniform(-0.2, 0.2, 0.01));
  L.openings = {o};
  // Local x (the flight) is world +z for a climb, -z for a descent; local y is world x.
  L.Q.col(0) = Vec3(0, 0, climb ? 1.0 : -1.0);
  L.Q.col(1) = Vec3::UnitX();
  L.Q.col(2) = L.Q.col(0).cross(L.Q.col(1));
  size_boxes(L, start_room(lv, rng));
  L.lead = box_length(L, lv, rng);
  L.tail = box_length(L, lv, rng);
  stand_on_ground(L);
  place_ends(L, rng);
  Draft d{build(L, source), lv.name, ""};
  const Mat3 R = passage_attitude(o, L);
  d.text = fmt::format(
      "a {} through a hole in a {} {:.2f} m thick: {} (direction in the horizontal plane); the "
      "witness stands the body on edge, {}{}; free boxes {:.2f} x {:.2f} m across, {:.2f} m "
      "below and {:.2f} m above; {}; {}",
      climb ? "climb" : "descent", climb ? "ceiling" : "floor", o.depth, opening_text(o, L),
      euler_text(R),
      long_body ? " (the body's 1.2 m length fits the hole only vertically)" : "",
      2 * L.half_y, 2 * L.half_z, climb ? L.lead : L.tail, climb ? L.tail : L.lead,
      body_text(L.body), end_text(d.built));
  return d;
}

Draft draw_tilted_window(Rng& rng, int index, const std::string& source) {
  const Level& lv = level_of(index);
  Layout L;
  L.body = draw_body(rng);
  const double yaw = rng.sign() * rng.uniform(15, 40, 0.1), tilt = rng.sign() * rng.uniform(15, 40, 0.1);
  Opening o;
  o.angle = rng.uniform(0, 180, 0.1) * kDeg;
  size_opening(o, L, lv, rng);
  o.depth = rng.uniform(0.1, 0.6, 0.01);
  o.centre = Eigen::Vector2d(rng.uniform(-0.2, 0.2, 0.01), rng.uniform(-0.2, 0.2, 0.01));
  L.openings = {o};
  // The wall (and the free slabs on either side) turned about z by `yaw`, then about y by
  // `tilt`: the window's normal leaves the horizontal plane.
  L.Q = about(Vec3::UnitZ(), yaw * kDeg) * about(Vec3::UnitY(), tilt * kDeg);
  size_boxes(L, start_room(lv, rng));
  L.lead = box_length(L, lv, rng);
  L.tail = box_length(L, lv, rng);
  stand_on_ground(L);
  place_ends(L, rng);
  Draft d{build(L, source), lv.name, ""};
  d.text = fmt::format(
      "a window in a wall {:.2f} m thick turned {:.1f} deg about z and {:.1f} deg about y "
      "(normal {}): {} (in the wall's plane); free slabs {:.2f} x {:.2f} m across, aligned with "
      "the wall; {}; {}",
      o.depth, yaw, tilt, v3(L.Q * Vec3::UnitX()), opening_text(o, L), 2 * L.half_y,
      2 * L.half_z, body_text(L.body), end_text(d.built));
  return d;
}

// A random point at least `clear` from every obstacle, or nothing.
std::optional<Vec3> free_point(Rng& rng, const ObstacleMap& map, const Vec3& lo, const Vec3& hi,
                               double clear) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Vec3 p(rng.uniform(lo.x(), hi.x(), 0.01), rng.uniform(lo.y(), hi.y(), 0.01),
                 rng.uniform(lo.z(), hi.z(), 0.01));
    if (distance_to_obstacles(map, p) >= clear) return p;
  }
  return std::nullopt;
}

// The map family's draft, or nothing when the front end found no path or corridor.
std::optional<Draft> draw_map(Rng& rng, const std::string& source) {
  RandomMapOptions ro;
  ro.size = Vec3(rng.uniform(10, 14, 0.1), rng.uniform(10, 14, 0.1), rng.uniform(3.5, 4.5, 0.1));
  const double density = rng.uniform(0.4, 1.0, 0.01);  // of the paper's 300 + 30 on 2500 m^2
  const double area = ro.size.x() * ro.size.y();
  ro.cylinders = static_cast<int>(std::round(density * 300 * area / 2500));
  ro.rings = static_cast<int>(std::round(density * 30 * area / 2500));
  ro.seed = rng.bits() >> 32;
  ro.free_radius = 1.5;
  ObstacleMap map;
  try {
    map = random_map(ro);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  const Vec3 lo(1.5, 1.5, 1.0), hi(ro.size.x() - 1.5, ro.size.y() - 1.5, ro.size.z() - 1.0);
  std::optional<Vec3> start, goal;
  for (int attempt = 0; attempt < 50 && !goal; ++attempt) {
    start = free_point(rng, map, lo, hi, 1.3);
    if (!start) return std::nullopt;
    goal = free_point(rng, map, lo, hi, 1.3);
    if (goal && (*goal - *start).norm() < 6.0) goal.reset();
  }
  if (!goal) return std::nullopt;
  const Body body = make_body(0);
  FrontendResult fr;
  try {
    fr = run_frontend(map, *start, *goal, FrontendOptions{}, body.vehicle);
  } catch (const PathNotFound&) {
    return std::nullopt;
  } catch (const CorridorError&) {
    return std::nullopt;
  }
  if (fr.corridor.polytopes.size() < 2) return std::nullopt;  // a free straight line: not hard
  Draft d;
  ProblemSpec& p = d.built.problem;
  p = std::move(fr.problem);
  p.source = source;
  const Corridor& C = fr.corridor;
  const double margin = p.settings.safety_margin + 0.005;
  // A random attitude at the start and the goal where the body can turn there, else level.
  auto end_q = [&](const ConvexPolytope& P, const Vec3& at) {
    const Vec4 q = rng.rotation();
    return inner_slack(P, at) >= body.radius + margin ? q : Vec4(1, 0, 0, 0);
  };
  p.start.attitude = quat_of(rotation_matrix(end_q(C.polytopes.front(), p.start.position)));
  p.goal.attitude = quat_of(rotation_matrix(end_q(C.polytopes.back(), p.goal.position)));
  // Witness: turn at the start to the first overlap's attitude, then from one overlap's fit
  // (generate_corridor found them) to the next, turning in place where their attitudes differ.
  auto& W = d.built.witness.poses;
  W.push_back({p.start.position, p.start.attitude, 0});
  Vec4 held = C.joints.empty() ? Vec4(1, 0, 0, 0) : quat_of(rotation_matrix(C.joints.front().attitude));
  W.push_back({p.start.position, held, 0});
  int turns_at_joints = 0;
  for (std::size_t k = 0; k < C.joints.size(); ++k) {
    const Vec4 q = quat_of(rotation_matrix(C.joints[k].attitude));
    if (k && (q - held).norm() > 1e-12) {
      W.push_back({C.joints[k - 1].position, q, static_cast<int>(k)});
      ++turns_at_joints;
    }
    W.push_back({C.joints[k].position, q, static_cast<int>(k) + 1});
    held = q;
  }
  const int last = static_cast<int>(p.corridor.size()) - 1;
  W.push_back({p.goal.position, held, last});
  W.push_back({p.goal.position, p.goal.attitude, last});
  d.built.start_R = rotation_matrix(p.start.attitude);
  d.built.goal_R = rotation_matrix(p.goal.attitude);
  d.built.witness.summary = fmt::format(
      "from the start through the {} overlap fits the corridor generator found (the body inside "
      "both polytopes), straight from one to the next, {} turns at overlaps",
      C.joints.size(), turns_at_joints);
  d.label = fmt::format("d{:.2f}", density);
  d.text = fmt::format(
      "random map {:.1f} x {:.1f} x {:.1f} m (map seed {}), {} cylinders and {} ring(s) (density "
      "{:.2f} of the paper's), front end at 0.2 m, {} polytopes; start {} at {}, goal {} at {}; "
      "settings as `omnitraj corridor` writes them (safety margin {:g} m); {}",
      ro.size.x(), ro.size.y(), ro.size.z(), ro.seed, ro.cylinders, ro.rings, density,
      p.corridor.size(), euler_text(d.built.start_R), v3(p.start.position),
      euler_text(d.built.goal_R), v3(p.goal.position), p.settings.safety_margin,
      body_text(body));
  return d;
}

std::string family_list() {
  std::string s;
  for (const std::string& f : suite_families()) s += (s.empty() ? "" : ", ") + f;
  return s;
}

}  // namespace

// ---------------------------------------------------------------- the check

WitnessCheck check_witness(const ProblemSpec& problem, const Witness& witness,
                           double extra_margin) {
  WitnessCheck c;
  c.margin = problem.settings.safety_margin + extra_margin;
  c.min_spare = std::numeric_limits<double>::infinity();
  auto fail = [&](std::string why) {
    c.ok = false;
    c.message = std::move(why);
    return c;
  };
  const int n = static_cast<int>(problem.corridor.size());
  if (n == 0) return fail("the corridor is empty");
  std::vector<ConvexPolytope> P;
  for (int k = 0; k < n; ++k) {
    PolytopeResult r = make_polytope(problem.corridor[k].A, problem.corridor[k].b);
    if (!r.polytope) return fail(fmt::format("corridor[{}]: {}", k, r.message));
    P.push_back(std::move(*r.polytope));
  }
  for (int k = 0; k + 1 < n; ++k)
    if (!intersect(P[k], P[k + 1]).polytope)
      return fail(fmt::format("corridor[{}] and corridor[{}] do not overlap", k, k + 1));

  const std::vector<WitnessPose>& W = witness.poses;
  if (W.size() < 2) return fail("the witness has fewer than two poses");
  auto same_rotation = [](const Vec4& a, const Vec4& b) {
    return (rotation_matrix(a) - rotation_matrix(b)).cwiseAbs().maxCoeff() <= 1e-9;
  };
  if ((W.front().position - problem.start.position).norm() > 1e-9 ||
      !same_rotation(W.front().attitude, problem.start.attitude) || W.front().polytope != 0)
    return fail("the witness does not begin at the start pose in corridor[0]");
  if ((W.back().position - problem.goal.position).norm() > 1e-9 ||
      !same_rotation(W.back().attitude, problem.goal.attitude) || W.back().polytope != n - 1)
    return fail("the witness does not end at the goal pose in the last polytope");

  const std::vector<Vec3>& shape = problem.vehicle.shape;
  double radius = 0.0;
  for (const Vec3& v : shape) radius = std::max(radius, v.norm());
  // m the body at (p, R) keeps from polytope k shrunk by the margin (< 0: outside).
  auto body_spare = [&](int k, const Vec3& p, const Mat3& R) {
    return -P[k].signed_distance(shape, p, R) - c.margin;
  };
  const double start_spare = body_spare(0, problem.start.position, rotation_matrix(problem.start.attitude));
  if (start_spare < 0)
    return fail(fmt::format("the start pose is {:.1f} mm short of fitting in corridor[0] less {:.3f} m",
                            -start_spare * 1e3, c.margin));
  const double goal_spare = body_spare(n - 1, problem.goal.position, rotation_matrix(problem.goal.attitude));
  if (goal_spare < 0)
    return fail(fmt::format("the goal pose is {:.1f} mm short of fitting in corridor[{}] less {:.3f} m",
                            -goal_spare * 1e3, n - 1, c.margin));
  c.min_spare = std::min(start_spare, goal_spare);

  for (std::size_t i = 0; i + 1 < W.size(); ++i) {
    const WitnessPose &a = W[i], &b = W[i + 1];
    if (a.polytope < 0 || b.polytope >= n || b.polytope < a.polytope)
      return fail(fmt::format("witness poses {} and {}: polytopes {} -> {} do not go forward",
                              i, i + 1, a.polytope, b.polytope));
    const bool moves = (b.position - a.position).norm() > 1e-9;
    const bool turns = !same_rotation(a.attitude, b.attitude);
    if (moves && turns)
      return fail(fmt::format("witness poses {} and {} differ in both position and attitude", i, i + 1));
    if (turns) {
      // Any rotation about the centre keeps the body in its circumscribed sphere.
      if (a.polytope != b.polytope)
        return fail(fmt::format("witness pose {}: a turn cannot change polytope", i));
      const double spare = inner_slack(P[a.polytope], a.position) - radius - c.margin;
      if (spare < 0)
        return fail(fmt::format(
            "turn at {}: the body's circumscribed sphere (radius {:.3f} m) is {:.1f} mm short of "
            "fitting in corridor[{}] less {:.3f} m",
            v3(a.position), radius, -spare * 1e3, a.polytope, c.margin));
      c.min_spare = std::min(c.min_spare, spare);
      ++c.turns;
      continue;
    }
    // A translation at attitude R. The body's vertices are checked on points <= kStep apart;
    // it moves on to the next polytope at the first point where it is inside both.
    const Mat3 R = rotation_matrix(a.attitude);
    const int steps = std::max(1, static_cast<int>(std::ceil((b.position - a.position).norm() / kStep)));
    int k = a.polytope;
    for (int j = 0; j <= steps; ++j) {
      const Vec3 p = a.position + (b.position - a.position) * (static_cast<double>(j) / steps);
      const double spare = body_spare(k, p, R);
      if (spare < 0) {
        // Say also how far the body is from fitting in the next polytope, which it had to
        // reach before it left this one.
        const std::string next =
            k < b.polytope ? fmt::format(", and {:.1f} mm outside corridor[{}], the next",
                                         -body_spare(k + 1, p, R) * 1e3, k + 1)
                           : "";
        return fail(fmt::format(
            "witness segment {} at {}: a vertex is {:.1f} mm outside corridor[{}] less {:.3f} m{}",
            i, v3(p), -spare * 1e3, k, c.margin, next));
      }
      ++c.points;
      while (k < b.polytope && body_spare(k + 1, p, R) >= 0) ++k;
      // The room at this point: in the best of the polytopes the segment may use (just after
      // a switch the new polytope's own spare is small by construction).
      double room = spare;
      for (int j = a.polytope; j <= b.polytope; ++j) room = std::max(room, body_spare(j, p, R));
      c.min_spare = std::min(c.min_spare, room);
    }
    if (k != b.polytope)
      return fail(fmt::format(
          "witness segment {} ends in corridor[{}], not corridor[{}]: no point of it holds the "
          "whole body in the overlap with the next polytope",
          i, k, b.polytope));
  }
  c.ok = true;
  c.message = fmt::format(
      "witness verified: {} points <= 1 cm apart with every vertex inside the corridor less "
      "{:.3f} m, {} turns with the circumscribed sphere inside, tightest spare {:.1f} mm",
      c.points, c.margin, c.turns, c.min_spare * 1e3);
  return c;
}

// ---------------------------------------------------------------- the suite

const std::vector<std::string>& suite_families() {
  static const std::vector<std::string> families = {"slot", "walls", "floor_hole",
                                                    "tilted_window", "map"};
  return families;
}

std::vector<std::string> parse_suite_families(const std::string& list) {
  if (list == "all") return suite_families();
  std::vector<bool> wanted(suite_families().size(), false);
  std::size_t from = 0;
  bool any = false;
  while (from <= list.size()) {
    const std::size_t comma = std::min(list.find(',', from), list.size());
    const std::string name = list.substr(from, comma - from);
    const auto& F = suite_families();
    const auto it = std::find(F.begin(), F.end(), name);
    if (it == F.end())
      throw SuiteError("unknown family '" + name + "' (families: " + family_list() + ", or all)");
    wanted[it - F.begin()] = true;
    any = true;
    from = comma + 1;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < wanted.size(); ++i)
    if (wanted[i]) out.push_back(suite_families()[i]);
  if (!any) throw SuiteError("no family given (families: " + family_list() + ")");
  return out;
}

SuiteProblem make_suite_problem(const std::string& family, std::uint64_t seed, int index) {
  const auto& F = suite_families();
  if (std::find(F.begin(), F.end(), family) == F.end())
    throw SuiteError("unknown family '" + family + "' (families: " + family_list() + ")");
  Rng rng(problem_key(family, seed, index));
  const std::string source = fmt::format("<suite {} seed {} #{}>", family, seed, index);
  std::string last_refusal = "no draw";
  for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
    std::optional<Draft> d;
    if (family == "slot") d = draw_slot(rng, index, source);
    if (family == "walls") d = draw_walls(rng, index, source);
    if (family == "floor_hole") d = draw_floor_hole(rng, index, source);
    if (family == "tilted_window") d = draw_tilted_window(rng, index, source);
    if (family == "map") {
      d = draw_map(rng, source);
      if (!d) {
        last_refusal = "the front end found no path or corridor, or one polytope only";
        continue;
      }
    }
    const WitnessCheck check = check_witness(d->built.problem, d->built.witness);
    if (!check.ok) {
      last_refusal = check.message;
      continue;
    }
    SuiteProblem s;
    s.family = family;
    s.seed = seed;
    s.index = index;
    s.label = d->label;
    s.name = fmt::format("{}-s{}-{:02d}-{}", family, seed, index, d->label);
    s.problem = std::move(d->built.problem);
    s.witness = std::move(d->built.witness);
    s.check = check;
    s.attempts = attempt;
    s.description = fmt::format(
        "{}, {}: {}. Feasible: {}; {}{}.", family, d->label, d->text, s.witness.summary,
        check.message, attempt > 1 ? fmt::format(" (draw {})", attempt) : "");
    return s;
  }
  throw SuiteError(fmt::format("{} seed {} #{}: refused after {} draws, the last because: {}",
                               family, seed, index, kMaxAttempts, last_refusal));
}

std::vector<int> suite_shares(const std::vector<std::string>& families, int count) {
  const int F = static_cast<int>(families.size());
  std::vector<int> shares(F, F ? count / F : 0);
  int rest = F ? count % F : 0;
  // floor_hole (the hardest) first, then in order.
  const auto hole = std::find(families.begin(), families.end(), "floor_hole");
  if (rest > 0 && hole != families.end()) ++shares[hole - families.begin()], --rest;
  for (int i = 0; i < F && rest > 0; ++i)
    if (families[i] != "floor_hole") ++shares[i], --rest;
  return shares;
}

std::vector<SuiteProblem> make_hard_suite(const std::vector<std::string>& families,
                                          std::uint64_t seed, int count) {
  if (count < 1) throw SuiteError(fmt::format("count must be >= 1 (got {})", count));
  if (families.empty()) throw SuiteError("no family given (families: " + family_list() + ")");
  std::vector<std::string> ordered;
  for (const std::string& f : suite_families())
    if (std::find(families.begin(), families.end(), f) != families.end()) ordered.push_back(f);
  for (const std::string& f : families)
    if (std::find(ordered.begin(), ordered.end(), f) == ordered.end())
      throw SuiteError("unknown family '" + f + "' (families: " + family_list() + ")");
  const std::vector<int> shares = suite_shares(ordered, count);
  std::vector<SuiteProblem> out;
  for (std::size_t f = 0; f < ordered.size(); ++f)
    for (int i = 0; i < shares[f]; ++i) out.push_back(make_suite_problem(ordered[f], seed, i));
  return out;
}

SuiteProblem make_fixed_slot(double width, double length, double angle_deg, double box_half) {
  Layout L;
  L.body = make_body(0);
  Opening o;
  o.width = width;
  o.length = length;
  o.angle = angle_deg * kDeg;
  L.openings = {o};
  L.half_y = L.half_z = box_half;
  L.lead = L.tail = reach(L) + 0.5;
  stand_on_ground(L);
  const double s = turn_clearance(L);
  L.start_local = Vec3(-L.lead + s, 0, 0);
  L.goal_local = Vec3(x_end(L) - s, 0, 0);
  Built b = build(L, "<suite fixed slot>");
  SuiteProblem out;
  out.family = "slot";
  out.check = check_witness(b.problem, b.witness);
  if (!out.check.ok)
    throw SuiteError(fmt::format("slot {:.3f} x {:.3f} m at {:g} deg refused: {}", width, length,
                                 angle_deg, out.check.message));
  out.label = "fixed";
  out.name = "slot-fixed";
  out.problem = std::move(b.problem);
  out.witness = std::move(b.witness);
  out.description = fmt::format("slot, fixed: {}; {}", opening_text(o, L), out.check.message);
  return out;
}

}  // namespace omnitraj
