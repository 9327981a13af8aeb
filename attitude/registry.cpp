// The process-wide attitude-map registry and the built-in maps.
#include <memory>
#include <stdexcept>

#include "attitude/attitude_map.hpp"
#include "attitude/euler_zyx.hpp"
#include "attitude/lie_algebra.hpp"
#include "attitude/stereographic.hpp"

namespace omnitraj {

AttitudeMapRegistry& attitude_maps() {
  // Filled with the built-ins on first use, so no caller can meet an empty registry.
  static AttitudeMapRegistry registry("attitude map");
  static const bool filled = (register_builtin_attitude_maps(registry), true);
  (void)filled;
  return registry;
}

// Reached only by a caller that did not ask has_angular_jerk() first.
void AttitudeMap::forward_jerk(const Vec3&, const Vec3&, const Vec3&, const Vec3&,
                               AttitudeState&, Vec3&) const {
  throw std::logic_error("attitude map " + name() +
                         " does not provide the angular jerk (has_angular_jerk() is false)");
}

void AttitudeMap::backward_jerk(const Vec3&, const Vec3&, const Vec3&, const Vec3&, const Mat3&,
                                const Vec3&, const Vec3&, const Vec3&, Vec3&, Vec3&, Vec3&,
                                Vec3&) const {
  throw std::logic_error("attitude map " + name() +
                         " does not provide the angular jerk (has_angular_jerk() is false)");
}

namespace {

template <class Map>
void add(AttitudeMapRegistry& registry) {
  const Map map;
  registry.add(
      map.name(), [] { return std::unique_ptr<AttitudeMap>(std::make_unique<Map>()); },
      map.description());
}

}  // namespace

void register_builtin_attitude_maps(AttitudeMapRegistry& registry) {
  add<StereographicMap>(registry);
  add<EulerZyxMap>(registry);
  add<LieAlgebraMap>(registry);
}

}  // namespace omnitraj
