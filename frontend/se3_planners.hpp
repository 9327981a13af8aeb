// OMPL's planners the SE(3) search offers by name (frontend/se3_search.hpp), each made seeded,
// and the objective the search gives them. For the code that talks to OMPL itself.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

namespace omnitraj {

struct Se3PlannerEntry {
  const char* name;
  bool deterministic;  // the same seed gives the same path (se3_planner_deterministic)
  std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr&, std::uint32_t)> make;
};

const std::vector<Se3PlannerEntry>& se3_planners();
// std::invalid_argument listing the names for an unknown one.
const Se3PlannerEntry& se3_planner(const std::string& name);

// Path length, with informed samples drawn by rejection from the space's sampler (ours) and a
// cost threshold any path meets: the planners that optimise stop at their first solution, and
// BIT* samples the guide as the others do (OMPL's direct informed sampler for SE(3) would not).
ompl::base::OptimizationObjectivePtr se3_first_path_objective(const ompl::base::SpaceInformationPtr& si);

// The seed of the k-th generator of a search seeded with `seed` (splitmix64's finaliser; never
// 0, which OMPL refuses).
std::uint32_t se3_derived_seed(std::uint64_t seed, std::uint64_t k);

}  // namespace omnitraj
