#include "frontend/fcl_mesh_distance.hpp"

#include <algorithm>

#include "frontend/fcl_geometry.hpp"
#include "math/convex_hull.hpp"

namespace omnitraj {

std::shared_ptr<fcl::Convexd> fcl_hull(const std::vector<Vec3>& shape) {
  const ConvexHull hull = convex_hull(shape, "the body's shape");
  auto points = std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(points, static_cast<int>(hull.triangles.size()), faces);
}

std::shared_ptr<fcl::CollisionGeometryd> fcl_geometry(const ConvexObstacle& o, fcl::Transform3d& T) {
  T = fcl::Transform3d::Identity();
  switch (o.kind) {
    case ConvexObstacle::Kind::box:
      T.translation() = 0.5 * (o.a + o.b);
      return std::make_shared<fcl::Boxd>(o.b - o.a);
    case ConvexObstacle::Kind::cylinder:
      T.translation() = 0.5 * (o.a + o.b);
      return std::make_shared<fcl::Cylinderd>(o.radius, (o.b - o.a).norm());
    case ConvexObstacle::Kind::capsule:
      T.translation() = 0.5 * (o.a + o.b);
      T.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), o.b - o.a).toRotationMatrix();
      return std::make_shared<fcl::Capsuled>(o.radius, (o.b - o.a).norm());
    case ConvexObstacle::Kind::triangle: {
      auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      mesh->beginModel();
      mesh->addTriangle(o.a, o.b, o.c);
      mesh->endModel();
      return mesh;
    }
  }
  return nullptr;
}

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> fcl_mesh(const TriangleMesh& mesh) {
  auto out = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces)
    triangles.emplace_back(static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                           static_cast<std::size_t>(f[2]));
  out->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  out->addSubModel(vertices, triangles);
  out->endModel();
  return out;
}

struct FclMeshDistance::Impl {
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> mesh;
  std::shared_ptr<fcl::Convexd> body;
  std::unique_ptr<fcl::CollisionObjectd> mesh_object, body_object;
};

FclMeshDistance::FclMeshDistance(const TriangleMesh& mesh, const std::vector<Vec3>& shape)
    : impl_(std::make_unique<Impl>()) {
  impl_->mesh = fcl_mesh(mesh);

  impl_->body = fcl_hull(shape);
  impl_->mesh_object = std::make_unique<fcl::CollisionObjectd>(impl_->mesh);
  impl_->body_object = std::make_unique<fcl::CollisionObjectd>(impl_->body);
}

FclMeshDistance::~FclMeshDistance() = default;
FclMeshDistance::FclMeshDistance(FclMeshDistance&&) noexcept = default;
FclMeshDistance& FclMeshDistance::operator=(FclMeshDistance&&) noexcept = default;

double FclMeshDistance::signed_distance(const Vec3& p, const Mat3& R, int* face) const {
  impl_->body_object->setTransform(fcl_pose(p, R));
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

struct FclPenetration::Impl {
  std::unique_ptr<fcl::CollisionObjectd> body;
};

FclPenetration::FclPenetration(const std::vector<Vec3>& shape) : impl_(std::make_unique<Impl>()) {
  impl_->body = std::make_unique<fcl::CollisionObjectd>(fcl_hull(shape));
}

FclPenetration::~FclPenetration() = default;

double FclPenetration::depth(const ConvexObstacle& o, const Vec3& p, const Mat3& R) const {
  fcl::Transform3d T;
  std::shared_ptr<fcl::CollisionGeometryd> g = fcl_geometry(o, T);
  const fcl::CollisionObjectd solid(g, T);
  impl_->body->setTransform(fcl_pose(p, R));
  impl_->body->computeAABB();
  fcl::CollisionRequestd request(8, true);
  fcl::CollisionResultd result;
  fcl::collide(impl_->body.get(), &solid, request, result);
  double d = 0.0;
  for (std::size_t i = 0; i < result.numContacts(); ++i)
    d = std::max(d, result.getContact(i).penetration_depth);
  return d;
}

}  // namespace omnitraj
