// Reads an omnitraj-trajectory/1 file back into a Trajectory (for `omnitraj simulate` and
// anything else that consumes plans). Only the polynomial pieces define the trajectory; the
// samples are a convenience of the file and are not read. Every problem is one
// InputError(file, field, problem), e.g. "pieces[3].coefficients[2][4]: must be a finite
// number (got null)"; keys the reader does not need are ignored (the writer may add some).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/input_limits.hpp"
#include "math/minco.hpp"
#include "problem/problem_spec.hpp"
#include "problem/trajectory.hpp"

namespace omnitraj {

struct TrajectoryFile {
  std::string source;        // file name for messages
  std::string status;        // the solver's status as written
  std::string solver;
  std::string attitude_map;  // a registered attitude map
  bool verified = false;
  double duration = 0.0;     // s, the sum of the piece durations
  int order = 0;             // MINCO s: every piece has 2s coefficient rows
  Minco::RowMat coefficients;     // (2s * pieces) x 6, ascending powers of local time
  VecX durations;                 // pieces
  std::vector<int> piece_polytope;  // pieces
};

// The limits of a file (kMaxTrajectoryPieces, kMaxTrajectorySamples, ...) are in
// io/input_limits.hpp; the samples are parsed but not kept.

// Validates an already parsed document.
TrajectoryFile parse_trajectory(const nlohmann::json& document, const std::string& source_name);

// Reads, parses and validates the file at `path`.
TrajectoryFile read_trajectory_file(const std::string& path);

// The trajectory of `file` flown by `problem`'s vehicle under its gravity. InputError when a
// piece names a polytope the problem's corridor does not have, or the attitude map is unknown.
Trajectory make_trajectory(const TrajectoryFile& file, const ProblemSpec& problem);
// The same flown by `vehicle` under `gravity`, with no corridor to check the pieces' polytopes
// against (for a command given the trajectory alone, such as `omnitraj export`).
Trajectory make_trajectory(const TrajectoryFile& file, const Vehicle& vehicle, double gravity);

}  // namespace omnitraj
