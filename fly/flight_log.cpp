#include "fly/flight_log.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnitraj {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double x = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(x));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - static_cast<double>(i)) * (v[j] - v[i]);
}

FlightStatistics flight_statistics(const FlightLog& log) {
  FlightStatistics s;
  std::vector<double> latency, warm, cold;
  for (const ReplanRecord& r : log.replans) {
    ++s.replans;
    s.switched += r.switched;
    s.verified += r.verified;
    s.certified += r.certified;
    s.late += r.late;
    latency.push_back(r.latency_ms);
    if (r.cold_iterations >= 0) {
      warm.push_back(r.iterations);
      cold.push_back(r.cold_iterations);
    }
  }
  s.latency_p50_ms = quantile(latency, 0.5);
  s.latency_p99_ms = quantile(latency, 0.99);
  s.latency_max_ms = latency.empty() ? 0.0 : *std::max_element(latency.begin(), latency.end());
  s.compared = static_cast<int>(warm.size());
  s.warm_median_iterations = quantile(warm, 0.5);
  s.cold_median_iterations = quantile(cold, 0.5);
  return s;
}

namespace {
nlohmann::json vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}
nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
}  // namespace

nlohmann::json flight_log_to_json(const FlightLog& log, const FlyOptions& o,
                                  const std::string& world, const Vec3& start, const Vec3& goal) {
  nlohmann::json j;
  j["format"] = kFlightFormat;
  j["world"] = world;
  j["start"] = vec(start);
  j["goal"] = vec(goal);
  j["options"] = {{"range", o.sensor.range},
                  {"horizontal_fov_deg", o.sensor.horizontal_fov * 180.0 / M_PI},
                  {"vertical_fov_deg", o.sensor.vertical_fov * 180.0 / M_PI},
                  {"rays", {o.sensor.horizontal_rays, o.sensor.vertical_rays}},
                  {"noise", o.sensor.noise},
                  {"seed", o.sensor.seed},
                  {"replan_period", o.replan_period},
                  {"budget", o.budget},
                  {"horizon", o.horizon},
                  {"voxel", o.voxel},
                  {"warm", o.warm},
                  {"compare_cold", o.compare_cold}};
  const FlightStatistics s = flight_statistics(log);
  j["outcome"] = log.outcome;
  j["reached"] = log.reached;
  j["collision_free"] = log.collision_free;
  j["hidden_world_check"] = {{"collision_free", log.hidden_check.collision_free},
                             {"min_clearance_m", log.hidden_check.min_clearance},
                             {"at_time", log.hidden_check.at_time},
                             {"nearest", log.hidden_check.nearest},
                             {"samples", log.hidden_check.samples},
                             {"first_collision", log.hidden_check.first_collision}};
  j["flight_time"] = log.flight_time;
  j["path_length"] = log.path_length;
  j["statistics"] = {{"replans", s.replans},
                     {"switched", s.switched},
                     {"verified", s.verified},
                     {"certified", s.certified},
                     {"late", s.late},
                     {"latency_p50_ms", number(s.latency_p50_ms)},
                     {"latency_p99_ms", number(s.latency_p99_ms)},
                     {"latency_max_ms", s.latency_max_ms},
                     {"compared_with_cold", s.compared},
                     {"warm_median_iterations", number(s.warm_median_iterations)},
                     {"cold_median_iterations", number(s.cold_median_iterations)}};
  nlohmann::json replans = nlohmann::json::array();
  for (const ReplanRecord& r : log.replans) {
    nlohmann::json e = {{"t", r.t},
                        {"latency_ms", r.latency_ms},
                        {"frontend_ms", r.frontend_ms},
                        {"plan_ms", r.plan_ms},
                        {"iterations", r.iterations},
                        {"verified", r.verified},
                        {"certified", r.certified},
                        {"switched", r.switched},
                        {"late", r.late},
                        {"reduced_clearance", r.reduced_clearance},
                        {"se3", r.se3},
                        {"urgent", r.urgent},
                        {"warm_joints", r.warm_joints},
                        {"joints", r.joints},
                        {"distance_to_goal", r.distance_to_goal},
                        {"revealed_voxels", r.revealed_voxels}};
    if (r.cold_iterations >= 0) {
      e["cold_iterations"] = r.cold_iterations;
      e["cold_verified"] = r.cold_verified;
    }
    if (!r.failure.empty()) e["failure"] = r.failure;
    replans.push_back(std::move(e));
  }
  j["replans"] = std::move(replans);
  nlohmann::json flown = nlohmann::json::array();
  for (std::size_t k = 0; k < log.t.size(); ++k)
    flown.push_back({log.t[k], log.p[k].x(), log.p[k].y(), log.p[k].z(), log.q[k][0],
                     log.q[k][1], log.q[k][2], log.q[k][3]});
  j["flown_columns"] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
  j["flown"] = std::move(flown);
  j["revealed_map"] = map_to_json(log.revealed);
  return j;
}

}  // namespace omnitraj
