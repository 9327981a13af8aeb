// Everything an evaluation needs that does not change during a solve: the terms, the attitude
// map, the corridor, the boundary conditions and the decision-vector layout.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "attitude/attitude_map.hpp"
#include "problem/corridor_model.hpp"
#include "problem/decision_layout.hpp"
#include "math/minco.hpp"
#include "problem/problem_spec.hpp"
#include "penalties/penalty.hpp"

namespace omnitraj {

// One named, weighted term. The model's list is the one home of each term's name, type,
// weight and switch from set-up on (Planner::set_weight and set_enabled write here); the
// spec's `penalties` are the statement it was made from. Switched off terms stay listed
// (ablations) but cost nothing.
struct Term {
  std::string name;  // unique in the problem (TermSpec::name)
  std::string type;
  double weight = 1.0;
  bool enabled = true;
  nlohmann::json params = nlohmann::json::object();  // its own parameters, as stated
  std::string field;  // where it was stated, e.g. "penalties[2]", for messages
  std::shared_ptr<const Penalty> penalty;
};

struct ProblemModel {
  // The statement, but for its terms: they moved into `terms` at set-up, so spec.penalties is
  // empty here (stated_problem() gives the statement with the terms as they are now).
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

// The problem as the model states it now: its spec with the terms, their weights and switches
// as set since set-up (for writers and independent checks).
ProblemSpec stated_problem(const ProblemModel& model);

}  // namespace omnitraj
