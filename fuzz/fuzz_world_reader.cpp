// Fuzzes the world readers written here (frontend/world_reader.hpp): PCD (frontend/
// pcd_reader.hpp, with its LZF decompressor), PLY and text clouds, and OctoMaps (the stream
// check of frontend/octomap_stream.hpp before liboctomap reads them). The first byte picks
// the format, the rest is the file. Any bytes end in a map or one InputError; an accepted
// map has finite bounds and obstacles. Meshes are not fuzzed here: they are parsed by assimp,
// whose own parsers are fuzzed upstream; this project checks only their declared sizes
// (tests/hostile_input_test.cpp, tests/mesh_map_test.cpp).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "frontend/world_reader.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace omnitraj;
  fuzz::init_once();
  if (size == 0) return 0;
  static const char* kExtensions[] = {".pcd", ".bt", ".ot", ".ply", ".xyz"};
  const std::string ext = kExtensions[data[0] % 5];
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("omnitraj_fuzz_world_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  const std::string path = dir + "/world" + ext;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data + 1),
                                              static_cast<std::streamsize>(size - 1));
  ObstacleMap map;
  try {
    map = load_world(path, CloudMapOptions{});
  } catch (const InputError&) {
    return 0;
  }
  FUZZ_CHECK(map.lo.allFinite() && map.hi.allFinite());
  FUZZ_CHECK((map.lo.array() < map.hi.array()).all());
  for (const Box& b : map.boxes) FUZZ_CHECK(b.min.allFinite() && b.max.allFinite());
  return 0;
}
