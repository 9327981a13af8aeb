// omnitraj export TRAJ.json --format F -o OUT [--rate HZ] [--frame enu|ned] [--problem P]:
// the trajectory's setpoints (full pose, rates, body thrust, rotor commands) in the format a
// controller's ecosystem reads (flight/export.hpp, docs/flying.md). Exit 0 written; 2 bad
// input, with nothing written.
#include <cmath>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "core/error.hpp"
#include "flight/export.hpp"
#include "io/problem_reader.hpp"
#include "io/trajectory_reader.hpp"

namespace omnitraj::cli {

namespace {

// ROS works in ENU/FLU, PX4 and MAVLink in NED/FRD.
Frame default_frame(const std::string& format) {
  return format == "rosbag" || format == "mcap" ? Frame::kEnuFlu : Frame::kNedFrd;
}

std::string format_list() {
  std::string text;
  for (const ExportFormat& f : export_formats())
    text += fmt::format("\n  {:<8} ({}) {}", f.name, f.extension, f.summary);
  return text;
}

}  // namespace

Run add_export_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "export", "Write a trajectory's setpoints for a controller (ROS bag, MCAP, PX4 CSV, MAVLink)");
  cmd->footer("Formats:" + format_list());
  struct Args {
    std::string trajectory, format, output, problem, frame;
    double rate = 50.0;
    double max_thrust = 0.0;
    double start_time = 0.0;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("trajectory", a->trajectory, "omnitraj-trajectory/1 file")->required();
  cmd->add_option("--format", a->format, "rosbag, mcap, px4-csv or mavlink")->required();
  cmd->add_option("-o,--output", a->output, "file to write")->required();
  cmd->add_option("--rate", a->rate, "setpoints per second, Hz")->capture_default_str();
  cmd->add_option("--frame", a->frame,
                  "enu (ENU world, FLU body: ROS) or ned (NED world, FRD body: PX4, MAVLink); "
                  "default: enu for rosbag and mcap, ned for px4-csv and mavlink");
  cmd->add_option("--problem", a->problem,
                  "the problem it was planned for: its vehicle's mass, inertia and rotors give "
                  "the body thrust, torque and rotor commands (default: the default vehicle, "
                  "2 kg, no rotors)");
  cmd->add_option("--max-thrust", a->max_thrust,
                  "N that PX4's and MAVLink's normalised thrust_body maps to 1 (default: the "
                  "sum of the rotors' f_max)");
  cmd->add_option("--start-time", a->start_time,
                  "s since the Unix epoch stamped on t = 0 (ROS stamps, .tlog records); 0: "
                  "stamps relative to the start")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors");

  return [a]() {
    const ExportFormat* format = nullptr;
    try {
      format = &export_format(a->format);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "--format", e.what());
    }
    Frame frame = default_frame(format->name);
    if (!a->frame.empty()) {
      try {
        frame = parse_frame(a->frame);
      } catch (const std::invalid_argument& e) {
        throw InputError("", "--frame", e.what());
      }
    }
    if (!(a->max_thrust >= 0.0) || !std::isfinite(a->max_thrust))
      throw InputError("", "--max-thrust", fmt::format("must be >= 0 N (got {})", a->max_thrust));
    if (!(a->start_time >= 0.0) || !std::isfinite(a->start_time))
      throw InputError("", "--start-time", fmt::format("must be >= 0 s (got {})", a->start_time));
    check_output_path(a->output);

    const TrajectoryFile file = read_trajectory_file(a->trajectory);
    std::optional<Trajectory> trajectory;
    if (a->problem.empty()) {
      trajectory.emplace(make_trajectory(file, Vehicle{}, ProblemSpec{}.gravity));
    } else {
      const ProblemSpec problem = read_problem_file(a->problem);
      trajectory.emplace(make_trajectory(file, problem));
    }
    ExportOptions options;
    options.start_time = a->start_time;
    options.max_thrust = a->max_thrust;
    const Vehicle& vehicle = trajectory->vehicle();
    if (options.max_thrust == 0.0)
      for (const Rotor& r : vehicle.actuators.rotors) options.max_thrust += r.f_max;

    SetpointStream stream;
    try {
      stream = sample_setpoints(*trajectory, a->rate, frame);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "--rate", e.what());
    }
    try {
      format->write(stream, options, a->output);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "--format " + format->name, e.what());
    }
    if (!a->quiet) {
      std::cout << fmt::format(
          "omnitraj export: {} -> {} ({})\n  {} setpoints at {:g} Hz over {:.3f} s, frame {}{}\n",
          a->trajectory, a->output, format->name, stream.setpoints.size(), stream.rate,
          trajectory->duration(), frame == Frame::kEnuFlu ? "ENU/FLU" : "NED/FRD",
          stream.rotors > 0 ? fmt::format(", {} rotor commands{}", stream.rotors,
                                          stream.tilting ? " with tilts" : "")
                            : "");
      if (a->problem.empty())
        std::cout << "  note: no --problem: thrust and torque are the default vehicle's (2 kg)\n";
    }
    return 0;
  };
}

OMNITRAJ_COMMAND(35, add_export_command);

}  // namespace omnitraj::cli
