#include "frontend/mesh_worlds.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

namespace omnitraj {
namespace {

using nlohmann::json;

// Doubles from the 53 high bits of mt19937_64, as random_map draws them (the standard fixes
// the engine's output but not uniform_real_distribution's).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  bool chance(double p) { return uniform() < p; }
  std::size_t index(std::size_t n) {  // in [0, n), n >= 1
    return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n)));
  }
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[index(i)]);
  }

 private:
  std::mt19937_64 engine_;
};

// A coordinate of the world: a multiple of 0.01 m plus 0.003 m, never on a face of a grid of
// 0.1 m cells (see the header). Idempotent.
double snap(double x) { return std::round(x * 100.0) / 100.0 + 0.003; }
// A length (a thickness, a width) as a multiple of 0.01 m, at least 0.01 m: a snapped
// coordinate plus a length is a snapped coordinate.
double snap_length(double t) { return std::max(0.01, std::round(t * 100.0) / 100.0); }

json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// Distance from p to box b in the maximum norm (0 inside): a body centre this far from every
// box in each axis is that far in Euclid's norm too, and leaves its grid cell free.
double max_norm_distance(const Box& b, const Vec3& p) {
  double d = 0.0;
  for (int a = 0; a < 3; ++a) d = std::max({d, b.min[a] - p[a], p[a] - b.max[a]});
  return d;
}

// A hole in a wall, in the wall's own coordinates: u along the wall (the horizontal axis
// that is not the normal), z up.
struct Hole {
  std::string name;
  double u0, u1, z0, z1;
  int room_a, room_b;
};

class WorldBuilder {
 public:
  WorldBuilder(const std::string& kind, std::uint64_t seed, const WorldBody& body)
      : rng(seed) {
    if (!(body.half.minCoeff() > 0.0) || !body.half.allFinite() || !(body.margin >= 0.0))
      throw std::invalid_argument("mesh world: the body's half-extents must be > 0, margin >= 0");
    world.kind = kind;
    world.seed = seed;
    world.body = body;
  }

  Random rng;
  MeshWorld world;

  const WorldBody& body() const { return world.body; }

  void box(const Vec3& lo, const Vec3& hi) {
    if (!((hi - lo).minCoeff() > 0.0)) return;  // a piece of no width (a hole at a wall's end)
    Box b;
    b.min = lo, b.max = hi;
    world.solids.push_back(b);
    append_box(world.map.mesh, b);
  }

  int room(const std::string& name, const Vec3& lo, const Vec3& hi, bool endpoints = true) {
    world.rooms.push_back({name, lo, hi, endpoints});
    return static_cast<int>(world.rooms.size()) - 1;
  }

  // A wall: the box [lo, hi] whose normal is `axis` (0 or 1), cut by `holes` (disjoint in u),
  // as the boxes between, below and above them. `unit` > 0 splits each full-height piece into
  // abutting pieces of about that length (shelving units). Records each hole as an opening.
  void wall(const Vec3& lo, const Vec3& hi, int axis, std::vector<Hole> holes, double unit = 0) {
    const int u = 1 - axis;
    std::sort(holes.begin(), holes.end(), [](const Hole& a, const Hole& b) { return a.u0 < b.u0; });
    auto piece = [&](double u0, double u1, double z0, double z1) {
      Vec3 a = lo, b = hi;
      a[u] = u0, b[u] = u1, a.z() = z0, b.z() = z1;
      box(a, b);
    };
    auto full = [&](double u0, double u1) {
      const int n = unit > 0.0 ? std::max(1, static_cast<int>(std::lround((u1 - u0) / unit))) : 1;
      double at = u0;
      for (int i = 1; i <= n; ++i) {
        const double next = i == n ? u1 : snap(u0 + (u1 - u0) * i / n);
        piece(at, next, lo.z(), hi.z());
        at = next;
      }
    };
    double at = lo[u];
    for (const Hole& h : holes) {
      if (!(h.u0 >= at && h.u1 > h.u0 && h.u1 <= hi[u] && h.z0 >= lo.z() && h.z1 > h.z0 &&
            h.z1 <= hi.z()))
        throw std::logic_error("mesh world: a hole outside its wall or overlapping another");
      full(at, h.u0);
      piece(h.u0, h.u1, lo.z(), h.z0);
      piece(h.u0, h.u1, h.z1, hi.z());
      at = h.u1;
      WorldOpening o;
      o.name = h.name;
      o.room_a = h.room_a, o.room_b = h.room_b;
      o.hole.min = lo, o.hole.max = hi;
      o.hole.min[u] = h.u0, o.hole.max[u] = h.u1;
      o.hole.min.z() = h.z0, o.hole.max.z() = h.z1;
      o.axis = axis;
      o.width = h.u1 - h.u0;
      o.height = h.z1 - h.z0;
      o.passage = classify_opening(o.width, o.height, body());
      world.openings.push_back(o);
    }
    full(at, hi[u]);
  }

