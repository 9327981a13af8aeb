#include "io/mesh_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include "core/error.hpp"
#include "io/input_limits.hpp"
#include "io/json_file.hpp"

namespace omnitraj {
namespace {

[[noreturn]] void too_many(const std::string& path, const std::string& where,
                           unsigned long long faces) {
  throw InputError(path, where,
                   fmt::format("{} {} triangles, more than the {} a mesh may have (simplify it, "
                               "e.g. by quadric decimation)",
                               where == "header" ? "declares" : "holds", faces, kMaxMeshFaces));
}

}  // namespace

PlyCounts ply_declared_counts(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  PlyCounts c;
  std::string line;
  std::size_t read = 0;
  while (std::getline(in, line) && read < kMaxPlyHeaderBytes) {
    read += line.size() + 1;
    std::istringstream s(line);
    std::string word, name;
    s >> word;
    if (word == "end_header") break;
    long long n = -1;
    if (word == "element" && (s >> name >> n)) {
      if (n < 0) c.negative = true;
      if (name == "face" && n > 0) c.faces = static_cast<unsigned long long>(n);
      if (name == "vertex" && n > 0) c.vertices = static_cast<unsigned long long>(n);
    }
  }
  return c;
}

namespace {

// assimp reserves what a file declares before it reads the data, so a short file that
// declares 10^8 faces would cost gigabytes: the declared counts of the formats that have them
// (PLY, binary STL) and the face lines of an OBJ are checked here first, against the limit and
// against what the file's size can hold.
void check_declared_size(const std::string& path, const std::string& ext, std::uintmax_t bytes) {
  std::ifstream in(path, std::ios::binary);
  if (ext == ".ply") {
    const PlyCounts counts = ply_declared_counts(path);
    if (counts.negative) throw InputError(path, "header", "an element count is negative");
    const unsigned long long faces = counts.faces, vertices = counts.vertices;
    if (faces > kMaxMeshFaces) too_many(path, "header", faces);
    // A face takes at least 4 bytes (ascii "3 0 1 2" is 7 and more, binary 1 + 3 indices);
    // a vertex at least 6 ("0 0 0" / three floats in binary take 12).
    if (faces * 4 + vertices * 6 > bytes)
      throw InputError(path, "header",
                       fmt::format("declares {} vertices and {} faces, more than its {} bytes "
                                   "can hold", vertices, faces, bytes));
  } else if (ext == ".stl") {
    char head[84] = {};
    in.read(head, sizeof head);
    if (in.gcount() == 84 && std::strncmp(head, "solid", 5) != 0) {
      std::uint32_t n = 0;
      std::memcpy(&n, head + 80, 4);
      if (n > kMaxMeshFaces) too_many(path, "header", n);
      if (84 + 50ull * n > bytes)
        throw InputError(path, "header",
                         fmt::format("declares {} triangles, but the file is {} bytes, not the "
                                     "{} they take", n, bytes, 84 + 50ull * n));
    } else if (bytes / 100 > kMaxMeshFaces) {  // ascii: a facet takes some 100 bytes or more
      too_many(path, "file size", bytes / 100);
    }
  } else if (ext == ".obj" && bytes / 8 > kMaxMeshFaces) {
    // Faces are lines starting with 'f' ("f 1 2 3" and a newline: 8 bytes at least).
    unsigned long long faces = 0;
    std::string line;
    while (std::getline(in, line))
      if (line.size() > 1 && line[0] == 'f' && (line[1] == ' ' || line[1] == '\t'))
        if (++faces > kMaxMeshFaces) too_many(path, "file", faces);
  }
}

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
             const Mat3& up, double scale, const std::string& path, TriangleMesh& out) {
  const aiMatrix4x4 m = parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
    unsigned triangles = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) triangles += mesh->mFaces[f].mNumIndices == 3;
    if (triangles == 0) continue;  // points and lines bound nothing
    if (out.faces.size() + triangles > kMaxMeshFaces)
      too_many(path, "file", out.faces.size() + triangles);
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = m * mesh->mVertices[v];
      const Vec3 x = scale * (up * Vec3(p.x, p.y, p.z));
      if (!x.allFinite())
        throw InputError(path, fmt::format("mesh '{}' vertex {}", mesh->mName.C_Str(), v),
                         "coordinates must be finite");
      out.vertices.push_back(x);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.faces.push_back({base + static_cast<int>(face.mIndices[0]),
                           base + static_cast<int>(face.mIndices[1]),
                           base + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect(scene, node->mChildren[c], m, up, scale, path, out);
}

}  // namespace

bool is_mesh_file(const std::string& path) {
  // assimp's list of extensions ("*.3ds;*.obj;..."), asked once: making an Importer registers
  // every format's reader, which costs as much as reading a small mesh.
  static const std::set<std::string> extensions = [] {
    Assimp::Importer importer;
    std::string list;
    importer.GetExtensionList(list);
    std::set<std::string> out;
    std::size_t start = 0;
    while (start < list.size()) {
      std::size_t end = list.find(';', start);
      if (end == std::string::npos) end = list.size();
      std::string e = list.substr(start, end - start);  // "*.obj"
      if (e.size() > 1 && e[0] == '*') e.erase(0, 1);
      for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      out.insert(e);
      start = end + 1;
    }
    return out;
  }();
  const std::string ext = lowercase_extension(path);
  return !ext.empty() && extensions.count(ext) > 0;
}

Mat3 mesh_up_rotation(const std::string& path, const std::string& up_axis) {
  std::string up = up_axis;
  if (up == "auto") {
    const std::string ext = lowercase_extension(path);
    up = ext == ".dae" || ext == ".gltf" || ext == ".glb" ? "y" : "z";
  }
  Mat3 R;
  if (up == "z") {
    R.setIdentity();
  } else if (up == "y") {  // (x, y, z) with y up -> (x, -z, y): y becomes z, right-handed
    R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  } else if (up == "x") {  // x becomes z: (x, y, z) -> (y, z, x)
    R << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  } else {
    throw InputError("", "--up-axis", fmt::format("must be auto, x, y or z (got '{}')", capped(up_axis)));
  }
  return R;
}

TriangleMesh read_mesh_file(const std::string& path, const MeshReadOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw InputError("", "--scale", fmt::format("must be a finite number > 0 (got {})", options.scale));
  const Mat3 up = mesh_up_rotation(path, options.up_axis);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", "cannot read: not a regular file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "", "cannot read the file");
  if (bytes > kMaxMeshFileBytes)
    throw InputError(path, "", fmt::format("is {} bytes, more than the {} MiB a mesh may have",
                                           bytes, kMaxMeshFileBytes / kMiB));
  const std::string ext = lowercase_extension(path);
  // The importer that reads the file answers for its extension too: a second Importer (or
  // is_mesh_file's list) would register every format's reader again.
  Assimp::Importer importer;
  if (ext.empty() || !importer.IsExtensionSupported(ext))
    throw InputError(path, "", fmt::format("'{}' is not a mesh format assimp reads", capped(ext)));
  check_declared_size(path, ext, bytes);

  // Polygons triangulated, and the scene validated (indices in range) before it is read here;
  // collect() skips lines and points (they bound nothing).
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "assimp could not read it";
    throw InputError(path, "", fmt::format("cannot read the mesh: {}", capped(why, 200)));
  }
  TriangleMesh mesh;
  collect(scene, scene->mRootNode, aiMatrix4x4(), up, options.scale, path, mesh);
  if (mesh.faces.empty()) throw InputError(path, "", "holds no triangles");
  return mesh;
}

}  // namespace omnitraj
