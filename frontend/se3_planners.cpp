#include "frontend/se3_planners.hpp"

#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "frontend/se3_search.hpp"

namespace omnitraj {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// A planner whose own generator (OMPL keeps it protected) is seeded from ours.
template <class P>
class Seeded : public P {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint32_t seed) : P(si) {
    this->rng_.setLocalSeed(seed);
  }
};

template <class P>
ob::PlannerPtr seeded(const ob::SpaceInformationPtr& si, std::uint32_t seed) {
  return std::make_shared<Seeded<P>>(si, seed);
}

class FirstPathLength : public ob::PathLengthOptimizationObjective {
 public:
  explicit FirstPathLength(const ob::SpaceInformationPtr& si)
      : ob::PathLengthOptimizationObjective(si) {
    setCostThreshold(infiniteCost());
  }
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& problem,
                                                   unsigned int max_calls) const override {
    return std::make_shared<ob::RejectionInfSampler>(problem, max_calls);
  }
};

}  // namespace

const std::vector<Se3PlannerEntry>& se3_planners() {
  static const std::vector<Se3PlannerEntry> list = {
      {"rrt_connect", true, &seeded<og::RRTConnect>},
      {"rrt", true, &seeded<og::RRT>},
      // PRM grows its roadmap in a thread of its own while another looks for a solution: what
      // it holds when one is found depends on timing.
      {"prm", false, &seeded<og::PRM>},
      // LazyPRM draws only from the sampler.
      {"lazy_prm", true,
       [](const ob::SpaceInformationPtr& si, std::uint32_t) -> ob::PlannerPtr {
         return std::make_shared<og::LazyPRM>(si);
       }},
      {"kpiece", true, &seeded<og::KPIECE1>},
      // BIT*'s implicit graph keeps a generator of its own that no subclass reaches.
      {"bit_star", false,
       [](const ob::SpaceInformationPtr& si, std::uint32_t) -> ob::PlannerPtr {
         return std::make_shared<og::BITstar>(si);
       }},
  };
  return list;
}

const Se3PlannerEntry& se3_planner(const std::string& name) {
  for (const Se3PlannerEntry& e : se3_planners())
    if (name == e.name) return e;
  throw std::invalid_argument(fmt::format("unknown SE(3) planner '{}' (known: {})", name,
                                          fmt::join(se3_planner_names(), ", ")));
}

ob::OptimizationObjectivePtr se3_first_path_objective(const ob::SpaceInformationPtr& si) {
  return std::make_shared<FirstPathLength>(si);
}

std::uint32_t se3_derived_seed(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (k + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z % 4294967291ULL) + 1;
}

}  // namespace omnitraj
