// The attitude-map tests' calls in the maps' own terms, one pass each: the second order
// (optionally through the cache) and the third, with sigma's derivatives and the adjoints as
// separate vectors, as the formulas the tests check are written.
#pragma once

#include "attitude/attitude_map.hpp"

namespace omnitraj {

inline void forward2(const AttitudeMap& map, const Vec3& s, const Vec3& ds, const Vec3& dds,
                     AttitudeState& out, AttitudeCache* cache = nullptr) {
  map.forward({s, ds, dds}, AttitudeOrder::second, out, cache);
}

// ADDS dL/ds, dL/dds, dL/ddds, as backward() does.
inline void backward2(const AttitudeMap& map, const Vec3& s, const Vec3& ds, const Vec3& dds,
                      const Mat3& gR, const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s,
                      Vec3& g_ds, Vec3& g_dds, const AttitudeCache* cache = nullptr) {
  AttitudeAdjoint adjoint;
  adjoint.R = gR;
  adjoint.omega = g_omega;
  adjoint.omega_dot = g_omega_dot;
  SigmaJet out{g_s, g_ds, g_dds};
  map.backward({s, ds, dds}, AttitudeOrder::second, adjoint, cache, out);
  g_s = out.s, g_ds = out.ds, g_dds = out.dds;
}

inline void forward3(const AttitudeMap& map, const Vec3& s, const Vec3& ds, const Vec3& dds,
                     const Vec3& ddds, AttitudeState& out, Vec3& omega_ddot) {
  map.forward({s, ds, dds, ddds}, AttitudeOrder::third, out, nullptr);
  omega_ddot = out.omega_ddot;
}

inline void backward3(const AttitudeMap& map, const Vec3& s, const Vec3& ds, const Vec3& dds,
                      const Vec3& ddds, const Mat3& gR, const Vec3& g_omega,
                      const Vec3& g_omega_dot, const Vec3& g_omega_ddot, Vec3& g_s, Vec3& g_ds,
                      Vec3& g_dds, Vec3& g_ddds) {
  AttitudeAdjoint adjoint;
  adjoint.R = gR;
  adjoint.omega = g_omega;
  adjoint.omega_dot = g_omega_dot;
  adjoint.omega_ddot = g_omega_ddot;
  SigmaJet out{g_s, g_ds, g_dds, g_ddds};
  map.backward({s, ds, dds, ddds}, AttitudeOrder::third, adjoint, nullptr, out);
  g_s = out.s, g_ds = out.ds, g_dds = out.dds, g_ddds = out.ddds;
}

}  // namespace omnitraj
