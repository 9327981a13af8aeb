// What the rotors must do along a planned trajectory: the minimum-norm allocation of each
// instant's body force and torque (state/actuators.hpp) and, for a tilt-rotor whose attitude
// map gives the angular jerk, the tilt rates. One place for the trajectory file and the
// Python module, so the two give the same numbers.
#pragma once

#include <optional>
#include <vector>

#include "penalties/body_wrench.hpp"
#include "problem/trajectory.hpp"
#include "state/actuators.hpp"

namespace omnitraj {

class RotorOutputs {
 public:
  // Nothing to give (any() false) when the trajectory's vehicle has no actuators.
  explicit RotorOutputs(const Trajectory& traj);

  bool any() const { return allocation_.has_value(); }
  bool tilting() const { return any() && allocation_->tilting(); }
  // Tilt rates need the rates of the force and torque, hence the map's angular jerk.
  bool tilt_rates() const { return tilt_rates_; }
  int rotors() const { return any() ? allocation_->rotors() : 0; }

  // At time t, with f = traj.state(t) (the caller has it already); any() must hold. With
  // tilt_rates() also the rates (rad/s) into *rates when rates is not null.
  RotorCommands at(double t, const FlatState& f, std::vector<double>* rates) const;

 private:
  const Trajectory& traj_;
  std::optional<Allocation> allocation_;
  bool tilt_rates_ = false;
  RigidBody body_;
};

}  // namespace omnitraj