  // A horizontal slab [lo, hi] with the hole [hole_lo, hole_hi] in x and y, joining rooms a
  // (below) and b (above).
  void slab(const Vec3& lo, const Vec3& hi, const Vec3& hole_lo, const Vec3& hole_hi, int a,
            int b) {
    box(lo, Vec3(hole_lo.x(), hi.y(), hi.z()));
    box(Vec3(hole_hi.x(), lo.y(), lo.z()), hi);
    box(Vec3(hole_lo.x(), lo.y(), lo.z()), Vec3(hole_hi.x(), hole_lo.y(), hi.z()));
    box(Vec3(hole_lo.x(), hole_hi.y(), lo.z()), Vec3(hole_hi.x(), hi.y(), hi.z()));
    WorldOpening o;
    o.name = "shaft";
    o.room_a = a, o.room_b = b;
    o.hole.min = Vec3(hole_lo.x(), hole_lo.y(), lo.z());
    o.hole.max = Vec3(hole_hi.x(), hole_hi.y(), hi.z());
    o.axis = 2;
    o.width = hole_hi.x() - hole_lo.x();
    o.height = hole_hi.y() - hole_lo.y();
    o.passage = classify_opening(o.width, o.height, body());
    world.openings.push_back(o);
  }

  // A width drawn for an opening of class c, with room to spare on both sides of the class's
  // limits (so that a grid of 0.1 m cells sees the class too).
  double width_of(Passage c) {
    const WorldBody& b = body();
    switch (c) {
      case Passage::passable:
        return snap_length(rng.uniform(b.passable_size() + 0.25, b.passable_size() + 0.6));
      case Passage::needs_turn: {
        const double lo = b.turn_across() + 0.25;
        const double hi = std::min(lo + 0.2, b.largest_width() - 0.1);
        if (!(lo <= hi))
          throw std::invalid_argument(
              "mesh world: the body is too even for an opening that needs a turn (its "
              "thickness + 2 margin + 0.35 m must be below its largest width)");
        return snap_length(rng.uniform(lo, hi));
      }
      case Passage::blocked: {
        const double thick = b.turn_across() - 2.0 * b.margin;
        return snap_length(rng.uniform(0.4 * thick, 0.8 * thick));
      }
    }
    return 0.0;
  }
  double door_height() const { return snap_length(body().passable_size() + 0.65); }
  double window_height() const { return snap_length(body().turn_along() + 0.3); }

  // Start/goal candidates: a point of the room's core at least radius + 0.15 m from every
  // solid in each axis (so the body fits at any attitude, and its cell is free in a grid of
  // 0.1 m cells grown by the radius).
  Vec3 point_in(int r) {
    const WorldRoom& room = world.rooms[r];
    const double keep = body().radius() + 0.2;
    const Vec3 lo = room.lo + Vec3::Constant(keep), hi = room.hi - Vec3::Constant(keep);
    if (!((hi - lo).minCoeff() >= 0.0))
      throw std::invalid_argument(fmt::format(
          "mesh world: room '{}' is too small for the body (it needs {:.3g} m on every side)",
          room.name, keep));
    for (int attempt = 0; attempt < 500; ++attempt) {
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = rng.uniform(lo[a], hi[a]);
      bool ok = true;
      for (const Box& b : world.solids)
        ok = ok && max_norm_distance(b, p) >= body().radius() + 0.15;
      if (ok) return p;
    }
    throw std::invalid_argument(
        fmt::format("mesh world: found no free point for the body in room '{}'", room.name));
  }

  // The best route between two rooms: the openings of the highest class that join them, by
  // breadth-first search over the rooms (fewest openings at that class).
  void label(WorldPair& p) const {
    if (p.start_room == p.goal_room) {
      p.label = Passage::passable;
      return;
    }
    for (Passage level : {Passage::passable, Passage::needs_turn}) {
      std::vector<int> via(world.rooms.size(), -2);  // opening entered by; -1 at the start
      std::deque<int> queue{p.start_room};
      via[p.start_room] = -1;
      while (!queue.empty()) {
        const int r = queue.front();
        queue.pop_front();
        for (std::size_t i = 0; i < world.openings.size(); ++i) {
          const WorldOpening& o = world.openings[i];
          if (o.passage < level || (o.room_a != r && o.room_b != r)) continue;
          const int next = o.room_a == r ? o.room_b : o.room_a;
          if (via[next] != -2) continue;
          via[next] = static_cast<int>(i);
          queue.push_back(next);
        }
      }
      if (via[p.goal_room] == -2) continue;
      p.label = level;
      for (int r = p.goal_room; via[r] >= 0;) {
        const WorldOpening& o = world.openings[via[r]];
        p.route.insert(p.route.begin(), via[r]);
        r = o.room_a == r ? o.room_b : o.room_a;
      }
      return;
    }
    p.label = Passage::blocked;
  }

  void pair(int a, int b) {
    WorldPair p;
    p.start_room = a, p.goal_room = b;
    p.start = point_in(a);
    p.goal = point_in(b);
    label(p);
    world.pairs.push_back(p);
  }
  // A pair for every two rooms that take endpoints.
  void all_pairs() {
    const int n = static_cast<int>(world.rooms.size());
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (world.rooms[a].endpoints && world.rooms[b].endpoints) pair(a, b);
  }

