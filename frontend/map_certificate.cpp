#include "frontend/map_certificate.hpp"

#include <algorithm>

namespace omnitraj {

MapClaim::MapClaim(const MapChecker& checker, const std::vector<Vec3>& shape)
    : checker_(checker) {
  for (const Vec3& v : shape) radius_ = std::max(radius_, v.norm());
}

void MapClaim::values(const SampleState& s, double* g) const { g[0] = checker_.clearance(s.p, s.R); }

Certificate certify_against_map(const MapChecker& checker, const ProblemModel& model,
                                const Trajectory& trajectory, CertificateOptions options) {
  const MapClaim claim(checker, model.spec.vehicle.shape);
  options.model_claims = false;
  return certify(model, trajectory, {&claim}, options);
}

}  // namespace omnitraj
