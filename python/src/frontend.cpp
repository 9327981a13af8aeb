// The front end from Python: maps (random like the paper's, from a file, from a point cloud
// as an N x 3 array) and the corridor along an A* path, as `omnitraj map` and `omnitraj
// corridor` make them. No path and no corridor raise PathNotFound and CorridorError
// (RuntimeErrors) with the CLI's message.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "bindings.hpp"
#include "core/error.hpp"
#include "frontend/obstacle_map.hpp"
#include "frontend/path_search.hpp"
#include "frontend/pipeline.hpp"
#include "frontend/point_cloud.hpp"
#include "frontend/world_reader.hpp"
#include "io/vehicle_file.hpp"
#include "frontend/random_map.hpp"
#include "problem/scenarios.hpp"

namespace py = pybind11;

namespace omnitraj::python {
namespace {

using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Rows4 = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

std::vector<Vec3> points_of(const Rows3& m) {
  std::vector<Vec3> out;
  for (int i = 0; i < m.rows(); ++i) out.push_back(m.row(i).transpose());
  return out;
}

}  // namespace

void add_frontend(py::module_& m) {
  py::register_exception<PathNotFound>(m, "PathNotFound", PyExc_RuntimeError);
  py::register_exception<CorridorError>(m, "CorridorError", PyExc_RuntimeError);

  py::class_<ObstacleMap>(m, "Map",
                          "An obstacle map (omnitraj-map/1): cylinders, rings, boxes, a mesh")
      .def_static("from_file", &read_map_file, py::arg("path"), "Reads an omnitraj-map/1 file")
      .def_static(
          "from_world",
          [](const std::string& path, double voxel, double padding, double scale,
             const std::string& up_axis, std::optional<Vec3> lo, std::optional<Vec3> hi) {
            if (lo.has_value() != hi.has_value())
              throw InputError("", lo ? "hi" : "lo", "give both bounds or neither");
            CloudMapOptions o;
            o.voxel = voxel, o.padding = padding, o.scale = scale, o.up_axis = up_axis;
            o.lo = lo, o.hi = hi;
            py::gil_scoped_release nogil;
            return load_world(path, o);
          },
          py::arg("path"), py::arg("voxel") = 0.1, py::arg("padding") = 1.0,
          py::arg("scale") = 1.0, py::arg("up_axis") = "auto", py::arg("lo") = py::none(),
          py::arg("hi") = py::none(),
          "The map of any world file, as `omnitraj map --from` makes it: a mesh (through "
          "assimp; its triangles kept), an OctoMap (.bt, .ot), a point cloud (.pcd, .ply, "
          "text) or a map file, by the extension")
      .def_property_readonly("triangles",
                             [](const ObstacleMap& map) { return map.mesh.faces.size(); },
                             "the number of the mesh's triangles (0 without a mesh)")
      .def_static(
          "from_points",
          [](const Rows3& points, double voxel, double padding, std::optional<Vec3> lo,
             std::optional<Vec3> hi) {
            if (!(voxel > 0.0)) throw InputError("", "voxel", "must be > 0");
            if (lo.has_value() != hi.has_value())
              throw InputError("", lo ? "hi" : "lo", "give both bounds or neither");
            CloudMapOptions o;
            o.voxel = voxel;
            o.padding = padding;
            o.lo = lo;
            o.hi = hi;
            return map_from_points(points_of(points), o);
          },
          py::arg("points"), py::arg("voxel") = 0.1, py::arg("padding") = 1.0,
          py::arg("lo") = py::none(), py::arg("hi") = py::none(),
          "A map from a point cloud (N x 3): the occupied voxels as boxes, as `omnitraj map "
          "--from-cloud` does; bounds lo, hi, or the points' box grown by `padding` (points "
          "outside given bounds are dropped)")
      .def_readonly("lo", &ObstacleMap::lo)
      .def_readonly("hi", &ObstacleMap::hi)
      .def_readonly("start", &ObstacleMap::start, "the suggested start, or None")
      .def_readonly("goal", &ObstacleMap::goal, "the suggested goal, or None")
      .def_property_readonly("obstacle_count", &ObstacleMap::obstacle_count)
      .def(
          "distance",
          [](const ObstacleMap& map, const Rows3& points) {
            Eigen::VectorXd d(points.rows());
            for (int i = 0; i < points.rows(); ++i)
              d[i] = distance_to_obstacles(map, points.row(i).transpose());
            return d;
          },
          py::arg("points"), "Distance from each point (N x 3) to the nearest obstacle (0 inside)")
      .def("to_json", [](const ObstacleMap& map) { return map_to_json(map).dump(1); })
      .def(
          "write", [](const ObstacleMap& map, const std::string& path) { write_map_file(path, map); },
          py::arg("path"));

  m.def(
      "random_map",
      [](std::uint64_t seed, const Vec3& size, int cylinders, int rings, double free_radius) {
        RandomMapOptions o;
        o.seed = seed;
        o.size = size;
        o.cylinders = cylinders;
        o.rings = rings;
        o.free_radius = free_radius;
        try {
          return random_map(o);
        } catch (const std::invalid_argument& e) {
          throw InputError("", "random_map", e.what());
        }
      },
      py::arg("seed") = 1, py::arg("size") = Vec3(50.0, 50.0, 6.0), py::arg("cylinders") = 300,
      py::arg("rings") = 30, py::arg("free_radius") = 3.0,
      "A seeded random map like the paper's (`omnitraj map`): the same arguments, the same map");

  m.def(
      "corridor",
      [](const ObstacleMap& map, std::optional<Vec3> start, std::optional<Vec3> goal,
         double resolution, double clearance, std::optional<std::string> vehicle_file,
         const std::string& front_end, std::uint64_t seed) {
        if (!(resolution >= 0.01 && resolution <= 5.0))
          throw InputError("", "resolution", "must be in [0.01, 5] m");
        if (!(clearance >= 0.0)) throw InputError("", "clearance", "must be >= 0");
        if (!start && !map.start) throw InputError("", "start", "is required (the map suggests none)");
        if (!goal && !map.goal) throw InputError("", "goal", "is required (the map suggests none)");
        FrontendOptions o;
        o.resolution = resolution;
        o.clearance = clearance;
        try {
          o.front_end = parse_front_end(front_end);
        } catch (const std::invalid_argument& e) {
          throw InputError("", "front_end", e.what());
        }
        if (o.front_end != FrontEnd::grid && !se3_front_end_built())
          throw InputError("", "front_end", "this omnitraj was built without OMPL (-DOMNITRAJ_WITH_OMPL=ON)");
        o.se3.seed = seed;
        const Vehicle vehicle = vehicle_file ? read_vehicle_file(*vehicle_file) : paper_vehicle();
        FrontendResult r;
        {
          py::gil_scoped_release nogil;
          r = run_frontend(map, start ? *start : *map.start, goal ? *goal : *map.goal, o,
                           vehicle);
        }
        py::dict info;
        Rows3 path(r.path.size(), 3);
        for (std::size_t i = 0; i < r.path.size(); ++i) path.row(i) = r.path[i];
        info["path"] = path;
        info["expanded"] = r.grid_path.expanded;
        info["polytopes"] = r.corridor.polytopes.size();
        info["grid_ms"] = r.t_grid_ms;
        info["search_ms"] = r.t_search_ms;
        info["corridor_ms"] = r.t_corridor_ms;
        info["front_end"] = r.front_end;
        info["se3_ms"] = r.t_se3_ms;
        info["turns"] = r.turns();
        if (r.se3) {
          Rows4 q(r.se3->attitudes.size(), 4);
          for (std::size_t i = 0; i < r.se3->attitudes.size(); ++i) q.row(i) = r.se3->attitudes[i];
          info["attitudes"] = q;
        }
        return py::make_tuple(r.problem, info);
      },
      py::arg("map"), py::arg("start") = py::none(), py::arg("goal") = py::none(),
      py::arg("resolution") = 0.2, py::arg("clearance") = 0.6, py::arg("vehicle") = py::none(),
      py::arg("front_end") = "grid", py::arg("seed") = 1,
      "A path on the map and a corridor along it, as `omnitraj corridor` does (front_end: "
      "'grid', 'se3' or 'auto'; seed: the SE(3) search's): returns (Problem for the vehicle of "
      "the file `vehicle`, as `corridor --vehicle` takes it, or for the paper's vehicle, {path, "
      "expanded, polytopes, grid_ms, search_ms, corridor_ms, front_end, se3_ms, turns, and "
      "attitudes (one row [w, x, y, z] per path point) when SE(3) served}). Raises "
      "PathNotFound or CorridorError.");
}

}  // namespace omnitraj::python
