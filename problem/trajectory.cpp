#include "problem/trajectory.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "problem/piece_sampler.hpp"
#include "problem/sample_chain.hpp"

namespace omnitraj {

Trajectory::Trajectory(int order, Minco::RowMat coefficients, VecX durations,
                       std::vector<int> piece_polytope,
                       std::shared_ptr<const AttitudeMap> attitude, Vehicle vehicle,
                       double gravity)
    : s_(order),
      c_(std::move(coefficients)),
      T_(std::move(durations)),
      total_(T_.sum()),
      piece_polytope_(std::move(piece_polytope)),
      attitude_(std::move(attitude)),
      vehicle_(std::move(vehicle)),
      gravity_(gravity) {
  // Each piece's start, summed in piece order once: sample_piece runs per certificate sample.
  start_.resize(static_cast<std::size_t>(T_.size()));
  double t = 0.0;
  for (Eigen::Index i = 0; i < T_.size(); ++i) start_[static_cast<std::size_t>(i)] = t, t += T_[i];
}

int Trajectory::locate(double t, double* local) const {
  t = std::clamp(t, 0.0, total_);
  int i = 0;
  while (i + 1 < pieces() && t > T_[i]) t -= T_[i], ++i;
  *local = std::min(std::max(t, 0.0), T_[i]);
  return i;
}

void Trajectory::derivatives(int piece, double t, Row6 (&z)[4]) const {
  piece_derivatives(c_.row(2 * s_ * piece).data(), s_, t, 3, z);
}

FlatState Trajectory::state(double t) const {
  double local = 0.0;
  const int i = locate(t, &local);
  FlatState f;
  f.t = std::clamp(t, 0.0, total_);
  Row6 z[4];
  derivatives(i, local, z);
  f.position = z[0].head<3>();
  f.velocity = z[1].head<3>();
  f.acceleration = z[2].head<3>();
  f.jerk = z[3].head<3>();
  f.sigma = z[0].tail<3>();
  SampleState a;
  const SigmaJet jet = assemble_state({z[0].data(), z[1].data(), z[2].data(), nullptr}, a);
  assemble_attitude(*attitude_, jet, AttitudeOrder::second, nullptr, a);
  f.attitude = a.q;
  f.R = a.R;
  f.angular_velocity = a.omega;
  f.angular_acceleration = a.omega_dot;
  // Newton-Euler in the body frame (the flatness map Psi_u). d(R^T w)/dt = R^T dw/dt because
  // R^T-dot w = -R^T [w]x w = 0.
  const Vec3 g(0.0, 0.0, -gravity_);
  f.force = vehicle_.mass * a.R.transpose() * (f.acceleration - g);
  const Vec3 wb = a.R.transpose() * a.omega, dwb = a.R.transpose() * a.omega_dot;
  f.torque = wb.cross(vehicle_.inertia * wb) + vehicle_.inertia * dwb;
  return f;
}

SampleState Trajectory::sample(double t) const { return sample(t, nullptr); }

SampleState Trajectory::sample(double t, Vec3* sigma) const {
  double local = 0.0;
  const int piece = locate(t, &local);
  return sample_at(piece, local, std::clamp(t, 0.0, total_), sigma);
}

SampleState Trajectory::sample_piece(int piece, double local, Vec3* sigma) const {
  if (piece < 0 || piece >= pieces())
    throw std::out_of_range("Trajectory::sample_piece: no piece " + std::to_string(piece));
  local = std::clamp(local, 0.0, T_[piece]);
  return sample_at(piece, local, start_[static_cast<std::size_t>(piece)] + local, sigma);
}

SampleState Trajectory::sample_at(int piece, double local, double t, Vec3* sigma) const {
  SampleState s;
  s.t = t;
  s.piece = piece;
  s.polytope = piece_polytope_[s.piece];
  Row6 z[4];
  derivatives(s.piece, local, z);
  const SigmaJet jet = assemble_state({z[0].data(), z[1].data(), z[2].data(), z[3].data()}, s);
  if (sigma) *sigma = jet.s;
  // One pass of the map: its third order gives the same q, R, omega and omega_dot as the
  // second (tests/attitude_jerk_test.cpp) and omega_ddot besides.
  if (attitude_->has_angular_jerk()) {
    assemble_attitude(*attitude_, jet, AttitudeOrder::third, nullptr, s);
  } else {
    assemble_attitude(*attitude_, jet, AttitudeOrder::second, nullptr, s);
    s.omega_ddot.setConstant(std::numeric_limits<double>::quiet_NaN());  // the map lacks it
  }
  return s;
}

}  // namespace omnitraj
