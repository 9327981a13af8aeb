#include "frontend/fcl_mesh_distance.hpp"

#include <algorithm>

#include <fcl/fcl.h>

#include "math/convex_hull.hpp"

namespace omnitraj {

struct FclMeshDistance::Impl {
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> mesh;
  std::shared_ptr<fcl::Convexd> body;
  std::unique_ptr<fcl::CollisionObjectd> mesh_object, body_object;
};

FclMeshDistance::FclMeshDistance(const TriangleMesh& mesh, const std::vector<Vec3>& shape)
    : impl_(std::make_unique<Impl>()) {
  impl_->mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces)
    triangles.emplace_back(static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                           static_cast<std::size_t>(f[2]));
  impl_->mesh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  impl_->mesh->addSubModel(vertices, triangles);
  impl_->mesh->endModel();

  const ConvexHull hull = convex_hull(shape, "the body's shape");
  auto points = std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  impl_->body = std::make_shared<fcl::Convexd>(points, static_cast<int>(hull.triangles.size()), faces);
  impl_->mesh_object = std::make_unique<fcl::CollisionObjectd>(impl_->mesh);
  impl_->body_object = std::make_unique<fcl::CollisionObjectd>(impl_->body);
}

FclMeshDistance::~FclMeshDistance() = default;
FclMeshDistance::FclMeshDistance(FclMeshDistance&&) noexcept = default;
FclMeshDistance& FclMeshDistance::operator=(FclMeshDistance&&) noexcept = default;

double FclMeshDistance::signed_distance(const Vec3& p, const Mat3& R, int* face) const {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = R;
  T.translation() = p;
  impl_->body_object->setTransform(T);
  impl_->body_object->computeAABB();
  fcl::DistanceRequestd request;
  request.distance_tolerance = 1e-8;
  fcl::DistanceResultd result;
  fcl::distance(impl_->body_object.get(), impl_->mesh_object.get(), request, result);
  // The mesh is the second object, but FCL computes the pair mesh-first and names the
  // triangle in b1.
  const auto primitive = [](intptr_t b1, intptr_t b2) { return static_cast<int>(b1 >= 0 ? b1 : b2); };
  if (result.min_distance > 0.0) {
    if (face) *face = primitive(result.b1, result.b2);
    return std::max(0.0, result.min_distance - kTolerance);
  }
  // In contact: the deepest of the contacts' penetration depths.
  fcl::CollisionRequestd creq(64, true);
  fcl::CollisionResultd cres;
  fcl::collide(impl_->body_object.get(), impl_->mesh_object.get(), creq, cres);
  double depth = 0.0;
  int which = -1;
  for (std::size_t i = 0; i < cres.numContacts(); ++i) {
    const fcl::Contactd& c = cres.getContact(i);
    if (which < 0 || c.penetration_depth > depth)
      depth = c.penetration_depth, which = primitive(c.b1, c.b2);
  }
  if (face) *face = which;
  return -depth;
}

}  // namespace omnitraj
