// The omnitraj-trajectory/1 file (see docs/file-formats.md): the solver's report, the
// polynomial pieces, and evenly spaced samples carrying every flatness quantity.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "planner/planner.hpp"

namespace omnitraj {

inline constexpr const char* kTrajectoryFormat = "omnitraj-trajectory/1";

// The most sample intervals a file holds: 2000 s at 0.01 s (a sample is about 1 KB of JSON,
// several while the document is built). A longer flight (an unconverged run can stand for
// hours) is sampled more coarsely; "sample_dt" and a warning in the file say so.
inline constexpr int kMaxWrittenSamples = 200'000;

// The spacing a trajectory file's samples may have: [1e-4, 10] s, else
// InputError("", field, "must be in [1e-4, 10] s (got ...)") (`omnitraj plan --sample-dt`, the
// Python module's sample_dt).
void check_sample_dt(double sample_dt, const std::string& field);

// The feasibility loop's rounds as the trajectory file's "feasibility" object; null when the
// first solve passed or the loop was off (the file then has no such object).
nlohmann::json feasibility_to_json(const FeasibilityReport& report, const ProblemModel& model);
// The certificate between samples as the trajectory file's "certificate" (docs/file-formats.md).
nlohmann::json certificate_to_json(const Certificate& certificate, const ProblemModel& model);

// samples every sample_dt seconds, both end points included.
nlohmann::json trajectory_to_json(const PlanResult& result, const ProblemModel& model,
                                  double sample_dt);

// Written atomically: an existing file is replaced only once the new one is complete.
void write_trajectory(const std::string& path, const PlanResult& result,
                      const ProblemModel& model, double sample_dt);

}  // namespace omnitraj
