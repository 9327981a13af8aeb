// omnitraj map -o MAP.json: a seeded random map like the paper's, or the map of a world file
// (a mesh, an OctoMap or a point cloud: --from).
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "core/error.hpp"
#include "frontend/point_cloud.hpp"
#include "frontend/world_reader.hpp"
#include "frontend/random_map.hpp"
#include "frontend/vector_text.hpp"

namespace omnitraj::cli {
namespace {


Vec3 vec3_option(const std::string& text, const char* option) {
  const auto v = parse_vector_text(text, 3);
  if (!v) throw InputError("", option, fmt::format("must be three numbers x,y,z (got '{}')", text));
  return *v;
}

}  // namespace

Run add_map_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "map", "Write a seeded random map (omnitraj-map/1), by default like the paper's: "
             "50 x 50 x 6 m, 300 cylinders, 30 rings; or the map of a mesh, an OctoMap or a "
             "point cloud (--from)");
  struct Args {
    std::string output, size = "50,50,6", from, cloud, bounds;
    RandomMapOptions random;
    CloudMapOptions world;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("-o,--output", a->output, "map file to write")->required();
  cmd->add_option("--seed", a->random.seed, "random seed (same seed, same map)")
      ->capture_default_str();
  cmd->add_option("--size", a->size, "x,y,z extent in m (bounds are [0, size])")
      ->capture_default_str();
  cmd->add_option("--cylinders", a->random.cylinders, "number of vertical cylinders")
      ->capture_default_str();
  cmd->add_option("--rings", a->random.rings, "number of rings (tori)")->capture_default_str();
  cmd->add_option("--free-radius", a->random.free_radius,
                  "m around start and goal kept free of obstacles")
      ->capture_default_str();
  cmd->add_option("--from", a->from,
                  "build the map from a world file instead, by its extension: a mesh (.dae, "
                  ".obj, .stl, .ply with faces, .gltf, .glb and the rest assimp reads; its "
                  "triangles kept exact), an OctoMap (.bt, .ot; occupied leaves as boxes) or a "
                  "point cloud (.pcd, .ply, text x y z; voxelised)");
  cmd->add_option("--from-cloud", a->cloud, "deprecated: the same as --from");
  cmd->add_option("--voxel", a->world.voxel, "voxel edge for point clouds, m")
      ->capture_default_str();
  cmd->add_option("--bounds", a->bounds,
                  "x0,y0,z0,x1,y1,z1 for --from (default: the world's box grown by --padding)");
  cmd->add_option("--padding", a->world.padding, "m the default bounds extend beyond the world")
      ->capture_default_str();
  cmd->add_option("--scale", a->world.scale,
                  "meshes: multiply every coordinate by this (after the file's own unit)")
      ->capture_default_str();
  cmd->add_option("--up-axis", a->world.up_axis,
                  "meshes: the file's up axis, turned to z (auto: y for .dae and glTF, whose "
                  "importer turns them to y up, z for the others)")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
  return [a]() {
    check_output_path(a->output);
    ObstacleMap map;
    if (!a->cloud.empty()) {
      if (!a->from.empty()) throw InputError("", "--from-cloud", "give --from or --from-cloud, not both");
      std::cerr << "omnitraj map: --from-cloud is deprecated; use --from (it reads meshes and "
                   "OctoMaps too)\n";
      a->from = a->cloud;
    }
    if (!a->from.empty()) {
      CloudMapOptions& o = a->world;
      if (!(o.voxel > 0.0)) throw InputError("", "--voxel", "must be > 0");
      if (!a->bounds.empty()) {
        const auto b = parse_vector_text(a->bounds, 6);
        if (!b) throw InputError("", "--bounds", "must be six numbers x0,y0,z0,x1,y1,z1");
        o.lo = Vec3(b->head<3>()), o.hi = Vec3(b->tail<3>());
      }
      map = load_world(a->from, o);
    } else {
      a->random.size = vec3_option(a->size, "--size");
      if (a->random.cylinders < 0) throw InputError("", "--cylinders", "must be >= 0");
      if (a->random.rings < 0) throw InputError("", "--rings", "must be >= 0");
      try {
        map = random_map(a->random);
      } catch (const std::invalid_argument& e) {
        // Name the options the generator's complaint is about.
        const std::string why = e.what();
        const char* field = why.find("could place") != std::string::npos ? "--cylinders/--rings"
                            : why.find("corners") != std::string::npos   ? "--size/--free-radius"
                                                                         : "--size";
        throw InputError("", field, why);
      }
    }
    write_map_file(a->output, map);
    if (!a->quiet) {
      const Vec3 s = map.hi - map.lo;
      std::cout << fmt::format(
          "omnitraj map: {:g} x {:g} x {:g} m, {} cylinders, {} rings, {} boxes, {} triangles "
          "-> {}\n",
          s.x(), s.y(), s.z(), map.cylinders.size(), map.rings.size(), map.boxes.size(),
          map.mesh.faces.size(), a->output);
      if (map.start && map.goal)
        std::cout << fmt::format("  start ({:g}, {:g}, {:g}), goal ({:g}, {:g}, {:g})\n",
                                 map.start->x(), map.start->y(), map.start->z(), map.goal->x(),
                                 map.goal->y(), map.goal->z());
    }
    return 0;
  };
}

OMNITRAJ_COMMAND(20, add_map_command);

}  // namespace omnitraj::cli
