// The planned trajectory as an object: evaluates position, attitude and every derivative the
// flatness maps give (the paper's Psi_x and Psi_u) at any time.
#pragma once

#include <memory>
#include <vector>

#include "attitude/attitude_map.hpp"
#include "math/minco.hpp"
#include "problem/problem_spec.hpp"
#include "state/flat_state.hpp"
#include "state/sample_state.hpp"
#include "state/vehicle.hpp"

namespace omnitraj {

class Trajectory {
 public:
  Trajectory() = default;
  Trajectory(int order, Minco::RowMat coefficients, VecX durations,
             std::vector<int> piece_polytope, std::shared_ptr<const AttitudeMap> attitude,
             Vehicle vehicle, double gravity);

  int order() const { return s_; }
  int pieces() const { return static_cast<int>(T_.size()); }
  double duration() const { return total_; }
  const VecX& durations() const { return T_; }
  const Minco::RowMat& coefficients() const { return c_; }
  const std::vector<int>& piece_polytope() const { return piece_polytope_; }
  const AttitudeMap& attitude_map() const { return *attitude_; }
  const Vehicle& vehicle() const { return vehicle_; }
  double gravity() const { return gravity_; }

  // t is clamped to [0, duration()].
  FlatState state(double t) const;
  // The same instant as the state a penalty term sees (omega_ddot is NaN when the attitude map
  // does not give the angular jerk).
  SampleState sample(double t) const;
  // The same, and (sigma non-null) the attitude parameter at t: for the dense check's
  // singularity margin without a second evaluation. An overload, not a default argument, so
  // that programs built against sample(double) keep linking.
  SampleState sample(double t, Vec3* sigma) const;
  // The state at local time `local` of piece `piece` (clamped to [0, T_piece]): a piece's end
  // belongs to that piece here, where sample(t) gives the next one's start. For the
  // optimiser's own sample points and the certificate between samples.
  SampleState sample_piece(int piece, double local, Vec3* sigma = nullptr) const;
  // Which piece holds time t, and the local time within it.
  int locate(double t, double* local) const;

 private:
  using Row6 = Eigen::Matrix<double, 1, 6>;
  // z .. z''' of one piece at local time t, in one pass over its coefficients.
  void derivatives(int piece, double t, Row6 (&z)[4]) const;
  SampleState sample_at(int piece, double local, double t, Vec3* sigma) const;

  int s_ = 4;
  Minco::RowMat c_;
  VecX T_;
  double total_ = 0.0;
  std::vector<double> start_;  // each piece's start time
  std::vector<int> piece_polytope_;
  std::shared_ptr<const AttitudeMap> attitude_;
  Vehicle vehicle_;
  double gravity_ = 9.81;
};

}  // namespace omnitraj
