// Everything an evaluation needs that does not change during a solve: the terms, the attitude
// map, the corridor, the boundary conditions and the decision-vector layout.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "attitude/attitude_map.hpp"
#include "problem/corridor_model.hpp"
#include "math/minco.hpp"
#include "problem/problem_spec.hpp"
#include "math/waypoint_map.hpp"
#include "penalties/penalty.hpp"

namespace omnitraj {

// One named, weighted term; switched off terms stay listed (ablations) but cost nothing.
struct Term {
  std::string name;  // unique in the problem (TermSpec::name)
  std::string type;
  double weight = 1.0;
  bool enabled = true;
  std::shared_ptr<const Penalty> penalty;
};

// x = [xi_1 .. xi_{M-1} | sigma_1 .. sigma_{M-1} | tau_1 .. tau_M]: joint j's position is
// hulls[j].forward(xi_j) (in the overlap of two polytopes a hull map; inside one, xi_j itself
// unless settings.inner_waypoints is "hull"), its attitude parameter sigma_j is free, and
// piece i lasts time_map::forward(tau_i).
struct DecisionLayout {
  int pieces = 0;
  std::vector<int> piece_polytope;  // M: which corridor polytope each piece must stay in
  std::vector<HullMap> hulls;       // M-1
  std::vector<int> xi_offset;       // M-1
  int sigma_offset = 0;
  int tau_offset = 0;
  int dimension = 0;
};

struct ProblemModel {
  ProblemSpec spec;
  CorridorModel corridor;
  std::shared_ptr<const AttitudeMap> attitude;
  std::vector<Term> terms;
  unsigned needs = 0;           // union of the enabled terms' StateNeeds
  DecisionLayout layout;
  Minco::RowMat head, tail;     // s x 6 boundary conditions in z = [p; sigma]
  // Found while setting up (e.g. an overlap too small for the body): reported with the result.
  std::vector<std::string> warnings;
};

}  // namespace omnitraj
