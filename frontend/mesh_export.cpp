#include "frontend/mesh_export.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "io/json_file.hpp"

namespace omnitraj {

std::vector<std::vector<int>> hull_faces(const std::vector<Vec3>& pts) {
  const int n = static_cast<int>(pts.size());
  double scale = 0.0;
  for (const Vec3& p : pts) scale = std::max(scale, p.norm());
  const double tol = 1e-9 * std::max(scale, 1.0);
  std::vector<Vec3> normals;
  std::vector<std::vector<int>> faces;
  // A supporting plane through three points with every point on one side is a face; faces
  // with the same normal are one face.
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        Vec3 nrm = (pts[j] - pts[i]).cross(pts[k] - pts[i]);
        if (nrm.norm() < tol) continue;
        nrm.normalize();
        double lo = 0.0, hi = 0.0;
        for (const Vec3& p : pts) {
          const double s = nrm.dot(p - pts[i]);
          lo = std::min(lo, s), hi = std::max(hi, s);
        }
        if (lo < -tol && hi > tol) continue;  // points on both sides
        if (hi > tol) nrm = -nrm;              // outward: every point behind the plane
        bool seen = false;
        for (const Vec3& m : normals) seen = seen || (m - nrm).norm() < 1e-7;
        if (seen) continue;
        std::vector<int> on;
        for (int l = 0; l < n; ++l)
          if (std::abs(nrm.dot(pts[l] - pts[i])) <= tol) on.push_back(l);
        // Counter-clockwise about the outward normal, around the face's centre.
        Vec3 c = Vec3::Zero();
        for (int l : on) c += pts[l];
        c /= static_cast<double>(on.size());
        const Vec3 u = (pts[on[0]] - c).normalized(), v = nrm.cross(u);
        std::sort(on.begin(), on.end(), [&](int a, int b) {
          return std::atan2((pts[a] - c).dot(v), (pts[a] - c).dot(u)) <
                 std::atan2((pts[b] - c).dot(v), (pts[b] - c).dot(u));
        });
        normals.push_back(nrm);
        faces.push_back(std::move(on));
      }
  if (faces.size() < 4) throw std::invalid_argument("hull_faces: the points span no volume");
  return faces;
}

namespace {

// One instance of the body (`vertices`, `faces` of them) at each sample.
SweptMeshInfo write_instances(const std::string& path, const Trajectory& trajectory,
                              const std::vector<Vec3>& shape,
                              const std::vector<std::vector<int>>& faces, double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("write_swept_body_obj: dt must be > 0");
  SweptMeshInfo info;
  std::string text = fmt::format(
      "# omnitraj: the body swept along the trajectory, one hull every {} s\n", dt);
  const double T = trajectory.duration();
  const double count = std::ceil(T / dt - 1e-9);
  // One hull per sample; a mesh of more than a million hulls is no use to a viewer.
  if (!std::isfinite(T) || !(count <= 1e6))
    throw std::invalid_argument(fmt::format(
        "write_swept_body_obj: a flight of {:.4g} s needs more than 1e6 hulls {} s apart", T, dt));
  const int steps = std::max(1, static_cast<int>(count));
  for (int k = 0; k <= steps; ++k) {
    const FlatState s = trajectory.state(std::min(T, k * dt));
    text += fmt::format("o body_{}\n", k);
    for (const Vec3& v : shape) {
      const Vec3 w = s.position + s.R * v;
      text += fmt::format("v {:.5f} {:.5f} {:.5f}\n", w.x(), w.y(), w.z());
    }
    for (const auto& f : faces) {
      text += "f";
      for (int l : f) text += fmt::format(" {}", info.vertices + l + 1);
      text += "\n";
    }
    info.vertices += static_cast<int>(shape.size());
    info.faces += static_cast<int>(faces.size());
    ++info.instances;
  }
  write_file_atomically(path, text);
  return info;
}

}  // namespace

SweptMeshInfo write_swept_body_obj(const std::string& path, const Trajectory& trajectory,
                                   const std::vector<Vec3>& shape, double dt) {
  return write_instances(path, trajectory, shape, hull_faces(shape), dt);
}

SweptMeshInfo write_swept_body_obj(const std::string& path, const Trajectory& trajectory,
                                   const TriangleMesh& body, double dt) {
  std::vector<std::vector<int>> faces;
  faces.reserve(body.faces.size());
  for (const auto& f : body.faces) faces.push_back({f[0], f[1], f[2]});
  return write_instances(path, trajectory, body.vertices, faces, dt);
}

}  // namespace omnitraj