  MeshWorld finish(const Vec3& lo, const Vec3& hi, json parameters) {
    ObstacleMap& map = world.map;
    map.lo = lo, map.hi = hi;
    for (const WorldPair& p : world.pairs)
      if (p.label == Passage::passable && p.start_room != p.goal_room) {
        map.start = p.start, map.goal = p.goal;
        break;
      }
    json openings = json::array();
    for (const WorldOpening& o : world.openings)
      openings.push_back({{"name", o.name},
                          {"rooms", {world.rooms[o.room_a].name, world.rooms[o.room_b].name}},
                          {"min", vec_json(o.hole.min)},
                          {"max", vec_json(o.hole.max)},
                          {"width", o.width},
                          {"height", o.height},
                          {"passage", passage_name(o.passage)}});
    json pairs = world_pairs_json(world);
    map.generator = {{"kind", world.kind},
                     {"seed", world.seed},
                     {"parameters", std::move(parameters)},
                     {"body", pairs["body"]},
                     {"openings", std::move(openings)},
                     {"pairs", std::move(pairs["pairs"])}};
    return std::move(world);
  }
};

json body_json(const WorldBody& b) {
  return {{"half_extents", vec_json(b.half)}, {"margin", b.margin}};
}

void check_range(double lo, double hi, const char* what) {
  if (!(0.0 < lo && lo <= hi && std::isfinite(hi)))
    throw std::invalid_argument(fmt::format("mesh world: need 0 < {} min <= max", what));
}

// Places a door of class c and perhaps a window in the stretch [s0, s1] of a wall between
// rooms a and b whose floor is at `floor`; returns the holes.
std::vector<Hole> wall_openings(WorldBuilder& w, Passage c, double s0, double s1, double floor,
                                double ceiling, int a, int b) {
  std::vector<Hole> holes;
  const double door_w = w.width_of(c);
  const double door_h = std::min(w.door_height(), snap_length(ceiling - floor - 0.3));
  if (s1 - s0 < door_w + 0.6)
    throw std::invalid_argument("mesh world: a wall is too short for its door");
  const double d0 = snap(w.rng.uniform(s0 + 0.3, s1 - 0.3 - door_w));
  holes.push_back({c == Passage::blocked ? "slot" : "door", d0, d0 + door_w, floor,
                   snap(floor + door_h), a, b});
  if (!w.rng.chance(0.6)) return holes;
  // The window needs a turn, or is a slot; never better than the door.
  const Passage wc = c != Passage::blocked && w.rng.chance(0.6) ? Passage::needs_turn
                                                               : Passage::blocked;
  const double win_w = w.width_of(wc);
  const double win_h = wc == Passage::needs_turn ? w.window_height() : 0.8;
  const double sill = snap(floor + std::min(0.8, ceiling - floor - win_h - 0.3));
  // In the longer stretch beside the door, when it holds the window with 0.3 m to spare.
  const double left = d0 - s0, right = s1 - (d0 + door_w);
  const double f0 = left > right ? s0 + 0.3 : d0 + door_w + 0.3;
  const double f1 = left > right ? d0 - 0.3 : s1 - 0.3;
  if (f1 - f0 < win_w || sill + win_h > ceiling - 0.1) return holes;
  const double u0 = snap(w.rng.uniform(f0, f1 - win_w));
  holes.push_back({"window", u0, u0 + win_w, sill, snap(sill + win_h), a, b});
  return holes;
}

}  // namespace

double WorldBody::turn_across() const { return 2.0 * half.minCoeff() + 2.0 * margin; }
double WorldBody::turn_along() const {
  Vec3 s = half;
  std::sort(s.data(), s.data() + 3);
  return 2.0 * s[1] + 2.0 * margin;
}

const char* passage_name(Passage p) {
  switch (p) {
    case Passage::passable: return "passable";
    case Passage::needs_turn: return "needs_turn";
    case Passage::blocked: return "blocked";
  }
  return "blocked";
}

Passage classify_opening(double width, double height, const WorldBody& body) {
  const double small = std::min(width, height), large = std::max(width, height);
  if (small >= body.passable_size()) return Passage::passable;
  if (small >= body.turn_across() && large >= body.turn_along()) return Passage::needs_turn;
  return Passage::blocked;
}

