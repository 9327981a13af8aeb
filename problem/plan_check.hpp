// The planner's own report on a trajectory: every enabled term's worst violation on dense
// samples, in physical units, against the documented tolerances. (The tests re-check results
// with an independent implementation; this is what `omnitraj plan` reports and exits on.)
#pragma once

#include <string>
#include <vector>

#include "problem/problem_model.hpp"
#include "problem/trajectory.hpp"

namespace omnitraj {

struct TermReport {
  std::string type;
  std::string unit;
  bool enabled = true;
  double max_violation = 0.0;  // worst over the samples; <= 0 means satisfied everywhere
  double at_time = 0.0;        // where the worst one is
  double allowed = 0.0;        // the tolerance it is judged against (same unit)
  bool ok = true;
};

struct CheckReport {
  std::vector<TermReport> terms;  // one per ProblemModel::terms entry, in order
  // The body inside the given corridor is judged always, whether or not a corridor term is
  // listed and enabled: "verified" never passes a body outside the corridor. Metres by which
  // the worst vertex is outside its piece's polytope (<= 0 inside), against
  // settings.check_corridor_tolerance.
  double body_outside = 0.0;
  double body_outside_time = 0.0;
  bool body_inside = true;
  bool ok = true;
  int samples = 0;
  // The attitude map's singularity margin at its smallest along the trajectory.
  double min_singularity_margin = 0.0;
  double singularity_time = 0.0;
  std::string warning;  // non-empty when the trajectory comes near the map's singular set
};

// The longest flight the dense check samples (about 28 h at 0.01 s). A longer one, or one of
// non-finite duration (an unconverged run can stand for either), is not checked and so not
// verified: its enabled terms report an infinite violation and `warning` says why.
inline constexpr double kMaxCheckSamples = 1e7;

// `piece_worst` (optional): also the worst violation of each term on each piece, terms x
// pieces row-major (-inf where a piece has no sample), for the feasibility loop; left empty
// when the trajectory is not checked.
CheckReport check_trajectory(const ProblemModel& model, const Trajectory& trajectory,
                             double dt, std::vector<double>* piece_worst = nullptr);

// The worst violation of each term at the optimiser's own samples: piece i at the fractions
// j / kappa[i] of its duration, j = 0 .. kappa[i], terms x pieces row-major as piece_worst
// (a piece's end counts as its own). The feasibility loop compares it with the dense check's
// to find violations that lie between the samples.
std::vector<double> optimiser_sample_worst(const ProblemModel& model,
                                           const Trajectory& trajectory,
                                           const std::vector<int>& kappa);

}  // namespace omnitraj
