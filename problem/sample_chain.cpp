#include "problem/sample_chain.hpp"

namespace omnitraj {

SigmaJet assemble_state(const SampleRows& z, SampleState& st) {
  SigmaJet jet;
  st.p = Vec3(z[0][0], z[0][1], z[0][2]);
  st.v = Vec3(z[1][0], z[1][1], z[1][2]);
  st.a = Vec3(z[2][0], z[2][1], z[2][2]);
  jet.s = Vec3(z[0][3], z[0][4], z[0][5]);
  jet.ds = Vec3(z[1][3], z[1][4], z[1][5]);
  jet.dds = Vec3(z[2][3], z[2][4], z[2][5]);
  if (z[3]) {
    st.j = Vec3(z[3][0], z[3][1], z[3][2]);
    jet.ddds = Vec3(z[3][3], z[3][4], z[3][5]);
  }
  return jet;
}

void assemble_attitude(const AttitudeMap& map, const SigmaJet& jet, AttitudeOrder order,
                       AttitudeCache* cache, SampleState& st) {
  AttitudeState att;
  map.forward(jet, order, att, cache);
  st.q = att.q;
  st.R = att.R;
  st.omega = att.omega;
  st.omega_dot = att.omega_dot;
  if (order == AttitudeOrder::third) st.omega_ddot = att.omega_ddot;
}

void pull_back_state(const StateGradient& grad, const AttitudeMap* map, const SigmaJet& jet,
                     AttitudeOrder order, const AttitudeCache* cache, PieceSampler::Row6* gz) {
  gz[0] << grad.p.transpose(), 0.0, 0.0, 0.0;
  gz[1] << grad.v.transpose(), 0.0, 0.0, 0.0;
  gz[2] << grad.a.transpose(), 0.0, 0.0, 0.0;
  gz[3] << grad.j.transpose(), 0.0, 0.0, 0.0;
  const bool third = order == AttitudeOrder::third;
  // The map's backward is linear in the adjoint: where the attitude's part is zero (only terms
  // on p, v, a or j are active here) it would add only zeros.
  if (!map || ((grad.R.array() == 0.0).all() && (grad.omega.array() == 0.0).all() &&
               (grad.omega_dot.array() == 0.0).all() &&
               (!third || (grad.omega_ddot.array() == 0.0).all())))
    return;
  AttitudeAdjoint adjoint;
  adjoint.R = grad.R;
  adjoint.omega = grad.omega;
  adjoint.omega_dot = grad.omega_dot;
  if (third) adjoint.omega_ddot = grad.omega_ddot;
  SigmaJet g;
  map->backward(jet, order, adjoint, cache, g);
  gz[0].tail<3>() = g.s.transpose();
  gz[1].tail<3>() = g.ds.transpose();
  gz[2].tail<3>() = g.dds.transpose();
  if (third) gz[3].tail<3>() = g.ddds.transpose();
}

}  // namespace omnitraj
