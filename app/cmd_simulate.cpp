// omnitraj simulate PROBLEM.json TRAJ.json [-o SIM.json]: flies the planned trajectory with the
// problem's vehicle as a rigid body under a feed-forward + PD tracking controller (see
// sim/simulator.hpp), optionally disturbed, and reports the tracking error and whether the
// body stayed inside the corridor. Exit 0: it stayed inside; 1: it left the corridor or the
// flight ran away; 2: bad input.
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "core/error.hpp"
#include "sim/simulator.hpp"
#include "io/json_file.hpp"
#include "io/json_vector.hpp"
#include "io/problem_reader.hpp"
#include "io/trajectory_reader.hpp"

namespace omnitraj::cli {


namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr const char* kSimulationFormat = "omnitraj-simulation/1";
constexpr double kMaxSteps = 5e7;  // a bound on the work one command may ask for

nlohmann::json vec(const Eigen::Ref<const VecX>& v) { return json_array(v); }

nlohmann::json report_to_json(const SimulationReport& r, const SimulationOptions& o,
                              const std::string& problem, const std::string& trajectory) {
  nlohmann::json j;
  j["format"] = kSimulationFormat;
  j["problem"] = problem;
  j["trajectory"] = trajectory;
  j["options"] = {
      {"dt", o.dt},
      {"output_dt", o.output_dt},
      {"hold", o.hold},
      {"controller",
       {{"feedback", o.feedback},
        {"position_frequency", o.position_frequency},
        {"position_damping", o.position_damping},
        {"attitude_frequency", o.attitude_frequency},
        {"attitude_damping", o.attitude_damping}}},
      {"disturbances",
       {{"wind_force", vec(o.wind_force)},
        {"torque_noise", o.torque_noise},
        {"torque_noise_interval", o.torque_noise_interval},
        {"initial_position_offset", vec(o.initial_position_offset)},
        {"initial_attitude_offset_deg", vec(kDeg * o.initial_attitude_offset)},
        {"seed", o.seed}}}};
  j["summary"] = {{"completed", r.completed},
                  {"message", r.message},
                  {"steps", r.steps},
                  {"duration", r.duration},
                  {"max_position_error_m", r.position_error.value},
                  {"max_position_error_time", r.position_error.time},
                  {"rms_position_error_m", r.rms_position_error},
                  {"final_position_error_m", r.final_position_error},
                  {"max_attitude_error_deg", kDeg * r.attitude_error.value},
                  {"max_attitude_error_time", r.attitude_error.time},
                  {"rms_attitude_error_deg", kDeg * r.rms_attitude_error},
                  {"final_attitude_error_deg", kDeg * r.final_attitude_error},
                  {"max_penetration_m", r.penetration.value},
                  {"max_penetration_time", r.penetration.time},
                  {"corridor_tolerance_m", r.corridor_tolerance},
                  {"inside_corridor", r.inside_corridor}};
  if (r.motors)
    j["summary"]["motors"] = {{"time_constant_s", r.motor_time_constant},
                              {"saturated_time_s", r.saturated_time},
                              {"max_commanded_thrust_n", r.max_commanded_thrust},
                              {"min_commanded_thrust_n", r.min_commanded_thrust}};
  nlohmann::json samples = nlohmann::json::array();
  for (const SimulationSample& s : r.samples)
    samples.push_back({{"t", s.t},
                       {"position", vec(s.position)},
                       {"attitude", vec(s.attitude)},
                       {"velocity", vec(s.velocity)},
                       {"reference_position", vec(s.reference_position)},
                       {"reference_attitude", vec(s.reference_attitude)},
                       {"reference_velocity", vec(s.reference_velocity)},
                       {"position_error_m", s.position_error},
                       {"attitude_error_deg", kDeg * s.attitude_error},
                       {"force", vec(s.force)},
                       {"torque", vec(s.torque)},
                       {"penetration_m", s.penetration}});
  if (r.motors)
    for (std::size_t k = 0; k < r.samples.size(); ++k) samples[k]["rotor_thrust"] = r.samples[k].rotor_thrust;
  j["samples"] = samples;
  return j;
}

Vec3 to_vec3(const std::vector<double>& v) {
  return v.size() == 3 ? Vec3(v[0], v[1], v[2]) : Vec3::Zero();
}

}  // namespace

