// omnitraj world KIND -o FILE: a seeded mesh world (rooms, shaft, warehouse, thin_walls) as a
// mesh file or an omnitraj-map/1 map, with its labelled start/goal pairs.
#include <cctype>
#include <charconv>
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/turn_option.hpp"
#include "app/output_path.hpp"
#include "core/error.hpp"
#include "frontend/mesh_worlds.hpp"
#include "frontend/mesh_writer.hpp"
#include "frontend/octomap_writer.hpp"
#include "io/json_file.hpp"

namespace omnitraj::cli {
namespace {

std::string kinds_text() {
  std::string s;
  for (const std::string& k : world_kinds()) s += (s.empty() ? "" : ", ") + k;
  return s;
}

// The format from --format, else from the output's extension.
std::string output_format(const std::string& format, const std::string& output) {
  if (!format.empty()) {
    if (format == "json" || format == "obj" || format == "stl" || format == "ply" ||
        format == "dae" || format == "bt" || format == "ot")
      return format;
    throw InputError("", "--format",
                     fmt::format("must be obj, stl, ply, dae, bt, ot or json (got '{}')", format));
  }
  const std::string ext = lowercase_extension(output);
  if (ext == ".json") return "json";
  if (ext == ".bt" || ext == ".ot") return ext.substr(1);
  try {
    return mesh_format_of(output);
  } catch (const InputError&) {
    throw InputError("", "-o/--output",
                     fmt::format("'{}': the extension names no format (.obj, .stl, .ply, .dae, "
                                 ".bt, .ot, .json); give --format", output));
  }
}

// CLI11 would read "-3" as 2^64 - 3: the seed is parsed here, digits only.
std::uint64_t seed_of(const std::string& text) {
  std::uint64_t seed = 0;
  const char* end = text.data() + text.size();
  const auto [at, error] = std::from_chars(text.data(), end, seed);
  if (text.empty() || error != std::errc() || at != end)
    throw InputError("", "--seed",
                     fmt::format("must be a whole number from 0 to 2^64 - 1 (got '{}')", text));
  return seed;
}

}  // namespace

Run add_world_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "world",
      "Write a seeded mesh world (" + kinds_text() +
          ") as OBJ, STL, PLY, COLLADA or an omnitraj-map/1 map, with start/goal pairs "
          "labelled passable, needs_turn or blocked for the paper's 1.0 x 1.0 x 0.35 m body");
  struct Args {
    std::string kind, output, format, pairs, dae_up_axis = "Z_UP", seed_text = "1";
    double dae_meter = 1.0, octree_resolution = 0.1;
    std::string turn;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("kind", a->kind, "the world: " + kinds_text())->required();
  cmd->add_option("-o,--output", a->output, "file to write")->required();
  cmd->add_option("--seed", a->seed_text, "random seed, 0 to 2^64 - 1 (same seed, same world)")
      ->capture_default_str();
  cmd->add_option("--format", a->format,
                  "obj | stl | ply | dae | bt | ot | json (default: from the output's extension); "
                  "bt and ot are OctoMaps of the world built with liboctomap (--octree-resolution "
                  "cells), json the omnitraj-map/1 map with the mesh inline, the first passable "
                  "pair as its start and goal, and the pairs in its generator object");
  cmd->add_option("--octree-resolution", a->octree_resolution,
                  "bt, ot: the OctoMap's finest cell, m")
      ->capture_default_str();
  cmd->add_option("--pairs", a->pairs,
                  "also write every start/goal pair with its label (omnitraj-world-pairs/1 JSON)");
  cmd->add_option("--turn", a->turn,
                  "YAW,TILT: the world turned as a whole about its centre, by TILT degrees about "
                  "x and then YAW about z (its walls and windows at angles; the old bounds "
                  "become a closed surface of the mesh)");
  cmd->add_option("--dae-meter", a->dae_meter, "dae: metres per unit of the file (<unit meter>)")
      ->capture_default_str();
  cmd->add_option("--dae-up-axis", a->dae_up_axis, "dae: Z_UP or Y_UP (<up_axis>)")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
  return [a]() {
    const std::uint64_t seed = seed_of(a->seed_text);
    check_output_path(a->output);
    if (!a->pairs.empty()) {
      check_output_path(a->pairs, "--pairs");
      if (a->pairs == a->output)
        throw InputError("", "--pairs", "must name another file than -o/--output");
    }
    const std::string format = output_format(a->format, a->output);
    MeshWriteOptions options;
    options.collada_meter = a->dae_meter;
    options.collada_up_axis = a->dae_up_axis;
    if (format != "dae" && (a->dae_meter != 1.0 || a->dae_up_axis != "Z_UP"))
      throw InputError("", "--dae-meter/--dae-up-axis", "apply to the dae format only");
    const auto [yaw, tilt] = turn_option(a->turn);
    MeshWorld world;
    try {
      world = turned_world(make_world(a->kind, seed), yaw, tilt);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "kind", e.what());
    }
    // Every byte is made before anything is written; each file is replaced atomically.
    std::string pairs_text;
    if (!a->pairs.empty()) pairs_text = world_pairs_json(world).dump(2) + "\n";
    if (!(a->octree_resolution >= 0.01 && a->octree_resolution <= 10.0))
      throw InputError("", "--octree-resolution", "must be in [0.01, 10] m");
    if (format == "json") {
      write_map_file(a->output, world.map);
    } else if (format == "bt" || format == "ot") {
      write_octomap(a->output, world.map, a->octree_resolution);
    } else {
      write_file_atomically(a->output, mesh_file_bytes(world.map.mesh, format, options));
    }
    if (!a->pairs.empty()) write_file_atomically(a->pairs, pairs_text);
    if (!a->quiet) {
      int counts[3] = {0, 0, 0};
      for (const WorldPair& p : world.pairs) ++counts[static_cast<int>(p.label)];
      const Vec3 s = world.map.hi - world.map.lo;
      std::cout << fmt::format(
          "omnitraj world: {} (seed {}), {:.2f} x {:.2f} x {:.2f} m, {} triangles, {} openings, "
          "{} pairs ({} passable, {} needs_turn, {} blocked) -> {}\n",
          world.kind, world.seed, s.x(), s.y(), s.z(), world.map.mesh.faces.size(),
          world.openings.size(), world.pairs.size(), counts[2], counts[1], counts[0], a->output);
      if (!a->pairs.empty()) std::cout << fmt::format("  pairs -> {}\n", a->pairs);
    }
    return 0;
  };
}

OMNITRAJ_COMMAND(22, add_world_command);

}  // namespace omnitraj::cli
