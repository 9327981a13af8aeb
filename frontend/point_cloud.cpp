#include "frontend/point_cloud.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "core/error.hpp"
#include "frontend/pcd_reader.hpp"
#include "frontend/cloud_sink.hpp"
#include "io/input_limits.hpp"

namespace omnitraj {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The next line of `in` without its '\n', at most kMaxCloudLineBytes long (a file without
// newlines must not become one huge string). False at the end of the input.
bool next_line(const std::string& path, std::istream& in, std::string& line, long long number) {
  char buffer[kMaxCloudLineBytes + 1];
  in.getline(buffer, sizeof buffer);
  const std::streamsize got = in.gcount();
  if (in.fail() && !in.eof() && got == static_cast<std::streamsize>(sizeof buffer - 1))
    throw InputError(path, fmt::format("line {}", number),
                     fmt::format("is longer than {} bytes", kMaxCloudLineBytes));
  if (got == 0 && (in.eof() || in.fail())) return false;
  line.assign(buffer);
  return true;
}

[[noreturn]] void too_many_points(const std::string& path, const std::string& where,
                                  unsigned long long count) {
  throw InputError(path, where,
                   fmt::format("{} {} points, more than the {} a cloud may have",
                               where == "header" ? "declares" : "holds", count,
                               kMaxCloudPoints));
}

std::vector<Vec3> read_text_cloud(const std::string& path, std::istream& in, CloudSink& pts) {
  std::string line;
  for (long long number = 1; next_line(path, in, line, number); ++number) {
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double x, y, z;
    if (!(s >> x >> y >> z))
      throw InputError(path, fmt::format("line {}", number), "expected three numbers x y z");
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw InputError(path, fmt::format("line {}", number), "coordinates must be finite");
    if (!pts.add(Vec3(x, y, z)))
      too_many_points(path, fmt::format("line {}", number), pts.points_read());
  }
  if (in.bad()) throw InputError(path, "", "cannot read: read error");
  return pts.finish();
}

struct PlyProperty {
  std::string name, type;
  bool list = false;
};

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" ||
      t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double decode(const unsigned char* b, const std::string& t, bool swap) {
  unsigned char buf[8];
  const int n = type_size(t);
  for (int i = 0; i < n; ++i) buf[i] = swap ? b[n - 1 - i] : b[i];
  auto get = [&](auto v) {
    std::memcpy(&v, buf, sizeof(v));
    return static_cast<double>(v);
  };
  if (t == "char" || t == "int8") return get(std::int8_t{});
  if (t == "uchar" || t == "uint8") return get(std::uint8_t{});
  if (t == "short" || t == "int16") return get(std::int16_t{});
  if (t == "ushort" || t == "uint16") return get(std::uint16_t{});
  if (t == "int" || t == "int32") return get(std::int32_t{});
  if (t == "uint" || t == "uint32") return get(std::uint32_t{});
  if (t == "float" || t == "float32") return get(float{});
  return get(double{});
}

std::vector<Vec3> read_ply(const std::string& path, std::istream& in, std::uintmax_t file_bytes,
                           CloudSink& sink) {
  auto fail = [&](const std::string& where, const std::string& what) -> void {
    throw InputError(path, where, what);
  };
  std::string line;
  long long line_number = 1;
  if (!next_line(path, in, line, line_number) || line.substr(0, 3) != "ply")
    fail("header", "does not start with 'ply'");
  std::string format;
  long long count = -1;
  bool in_vertex = false, vertex_seen = false, other_before = false;
  std::vector<PlyProperty> props;
  while (true) {
    if (!next_line(path, in, line, ++line_number)) fail("header", "ends before 'end_header'");
    if (static_cast<std::size_t>(in.tellg()) > kMaxPlyHeaderBytes)
      fail("header", fmt::format("is longer than {} bytes", kMaxPlyHeaderBytes));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream s(line);
    std::string word;
    s >> word;
    if (word == "end_header") break;
    if (word == "format") {
      s >> format;
    } else if (word == "element") {
      std::string name;
      long long n = 0;
      s >> name >> n;
      in_vertex = name == "vertex";
      if (in_vertex) {
        if (vertex_seen) fail("header", "has two vertex elements");
        vertex_seen = true, count = n;
      } else if (!vertex_seen) {
        other_before = true;
      }
    } else if (word == "property" && in_vertex) {
      PlyProperty p;
      std::string type;
      s >> type;
      if (type == "list") {
        std::string a, b;
        s >> a >> b >> p.name;
        p.list = true, p.type = b;
      } else {
        p.type = type;
        s >> p.name;
        if (type_size(type) == 0) fail("header", "unknown property type '" + type + "'");
      }
      if (props.size() == kMaxPlyProperties)
        fail("header", fmt::format("the vertex element has more than {} properties",
                                   kMaxPlyProperties));
      props.push_back(p);
    }
  }
  if (!vertex_seen || count < 0) fail("header", "has no vertex element");
  if (other_before) fail("header", "the vertex element must come first");
  int ix = -1, iy = -1, iz = -1;
  for (int i = 0; i < static_cast<int>(props.size()); ++i) {
    if (props[i].list) fail("header", "list properties in the vertex element are not supported");
    if (props[i].name == "x") ix = i;
    if (props[i].name == "y") iy = i;
    if (props[i].name == "z") iz = i;
  }
  if (ix < 0 || iy < 0 || iz < 0) fail("header", "the vertex element lacks x, y or z");
  if (!sink.accepts(static_cast<unsigned long long>(count)))
    too_many_points(path, "header", static_cast<unsigned long long>(count));
  // The data must fit in what is left of the file (binary: stride bytes per vertex; ascii: at
  // least "0 " per property), so a short file claiming millions of vertices reserves nothing.
  const bool binary = format == "binary_little_endian" || format == "binary_big_endian";
  std::uintmax_t per_vertex = 0;
  for (const PlyProperty& p : props) per_vertex += binary ? type_size(p.type) : 2;
  const std::uintmax_t header_bytes = static_cast<std::uintmax_t>(in.tellg());
  const std::uintmax_t left = file_bytes > header_bytes ? file_bytes - header_bytes : 0;
  if (static_cast<std::uintmax_t>(count) * per_vertex > left + (binary ? 0 : 1))
    fail("header", fmt::format("declares {} vertices, but the {} bytes after the header hold "
                               "at most {}", count, left, left / std::max<std::uintmax_t>(1, per_vertex)));

  // Each vertex checked as it is read (a reduced cloud keeps only its cells' corners).
  const auto put = [&](long long v, const Vec3& p) {
    if (!p.allFinite()) fail(fmt::format("vertex {}", v), "coordinates must be finite");
    sink.add(p);  // the header's count was accepted: it never refuses
  };
  if (format == "ascii") {
    for (long long v = 0; v < count; ++v) {
      std::vector<double> values(props.size());
      for (auto& x : values)
        if (!(in >> x)) fail(fmt::format("vertex {}", v), "expected a number");
      put(v, Vec3(values[ix], values[iy], values[iz]));
    }
  } else if (format == "binary_little_endian" || format == "binary_big_endian") {
    const std::uint16_t probe = 1;
    unsigned char first;
    std::memcpy(&first, &probe, 1);
    const bool host_little = first == 1;
    const bool swap = (format == "binary_little_endian") != host_little;
    std::vector<int> offset(props.size());
    int stride = 0;
    for (std::size_t i = 0; i < props.size(); ++i) offset[i] = stride, stride += type_size(props[i].type);
    std::vector<unsigned char> rec(stride);
    for (long long v = 0; v < count; ++v) {
      if (!in.read(reinterpret_cast<char*>(rec.data()), stride))
        fail(fmt::format("vertex {}", v), "the file ends early");
      put(v, Vec3(decode(&rec[offset[ix]], props[ix].type, swap),
                  decode(&rec[offset[iy]], props[iy].type, swap),
                  decode(&rec[offset[iz]], props[iz].type, swap)));
    }
  } else {
    fail("header", "unknown format '" + format + "'");
  }
  return sink.finish();
}

}  // namespace

std::vector<Vec3> read_point_cloud(const std::string& path) { return read_point_cloud(path, 0.0); }

std::vector<Vec3> read_point_cloud(const std::string& path, double reduce_voxel) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the file");
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec || !std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", "cannot read: not a regular file");
  if (bytes > kMaxCloudFileBytes)
    throw InputError(path, "", fmt::format("is {} bytes, more than the {} MiB a point cloud may have",
                                           bytes, kMaxCloudFileBytes / kMiB));
  const std::string ext = lower(path.size() >= 4 ? path.substr(path.size() - 4) : "");
  CloudSink sink(path, reduce_voxel);
  std::vector<Vec3> pts = ext == ".ply"   ? read_ply(path, in, bytes, sink)
                          : ext == ".pcd" ? read_pcd(path, in, bytes, sink)
                                          : read_text_cloud(path, in, sink);
  if (pts.empty()) throw InputError(path, "", "holds no points");
  return pts;
}