Run add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate", "Fly a planned trajectory as a rigid body under a tracking controller");
  struct Args {
    std::string problem, trajectory, output;
    SimulationOptions o;
    bool feed_forward_only = false, ideal_wrench = false, quiet = false;
    std::vector<double> wind, offset_position, offset_attitude_deg;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("problem", a->problem, "omnitraj-problem/1 file the trajectory was planned for")
      ->required();
  cmd->add_option("trajectory", a->trajectory, "omnitraj-trajectory/1 file to fly")->required();
  cmd->add_option("-o,--output", a->output, "simulation file to write (omnitraj-simulation/1)");
  cmd->add_option("--dt", a->o.dt, "integration step, s (RK4)")->capture_default_str();
  cmd->add_option("--output-dt", a->o.output_dt, "spacing of the reported samples, s")
      ->capture_default_str();
  cmd->add_option("--hold", a->o.hold, "time flown after the end, holding the final state, s")
      ->capture_default_str();
  cmd->add_flag("--feed-forward-only", a->feed_forward_only,
                "apply the planned body force and torque alone (no feedback)");
  cmd->add_option("--position-frequency", a->o.position_frequency,
                  "natural frequency of the position loop, rad/s")
      ->capture_default_str();
  cmd->add_option("--position-damping", a->o.position_damping, "damping ratio of the position loop")
      ->capture_default_str();
  cmd->add_option("--attitude-frequency", a->o.attitude_frequency,
                  "natural frequency of the attitude loop, rad/s")
      ->capture_default_str();
  cmd->add_option("--attitude-damping", a->o.attitude_damping, "damping ratio of the attitude loop")
      ->capture_default_str();
  cmd->add_option("--wind", a->wind, "constant wind force FX FY FZ, N (world frame)")
      ->expected(3);
  cmd->add_option("--torque-noise", a->o.torque_noise,
                  "standard deviation of a random body torque per axis, N m")
      ->capture_default_str();
  cmd->add_option("--torque-noise-interval", a->o.torque_noise_interval,
                  "time each random torque is held, s")
      ->capture_default_str();
  cmd->add_option("--offset-position", a->offset_position, "initial position offset X Y Z, m")
      ->expected(3);
  cmd->add_option("--offset-attitude", a->offset_attitude_deg,
                  "initial attitude offset as a body rotation vector RX RY RZ, degrees")
      ->expected(3);
  cmd->add_option("--seed", a->o.seed, "seed of the torque noise")->capture_default_str();
  cmd->add_flag("--ideal-wrench", a->ideal_wrench,
                "with vehicle.actuators: apply the commanded wrench itself (no allocation, "
                "saturation or motor lag)");
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors");

  return [a]() {
    SimulationOptions o = a->o;
    o.feedback = !a->feed_forward_only;
    o.motors = !a->ideal_wrench;
    o.wind_force = to_vec3(a->wind);
    o.initial_position_offset = to_vec3(a->offset_position);
    o.initial_attitude_offset = to_vec3(a->offset_attitude_deg) / kDeg;
    if (const std::string why = o.validate(); !why.empty()) throw InputError("", "options", why);
    if (!a->output.empty()) check_output_path(a->output);

    const ProblemSpec problem = read_problem_file(a->problem);
    load_problem_plugins(problem);  // the problem's "plugins", loaded explicitly
    const TrajectoryFile file = read_trajectory_file(a->trajectory);
    const Trajectory trajectory = make_trajectory(file, problem);
    if ((trajectory.duration() + o.hold) / o.dt > kMaxSteps)
      throw InputError("", "--dt", fmt::format("{:.3g} s over {:.4g} s is more than {:.0e} steps",
                                               o.dt, trajectory.duration() + o.hold, kMaxSteps));

    const SimulationReport r = simulate(trajectory, problem, o);
    if (!a->output.empty())
      write_file_atomically(a->output,
                            report_to_json(r, o, a->problem, a->trajectory).dump(1) + "\n");
    if (!a->quiet) {
      std::cout << fmt::format("omnitraj simulate: {} on {}\n", a->trajectory, a->problem);
      std::cout << fmt::format("  {:.2f} s, {} RK4 steps of <= {} s, {}\n", r.duration, r.steps, o.dt,
                               o.feedback ? fmt::format("feed-forward + PD (position {} rad/s, "
                                                        "attitude {} rad/s)",
                                                        o.position_frequency, o.attitude_frequency)
                                          : "feed-forward only");
      if (!r.completed) std::cout << "  STOPPED: " << r.message << "\n";
      std::cout << fmt::format(
          "  position error: max {:.4g} mm at t = {:.2f} s, rms {:.4g} mm, final {:.4g} mm\n",
          1e3 * r.position_error.value, r.position_error.time, 1e3 * r.rms_position_error,
          1e3 * r.final_position_error);
      std::cout << fmt::format(
          "  attitude error: max {:.4g} deg at t = {:.2f} s, rms {:.4g} deg, final {:.4g} deg\n",
          kDeg * r.attitude_error.value, r.attitude_error.time, kDeg * r.rms_attitude_error,
          kDeg * r.final_attitude_error);
      std::cout << fmt::format(
          "  corridor: worst penetration {:+.4f} m at t = {:.2f} s (tolerance {:.3g} m): {}\n",
          r.penetration.value, r.penetration.time, r.corridor_tolerance,
          r.inside_corridor ? "inside" : "LEFT THE CORRIDOR");
      if (r.motors)
        std::cout << fmt::format(
            "  rotors: commands allocated, saturated and lagged by {:g} s motors; commanded "
            "thrust {:.3g} to {:.3g} N, saturated for {:.3g} s\n",
            r.motor_time_constant, r.min_commanded_thrust, r.max_commanded_thrust, r.saturated_time);
      if (!a->output.empty()) std::cout << "  wrote " << a->output << "\n";
    }
    return r.inside_corridor ? 0 : 1;
  };
}

OMNITRAJ_COMMAND(40, add_simulate_command);

}  // namespace omnitraj::cli
