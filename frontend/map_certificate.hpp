// A map's obstacles as a claim of the certificate between samples (problem/certificate.hpp):
// the body's clearance from every obstacle and from the map's bounds stays >= 0 at every
// instant, not only at the samples MapChecker::check looks at.
//
// The clearance (MapChecker::clearance) is a lower bound of the distance between the body's
// hull and the obstacles. Every point of the hull is a fixed convex combination of the
// vertices, so it moves at most |v|max + |omega|max r (r: the largest vertex radius) per
// second, and a distance to a fixed set changes by no more than the points it is measured
// from: the clearance's rate is bounded by the same.
#pragma once

#include "frontend/map_check.hpp"
#include "problem/certificate.hpp"

namespace omnitraj {

class MapClaim final : public ClearanceClaim {
 public:
  MapClaim(const MapChecker& checker, const std::vector<Vec3>& shape);
  std::string name() const override { return "map"; }
  int count(const SampleState&) const override { return 1; }
  int max_count() const override { return 1; }
  void values(const SampleState& s, double* g) const override;
  double rate(const SampleState&, int, double speed, double spin) const override {
    return speed + spin * radius_;
  }

 private:
  const MapChecker& checker_;
  double radius_ = 0.0;
};

// The certificate of `trajectory` against the map alone (options.model_claims off): its
// claims[0] is the map's, with the least clearance it shows.
Certificate certify_against_map(const MapChecker& checker, const ProblemModel& model,
                                const Trajectory& trajectory, CertificateOptions options = {});

}  // namespace omnitraj
