#include "study/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnitraj::study {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool eligible(const RunRecord& r) {
  return r.verified() && r.result.value("form", std::string()) == "penalty" &&
         r.result.contains("cost") && r.result["cost"].is_number();
}

}  // namespace

std::string target_group(const RunRecord& run, const std::string& variant_settings) {
  return run.problem + "|" + run.result.value("attitude_map", std::string()) + "|" + variant_settings;
}

std::vector<double> times_to_target(const std::vector<RunRecord>& runs,
                                    const std::map<std::string, std::string>& settings_of,
                                    double gap) {
  const auto group = [&](const RunRecord& r) {
    const auto it = settings_of.find(r.variant);
    return target_group(r, it == settings_of.end() ? std::string() : it->second);
  };
  std::map<std::string, double> best;
  for (const RunRecord& r : runs) {
    if (!eligible(r)) continue;
    const double c = r.result["cost"].get<double>();
    auto [it, fresh] = best.emplace(group(r), c);
    if (!fresh) it->second = std::min(it->second, c);
  }
  std::vector<double> out(runs.size(), kNaN);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = runs[i];
    if (!eligible(r)) continue;
    const double f = best.at(group(r));
    const double target = f + gap * std::max(1.0, std::abs(f));
    for (const auto& [ms, cost] : r.trace)
      if (cost <= target) {
        out[i] = ms;
        break;
      }
  }
  return out;
}

}  // namespace omnitraj::study
