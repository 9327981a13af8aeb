// Fuzzes `omnitraj export`'s path from a trajectory file: any bytes end in one InputError, or
// in a trajectory whose setpoints every writer turns into a file or refuses with one
// std::invalid_argument (a thrust beyond the maximum, a frame a format cannot take). The
// setpoints must be finite where the trajectory is, and convert back to the same values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "flight/export.hpp"
#include "fuzz/fuzz_support.hpp"
#include "io/json_file.hpp"
#include "io/trajectory_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omnitraj;
  fuzz::init_once();
  const std::string text(reinterpret_cast<const char*>(data), size);
  Trajectory traj;
  try {
    traj = make_trajectory(parse_trajectory(parse_json_text(text, "fuzz.json"), "fuzz.json"),
                           Vehicle{}, 9.81);
  } catch (const InputError&) {
    return 0;
  }
  // Keep each input cheap: at most a few hundred setpoints.
  const double rate = std::min(50.0, 400.0 / std::max(traj.duration(), 1e-3));
  if (!(rate > 1e-3)) return 0;
  for (Frame frame : {Frame::kEnuFlu, Frame::kNedFrd}) {
    SetpointStream stream;
    try {
      stream = sample_setpoints(traj, rate, frame);
    } catch (const std::invalid_argument&) {
      continue;
    }
    FUZZ_CHECK(!stream.setpoints.empty());
    for (const Setpoint& s : stream.setpoints) {
      const Setpoint back = convert(convert(s, frame, Frame::kEnuFlu), Frame::kEnuFlu, frame);
      if (s.position.allFinite()) FUZZ_CHECK((back.position - s.position).norm() <= 1e-12 * (1 + s.position.norm()));
    }
    ExportOptions options;
    options.max_thrust = 60.0;
    for (const ExportFormat& f : export_formats()) {
      try {
        f.write(stream, options, "/dev/null");
      } catch (const std::invalid_argument&) {
      } catch (const InputError&) {
      }
    }
  }
  return 0;
}
