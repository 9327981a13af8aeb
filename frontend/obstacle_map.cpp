#include "frontend/obstacle_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/input_limits.hpp"
#include "io/json_file.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;

std::string type_of(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

// Typed access with one InputError per problem, naming the file and the field.
class MapReader {
 public:
  explicit MapReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file_, field, problem);
  }
  void only_keys(const json& o, const std::string& path,
                 std::initializer_list<const char*> keys) const {
    for (auto it = o.begin(); it != o.end(); ++it) {
      bool known = false;
      std::string list;
      for (const char* k : keys) {
        known = known || it.key() == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!known)
        fail(path.empty() ? capped(it.key()) : path + "." + capped(it.key()),
             fmt::format("is not a known key here (known: {})", list));
    }
  }
  const json& object(const json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, "must be an object (got " + type_of(v) + ")");
    return v;
  }
  const json& array(const json& v, const std::string& field) const {
    if (!v.is_array()) fail(field, "must be an array (got " + type_of(v) + ")");
    return v;
  }
  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "must be a number (got " + type_of(v) + ")");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(field, "must be finite");
    return x;
  }
  double positive(const json& v, const std::string& field) const {
    const double x = number(v, field);
    if (!(x > 0.0)) fail(field, fmt::format("must be > 0 (got {})", x));
    return x;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(const json& v, const std::string& field) const {
    array(v, field);
    if (v.size() != N) fail(field, fmt::format("must have {} numbers (got {})", N, v.size()));
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = number(v[i], fmt::format("{}[{}]", field, i));
    return out;
  }
  const json& required(const json& o, const std::string& path, const char* key) const {
    auto it = o.find(key);
    if (it == o.end()) fail(path.empty() ? key : path + "." + key, "is required");
    return *it;
  }

 private:
  std::string file_;
};

json vec_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// "mesh": {"vertices": [[x, y, z], ...], "faces": [[i, j, k], ...]}, every index a vertex's.
void read_mesh(const MapReader& r, const json& m, TriangleMesh& mesh) {
  r.object(m, "mesh");
  r.only_keys(m, "mesh", {"vertices", "faces"});
  const json& vertices = r.array(r.required(m, "mesh", "vertices"), "mesh.vertices");
  const json& faces = r.array(r.required(m, "mesh", "faces"), "mesh.faces");
  if (faces.size() > kMaxMeshFaces)
    r.fail("mesh.faces", fmt::format("the mesh has {} faces, more than the {} allowed",
                                     faces.size(), kMaxMeshFaces));
  mesh.vertices.reserve(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i)
    mesh.vertices.push_back(r.vec<3>(vertices[i], fmt::format("mesh.vertices[{}]", i)));
  const double n = static_cast<double>(vertices.size());
  mesh.faces.reserve(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const std::string f = fmt::format("mesh.faces[{}]", i);
    const Vec3 ids = r.vec<3>(faces[i], f);
    std::array<int, 3> face{};
    for (int k = 0; k < 3; ++k) {
      if (!(ids[k] >= 0.0 && ids[k] < n && ids[k] == std::floor(ids[k])))
        r.fail(fmt::format("{}[{}]", f, k),
               fmt::format("must be a vertex index, 0 to {} (got {})", vertices.size() - 1, ids[k]));
      face[k] = static_cast<int>(ids[k]);
    }
    mesh.faces.push_back(face);
  }
}

}  // namespace

std::string ObstacleMap::obstacle_name(int i) const {
  const int nc = static_cast<int>(cylinders.size()), nr = static_cast<int>(rings.size());
  if (i < nc) return fmt::format("cylinders[{}]", i);
  if (i < nc + nr) return fmt::format("rings[{}]", i - nc);
  const int nb = static_cast<int>(boxes.size());
  if (i < nc + nr + nb) return fmt::format("boxes[{}]", i - nc - nr);
  return fmt::format("mesh.faces[{}]", i - nc - nr - nb);
}

double distance(const Cylinder& c, const Vec3& p) {
  return cylinder_distance(cylinder_radial(c, p), cylinder_axial(c, p.z()));
}

double distance(const Ring& r, const Vec3& p) {
  const Vec3 u = p - r.center;
  const double h = u.dot(r.axis);
  const double radial = (u - h * r.axis).norm();
  const double off = radial - r.radius;
  return std::max(0.0, std::sqrt(off * off + h * h) - r.thickness);
}

