// omnitraj.Trajectory: the planned polynomial, evaluated at one time (state) or at many
// (sample: numpy arrays, computed without the GIL).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "bindings.hpp"
#include "core/error.hpp"
#include "problem/rotor_outputs.hpp"
#include "problem/trajectory.hpp"

namespace py = pybind11;

namespace omnitraj::python {
namespace {

using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Rows4 = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;
using RowsX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

py::dict state_dict(const FlatState& f) {
  py::dict d;
  d["t"] = f.t;
  d["position"] = Vec3(f.position);
  d["attitude"] = Vec4(f.attitude);
  d["velocity"] = Vec3(f.velocity);
  d["acceleration"] = Vec3(f.acceleration);
  d["jerk"] = Vec3(f.jerk);
  d["angular_velocity"] = Vec3(f.angular_velocity);
  d["angular_acceleration"] = Vec3(f.angular_acceleration);
  d["force"] = Vec3(f.force);
  d["torque"] = Vec3(f.torque);
  d["sigma"] = Vec3(f.sigma);
  d["R"] = Mat3(f.R);
  return d;
}

void check_time(const Trajectory& traj, double t, const char* what) {
  if (!std::isfinite(t) || t < 0.0 || t > traj.duration() * (1 + 1e-12) + 1e-12)
    throw InputError("", what, fmt::format("{} is outside the trajectory's [0, {}] s", t,
                                           traj.duration()));
}

}  // namespace

void add_trajectory(py::module_& m) {
  py::class_<Trajectory>(m, "Trajectory",
                         "The planned 6-D piecewise polynomial z(t) = [p; sigma] and every "
                         "quantity the flatness maps give from it")
      .def_property_readonly("duration", &Trajectory::duration, "s")
      .def_property_readonly("pieces", &Trajectory::pieces)
      .def_property_readonly("order", &Trajectory::order, "MINCO s (degree 2s - 1)")
      .def_property_readonly("durations", [](const Trajectory& t) { return VecX(t.durations()); },
                             "each piece's duration, s")
      .def_property_readonly(
          "coefficients",
          [](const Trajectory& t) {
            return Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>(
                t.coefficients());
          },
          "(2s * pieces) x 6: piece i's rows 2s*i .. 2s*i + 2s - 1, ascending powers of the "
          "local time, columns [p; sigma]")
      .def_property_readonly("piece_polytope", &Trajectory::piece_polytope,
                             "the corridor polytope each piece is assigned to")
      .def_property_readonly("attitude_map",
                             [](const Trajectory& t) { return t.attitude_map().name(); })
      .def(
          "state",
          [](const Trajectory& traj, double t) {
            check_time(traj, t, "t");
            return state_dict(traj.state(t));
          },
          py::arg("t"),
          "Everything at time t as a dict of numpy arrays: position, attitude [w, x, y, z], "
          "velocity, acceleration, jerk, angular_velocity and angular_acceleration (world), "
          "force and torque (body frame), sigma, R")
      .def(
          "sample",
          [](const Trajectory& traj, const Eigen::Ref<const VecX>& ts) {
            const Eigen::Index n = ts.size();
            for (Eigen::Index k = 0; k < n; ++k) check_time(traj, ts[k], "ts");
            Rows3 p(n, 3), v(n, 3), a(n, 3), j(n, 3), w(n, 3), dw(n, 3), f(n, 3), tau(n, 3);
            Rows4 q(n, 4);
            // With actuators, what the rotors must do, as the trajectory file gives it.
            const RotorOutputs outputs(traj);
            const bool tilting = outputs.tilting(), rates = outputs.tilt_rates();
            const Eigen::Index rotors = outputs.rotors();
            RowsX thrust(outputs.any() ? n : 0, rotors), tilt(tilting ? n : 0, rotors),
                tilt_rate(rates ? n : 0, rotors);
            std::vector<double> rate;
            {
              py::gil_scoped_release nogil;
              Vec4 previous = Vec4::Zero();
              for (Eigen::Index k = 0; k < n; ++k) {
                const FlatState s = traj.state(ts[k]);
                // q and -q are one attitude: keep the sign continuous along the samples.
                Vec4 qk = s.attitude;
                if (k > 0 && qk.dot(previous) < 0.0) qk = -qk;
                previous = qk;
                p.row(k) = s.position, v.row(k) = s.velocity, a.row(k) = s.acceleration;
                j.row(k) = s.jerk, w.row(k) = s.angular_velocity;
                dw.row(k) = s.angular_acceleration, f.row(k) = s.force, tau.row(k) = s.torque;
                q.row(k) = qk;
                if (!outputs.any()) continue;
                const RotorCommands c = outputs.at(ts[k], s, &rate);
                for (Eigen::Index r = 0; r < rotors; ++r) {
                  const std::size_t i = static_cast<std::size_t>(r);
                  thrust(k, r) = c.thrust[i];
                  if (tilting) tilt(k, r) = c.tilt[i];
                  if (rates) tilt_rate(k, r) = rate[i];
                }
              }
            }
            py::dict d;
            d["t"] = VecX(ts);
            d["position"] = p, d["attitude"] = q, d["velocity"] = v, d["acceleration"] = a;
            d["jerk"] = j, d["angular_velocity"] = w, d["angular_acceleration"] = dw;
            d["force"] = f, d["torque"] = tau;
            if (outputs.any()) d["rotor_thrust"] = thrust;
            if (tilting) d["rotor_tilt"] = tilt;
            if (rates) d["rotor_tilt_rate"] = tilt_rate;
            return d;
          },
          py::arg("ts"),
          "state() at every time of the 1-D array ts, as a dict of N x 3 (attitude N x 4) "
          "arrays; the quaternions' sign is kept continuous along ts. With actuators also "
          "rotor_thrust (N x rotors, N), and for a tilt-rotor rotor_tilt (rad) and, where the "
          "attitude map gives the angular jerk, rotor_tilt_rate (rad/s): the trajectory file's "
          "values");
}

}  // namespace omnitraj::python
