// The attitude-map interface of plugin ABI 4 (six passes with positional vectors), kept for
// one release so that a map written against it ports by one word: derive from
// LegacyAttitudeMap instead of AttitudeMap. It turns the two passes of today's interface
// into the old six. Deprecated: write forward/backward over a SigmaJet (docs/extending.md).
#pragma once

#include <stdexcept>
#include <string>

#include "attitude/attitude_map.hpp"

namespace omnitraj {

class [[deprecated(
    "LegacyAttitudeMap is the attitude-map interface of plugin ABI 4, kept for one release: "
    "implement AttitudeMap::forward/backward over a SigmaJet (docs/extending.md)")]]
LegacyAttitudeMap : public AttitudeMap {
 public:
  // ABI 4's passes, as they were.
  virtual void forward(const Vec3& s, const Vec3& ds, const Vec3& dds,
                       AttitudeState& out) const = 0;
  virtual void backward(const Vec3& s, const Vec3& ds, const Vec3& dds, const Mat3& gR,
                        const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds,
                        Vec3& g_dds) const = 0;
  virtual void forward_cached(const Vec3& s, const Vec3& ds, const Vec3& dds, AttitudeState& out,
                              AttitudeCache& /*cache*/) const {
    forward(s, ds, dds, out);
  }
  virtual void backward_cached(const AttitudeCache& /*cache*/, const Vec3& s, const Vec3& ds,
                               const Vec3& dds, const Mat3& gR, const Vec3& g_omega,
                               const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds,
                               Vec3& g_dds) const {
    backward(s, ds, dds, gR, g_omega, g_omega_dot, g_s, g_ds, g_dds);
  }
  // Virtual again here, as in ABI 4 (it hides AttitudeMap's), so that an old map's override
  // still overrides.
  virtual bool has_angular_jerk() const { return false; }
  virtual void forward_jerk(const Vec3&, const Vec3&, const Vec3&, const Vec3&, AttitudeState&,
                            Vec3&) const {
    throw std::logic_error("attitude map " + name() + " does not provide the angular jerk");
  }
  virtual void backward_jerk(const Vec3&, const Vec3&, const Vec3&, const Vec3&, const Mat3&,
                             const Vec3&, const Vec3&, const Vec3&, Vec3&, Vec3&, Vec3&,
                             Vec3&) const {
    throw std::logic_error("attitude map " + name() + " does not provide the angular jerk");
  }

  // Today's interface on top of them.
  AttitudeOrder highest_order() const final {
    return has_angular_jerk() ? AttitudeOrder::third : AttitudeOrder::second;
  }
  void forward(const SigmaJet& j, AttitudeOrder order, AttitudeState& out,
               AttitudeCache* cache) const final {
    if (order == AttitudeOrder::third)
      forward_jerk(j.s, j.ds, j.dds, j.ddds, out, out.omega_ddot);
    else if (cache)
      forward_cached(j.s, j.ds, j.dds, out, *cache);
    else
      forward(j.s, j.ds, j.dds, out);
  }
  void backward(const SigmaJet& j, AttitudeOrder order, const AttitudeAdjoint& g,
                const AttitudeCache* cache, SigmaJet& out) const final {
    if (order == AttitudeOrder::third)
      backward_jerk(j.s, j.ds, j.dds, j.ddds, g.R, g.omega, g.omega_dot, g.omega_ddot, out.s,
                    out.ds, out.dds, out.ddds);
    else if (cache)
      backward_cached(*cache, j.s, j.ds, j.dds, g.R, g.omega, g.omega_dot, out.s, out.ds,
                      out.dds);
    else
      backward(j.s, j.ds, j.dds, g.R, g.omega, g.omega_dot, out.s, out.ds, out.dds);
  }
};

}  // namespace omnitraj