void append_box(TriangleMesh& mesh, const Box& b) {
  const int base = static_cast<int>(mesh.vertices.size());
  for (int k = 0; k < 8; ++k)  // vertex k: bit 0 x, bit 1 y, bit 2 z (0 min, 1 max)
    mesh.vertices.emplace_back(k & 1 ? b.max.x() : b.min.x(), k & 2 ? b.max.y() : b.min.y(),
                               k & 4 ? b.max.z() : b.min.z());
  // Two triangles per side, counter-clockwise seen from outside.
  static constexpr int kFaces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // z
                                        {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // y
                                        {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // x
  for (const auto& f : kFaces) mesh.faces.push_back({base + f[0], base + f[1], base + f[2]});
}

MeshWorld rooms_world(const RoomsOptions& o) {
  if (o.columns < 1 || o.rows < 1 || o.columns * o.rows < 4 || o.columns * o.rows > 64)
    throw std::invalid_argument("rooms world: need 4 to 64 rooms (columns x rows)");
  check_range(o.room_min, o.room_max, "room size");
  if (!(o.wall > 0.0 && o.height > 0.0))
    throw std::invalid_argument("rooms world: need wall, height > 0");
  WorldBuilder w("rooms", o.seed, o.body);
  const double t = snap_length(o.wall), H = snap(o.height);
  // Wall lines: wall i occupies [x[i], x[i] + t]; room i lies between walls i and i + 1.
  std::vector<double> x{0.0}, y{0.0};
  for (int i = 0; i < o.columns; ++i)
    x.push_back(snap(x.back() + t + snap_length(w.rng.uniform(o.room_min, o.room_max))));
  for (int j = 0; j < o.rows; ++j)
    y.push_back(snap(y.back() + t + snap_length(w.rng.uniform(o.room_min, o.room_max))));
  const double X = snap(x.back() + t), Y = snap(y.back() + t);
  auto id = [&](int i, int j) { return j * o.columns + i; };
  for (int j = 0; j < o.rows; ++j)
    for (int i = 0; i < o.columns; ++i)
      w.room(fmt::format("room {},{}", i, j), Vec3(snap(x[i] + t), snap(y[j] + t), 0.0),
             Vec3(x[i + 1], y[j + 1], H));

  // A snake through the rooms (by rows or by columns, either way round): its last room is a
  // corner and sealed, the one before it is reached only through openings that need a turn,
  // and consecutive rooms before those are joined by passable doors.
  std::vector<int> snake;
  const bool by_rows = w.rng.chance(0.5);
  const int outer = by_rows ? o.rows : o.columns, inner = by_rows ? o.columns : o.rows;
  for (int a = 0; a < outer; ++a)
    for (int b = 0; b < inner; ++b) {
      const int c = a % 2 == 0 ? b : inner - 1 - b;
      snake.push_back(by_rows ? id(c, a) : id(a, c));
    }
  if (w.rng.chance(0.5)) std::reverse(snake.begin(), snake.end());
  const int sealed = snake.back(), turn = snake[snake.size() - 2];
  auto consecutive = [&](int a, int b) {
    for (std::size_t k = 1; k < snake.size(); ++k)
      if ((snake[k - 1] == a && snake[k] == b) || (snake[k - 1] == b && snake[k] == a))
        return true;
    return false;
  };
  auto class_of = [&](int a, int b) {
    if (a == sealed || b == sealed) return Passage::blocked;
    if (a == turn || b == turn)
      return consecutive(a, b) || w.rng.chance(0.5) ? Passage::needs_turn : Passage::blocked;
    if (consecutive(a, b)) return Passage::passable;
    const double r = w.rng.uniform();
    return r < 0.5 ? Passage::passable : r < 0.75 ? Passage::needs_turn : Passage::blocked;
  };

  // Walls across x (normal x) between columns i - 1 and i, then along x; the outer ones whole.
  for (int i = 0; i <= o.columns; ++i) {
    std::vector<Hole> holes;
    if (i > 0 && i < o.columns)
      for (int j = 0; j < o.rows; ++j) {
        const WorldRoom& r = w.world.rooms[id(i, j)];
        const auto h = wall_openings(w, class_of(id(i - 1, j), id(i, j)), r.lo.y(), r.hi.y(),
                                     0.0, H, id(i - 1, j), id(i, j));
        holes.insert(holes.end(), h.begin(), h.end());
      }
    w.wall(Vec3(x[i], 0.0, 0.0), Vec3(snap(x[i] + t), Y, H), 0, holes);
  }
  for (int j = 0; j <= o.rows; ++j) {
    std::vector<Hole> holes;
    if (j > 0 && j < o.rows)
      for (int i = 0; i < o.columns; ++i) {
        const WorldRoom& r = w.world.rooms[id(i, j)];
        const auto h = wall_openings(w, class_of(id(i, j - 1), id(i, j)), r.lo.x(), r.hi.x(),
                                     0.0, H, id(i, j - 1), id(i, j));
        holes.insert(holes.end(), h.begin(), h.end());
      }
    w.wall(Vec3(0.0, y[j], 0.0), Vec3(X, snap(y[j] + t), H), 1, holes);
  }
  w.all_pairs();
  return w.finish(Vec3::Zero(), Vec3(X, Y, H),
                  {{"columns", o.columns}, {"rows", o.rows}, {"room", {o.room_min, o.room_max}},
                   {"height", o.height}, {"wall", o.wall}});
}

MeshWorld shaft_world(const ShaftOptions& o) {
  check_range(o.shaft_min, o.shaft_max, "shaft");
  if (!(o.wall > 0.0 && o.slab > 0.0 && o.level_height > 0.0))
    throw std::invalid_argument("shaft world: need wall, slab, level height > 0");
  WorldBuilder w("shaft", o.seed, o.body);
  // t is a thickness, tc the coordinate of an outer wall's inner face (snapped).
  const double t = snap_length(o.wall), tc = snap(t), L = snap(o.length), W = snap(o.width);
  const double h1 = snap(o.level_height), s1 = snap(h1 + o.slab), top = snap(s1 + o.level_height);
  const double s = snap_length(w.rng.uniform(o.shaft_min, o.shaft_max));
  const double sx0 = snap(0.5 * (L - s)), sx1 = sx0 + s, sy0 = snap(0.5 * (W - s)), sy1 = sy0 + s;
  const double px0 = snap(0.5 * (L - t)), px1 = px0 + t;  // the partitions
  if (!(sx0 - t > 2.0 * t + 2.0 * (w.body().radius() + 0.2) && sy0 - 2.0 * t > 0.9))
    throw std::invalid_argument("shaft world: the footprint is too small for the shaft");

  const int lw = w.room("lower west", Vec3(tc, tc, 0.0), Vec3(snap(sx0 - t), W - t, h1));
  const int le = w.room("lower east", Vec3(snap(sx1 + t), tc, 0.0), Vec3(snap(L - t), W - t, h1));
  const int uw = w.room("upper west", Vec3(tc, tc, s1), Vec3(snap(sx0 - t), W - t, top));
  const int ue = w.room("upper east", Vec3(snap(sx1 + t), tc, s1), Vec3(snap(L - t), W - t, top));
  const int sl = w.room("shaft lower", Vec3(sx0, sy0, 0.0), Vec3(sx1, sy1, h1), false);
  const int su = w.room("shaft upper", Vec3(sx0, sy0, s1), Vec3(sx1, sy1, top), false);

  // Outer walls, whole.
  w.wall(Vec3(0, 0, 0), Vec3(tc, W, top), 0, {});
  w.wall(Vec3(snap(L - t), 0, 0), Vec3(L, W, top), 0, {});
  w.wall(Vec3(0, 0, 0), Vec3(L, tc, top), 1, {});
  w.wall(Vec3(0, snap(W - t), 0), Vec3(L, W, top), 1, {});
  // The shaft's walls, from floor to roof; its doors as wide as the shaft allows.
  auto door = [&](Passage c, double floor, int a, int b) {
    const double width = std::min(w.width_of(c), s - 0.04);
    const double u0 = snap(0.5 * (W - width));
    return Hole{"door", u0, u0 + width, floor, snap(floor + w.door_height()), a, b};
  };
  // Each side wall in two storeys (below the slab's top and above it), as their doors lie
  // one above the other.
  w.wall(Vec3(snap(sx0 - t), snap(sy0 - t), 0), Vec3(sx0, snap(sy1 + t), s1), 0,
         {door(Passage::passable, 0.0, lw, sl)});
  w.wall(Vec3(snap(sx0 - t), snap(sy0 - t), s1), Vec3(sx0, snap(sy1 + t), top), 0,
         {door(Passage::needs_turn, s1, su, uw)});
  w.wall(Vec3(sx1, snap(sy0 - t), 0), Vec3(snap(sx1 + t), snap(sy1 + t), top), 0,
         {door(Passage::passable, s1, su, ue)});
  w.wall(Vec3(sx0, snap(sy0 - t), 0), Vec3(sx1, sy0, top), 1, {});
  w.wall(Vec3(sx0, sy1, 0), Vec3(sx1, snap(sy1 + t), top), 1, {});
  // The slab, with the shaft's hole.
  w.slab(Vec3(0, 0, h1), Vec3(L, W, s1), Vec3(sx0, sy0, h1), Vec3(sx1, sy1, s1), sl, su);
  // Partitions south and north of the shaft on each floor; the southern ones hold a slot (a
  // door-high one below, a window-high one above) narrower than the body's thickness.
  const double slot_w = w.width_of(Passage::blocked);
  const double u_slot = snap(w.rng.uniform(t + 0.3, sy0 - t - 0.3 - slot_w));
  w.wall(Vec3(px0, 0, 0), Vec3(px1, snap(sy0 - t), h1), 0,
         {{"slot", u_slot, u_slot + slot_w, 0.0, snap(w.door_height()), lw, le}});
  w.wall(Vec3(px0, snap(sy1 + t), 0), Vec3(px1, W, h1), 0, {});
  const double u_win = snap(w.rng.uniform(t + 0.3, sy0 - t - 0.3 - slot_w));
  w.wall(Vec3(px0, 0, s1), Vec3(px1, snap(sy0 - t), top), 0,
         {{"slot", u_win, u_win + slot_w, snap(s1 + 1.0), snap(s1 + 1.8), uw, ue}});
  w.wall(Vec3(px0, snap(sy1 + t), s1), Vec3(px1, W, top), 0, {});
  w.all_pairs();
  return w.finish(Vec3::Zero(), Vec3(L, W, top),
                  {{"length", o.length}, {"width", o.width}, {"level_height", o.level_height},
                   {"slab", o.slab}, {"shaft", {o.shaft_min, o.shaft_max}}, {"shaft_width", s},
                   {"wall", o.wall}});
}

MeshWorld warehouse_world(const WarehouseOptions& o) {
  check_range(o.aisle_min, o.aisle_max, "aisle");
  if (o.racks < 1 || o.racks > 20 || o.pillars < 0 || o.crates < 0)
    throw std::invalid_argument("warehouse world: need 1 to 20 racks, counts >= 0");
  if (!(o.rack_depth > 0.0 && o.wall > 0.0 && o.pillar_size > 0.0 && o.length >= 8.0))
    throw std::invalid_argument("warehouse world: need sizes > 0 and a length of 8 m or more");
  WorldBuilder w("warehouse", o.seed, o.body);
  // Beside a pillar an aisle keeps 0.2 m over the body's passable size.
  if (o.aisle_min < w.body().passable_size() + o.pillar_size + 0.2)
    throw std::invalid_argument(fmt::format(
        "warehouse world: aisles must be at least {:.3g} m (the body's passable size + a "
        "pillar + 0.2 m)", w.body().passable_size() + o.pillar_size + 0.2));
  const double t = snap_length(o.wall), tc = snap(t), X = snap(o.length), H = snap(o.height);
  const double depth = snap_length(o.rack_depth), p = snap_length(o.pillar_size);
  if (H < w.body().passable_size() + 1.2)
    throw std::invalid_argument("warehouse world: the hall is too low to fly over the crates");

  // Across the hall (y): wall, aisle 0, rack 0, aisle 1, ..., aisle `racks`, wall.
  std::vector<double> aisle_lo, aisle_hi;
  double y = tc;
  for (int k = 0; k <= o.racks; ++k) {
    aisle_lo.push_back(snap(y));
    y = snap(y + snap_length(w.rng.uniform(o.aisle_min, o.aisle_max)));
    aisle_hi.push_back(y);
    if (k < o.racks) y = snap(y + depth);
  }
  const double Y = snap(y + t);
  for (int k = 0; k <= o.racks; ++k)
    w.room(fmt::format("aisle {}", k), Vec3(tc, aisle_lo[k], 0.0),
           Vec3(snap(X - t), aisle_hi[k], H));
  w.wall(Vec3(0, 0, 0), Vec3(tc, Y, H), 0, {});
  w.wall(Vec3(snap(X - t), 0, 0), Vec3(X, Y, H), 0, {});
  w.wall(Vec3(0, 0, 0), Vec3(X, tc, H), 1, {});
  w.wall(Vec3(0, snap(Y - t), 0), Vec3(X, Y, H), 1, {});

  // Rack rows with their gaps; the rows' classes cycle through a shuffled list of the three.
  std::vector<Passage> classes{Passage::passable, Passage::needs_turn, Passage::blocked};
  w.rng.shuffle(classes);
  std::vector<std::vector<std::pair<double, double>>> gaps(o.racks);
  for (int r = 0; r < o.racks; ++r) {
    const Passage c = classes[r % 3];
    const int count = w.rng.chance(0.5) ? 2 : 1;
    std::vector<Hole> holes;
    for (int g = 0; g < count; ++g) {
      const Passage gc = g == 0 ? c : Passage::blocked;
      const double gw = w.width_of(gc);
      for (int attempt = 0; attempt < 100 && holes.size() == static_cast<std::size_t>(g);
           ++attempt) {
        const double u0 = snap(w.rng.uniform(t + 1.5, X - t - 1.5 - gw));
        bool apart = true;
        for (const auto& [a, b] : gaps[r]) apart = apart && (u0 > b + 3.0 || u0 + gw < a - 3.0);
        if (!apart) continue;
        gaps[r].emplace_back(u0, u0 + gw);
        holes.push_back({"gap", u0, u0 + gw, 0.0, H, r, r + 1});
      }
      // The row's own class must be there; a second slot that finds no room is left out.
      if (holes.empty())
        throw std::invalid_argument("warehouse world: a rack row has no room for its gap");
    }
    w.wall(Vec3(tc, aisle_hi[r], 0.0), Vec3(snap(X - t), aisle_lo[r + 1], H), 1, holes, 3.0);
  }

  // Pillars (floor to roof) and crates (low) against a side of an aisle, off the gaps of its
  // racks and 0.3 m apart from each other's extent along the aisle, so that every aisle stays
  // passable beside them (and above the crates).
  std::vector<std::vector<std::pair<double, double>>> taken(o.racks + 1);
  auto place = [&](double sx, double sy, double sz, const char* what) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const int k = static_cast<int>(w.rng.index(aisle_lo.size()));
      const bool south = w.rng.chance(0.5);
      const double x0 = snap(w.rng.uniform(t + 0.3, X - t - 0.3 - sx)), x1 = x0 + sx;
      bool ok = true;
      for (int r : {k - 1, k})
        if (r >= 0 && r < o.racks)
          for (const auto& [a, b] : gaps[r]) ok = ok && (x1 < a - 1.0 || x0 > b + 1.0);
      for (const auto& [a, b] : taken[k]) ok = ok && (x1 < a - 0.3 || x0 > b + 0.3);
      if (!ok) continue;
      taken[k].emplace_back(x0, x1);
      const double y0 = south ? aisle_lo[k] : aisle_hi[k] - sy;
      w.box(Vec3(x0, y0, 0.0), Vec3(x1, y0 + sy, sz));
      return;
    }
    throw std::invalid_argument(fmt::format("warehouse world: no room left for a {}", what));
  };
  for (int i = 0; i < o.pillars; ++i) place(p, p, H, "pillar");
  for (int i = 0; i < o.crates; ++i) {
    const double sx = snap_length(w.rng.uniform(0.6, 1.2));
    const double sy = snap_length(w.rng.uniform(0.6, 1.0));
    place(sx, std::min(sy, snap_length(o.aisle_min - w.body().passable_size() - 0.2)),
          snap(w.rng.uniform(0.4, 1.0)), "crate");
  }
  w.all_pairs();
  for (int k = 0; k <= o.racks; ++k) w.pair(k, k);  // along each aisle
  return w.finish(Vec3::Zero(), Vec3(X, Y, H),
                  {{"length", o.length}, {"height", o.height}, {"racks", o.racks},
                   {"rack_depth", o.rack_depth}, {"aisle", {o.aisle_min, o.aisle_max}},
                   {"pillars", o.pillars}, {"crates", o.crates}, {"pillar_size", o.pillar_size},
                   {"wall", o.wall}});
}