double distance(const Box& b, const Vec3& p) {
  const Vec3 out = (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0);
  return out.norm();
}

// The nearest point lies in one of the triangle's seven Voronoi regions (three vertices, three
// edges, the face); the barycentric tests below pick it from p's projections on the edges.
Vec3 closest_on_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) {  // degenerate (collinear) triangle: its longest edge
    Vec3 best = a;
    for (const auto& [u, w] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const Vec3 d = w - u;
      const double dd = d.squaredNorm();
      const Vec3 x = dd > 0.0 ? Vec3(u + d * std::clamp((p - u).dot(d) / dd, 0.0, 1.0)) : u;
      if ((x - p).squaredNorm() < (best - p).squaredNorm()) best = x;
    }
    return best;
  }
  return a + ab * (vb / denom) + ac * (vc / denom);
}

double distance_to_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  return (closest_on_triangle(a, b, c, p) - p).norm();
}

double distance_to_obstacles(const ObstacleMap& map, const Vec3& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& c : map.cylinders) d = std::min(d, distance(c, p));
  for (const auto& r : map.rings) d = std::min(d, distance(r, p));
  for (const auto& b : map.boxes) d = std::min(d, distance(b, p));
  const auto& v = map.mesh.vertices;
  for (const auto& f : map.mesh.faces) d = std::min(d, distance_to_triangle(v[f[0]], v[f[1]], v[f[2]], p));
  return d;
}

json map_to_json(const ObstacleMap& map) {
  json j;
  j["format"] = kMapFormat;
  j["bounds"] = {{"min", vec_json(map.lo)}, {"max", vec_json(map.hi)}};
  if (map.start) j["start"] = vec_json(*map.start);
  if (map.goal) j["goal"] = vec_json(*map.goal);
  if (!map.generator.is_null()) j["generator"] = map.generator;
  json cyl = json::array();
  for (const auto& c : map.cylinders)
    cyl.push_back({{"center", vec_json(c.center)}, {"radius", c.radius}, {"z", {c.z0, c.z1}}});
  json rings = json::array();
  for (const auto& r : map.rings)
    rings.push_back({{"center", vec_json(r.center)},
                     {"axis", vec_json(r.axis)},
                     {"radius", r.radius},
                     {"thickness", r.thickness}});
  json boxes = json::array();
  for (const auto& b : map.boxes)
    boxes.push_back({{"min", vec_json(b.min)}, {"max", vec_json(b.max)}});
  j["cylinders"] = cyl;
  j["rings"] = rings;
  j["boxes"] = boxes;
  if (!map.mesh.empty()) {
    json vertices = json::array(), faces = json::array();
    for (const Vec3& v : map.mesh.vertices) vertices.push_back(vec_json(v));
    for (const auto& f : map.mesh.faces) faces.push_back({f[0], f[1], f[2]});
    j["mesh"] = {{"vertices", vertices}, {"faces", faces}};
  }
  return j;
}

