// Fuzzes `plan` on tiny problems: the bytes choose a box-shaped vehicle, a corridor of one to
// three (possibly rotated, possibly disjoint) boxes, start and goal states, the terms and
// their limits, and the settings (order, samples, attitude map, solver, a small iteration
// budget and time limit). The problem goes through the file reader as a user's would, then
// through Planner, plan(), the trajectory writer and the trajectory reader.
//
// Invariants (a violation aborts, i.e. it is a finding):
//  - only InputError may escape set-up; plan() itself never throws;
//  - a verified trajectory is finite, and the independent check (tests/support, no shared
//    evaluation code) finds its body inside the corridor and its limits held;
//  - the file says "verified" exactly when the planner's check accepted it, and with finite
//    coefficients the trajectory reader accepts it and reproduces the same positions.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "planner/planner.hpp"
#include "fuzz/fuzz_support.hpp"
#include "io/json_file.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "io/trajectory_reader.hpp"
#include "io/trajectory_writer.hpp"
#include "verify/independent_check.hpp"

namespace omnitraj {
namespace {

double in_range(FuzzedDataProvider& in, double lo, double hi) {
  return in.ConsumeFloatingPointInRange<double>(lo, hi);
}
Vec3 vec_in(FuzzedDataProvider& in, double lo, double hi) {
  const double x = in_range(in, lo, hi), y = in_range(in, lo, hi), z = in_range(in, lo, hi);
  return Vec3(x, y, z);
}
Vec4 attitude(FuzzedDataProvider& in) {
  Vec4 q;
  for (int i = 0; i < 4; ++i) q[i] = in_range(in, -1.0, 1.0);
  return q.norm() > 1e-3 ? Vec4(q.normalized()) : Vec4(1, 0, 0, 0);
}

// A box with half-extents h, centred at c, turned by `yaw` about z and `tilt` about x.
PolytopeSpec box(const Vec3& c, const Vec3& h, double yaw, double tilt) {
  const Mat3 R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(tilt, Vec3::UnitX()))
                     .toRotationMatrix();
  PolytopeSpec P;
  P.A.resize(6, 3);
  P.b.resize(6);
  for (int k = 0; k < 3; ++k) {
    const Vec3 n = R.col(k);
    P.A.row(2 * k) = n.transpose();
    P.b[2 * k] = n.dot(c) + h[k];
    P.A.row(2 * k + 1) = -n.transpose();
    P.b[2 * k + 1] = -n.dot(c) + h[k];
  }
  return P;
}

ProblemSpec tiny_problem(FuzzedDataProvider& in) {
  ProblemSpec spec;
  spec.source = "fuzz.json";
  const Vec3 half = vec_in(in, 0.02, 0.7);
  spec.vehicle.mass = in_range(in, 0.2, 8.0);
  spec.vehicle.inertia = vec_in(in, 0.005, 0.5).asDiagonal();
  spec.vehicle.shape.clear();
  for (int i = 0; i < 8; ++i)
    spec.vehicle.shape.emplace_back((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(),
                                    (i & 4 ? 1 : -1) * half.z());

  const int n = in.ConsumeIntegralInRange(1, 3);
  Vec3 c(0.0, 0.0, 1.5);
  std::vector<Vec3> centres, halves;
  for (int k = 0; k < n; ++k) {
    const Vec3 h = vec_in(in, 0.05, 2.5);
    const double yaw = in.ConsumeBool() ? in_range(in, -M_PI, M_PI) : 0.0;
    const double tilt = in.ConsumeBool() ? in_range(in, -0.6, 0.6) : 0.0;
    spec.corridor.push_back(box(c, h, yaw, tilt));
    centres.push_back(c), halves.push_back(h);
    c += vec_in(in, -2.5, 2.5);
  }
  spec.start.position = centres.front() + halves.front().cwiseProduct(vec_in(in, -0.9, 0.9));
  spec.goal.position = centres.back() + halves.back().cwiseProduct(vec_in(in, -0.9, 0.9));
  spec.start.attitude = attitude(in);
  spec.goal.attitude = attitude(in);
  if (in.ConsumeBool()) spec.start.velocity = vec_in(in, -1.0, 1.0);
  if (in.ConsumeBool()) spec.goal.velocity = vec_in(in, -1.0, 1.0);
  if (in.ConsumeBool()) spec.start.angular_velocity = vec_in(in, -1.0, 1.0);

  const char* limits[] = {"velocity", "acceleration", "angular_velocity"};
  const double lo[] = {0.05, 0.2, 0.05}, hi[] = {3.0, 12.0, 3.0};
  for (int k = 0; k < 3; ++k) {
    TermSpec t;
    t.type = limits[k];
    t.weight = in_range(in, 1.0, 1e5);
    t.enabled = in.ConsumeBool();
    t.params = {{"max", in_range(in, lo[k], hi[k])}};
    spec.penalties.push_back(t);
  }
  TermSpec corridor;
  corridor.type = "corridor";
  corridor.weight = in_range(in, 1.0, 1e6);
  corridor.enabled = in.ConsumeBool() || in.ConsumeBool();
  spec.penalties.push_back(corridor);

  Settings& S = spec.settings;
  S.order = in.ConsumeIntegralInRange(2, 4);
  S.samples_per_piece = in.ConsumeIntegralInRange(1, 8);
  const auto maps = attitude_maps().entries();
  S.attitude_map = maps[in.ConsumeIntegralInRange<size_t>(0, maps.size() - 1)].name;
  const auto backends = solvers().entries();
  S.solver = backends[in.ConsumeIntegralInRange<size_t>(0, backends.size() - 1)].name;
  S.time_weight = in_range(in, 0.1, 100.0);
  S.piece_length = in_range(in, 0.3, 3.0);
  S.min_pieces_per_polytope = in.ConsumeIntegralInRange(1, 3);
  S.safety_margin = in_range(in, 0.0, 0.1);
  S.max_iterations = in.ConsumeIntegralInRange(1, 25);
  S.time_limit = 0.3;
  S.memory = in.ConsumeIntegralInRange(1, 16);
  S.inner_waypoints = in.ConsumeBool() ? "hull" : "free";  // last: older inputs read the same
  return spec;
}

}  // namespace
}  // namespace omnitraj

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omnitraj;
  fuzz::init_once();
  FuzzedDataProvider in(data, size);
  const ProblemSpec made = tiny_problem(in);
  ProblemSpec spec;
  std::unique_ptr<Planner> planner;
  try {
    // Through the reader, exactly as a user's file would go.
    spec = parse_problem(problem_to_json(made), "fuzz.json", "");
    planner = std::make_unique<Planner>(spec);
  } catch (const InputError&) {
    return 0;
  }
  const PlanResult r = planner->plan();
  const ProblemModel& model = planner->model();
  const nlohmann::json file = trajectory_to_json(r, model, 0.01);
  FUZZ_CHECK(file["verified"].get<bool>() == r.check.ok);

  if (r.usable()) {
    FUZZ_CHECK(std::isfinite(r.summary.final_cost));
    FUZZ_CHECK(r.trajectory.coefficients().allFinite());
    // What the planner calls safe, the independent check must find safe.
    const testing::IndependentReport ind = testing::independent_check(file, spec, 0.01);
    for (const char* item : {"corridor_penetration_m", "speed_m_s", "acceleration_m_s2",
                             "angular_speed_rad_s", "polynomial_position_m"}) {
      const testing::CheckItem* it = ind.item(item);
      if (!it || !it->ok) {
        // The problem too, so that a finding replays with `omnitraj plan` as a file.
        std::fprintf(stderr, "verified trajectory fails the independent check:\n%s\nproblem:\n%s\n",
                     ind.describe().c_str(), problem_to_json(spec).dump().c_str());
        std::abort();
      }
    }
  }
  if (r.trajectory.coefficients().allFinite() && r.trajectory.durations().allFinite()) {
    TrajectoryFile back;
    try {
      back = parse_trajectory(parse_json_text(file.dump(1), "written"), "written");
    } catch (const InputError& e) {
      std::fprintf(stderr, "the reader rejects the writer's file: %s\n", e.what());
      std::abort();
    }
    const Trajectory again = make_trajectory(back, spec);
    for (double u : {0.0, 0.5, 1.0}) {
      const double t = u * r.trajectory.duration();
      const Vec3 a = r.trajectory.state(t).position, b = again.state(t).position;
      FUZZ_CHECK((a - b).norm() <= 1e-9 * std::max(1.0, a.norm()));
    }
  }
  return 0;
}
