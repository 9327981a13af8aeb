#include "frontend/mesh_writer.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/json_file.hpp"

namespace omnitraj {
namespace {

void check_faces(const TriangleMesh& mesh) {
  const long long n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int i : mesh.faces[f])
      if (i < 0 || i >= n)
        throw InputError("", fmt::format("mesh.faces[{}]", f),
                         fmt::format("index {} is not one of the {} vertices", i, n));
}

// "{}" prints the shortest text that reads back as the same double, so a text format loses
// nothing before the reader's own rounding (assimp keeps floats).
std::string obj_text(const TriangleMesh& mesh) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "# omnitraj mesh world: {} vertices, {} triangles\n",
                 mesh.vertices.size(), mesh.faces.size());
  for (const Vec3& v : mesh.vertices)
    fmt::format_to(std::back_inserter(out), "v {} {} {}\n", v.x(), v.y(), v.z());
  for (const auto& f : mesh.faces)  // OBJ indices start at 1
    fmt::format_to(std::back_inserter(out), "f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
  return fmt::to_string(out);
}

std::string ply_text(const TriangleMesh& mesh) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out),
                 "ply\nformat ascii 1.0\ncomment omnitraj mesh world\n"
                 "element vertex {}\nproperty double x\nproperty double y\nproperty double z\n"
                 "element face {}\nproperty list uchar int vertex_indices\nend_header\n",
                 mesh.vertices.size(), mesh.faces.size());
  for (const Vec3& v : mesh.vertices)
    fmt::format_to(std::back_inserter(out), "{} {} {}\n", v.x(), v.y(), v.z());
  for (const auto& f : mesh.faces)
    fmt::format_to(std::back_inserter(out), "3 {} {} {}\n", f[0], f[1], f[2]);
  return fmt::to_string(out);
}

// Binary STL is little-endian whatever the host: each value goes out byte by byte.
void put_u32(std::string& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xff));
}
void put_float(std::string& out, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  put_u32(out, bits);
}

std::string stl_bytes(const TriangleMesh& mesh) {
  std::string out;
  out.reserve(84 + 50 * mesh.faces.size());
  // The 80-byte header must not start with "solid": readers take such a file for ascii STL.
  std::string header = "omnitraj mesh world (binary STL, metres, z up)";
  header.resize(80, ' ');
  out += header;
  put_u32(out, static_cast<std::uint32_t>(mesh.faces.size()));
  for (const auto& f : mesh.faces) {
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    Vec3 n = (b - a).cross(c - a);
    n = n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3::Zero();  // a segment has no normal
    for (const Vec3& p : {n, a, b, c})
      for (int k = 0; k < 3; ++k) put_float(out, p[k]);
    out.push_back('\0');  // attribute byte count: 0
    out.push_back('\0');
  }
  return out;
}

// The name is for people; readers go by `meter`.
const char* unit_name(double meter) {
  return meter == 1.0 ? "meter" : meter == 0.01 ? "centimeter" : meter == 0.001 ? "millimeter"
                                                                                : "unit";
}

std::string dae_text(const TriangleMesh& mesh, const MeshWriteOptions& o) {
  if (!(o.collada_meter > 0.0) || !std::isfinite(o.collada_meter))
    throw InputError("", "collada unit", fmt::format("must be a finite number > 0 (got {})",
                                                     o.collada_meter));
  const bool y_up = o.collada_up_axis == "Y_UP";
  if (!y_up && o.collada_up_axis != "Z_UP")
    throw InputError("", "collada up axis",
                     fmt::format("must be Z_UP or Y_UP (got '{}')", o.collada_up_axis));
  const double per_metre = 1.0 / o.collada_meter;
  fmt::memory_buffer out;
  auto put = [&](auto&&... args) { fmt::format_to(std::back_inserter(out), args...); };
  // The dates are fixed so that the same world gives the same bytes.
  put("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      "  <asset>\n"
      "    <contributor><authoring_tool>omnitraj</authoring_tool></contributor>\n"
      "    <created>2000-01-01T00:00:00Z</created>\n"
      "    <modified>2000-01-01T00:00:00Z</modified>\n"
      "    <unit name=\"{}\" meter=\"{}\"/>\n"
      "    <up_axis>{}</up_axis>\n"
      "  </asset>\n"
      "  <library_geometries>\n"
      "    <geometry id=\"world-mesh\" name=\"world\">\n"
      "      <mesh>\n"
      "        <source id=\"world-positions\">\n"
      "          <float_array id=\"world-positions-array\" count=\"{}\">",
      unit_name(o.collada_meter), o.collada_meter, o.collada_up_axis,
      3 * mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) {
    // A Y_UP file holds (x, z, -y) of the z-up world: turned to z up, that is (x, y, z) again.
    const Vec3 w = per_metre * (y_up ? Vec3(v.x(), v.z(), 0.0 - v.y()) : v);  // no "-0"
    put(" {} {} {}", w.x(), w.y(), w.z());
  }
  put("</float_array>\n"
      "          <technique_common>\n"
      "            <accessor source=\"#world-positions-array\" count=\"{}\" stride=\"3\">\n"
      "              <param name=\"X\" type=\"float\"/>\n"
      "              <param name=\"Y\" type=\"float\"/>\n"
      "              <param name=\"Z\" type=\"float\"/>\n"
      "            </accessor>\n"
      "          </technique_common>\n"
      "        </source>\n"
      "        <vertices id=\"world-vertices\">\n"
      "          <input semantic=\"POSITION\" source=\"#world-positions\"/>\n"
      "        </vertices>\n"
      "        <triangles count=\"{}\">\n"
      "          <input semantic=\"VERTEX\" source=\"#world-vertices\" offset=\"0\"/>\n"
      "          <p>",
      mesh.vertices.size(), mesh.faces.size());
  for (const auto& f : mesh.faces) put(" {} {} {}", f[0], f[1], f[2]);
  put("</p>\n"
      "        </triangles>\n"
      "      </mesh>\n"
      "    </geometry>\n"
      "  </library_geometries>\n"
      "  <library_visual_scenes>\n"
      "    <visual_scene id=\"scene\" name=\"scene\">\n"
      "      <node id=\"world\" name=\"world\">\n"
      "        <instance_geometry url=\"#world-mesh\"/>\n"
      "      </node>\n"
      "    </visual_scene>\n"
      "  </library_visual_scenes>\n"
      "  <scene>\n"
      "    <instance_visual_scene url=\"#scene\"/>\n"
      "  </scene>\n"
      "</COLLADA>\n");
  return fmt::to_string(out);
}

}  // namespace

std::string mesh_format_of(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".dae") return ext.substr(1);
  throw InputError(path, "",
                   fmt::format("cannot write a mesh as '{}' (the formats are .obj, .stl, .ply "
                               "and .dae)", ext.empty() ? std::string("no extension") : ext));
}

std::string mesh_file_bytes(const TriangleMesh& mesh, const std::string& format,
                            const MeshWriteOptions& options) {
  check_faces(mesh);
  if (format == "obj") return obj_text(mesh);
  if (format == "stl") return stl_bytes(mesh);
  if (format == "ply") return ply_text(mesh);
  if (format == "dae") return dae_text(mesh, options);
  throw InputError("", "format",
                   fmt::format("must be obj, stl, ply or dae (got '{}')", format));
}

void write_mesh_file(const std::string& path, const TriangleMesh& mesh,
                     const MeshWriteOptions& options) {
  write_file_atomically(path, mesh_file_bytes(mesh, mesh_format_of(path), options));
}

}  // namespace omnitraj
