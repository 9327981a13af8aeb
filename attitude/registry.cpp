// The process-wide attitude-map registry and the built-in maps.
#include <memory>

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
