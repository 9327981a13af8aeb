#include "problem/scenarios.hpp"

#include <cmath>
#include <stdexcept>

namespace omnitraj {
namespace {

Vec4 quat_about(const Vec3& axis, double angle) {
  const Vec3 a = axis.normalized() * std::sin(angle / 2);
  return Vec4(std::cos(angle / 2), a.x(), a.y(), a.z());
}

ProblemSpec base(const std::string& name) {
  ProblemSpec p;
  p.source = "<built-in " + name + ">";
  p.vehicle = paper_vehicle();
  p.penalties = default_penalties();
  return p;
}

// A slot through the wall x in [4, 5] whose cross-section is 0.6 m along `across` and 2 m along
// `along` (both unit, orthogonal to x), centred at height 1.5 m, reaching 1.6 m out of the wall
// on both sides. The overlap with the free space must hold the whole (1 m long) body: at the
// joint between two pieces the body is in both polytopes at once.
PolytopeSpec slot(const Vec3& across, const Vec3& along) {
  const Vec3 c(0.0, 0.0, 1.5);
  PolytopeSpec s;
  s.A.resize(6, 3);
  s.b.resize(6);
  s.A.row(0) = Vec3(1, 0, 0).transpose(), s.b[0] = 6.6;
  s.A.row(1) = Vec3(-1, 0, 0).transpose(), s.b[1] = -2.4;
  s.A.row(2) = across.transpose(), s.b[2] = across.dot(c) + 0.3;
  s.A.row(3) = -across.transpose(), s.b[3] = -across.dot(c) + 0.3;
  s.A.row(4) = along.transpose(), s.b[4] = along.dot(c) + 1.0;
  s.A.row(5) = -along.transpose(), s.b[5] = -along.dot(c) + 1.0;
  return s;
}

ProblemSpec through_wall(const std::string& name, const Vec3& across, const Vec3& along) {
  ProblemSpec p = base(name);
  p.start.position = Vec3(0.0, 0.0, 1.5);
  p.goal.position = Vec3(9.0, 0.0, 1.5);
  p.corridor = {box(Vec3(-1, -2, 0), Vec3(4, 2, 3)), slot(across, along),
                box(Vec3(5, -2, 0), Vec3(10, 2, 3))};
  return p;
}

}  // namespace

Vehicle paper_vehicle() {
  Vehicle v;
  v.mass = 2.0;
  v.inertia = Vec3(0.06, 0.06, 0.1).asDiagonal();
  for (double x : {-0.5, 0.5})
    for (double y : {-0.5, 0.5})
      for (double z : {-0.175, 0.175}) v.shape.emplace_back(x, y, z);
  return v;
}

PolytopeSpec box(const Vec3& lo, const Vec3& hi) {
  PolytopeSpec b;
  b.A.resize(6, 3);
  b.b.resize(6);
  for (int k = 0; k < 3; ++k) {
    b.A.row(2 * k) = Vec3::Unit(k).transpose();
    b.b[2 * k] = hi[k];
    b.A.row(2 * k + 1) = -Vec3::Unit(k).transpose();
    b.b[2 * k + 1] = -lo[k];
  }
  return b;
}

ProblemSpec slot_problem() {
  return through_wall("slot", Vec3::UnitY(), Vec3::UnitZ());
}

ProblemSpec tilted_slot_problem() {
  const double c = std::sqrt(0.5);
  return through_wall("tilted_slot", Vec3(0, c, c), Vec3(0, -c, c));
}

ProblemSpec open_space_problem() {
  ProblemSpec p = base("open_space");
  p.start.position = Vec3(0.0, 0.0, 1.5);
  p.goal.position = Vec3(8.0, 1.0, 1.5);
  p.goal.attitude = quat_about(Vec3::UnitZ(), M_PI / 2);
  p.corridor = {box(Vec3(-1, -3, 0), Vec3(9, 3, 3))};
  return p;
}

ProblemSpec pitch_up_problem() {
  ProblemSpec p = open_space_problem();
  p.source = "<built-in pitch_up>";
  p.goal.attitude = quat_about(Vec3::UnitY(), M_PI / 2);
  return p;
}

std::vector<std::string> scenario_names() {
  return {"slot", "tilted_slot", "open_space", "pitch_up"};
}

ProblemSpec scenario(const std::string& name) {
  if (name == "slot") return slot_problem();
  if (name == "tilted_slot") return tilted_slot_problem();
  if (name == "open_space") return open_space_problem();
  if (name == "pitch_up") return pitch_up_problem();
  throw std::invalid_argument("unknown scenario '" + name +
                              "' (known: slot, tilted_slot, open_space, pitch_up)");
}

}  // namespace omnitraj
