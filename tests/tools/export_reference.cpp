// export_reference PROBLEM.json TRAJ.json RATE enu|ned OUT.json: the values every export of
// TRAJ.json at RATE must hold, computed without flight/: the trajectory's flat state at the
// export's times, with the frames changed by their matrices (not flight/frames.cpp's
// quaternion products), for the independent readers of the export tests (tests/js,
// tests/python) to compare with what they decode.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/problem_reader.hpp"
#include "io/trajectory_reader.hpp"
#include "state/actuators.hpp"

using omnitraj::Mat3;
using omnitraj::Vec3;

namespace {

nlohmann::json array(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: export_reference PROBLEM.json TRAJ.json RATE enu|ned OUT.json\n";
    return 2;
  }
  try {
    const omnitraj::ProblemSpec problem = omnitraj::read_problem_file(argv[1]);
    const omnitraj::Trajectory traj =
        omnitraj::make_trajectory(omnitraj::read_trajectory_file(argv[2]), problem);
    const double rate = std::stod(argv[3]);
    const bool ned = std::string(argv[4]) == "ned";
    Mat3 Cw = Mat3::Identity(), Cb = Mat3::Identity();
    if (ned) {
      Cw << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // ENU -> NED
      Cb << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // FLU -> FRD
    }
    std::vector<double> times;
    for (long k = 0;; ++k) {
      const double t = static_cast<double>(k) / rate;
      if (t >= traj.duration()) break;
      times.push_back(t);
    }
    times.push_back(traj.duration());
    const bool rotors = traj.vehicle().has_actuators();
    std::unique_ptr<omnitraj::Allocation> allocation;
    if (rotors) allocation = std::make_unique<omnitraj::Allocation>(traj.vehicle().actuators);
    nlohmann::json out;
    out["frame"] = ned ? "ned" : "enu";
    out["rate"] = rate;
    out["duration"] = traj.duration();
    out["mass"] = traj.vehicle().mass;
    nlohmann::json list = nlohmann::json::array();
    for (double t : times) {
      const omnitraj::FlatState f = traj.state(t);
      const Mat3 R = Cw * f.R * Cb;  // body' -> world'
      const Eigen::Quaterniond q(R);
      const Vec3 w_body = Cb.transpose() * (f.R.transpose() * f.angular_velocity);
      const Vec3 dw_body = Cb.transpose() * (f.R.transpose() * f.angular_acceleration);
      nlohmann::json s;
      s["t"] = t;
      s["position"] = array(Cw * f.position);
      s["velocity"] = array(Cw * f.velocity);
      s["acceleration"] = array(Cw * f.acceleration);
      s["jerk"] = array(Cw * f.jerk);
      // Up to sign: readers compare q and -q.
      s["attitude"] = {q.w(), q.x(), q.y(), q.z()};
      s["angular_velocity_body"] = array(w_body);
      s["angular_velocity_world"] = array(Cw * f.angular_velocity);
      s["angular_acceleration_body"] = array(dw_body);
      s["thrust_body"] = array(Cb.transpose() * f.force);
      s["torque_body"] = array(Cb.transpose() * f.torque);
      if (rotors) {
        const omnitraj::RotorCommands c = allocation->allocate(f.force, f.torque);
        s["rotor_thrust"] = c.thrust;
        s["rotor_tilt"] = c.tilt;
      }
      list.push_back(std::move(s));
    }
    out["setpoints"] = std::move(list);
    std::ofstream(argv[5]) << out.dump(1) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "export_reference: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