ObstacleMap map_from_json(const json& doc, const std::string& source) {
  MapReader r(source);
  r.object(doc, "");
  r.only_keys(doc, "",
              {"format", "bounds", "cylinders", "rings", "boxes", "mesh", "start", "goal",
               "generator"});
  const json& format = r.required(doc, "", "format");
  if (!format.is_string() || format.get<std::string>() != kMapFormat)
    r.fail("format", fmt::format("must be \"{}\" (got {})", kMapFormat, capped(format.dump())));

  // Counted before any is read (every distance query visits every obstacle); the message
  // names the list in which the count passes the limit.
  std::size_t obstacles = 0;
  for (const char* key : {"cylinders", "rings", "boxes"}) {
    if (auto it = doc.find(key); it != doc.end() && it->is_array()) obstacles += it->size();
    if (obstacles > kMaxMapObstacles)
      r.fail(key, fmt::format("the map holds {} obstacles or more (cylinders, rings and boxes), "
                              "more than the {} allowed", obstacles, kMaxMapObstacles));
  }

  ObstacleMap map;
  const json& bounds = r.object(r.required(doc, "", "bounds"), "bounds");
  r.only_keys(bounds, "bounds", {"min", "max"});
  map.lo = r.vec<3>(r.required(bounds, "bounds", "min"), "bounds.min");
  map.hi = r.vec<3>(r.required(bounds, "bounds", "max"), "bounds.max");
  for (int k = 0; k < 3; ++k)
    if (!(map.lo[k] < map.hi[k]))
      r.fail("bounds", fmt::format("min[{0}] must be < max[{0}] (got {1} and {2})", k,
                                   map.lo[k], map.hi[k]));
  if (doc.contains("start")) map.start = r.vec<3>(doc["start"], "start");
  if (doc.contains("goal")) map.goal = r.vec<3>(doc["goal"], "goal");
  if (doc.contains("generator")) map.generator = r.object(doc["generator"], "generator");

  if (doc.contains("cylinders")) {
    const json& a = r.array(doc["cylinders"], "cylinders");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string f = fmt::format("cylinders[{}]", i);
      r.object(a[i], f);
      r.only_keys(a[i], f, {"center", "radius", "z"});
      Cylinder c;
      c.center = r.vec<2>(r.required(a[i], f, "center"), f + ".center");
      c.radius = r.positive(r.required(a[i], f, "radius"), f + ".radius");
      c.z0 = map.lo.z(), c.z1 = map.hi.z();
      if (a[i].contains("z")) {
        const Eigen::Vector2d z = r.vec<2>(a[i]["z"], f + ".z");
        if (!(z[0] < z[1])) r.fail(f + ".z", fmt::format("must be [z0, z1] with z0 < z1"));
        c.z0 = z[0], c.z1 = z[1];
      }
      map.cylinders.push_back(c);
    }
  }
  if (doc.contains("rings")) {
    const json& a = r.array(doc["rings"], "rings");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string f = fmt::format("rings[{}]", i);
      r.object(a[i], f);
      r.only_keys(a[i], f, {"center", "axis", "radius", "thickness"});
      Ring g;
      g.center = r.vec<3>(r.required(a[i], f, "center"), f + ".center");
      g.axis = r.vec<3>(r.required(a[i], f, "axis"), f + ".axis");
      if (!(g.axis.norm() > 1e-12)) r.fail(f + ".axis", "must not be zero");
      g.axis.normalize();
      g.radius = r.positive(r.required(a[i], f, "radius"), f + ".radius");
      g.thickness = r.positive(r.required(a[i], f, "thickness"), f + ".thickness");
      map.rings.push_back(g);
    }
  }
  if (doc.contains("boxes")) {
    const json& a = r.array(doc["boxes"], "boxes");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string f = fmt::format("boxes[{}]", i);
      r.object(a[i], f);
      r.only_keys(a[i], f, {"min", "max"});
      Box b;
      b.min = r.vec<3>(r.required(a[i], f, "min"), f + ".min");
      b.max = r.vec<3>(r.required(a[i], f, "max"), f + ".max");
      for (int k = 0; k < 3; ++k)
        if (!(b.min[k] < b.max[k]))
          r.fail(f, fmt::format("min[{0}] must be < max[{0}] (got {1} and {2})", k, b.min[k],
                                b.max[k]));
      map.boxes.push_back(b);
    }
  }
  if (doc.contains("mesh")) read_mesh(r, doc["mesh"], map.mesh);
  return map;
}

ObstacleMap read_map_file(const std::string& path) {
  return map_from_json(read_json_file(path), path);
}

// One key per line and one obstacle per line: readable and diff-friendly.
void write_map_file(const std::string& path, const ObstacleMap& map) {
  const json j = map_to_json(map);
  std::string text = "{\n";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    text += first ? "" : ",\n";
    first = false;
    text += " " + json(it.key()).dump() + ": ";
    const auto rows = [&text](const json& a, const char* indent) {
      text += "[\n";
      for (std::size_t i = 0; i < a.size(); ++i)
        text += indent + a[i].dump() + (i + 1 < a.size() ? ",\n" : "\n");
      text += std::string(indent).substr(1) + "]";
    };
    if (it->is_array() && !it->empty()) {
      rows(*it, "  ");
    } else if (it.key() == "mesh") {
      text += "{\n  \"vertices\": ";
      rows((*it)["vertices"], "   ");
      text += ",\n  \"faces\": ";
      rows((*it)["faces"], "   ");
      text += "\n }";
    } else {
      text += it->dump();
    }
  }
  text += "\n}\n";
  write_file_atomically(path, text);
}

}  // namespace omnitraj
