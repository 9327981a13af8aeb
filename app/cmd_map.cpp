// omnitraj map -o MAP.json: a seeded random map like the paper's (or a map from a point cloud).
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "core/error.hpp"
#include "frontend/point_cloud.hpp"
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
             "50 x 50 x 6 m, 300 cylinders, 30 rings; or a map from a point cloud");
  struct Args {
    std::string output, size = "50,50,6", cloud, bounds;
    RandomMapOptions random;
    double voxel = 0.1;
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
  cmd->add_option("--from-cloud", a->cloud,
                  "build the map from a point cloud instead (.ply, .pcd, or text with x y z per "
                  "line)");
  cmd->add_option("--voxel", a->voxel, "voxel edge for --from-cloud, m")->capture_default_str();
  cmd->add_option("--bounds", a->bounds,
                  "x0,y0,z0,x1,y1,z1 for --from-cloud (default: the points' box + 1 m)");
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
  return [a]() {
    check_output_path(a->output);
    ObstacleMap map;
    if (!a->cloud.empty()) {
      CloudMapOptions o;
      o.voxel = a->voxel;
      if (!(o.voxel > 0.0)) throw InputError("", "--voxel", "must be > 0");
      if (!a->bounds.empty()) {
        const auto b = parse_vector_text(a->bounds, 6);
        if (!b) throw InputError("", "--bounds", "must be six numbers x0,y0,z0,x1,y1,z1");
        o.lo = Vec3(b->head<3>()), o.hi = Vec3(b->tail<3>());
      }
      map = map_from_points(read_point_cloud(a->cloud), o);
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
          "omnitraj map: {:g} x {:g} x {:g} m, {} cylinders, {} rings, {} boxes -> {}\n", s.x(),
          s.y(), s.z(), map.cylinders.size(), map.rings.size(), map.boxes.size(), a->output);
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
