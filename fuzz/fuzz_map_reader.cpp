// Fuzzes the map reader (frontend/obstacle_map.hpp): any bytes end in an ObstacleMap or one
// InputError. An accepted map must survive the round trip through its own writer (the
// reader accepts what the writer writes) and answer distance queries without NaN (the reader only accepts finite, valid solids).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "frontend/obstacle_map.hpp"
#include "fuzz/fuzz_support.hpp"
#include "io/json_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omnitraj;
  fuzz::init_once();
  const std::string text(reinterpret_cast<const char*>(data), size);
  ObstacleMap map;
  try {
    map = map_from_json(parse_json_text(text, "fuzz.json"), "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  // Written and read again, the map is the same map.
  const nlohmann::json once = map_to_json(map);
  ObstacleMap again;
  try {
    again = map_from_json(once, "round-trip");
  } catch (const InputError& e) {
    std::fprintf(stderr, "the writer's output is rejected by the reader: %s\n", e.what());
    std::abort();
  }
  FUZZ_CHECK(again.obstacle_count() == map.obstacle_count());
  const Vec3 probes[] = {map.lo, map.hi, 0.5 * (map.lo + map.hi)};
  for (const Vec3& p : probes) {
    if (!p.allFinite()) continue;
    FUZZ_CHECK(!std::isnan(distance_to_obstacles(map, p)));
  }
  return 0;
}
