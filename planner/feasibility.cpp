#include "planner/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omnitraj {

int raise_multipliers(const ProblemModel& model, const CheckReport& check,
                      const std::vector<double>& piece_worst, double growth,
                      std::vector<double>& multipliers) {
  const std::size_t terms = model.terms.size();
  if (terms == 0 || piece_worst.size() != multipliers.size()) return 0;
  const std::size_t pieces = multipliers.size() / terms;
  const double half_growth = std::sqrt(growth);
  int raised = 0;
  for (std::size_t k = 0; k < terms; ++k) {
    if (!model.terms[k].enabled || k >= check.terms.size()) continue;
    const double allowed = check.terms[k].allowed;
    for (std::size_t i = 0; i < pieces; ++i) {
      const double v = piece_worst[k * pieces + i];
      double& m = multipliers[k * pieces + i];
      double factor = 1.0;
      if (v > allowed) factor = growth, ++raised;  // also +inf (a broken sample)
      else if (v > 0.5 * allowed) factor = half_growth;
      m = std::min(kMaxFeasibilityMultiplier, m * factor);
    }
  }
  return raised;
}

int refine_pieces(const ProblemModel& model, const CheckReport& check,
                  const std::vector<double>& piece_worst,
                  const std::vector<double>& sampled_worst, int max_level,
                  std::vector<int>& levels) {
  const std::size_t terms = model.terms.size(), pieces = levels.size();
  if (terms == 0 || piece_worst.size() != terms * pieces ||
      sampled_worst.size() != piece_worst.size())
    return 0;
  int refined = 0;
  for (std::size_t i = 0; i < pieces; ++i) {
    if (levels[i] >= max_level) continue;
    for (std::size_t k = 0; k < terms && k < check.terms.size(); ++k) {
      if (!model.terms[k].enabled) continue;
      const double v = piece_worst[k * pieces + i], seen = sampled_worst[k * pieces + i];
      if (v > check.terms[k].allowed && std::isfinite(v) && !(seen >= 0.5 * v)) {
        ++levels[i], ++refined;
        break;
      }
    }
  }
  return refined;
}

bool FeasibilityReport::refined() const {
  for (std::size_t i = 1; i < piece_samples.size(); ++i)
    if (piece_samples[i] != piece_samples[0]) return true;
  return false;
}

double check_badness(const CheckReport& check, double corridor_tolerance) {
  double worst = check.body_outside / corridor_tolerance;
  for (const TermReport& t : check.terms)
    if (t.enabled)
      worst = std::max(worst, t.allowed > 0.0 ? t.max_violation / t.allowed
                                              : std::numeric_limits<double>::infinity());
  return std::isnan(worst) ? std::numeric_limits<double>::infinity() : worst;
}

}  // namespace omnitraj
