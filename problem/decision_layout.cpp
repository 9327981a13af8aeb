#include "problem/decision_layout.hpp"

#include <algorithm>

namespace omnitraj {

DecisionLayout::DecisionLayout(std::vector<int> piece_polytope_in, std::vector<HullMap> hulls_in)
    : pieces(static_cast<int>(piece_polytope_in.size())),
      piece_polytope(std::move(piece_polytope_in)),
      hulls(std::move(hulls_in)) {
  int offset = 0;
  for (const HullMap& h : hulls) xi_offset.push_back(offset), offset += h.dimension();
  sigma_offset = offset;
  tau_offset = offset + 3 * (pieces - 1);
  dimension = tau_offset + pieces;
}

void DecisionLayout::decode(const VecX& x, Minco::RowMat& points, VecX& durations) const {
  points.resize(pieces - 1, 6);
  durations.resize(pieces);
  for (int j = 0; j + 1 < pieces; ++j) {
    points.row(j).head<3>() = hulls[j].forward(x.data() + xi_offset[j]).transpose();
    points.row(j).tail<3>() = x.segment<3>(sigma_offset + 3 * j).transpose();
  }
  for (int i = 0; i < pieces; ++i) durations[i] = time_map::forward(x[tau_offset + i]);
}

VecX DecisionLayout::encode(const std::vector<Vec3>& positions, const std::vector<Vec3>& sigmas,
                            const VecX& durations) const {
  VecX x(dimension);
  for (int j = 0; j + 1 < pieces; ++j) {
    x.segment(xi_offset[j], hulls[j].dimension()) = hulls[j].inverse(positions[j]);
    x.segment<3>(sigma_offset + 3 * j) = sigmas[j];
  }
  for (int i = 0; i < pieces; ++i) x[tau_offset + i] = time_map::inverse(durations[i]);
  return x;
}

void DecisionLayout::pull_back(const VecX& x, const Minco::RowMat& gq, const VecX& gT,
                               double norm_weight, VecX& g, double* regulariser, int begin,
                               int end) const {
  for (int i = begin; i < end; ++i)
    g[tau_offset + i] = gT[i] * time_map::derivative(x[tau_offset + i]);
  for (int j = begin; j < std::min(end, pieces - 1); ++j) {
    const double* xi = x.data() + xi_offset[j];
    double* gxi = g.data() + xi_offset[j];
    hulls[j].backward(xi, gq.row(j).head<3>().transpose(), gxi);
    regulariser[j] = hulls[j].regulariser(xi, norm_weight, gxi);
    g.segment<3>(sigma_offset + 3 * j) = gq.row(j).tail<3>().transpose();
  }
}

}  // namespace omnitraj