MeshWorld thin_walls_world(const ThinWallsOptions& o) {
  if (o.rooms < 2 || o.rooms > 64)
    throw std::invalid_argument("thin walls world: need 2 to 64 rooms");
  check_range(o.room_min, o.room_max, "room size");
  check_range(o.wall_min, o.wall_max, "wall");
  if (!(o.outside > 0.0 && o.height > 0.0))
    throw std::invalid_argument("thin walls world: need outside, height > 0");
  WorldBuilder w("thin_walls", o.seed, o.body);
  const double H = snap(o.height), out = snap(o.outside);
  auto thickness = [&] { return snap_length(w.rng.uniform(o.wall_min, o.wall_max)); };
  std::vector<double> x{out}, wall_t;
  for (int i = 0; i < o.rooms; ++i) {
    wall_t.push_back(thickness());
    const double width = snap_length(w.rng.uniform(o.room_min, o.room_max));
    x.push_back(snap(x.back() + wall_t.back() + width));
  }
  wall_t.push_back(thickness());
  const double ts = thickness(), tn = thickness();
  const double y0 = snap(out + ts);
  const double y1 = snap(y0 + snap_length(w.rng.uniform(o.room_min, o.room_max)));
  const double X = snap(x.back() + wall_t.back() + out), Y = snap(y1 + tn + out);
  for (int i = 0; i < o.rooms; ++i)
    w.room(fmt::format("room {}", i), Vec3(snap(x[i] + wall_t[i]), y0, 0.0),
           Vec3(x[i + 1], y1, H));
  w.room("outside", Vec3::Zero(), Vec3(out, Y, H), false);

  // One wall of each class in turn, shuffled: a passable door and a window that needs a turn;
  // a window that needs a turn and a slot; two slots.
  std::vector<Passage> classes;
  for (int i = 0; i + 1 < o.rooms; ++i) classes.push_back(static_cast<Passage>(2 - i % 3));
  w.rng.shuffle(classes);
  const double door_h = w.door_height(), win_h = w.window_height();
  for (int i = 0; i <= o.rooms; ++i) {
    std::vector<Hole> holes;
    if (i > 0 && i < o.rooms) {
      const Passage c = classes[i - 1];
      const Passage c2 = c == Passage::passable ? Passage::needs_turn : Passage::blocked;
      const double first = w.width_of(c), second = w.width_of(c2);
      // One after the other along the wall, 0.3 m from its ends and from each other.
      if (first + second + 0.9 > y1 - y0)
        throw std::invalid_argument("thin walls world: the rooms are too small for the openings");
      const double u0 = snap(w.rng.uniform(y0 + 0.3, y1 - 0.6 - first - second));
      const double u1 = snap(w.rng.uniform(u0 + first + 0.3, y1 - 0.3 - second));
      // A passable opening is a door; one that needs a turn a window; a blocked one a slot
      // at window height.
      auto hole = [&](Passage k, double u, double width) {
        const double sill = snap(0.8);
        if (k == Passage::passable) return Hole{"door", u, u + width, 0.0, snap(door_h), i - 1, i};
        if (k == Passage::needs_turn)
          return Hole{"window", u, u + width, sill, snap(sill + win_h), i - 1, i};
        return Hole{"slot", u, u + width, sill, snap(sill + 0.8), i - 1, i};
      };
      holes.push_back(hole(c, u0, first));
      holes.push_back(hole(c2, u1, second));
    }
    w.wall(Vec3(x[i], out, 0.0), Vec3(snap(x[i] + wall_t[i]), snap(y1 + tn), H), 0, holes);
  }
  w.wall(Vec3(out, out, 0.0), Vec3(snap(x.back() + wall_t.back()), y0, H), 1, {});
  w.wall(Vec3(out, y1, 0.0), Vec3(snap(x.back() + wall_t.back()), snap(y1 + tn), H), 1, {});
  w.all_pairs();
  return w.finish(Vec3::Zero(), Vec3(X, Y, H),
                  {{"rooms", o.rooms}, {"room", {o.room_min, o.room_max}}, {"height", o.height},
                   {"wall", {o.wall_min, o.wall_max}}, {"outside", o.outside}});
}

