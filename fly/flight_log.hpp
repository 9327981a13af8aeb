// The flight log of `omnitraj fly` (omnitraj-flight/1): every replan, the flown path, the
// revealed map and the latency and iteration statistics, as JSON (docs/flying.md).
#pragma once

#include <nlohmann/json.hpp>

#include "fly/receding_horizon.hpp"

namespace omnitraj {

inline constexpr const char* kFlightFormat = "omnitraj-flight/1";

// The q-quantile (0..1, linear between order statistics) of `values`; NaN when empty.
double quantile(std::vector<double> values, double q);

struct FlightStatistics {
  int replans = 0, switched = 0, verified = 0, certified = 0, late = 0;
  double latency_p50_ms = 0, latency_p99_ms = 0, latency_max_ms = 0;
  // Over the replans that have both (compare_cold): median iterations, and their ratio.
  int compared = 0;
  double warm_median_iterations = 0, cold_median_iterations = 0;
};
FlightStatistics flight_statistics(const FlightLog& log);

nlohmann::json flight_log_to_json(const FlightLog& log, const FlyOptions& options,
                                  const std::string& world, const Vec3& start, const Vec3& goal);

}  // namespace omnitraj
