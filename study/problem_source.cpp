#include "study/problem_source.hpp"

#include <fmt/format.h>

#include "bench/hard_suite.hpp"
#include "frontend/corridor_generator.hpp"
#include "frontend/path_search.hpp"
#include "frontend/mesh_worlds.hpp"
#include "frontend/pipeline.hpp"
#include "io/vehicle_file.hpp"
#include "frontend/random_map.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "problem/scenarios.hpp"

namespace omnitraj::study {

namespace {

void finish(BuiltProblem& b) {
  b.ok = true;
  b.document = problem_to_json(b.spec);
  b.hash = stable_hash(b.document.dump());
}

Vehicle vehicle_of(const StudyProblem& source) {
  return source.vehicle.empty() ? paper_vehicle() : read_vehicle_file(source.vehicle);
}

// A map's or a world's problem: the source's front end from start to goal; no path or no
// corridor is a problem that could not be made, with the reason.
void through_front_end(BuiltProblem& b, const StudyProblem& source,
                       std::shared_ptr<ObstacleMap> map, const Vec3& start, const Vec3& goal,
                       std::string name) {
  try {
    FrontendOptions fo;
    fo.front_end = parse_front_end(source.front_end);
    FrontendResult fr = run_frontend(*map, start, goal, fo, vehicle_of(source));
    // Which front end served and its path (deterministic per seed; its time is not, and stays
    // out of what every shard must build alike).
    if (fr.front_end == "se3")
      b.description += fmt::format("; the SE(3) front end served{}: path {:.2f} m, {} turns",
                                   fr.grid_failure.empty() ? "" : " (the grid found none)",
                                   fr.se3->length, fr.se3->turns);
    b.spec = std::move(fr.problem);
    b.spec.source = std::move(name);
    b.map = std::move(map);
    finish(b);
  } catch (const PathNotFound& e) {
    b.error = std::string("no path: ") + e.what();
  } catch (const CorridorError& e) {
    b.error = std::string("no corridor: ") + e.what();
  }
}

}  // namespace

BuiltProblem build_problem(const StudyProblem& source) {
  BuiltProblem b;
  switch (source.kind) {
    case StudyProblem::Kind::file:
      b.spec = read_problem_file(source.path);
      load_problem_plugins(b.spec);
      b.description = "file " + source.path;
      finish(b);
      return b;
    case StudyProblem::Kind::suite:
      try {
        SuiteProblem s = make_suite_problem(source.family, source.seed, source.index);
        b.spec = std::move(s.problem);
        b.description = s.name + ": " + s.description;
        finish(b);
      } catch (const SuiteError& e) {
        b.error = e.what();
      }
      return b;
    case StudyProblem::Kind::map: {
      auto map = std::make_shared<ObstacleMap>(random_map(source.map));
      b.description = fmt::format("random map seed {}: {} cylinders, {} rings, corner to corner",
                                  source.seed, source.map.cylinders, source.map.rings);
      const Vec3 start = *map->start, goal = *map->goal;
      through_front_end(b, source, std::move(map), start, goal,
                        fmt::format("<study map seed {}>", source.seed));
      return b;
    }
    case StudyProblem::Kind::world: {
      MeshWorld world;
      try {
        world = turned_world(make_world(source.world_kind, source.seed,
                                        world_body_of(vehicle_of(source).shape)),
                             source.turn_yaw, source.turn_tilt);
      } catch (const std::invalid_argument& e) {
        b.error = e.what();
        return b;
      }
      const WorldPair& pair = world.pairs.at(static_cast<std::size_t>(source.index));
      b.description = fmt::format(
          "{} world seed {}{}, pair {} ({}), front end {}", source.world_kind, source.seed,
          source.turn_yaw != 0.0 || source.turn_tilt != 0.0
              ? fmt::format(" turned {:g}, {:g} degrees", source.turn_yaw, source.turn_tilt)
              : std::string(),
          source.index, passage_name(pair.label), source.front_end);
      through_front_end(b, source, std::make_shared<ObstacleMap>(world.map), pair.start, pair.goal,
                        fmt::format("<study world {} seed {} pair {}>", source.world_kind,
                                    source.seed, source.index));
      return b;
    }
  }
  return b;
}

}  // namespace omnitraj::study
