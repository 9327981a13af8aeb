// The omnitraj-trajectory/1 file (see docs/file-formats.md): the solver's report, the
// polynomial pieces, and evenly spaced samples carrying every flatness quantity.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/planner.hpp"

namespace omnitraj {

inline constexpr const char* kTrajectoryFormat = "omnitraj-trajectory/1";

// samples every sample_dt seconds, both end points included.
nlohmann::json trajectory_to_json(const PlanResult& result, const ProblemModel& model,
                                  double sample_dt);

// Written atomically: an existing file is replaced only once the new one is complete.
void write_trajectory(const std::string& path, const PlanResult& result,
                      const ProblemModel& model, double sample_dt);

}  // namespace omnitraj
