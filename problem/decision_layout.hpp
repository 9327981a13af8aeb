// The decision vector x = [xi_1 .. xi_{M-1} | sigma_1 .. sigma_{M-1} | tau_1 .. tau_M] and the
// one place that reads and writes it: joint j's position is hulls[j].forward(xi_j) (in the
// overlap of two polytopes a hull map; inside one, xi_j itself unless settings.inner_waypoints
// is "hull"), its attitude parameter sigma_j is free, and piece i lasts time_map::forward(tau_i).
#pragma once

#include <vector>

#include "core/types.hpp"
#include "math/minco.hpp"
#include "math/waypoint_map.hpp"

namespace omnitraj {

class DecisionLayout {
 public:
  DecisionLayout() = default;
  // M pieces (which corridor polytope each must stay in) and the M-1 joints' position maps.
  DecisionLayout(std::vector<int> piece_polytope, std::vector<HullMap> hulls);

  int pieces = 0;
  std::vector<int> piece_polytope;  // M
  std::vector<HullMap> hulls;       // M-1
  std::vector<int> xi_offset;       // M-1
  int sigma_offset = 0;
  int tau_offset = 0;
  int dimension = 0;

  // x -> the joints (M-1 rows of z = [p; sigma]) and the durations (M).
  void decode(const VecX& x, Minco::RowMat& points, VecX& durations) const;
  // The joints' positions and attitude parameters and the durations -> x, the inverse of
  // decode() for positions that the hull maps reach.
  VecX encode(const std::vector<Vec3>& positions, const std::vector<Vec3>& sigmas,
              const VecX& durations) const;
  // The pull-back of dL/d(joints) (gq, M-1 rows of 6) and dL/dT (gT) into dL/dx, for the
  // pieces [begin, end) and the joints that end them: writes those entries of g (the hull
  // maps' parts are added, so they must be zero before), adds each joint's regulariser
  // (HullMap::regulariser at `norm_weight`) to g and stores its value in regulariser[j].
  void pull_back(const VecX& x, const Minco::RowMat& gq, const VecX& gT, double norm_weight,
                 VecX& g, double* regulariser, int begin, int end) const;
};

}  // namespace omnitraj