ObstacleMap map_from_points(const std::vector<Vec3>& points, const CloudMapOptions& o) {
  if (!(o.voxel > 0.0)) throw InputError("", "--voxel", "must be > 0");
  ObstacleMap map;
  Vec3 plo = Vec3::Constant(1e300), phi = Vec3::Constant(-1e300);
  for (const Vec3& p : points) plo = plo.cwiseMin(p), phi = phi.cwiseMax(p);
  map.lo = o.lo ? *o.lo : Vec3(plo - Vec3::Constant(o.padding));
  map.hi = o.hi ? *o.hi : Vec3(phi + Vec3::Constant(o.padding));
  for (int a = 0; a < 3; ++a)
    if (!(map.lo[a] < map.hi[a])) throw InputError("", "--bounds", "min must be < max");
  // Voxel indices are integers: bounds of more than 10^12 voxels along an axis (a cloud with
  // points 10^11 m apart) cannot be indexed, and would be no map to plan in anyway.
  const double span = (map.hi - map.lo).maxCoeff() / o.voxel;
  if (!(span <= 1e12))
    throw InputError("", "--voxel",
                     fmt::format("the bounds span {:.3g} voxels of {} m along an axis, more than "
                                 "the 1e12 a map may index (are some points far away?)",
                                 span, o.voxel));

  // Occupied voxels, then runs along x, rectangles in y, boxes in z.
  using Key = std::tuple<long, long, long>;  // (k, j, i): sorted by z, then y, then x
  std::set<Key> voxels;
  for (const Vec3& p : points) {
    if (((p - map.lo).array() < 0.0).any() || ((map.hi - p).array() < 0.0).any()) continue;
    const Vec3 u = (p - map.lo) / o.voxel;
    voxels.emplace(static_cast<long>(std::floor(u.z())), static_cast<long>(std::floor(u.y())),
                   static_cast<long>(std::floor(u.x())));
  }
  std::map<std::tuple<long, long, long>, std::vector<long>> rows;  // (i0, i1, k) -> j list
  for (auto it = voxels.begin(); it != voxels.end();) {
    const auto [k, j, i0] = *it;
    long i1 = i0;
    auto next = std::next(it);
    while (next != voxels.end() && *next == Key{k, j, i1 + 1}) ++i1, ++next;
    rows[{i0, i1, k}].push_back(j);
    it = next;
  }
  std::map<std::tuple<long, long, long, long>, std::vector<long>> plates;  // (i0,i1,j0,j1) -> k
  for (auto& [key, js] : rows) {
    const auto [i0, i1, k] = key;
    std::sort(js.begin(), js.end());
    for (std::size_t a = 0; a < js.size();) {
      std::size_t b = a;
      while (b + 1 < js.size() && js[b + 1] == js[b] + 1) ++b;
      plates[{i0, i1, js[a], js[b]}].push_back(k);
      a = b + 1;
    }
  }
  for (auto& [key, ks] : plates) {
    const auto [i0, i1, j0, j1] = key;
    std::sort(ks.begin(), ks.end());
    for (std::size_t a = 0; a < ks.size();) {
      std::size_t b = a;
      while (b + 1 < ks.size() && ks[b + 1] == ks[b] + 1) ++b;
      Box box;
      box.min = map.lo + o.voxel * Vec3(double(i0), double(j0), double(ks[a]));
      box.max = map.lo + o.voxel * Vec3(double(i1 + 1), double(j1 + 1), double(ks[b] + 1));
      // Grown by a rounding's worth so that a point on a voxel face is inside for sure.
      const double eps = 1e-9 * (1.0 + map.lo.cwiseAbs().maxCoeff() + map.hi.cwiseAbs().maxCoeff());
      box.min.array() -= eps;
      box.max.array() += eps;
      map.boxes.push_back(box);
      a = b + 1;
    }
  }
  // A map of more boxes could not be read back (kMaxMapObstacles).
  if (map.boxes.size() > kMaxMapObstacles)
    throw InputError("", "--voxel",
                     fmt::format("the cloud makes {} boxes at a voxel of {} m, more than the {} "
                                 "a map may hold (a larger voxel makes fewer)",
                                 map.boxes.size(), o.voxel, kMaxMapObstacles));
  map.generator = {{"kind", "point_cloud"}, {"points", points.size()}, {"voxel", o.voxel}};
  return map;
}

}  // namespace omnitraj
