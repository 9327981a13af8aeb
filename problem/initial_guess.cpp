#include "problem/initial_guess.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace omnitraj {
namespace {

// sigma', sigma'' at a boundary for a given world angular velocity and zero angular
// acceleration: omega = E(sigma) sigma', omega_dot = E sigma'' + (dE/dt) sigma'.
void boundary_rates(const ProblemModel& m, const Vec3& sigma, const Vec3& omega,
                    const char* which, Vec3& ds, Vec3& dds) {
  ds.setZero();
  dds.setZero();
  if (omega.norm() == 0.0) return;
  Mat3 E;
  AttitudeState a;
  for (int k = 0; k < 3; ++k) {
    m.attitude->forward({sigma, Vec3::Unit(k)}, AttitudeOrder::second, a, nullptr);
    E.col(k) = a.omega;
  }
  Eigen::JacobiSVD<Mat3> svd(E);
  if (svd.singularValues()[2] < 1e-9 * std::max(1.0, svd.singularValues()[0]))
    throw InputError(m.spec.source, std::string(which) + ".angular_velocity",
                     fmt::format("cannot be expressed with the {} attitude map at this "
                                 "attitude (its Jacobian is singular there: {})",
                                 m.attitude->name(), m.attitude->singularity_note()));
  ds = E.colPivHouseholderQr().solve(omega);
  m.attitude->forward({sigma, ds}, AttitudeOrder::second, a, nullptr);
  dds = E.colPivHouseholderQr().solve(-a.omega_dot);
}

Vec4 times(const Vec4& a, const Vec4& b) {
  Eigen::Quaterniond p(a[0], a[1], a[2], a[3]), q(b[0], b[1], b[2], b[3]);
  Eigen::Quaterniond r = p * q;
  return Vec4(r.w(), r.x(), r.y(), r.z());
}

// How far the body at (p, q) sticks out of P: its worst vertex's signed distance.
double protrusion(const ConvexPolytope& P, const std::vector<Vec3>& shape, const Vec3& p,
                  const Vec4& q) {
  const Mat3 R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  return std::max(-1e300, P.signed_distance(shape, p, R));
}

// q turned by angle a about body axis `axis`.
Vec4 turned(const Vec4& q, int axis, double a) {
  const Vec3 u = Vec3::Unit(axis) * std::sin(a / 2);
  return times(q, Vec4(std::cos(a / 2), u.x(), u.y(), u.z()));
}

// An attitude near `guess` with which the body fits in P at p. Without it a level body in a
// narrow slot sits on a saddle: by symmetry the gradient with respect to roll vanishes and the
// solver cannot start rolling; and a body that starts the wrong way round in a tight opening
// stays in that basin however the weights are raised (measured on `omnitraj suite`). Tried in
// order of cost, the first stage with a fit wins:
//  1. the previous joint's attitude, and turns about one body axis, 15 degree steps up to 90;
//  2. a turn about one body axis then about another, the same steps (a climb through a floor
//     hole whose long side is at an angle to the heading needs a pitch and a yaw);
//  3. from the least protruding of those, a pattern search of small turns about the three body
//     axes (7.5 degrees halved down to 0.25) that lowers the protrusion: the opening may be
//     narrower than the 15 degree grid resolves.
// Among fits the least turn from the guess wins, then the least from the previous joint.
Vec4 fitting_attitude(const ConvexPolytope& P, const std::vector<Vec3>& shape, const Vec3& p,
                      const Vec4& guess, const Vec4& previous) {
  constexpr double kStep = M_PI / 12.0;
  Vec4 best = guess, least = guess;
  double best_score = 1e300, least_out = 1e300;
  const auto consider = [&](const Vec4& q) {
    const double out = protrusion(P, shape, p, q);
    if (out < least_out) least_out = out, least = q;
    const double score = (out > 0.0 ? 1e3 + out : 0.0) + rotation_between(q, guess) +
                         0.5 * rotation_between(q, previous);
    if (score < best_score) best_score = score, best = q;
  };
  consider(previous);
  for (int axis = 0; axis < 3; ++axis)
    for (int k = -6; k <= 6; ++k)
      if (k != 0 || axis == 0) consider(turned(guess, axis, k * kStep));
  if (least_out <= 0.0) return best;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b)
        for (int i = -6; i <= 6; ++i)
          for (int j = -6; j <= 6; ++j)
            if (i != 0 && j != 0) consider(turned(turned(guess, a, i * kStep), b, j * kStep));
  if (least_out <= 0.0) return best;
  Vec4 q = least;
  double out = least_out;
  for (double step = kStep / 2; step > 0.25 * M_PI / 180 && out > 0.0;) {
    bool improved = false;
    for (int axis = 0; axis < 3; ++axis)
      for (const double sign : {1.0, -1.0}) {
        const Vec4 t = turned(q, axis, sign * step);
        const double o = protrusion(P, shape, p, t);
        if (o < out) out = o, q = t, improved = true;
      }
    if (!improved) step /= 2;
  }
  return out <= 0.0 ? q : best;
}