const std::vector<std::string>& world_kinds() {
  static const std::vector<std::string> kinds{"rooms", "shaft", "warehouse", "thin_walls"};
  return kinds;
}

WorldBody world_body_of(const std::vector<Vec3>& shape, double margin) {
  WorldBody b;
  b.half = Vec3::Zero();
  for (const Vec3& v : shape) b.half = b.half.cwiseMax(v.cwiseAbs());
  b.margin = margin;
  return b;
}

MeshWorld make_world(const std::string& kind, std::uint64_t seed) {
  return make_world(kind, seed, WorldBody{});
}

MeshWorld make_world(const std::string& kind, std::uint64_t seed, const WorldBody& body) {
  // Each kind's default options with the seed and the body set.
  const auto made = [&](auto options, MeshWorld (*make)(const decltype(options)&)) {
    options.seed = seed, options.body = body;
    return make(options);
  };
  if (kind == "rooms") return made(RoomsOptions{}, &rooms_world);
  if (kind == "shaft") return made(ShaftOptions{}, &shaft_world);
  if (kind == "warehouse") return made(WarehouseOptions{}, &warehouse_world);
  if (kind == "thin_walls") return made(ThinWallsOptions{}, &thin_walls_world);
  throw std::invalid_argument(fmt::format(
      "unknown world kind '{}' (the kinds are rooms, shaft, warehouse, thin_walls)", kind));
}

