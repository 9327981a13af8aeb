// Fuzzes the trajectory reader: any bytes end in a TrajectoryFile or one InputError; an
// accepted file is then turned into a Trajectory for a fixed problem and evaluated at a few
// times, where the attitude must be a rotation.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "problem/scenarios.hpp"
#include "fuzz/fuzz_support.hpp"
#include "io/json_file.hpp"
#include "io/trajectory_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omnitraj;
  fuzz::init_once();
  static const ProblemSpec problem = scenario("slot");
  const std::string text(reinterpret_cast<const char*>(data), size);
  TrajectoryFile file;
  Trajectory traj;
  try {
    file = parse_trajectory(parse_json_text(text, "fuzz.json"), "fuzz.json");
    traj = make_trajectory(file, problem);
  } catch (const InputError&) {
    return 0;
  }
  FUZZ_CHECK(traj.pieces() == static_cast<int>(file.durations.size()));
  FUZZ_CHECK(std::isfinite(traj.duration()) && traj.duration() > 0.0);
  for (double u : {0.0, 0.37, 1.0}) {
    const FlatState s = traj.state(u * traj.duration());
    // Every attitude map is total on R^3: moderate finite sigma must give a rotation.
    if (s.sigma.allFinite() && s.sigma.norm() < 1e6) {
      FUZZ_CHECK(s.R.allFinite());
      FUZZ_CHECK((s.R.transpose() * s.R - Mat3::Identity()).norm() < 1e-6);
    }
  }
  return 0;
}
