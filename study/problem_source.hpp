// The problems of a study, built from their sources: a file read (its plugins loaded), a
// problem of the hard suite drawn and witness-checked, or a random map of the paper's kind
// through the front end. Generated problems depend on their parameters only, so every shard of
// a study builds the same ones.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "frontend/obstacle_map.hpp"
#include "problem/problem_spec.hpp"
#include "study/study_spec.hpp"

namespace omnitraj::study {

struct BuiltProblem {
  bool ok = false;
  std::string error;        // why there is no problem (a suite draw refused, no path, no corridor)
  std::string description;  // what it is, one line
  ProblemSpec spec;
  std::shared_ptr<const ObstacleMap> map;  // maps only: the obstacles the result is checked against
  nlohmann::json document;  // the problem file (omnitraj-problem/1) of spec
  std::string hash;         // of the document
};

// A file that cannot be read is bad input (InputError); a generated problem that cannot be
// made is a BuiltProblem with ok = false and the reason (its runs are recorded as such).
BuiltProblem build_problem(const StudyProblem& source);

}  // namespace omnitraj::study
