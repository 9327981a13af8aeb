#include "frontend/world_reader.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "core/error.hpp"
#include "frontend/octomap_reader.hpp"
#include "io/mesh_reader.hpp"
#include "io/input_limits.hpp"
#include "io/json_file.hpp"

namespace omnitraj {

std::string world_kind(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext == ".json") return "map";
  if (is_octomap_file(path)) return "octomap";
  if (ext == ".pcd" || ext == ".txt" || ext == ".xyz" || ext == ".csv" || ext == ".pts")
    return "cloud";
  if (ext == ".ply") return ply_declared_counts(path).faces > 0 ? "mesh" : "cloud";  // voxblox's meshes; scans' clouds
  if (is_mesh_file(path)) return "mesh";
  return "cloud";  // as before meshes were read: a text cloud, whatever its extension
}

ObstacleMap map_from_mesh(TriangleMesh mesh, const CloudMapOptions& o, const std::string& source) {
  ObstacleMap map;
  Vec3 mlo = Vec3::Constant(1e300), mhi = Vec3::Constant(-1e300);
  for (const Vec3& v : mesh.vertices) mlo = mlo.cwiseMin(v), mhi = mhi.cwiseMax(v);
  if (!(o.padding >= 0.0)) throw InputError("", "--padding", "must be >= 0");
  map.lo = o.lo ? *o.lo : Vec3(mlo - Vec3::Constant(o.padding));
  map.hi = o.hi ? *o.hi : Vec3(mhi + Vec3::Constant(o.padding));
  for (int a = 0; a < 3; ++a)
    if (!(map.lo[a] < map.hi[a]))
      throw InputError("", "--bounds", fmt::format("min must be < max (axis {})", a));
  // Triangles wholly outside the bounds cannot matter (outside is occupied anyway); the
  // vertices they alone use go with them.
  std::vector<int> renumber(mesh.vertices.size(), -1);
  TriangleMesh kept;
  for (const auto& f : mesh.faces) {
    Vec3 lo = mesh.vertices[f[0]], hi = lo;
    for (int k = 1; k < 3; ++k)
      lo = lo.cwiseMin(mesh.vertices[f[k]]), hi = hi.cwiseMax(mesh.vertices[f[k]]);
    if ((hi.array() < map.lo.array()).any() || (lo.array() > map.hi.array()).any()) continue;
    std::array<int, 3> g{};
    for (int k = 0; k < 3; ++k) {
      int& id = renumber[static_cast<std::size_t>(f[k])];
      if (id < 0) id = static_cast<int>(kept.vertices.size()), kept.vertices.push_back(mesh.vertices[f[k]]);
      g[k] = id;
    }
    kept.faces.push_back(g);
  }
  map.generator = {{"kind", "mesh"}, {"triangles", mesh.faces.size()},
                   {"triangles_in_bounds", kept.faces.size()}, {"scale", o.scale},
                   {"up_axis", o.up_axis}};
  if (!source.empty()) map.generator["file"] = source;
  map.mesh = std::move(kept);
  return map;
}

ObstacleMap load_world(const std::string& path, const CloudMapOptions& options) {
  const std::string kind = world_kind(path);
  if (kind == "map") return read_map_file(path);
  if (kind == "octomap") return map_from_octomap(path, options);
  if (kind == "mesh") {
    MeshReadOptions m;
    m.scale = options.scale;
    m.up_axis = options.up_axis;
    return map_from_mesh(read_mesh_file(path, m), options,
                         std::filesystem::path(path).filename().string());
  }
  return map_from_points(read_point_cloud(path, options.voxel), options);
}

ObstacleMap load_map_or_cloud(const std::string& path, const CloudMapOptions& options) {
  return load_world(path, options);
}

}  // namespace omnitraj