// A free joint's start a little off the initial path: 1e-3 of its clearance from the region's
// planes, along the j-th direction of a Fibonacci sphere (fixed, so plans are repeatable). On
// a straight path through a symmetric term (a clearance around a point on the line, say) the
// gradient has no sideways part, and joints that start exactly on the line never leave it.
// The hull map's curved metric breaks that symmetry by itself; a free joint needs the nudge.
Vec3 nudge(int j, const ConvexPolytope& region, const Vec3& point) {
  const double size = 1e-3 * std::max(0.0, inner_slack(region, point));
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  const double z = 1.0 - 2.0 * std::fmod((j + 0.5) * golden, 1.0);
  const double phi = 2.0 * M_PI * std::fmod(j * golden * golden, 1.0);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return size * Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

}  // namespace

VecX build_layout_and_initial_guess(ProblemModel& m, double speed, double angular_speed) {
  const Settings& S = m.spec.settings;
  const CorridorModel& C = m.corridor;
  const int N = static_cast<int>(C.given.size());

  // The initial path and its segments, one per polytope.
  // A front end's joint poses (spec.corridor_joints), when given, replace the overlaps'
  // centres and the slerp's attitudes there.
  const std::vector<CorridorJoint>& hints = m.spec.corridor_joints;
  std::vector<Vec3> path{m.spec.start.position};
  for (std::size_t k = 0; k < C.overlaps.size(); ++k)
    path.push_back(hints.empty() ? C.overlaps[k].centroid() : hints[k].position);
  path.push_back(m.spec.goal.position);
  std::vector<int> pieces_in(N);
  for (int k = 0; k < N; ++k) {
    const double len = (path[k + 1] - path[k]).norm();
    pieces_in[k] = std::max(S.min_pieces_per_polytope,
                            static_cast<int>(std::ceil(len / S.piece_length - 1e-9)));
  }

  std::vector<int> piece_polytope;
  std::vector<HullMap> hulls;
  std::vector<Vec3> joints;
  std::vector<const ConvexPolytope*> joint_region;
  std::vector<int> joint_hint;  // the index into hints of a joint at an overlap, else -1
  for (int k = 0; k < N; ++k) {
    for (int p = 0; p < pieces_in[k]; ++p) piece_polytope.push_back(k);
    for (int p = 1; p < pieces_in[k]; ++p) {
      joints.push_back(path[k] + (path[k + 1] - path[k]) * (double(p) / pieces_in[k]));
      hulls.push_back(S.inner_waypoints == "hull" ? HullMap(C.shrunk[k].vertices)
                                                  : HullMap::free_point());
      joint_region.push_back(&C.shrunk[k]);
      joint_hint.push_back(-1);
    }
    if (k + 1 < N) {
      joints.push_back(path[k + 1]);
      hulls.emplace_back(C.overlaps[k].vertices);
      joint_region.push_back(&C.overlaps[k]);
      joint_hint.push_back(hints.empty() ? -1 : k);
    }
  }
  m.layout = DecisionLayout(std::move(piece_polytope), std::move(hulls));
  const DecisionLayout& L = m.layout;
  const int M = L.pieces;

  // Cumulative path length at every joint, for the attitude interpolation.
  std::vector<Vec3> all{m.spec.start.position};
  all.insert(all.end(), joints.begin(), joints.end());
  all.push_back(m.spec.goal.position);
  std::vector<double> arc(all.size(), 0.0);
  for (size_t i = 1; i < all.size(); ++i) arc[i] = arc[i - 1] + (all[i] - all[i - 1]).norm();
  const double total = std::max(arc.back(), 1e-12);

  const Vec3 sigma_start = m.attitude->from_quaternion(m.spec.start.attitude, Vec3::Zero());
  Vec3 previous = sigma_start;
  std::vector<Vec3> sigmas;
  std::vector<Vec4> q_at{m.spec.start.attitude.normalized()};
  // The attitudes known along the path (start, the hinted joints, goal) at their arc lengths;
  // every other joint's guess is the slerp between the two around it.
  std::vector<std::pair<double, Vec4>> keys{{0.0, m.spec.start.attitude}};
  for (int j = 0; j + 1 < M; ++j)
    if (joint_hint[j] >= 0) keys.emplace_back(arc[j + 1], hints[joint_hint[j]].attitude);
  keys.emplace_back(arc.back(), m.spec.goal.attitude);
  auto guess_at = [&](int j) {
    if (hints.empty()) {
      const double u = arc.back() > 1e-12 ? arc[j + 1] / total : double(j + 1) / M;
      return quaternion_slerp(m.spec.start.attitude, m.spec.goal.attitude, u);
    }
    if (joint_hint[j] >= 0) return Vec4(hints[joint_hint[j]].attitude.normalized());
    std::size_t k = 1;
    while (k + 1 < keys.size() && keys[k].first < arc[j + 1]) ++k;
    const double span = keys[k].first - keys[k - 1].first;
    const double u = span > 1e-12 ? (arc[j + 1] - keys[k - 1].first) / span : 0.5;
    return quaternion_slerp(keys[k - 1].second, keys[k].second, std::clamp(u, 0.0, 1.0));
  };
  for (int j = 0; j + 1 < M; ++j) {
    const Vec4 guess = guess_at(j);
    const Vec4 q = fitting_attitude(*joint_region[j], m.spec.vehicle.shape, joints[j], guess,
                                    q_at.back());
    const double out = protrusion(*joint_region[j], m.spec.vehicle.shape, joints[j], q);
    if (out > 0.0 && joint_region[j] != &C.shrunk[L.piece_polytope[j]])
      m.warnings.push_back(fmt::format(
          "the overlap of corridor[{}] and corridor[{}] may be too small for the body: at its "
          "centre no tried attitude fits (best: {:.3f} m out). At a joint the body must be "
          "inside both polytopes; enlarge the overlap",
          L.piece_polytope[j], L.piece_polytope[j] + 1, out));
    q_at.push_back(q);
    previous = m.attitude->from_quaternion(q, previous);
    sigmas.push_back(previous);
  }
  q_at.push_back(m.spec.goal.attitude.normalized());
  const Vec3 sigma_goal = m.attitude->from_quaternion(m.spec.goal.attitude, previous);
  VecX durations(M);
  for (int i = 0; i < M; ++i) {
    const double len = (all[i + 1] - all[i]).norm();
    const double rot = rotation_between(q_at[i], q_at[i + 1]);
    durations[i] = std::max({len / speed, rot / angular_speed, 0.1});
  }
  VecX x = L.encode(joints, sigmas, durations);
  for (int j = 0; j + 1 < M; ++j)  // a free joint starts a little off the path (nudge)
    if (L.hulls[j].is_free()) x.segment<3>(L.xi_offset[j]) += nudge(j, *joint_region[j], joints[j]);

  // Boundary conditions: position derivatives from the file, attitude rates from omega.
  const int s = S.order;
  auto boundary = [&](const BoundaryState& b, const Vec3& sigma, const char* which) {
    Minco::RowMat z = Minco::RowMat::Zero(s, 6);
    Vec3 ds, dds;
    boundary_rates(m, sigma, b.angular_velocity, which, ds, dds);
    const Vec3 lin[4] = {b.position, b.velocity, b.acceleration, b.jerk};
    const Vec3 ang[4] = {sigma, ds, dds, Vec3::Zero()};
    for (int d = 0; d < s && d < 4; ++d) {
      z.row(d).head<3>() = lin[d].transpose();
      z.row(d).tail<3>() = ang[d].transpose();
    }
    return z;
  };
  m.head = boundary(m.spec.start, sigma_start, "start");
  m.tail = boundary(m.spec.goal, sigma_goal, "goal");
  return x;
}

}  // namespace omnitraj