MeshWorld turned_world(const MeshWorld& world, double yaw_degrees, double tilt_degrees) {
  if (!std::isfinite(yaw_degrees) || !std::isfinite(tilt_degrees))
    throw std::invalid_argument("turned_world: the angles must be finite");
  if (yaw_degrees == 0.0 && tilt_degrees == 0.0) return world;
  if (!world.turn.isIdentity(0.0)) throw std::invalid_argument("turned_world: the world is turned already");
  MeshWorld w = world;
  const Mat3 R = (Eigen::AngleAxisd(yaw_degrees * M_PI / 180.0, Vec3::UnitZ()) *
                  Eigen::AngleAxisd(tilt_degrees * M_PI / 180.0, Vec3::UnitX()))
                     .toRotationMatrix();
  const Vec3 c = 0.5 * (world.map.lo + world.map.hi);
  auto move = [&](const Vec3& x) { return Vec3(c + R * (x - c)); };
  append_box(w.map.mesh, Box{world.map.lo, world.map.hi});  // the old bounds, as a surface
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (Vec3& v : w.map.mesh.vertices) {
    v = move(v);
    lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  w.map.lo = lo, w.map.hi = hi;
  for (WorldPair& p : w.pairs) p.start = move(p.start), p.goal = move(p.goal);
  if (w.map.start) w.map.start = move(*w.map.start);
  if (w.map.goal) w.map.goal = move(*w.map.goal);
  w.turn = R;
  w.turn_centre = c;
  w.map.generator["turned"] = {{"yaw_degrees", yaw_degrees}, {"tilt_degrees", tilt_degrees}};
  // The generator's pairs as the pairs now are; its openings keep the frame before the turn.
  w.map.generator["pairs"] = world_pairs_json(w)["pairs"];
  return w;
}

json world_pairs_json(const MeshWorld& w) {
  json pairs = json::array();
  for (const WorldPair& p : w.pairs) {
    json route = json::array();
    for (int i : p.route) {
      const WorldOpening& o = w.openings[i];
      route.push_back(fmt::format("{} {} / {}", o.name, w.rooms[o.room_a].name,
                                  w.rooms[o.room_b].name));
    }
    pairs.push_back({{"start", vec_json(p.start)},
                     {"goal", vec_json(p.goal)},
                     {"label", passage_name(p.label)},
                     {"start_room", w.rooms[p.start_room].name},
                     {"goal_room", w.rooms[p.goal_room].name},
                     {"route", std::move(route)}});
  }
  return {{"format", "omnitraj-world-pairs/1"},
          {"kind", w.kind},
          {"seed", w.seed},
          {"body", body_json(w.body)},
          {"pairs", std::move(pairs)}};
}

}  // namespace omnitraj
