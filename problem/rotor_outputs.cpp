#include "problem/rotor_outputs.hpp"

namespace omnitraj {

RotorOutputs::RotorOutputs(const Trajectory& traj)
    : traj_(traj),
      body_{traj.vehicle().mass, traj.vehicle().inertia, traj.gravity()} {
  if (!traj.vehicle().has_actuators()) return;
  allocation_.emplace(traj.vehicle().actuators);
  tilt_rates_ = allocation_->tilting() && traj.attitude_map().has_angular_jerk();
}

RotorCommands RotorOutputs::at(double t, const FlatState& f, std::vector<double>* rates) const {
  RotorCommands c = allocation_->allocate(f.force, f.torque);
  if (tilt_rates_ && rates) {
    const SampleState st = traj_.sample(t);
    *rates = allocation_->tilt_rates(f.force, f.torque, body_force_rate(body_, st),
                                     body_torque_rate(body_, st));
  }
  return c;
}

}  // namespace omnitraj
