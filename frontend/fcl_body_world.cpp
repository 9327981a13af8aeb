#include "frontend/fcl_body_world.hpp"

#include <stdexcept>

#include "frontend/convex_obstacles.hpp"
#include "frontend/fcl_geometry.hpp"

namespace omnitraj {

struct FclBodyWorld::Impl {
  Vec3 lo, hi;
  std::vector<Vec3> grown;  // the grown body's vertices (body frame)
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> solids;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::unique_ptr<fcl::CollisionObjectd> mesh, body;
};

namespace {

// Stops FCL's broad phase at the first pair in contact.
bool first_contact(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  bool& hit = *static_cast<bool*>(data);
  if (hit) return true;
  fcl::CollisionRequestd request;  // one contact, no details
  fcl::CollisionResultd result;
  fcl::collide(a, b, request, result);
  hit = result.isCollision();
  return hit;
}

}  // namespace

FclBodyWorld::FclBodyWorld(const ObstacleMap& map, const std::vector<Vec3>& shape, double margin,
                           int ring_segments)
    : impl_(std::make_unique<Impl>()), margin_(margin) {
  if (!(margin >= 0.0)) throw std::invalid_argument("FclBodyWorld: margin must be >= 0");
  impl_->lo = map.lo;
  impl_->hi = map.hi;
  for (const Vec3& v : shape)
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? margin : -margin, (c & 2) ? margin : -margin,
                        (c & 4) ? margin : -margin);
      impl_->grown.push_back(v + corner);
      radius_ = std::max(radius_, impl_->grown.back().norm());
    }
  for (const ConvexObstacle& o : convex_cover(map, ring_segments)) {
    if (o.kind == ConvexObstacle::Kind::triangle) continue;  // the mesh goes in whole below
    fcl::Transform3d T;
    std::shared_ptr<fcl::CollisionGeometryd> g = fcl_geometry(o, T);
    impl_->solids.push_back(std::make_unique<fcl::CollisionObjectd>(g, T));
    impl_->solids.back()->computeAABB();
    impl_->manager.registerObject(impl_->solids.back().get());
  }
  impl_->manager.setup();
  if (!map.mesh.faces.empty())
    impl_->mesh = std::make_unique<fcl::CollisionObjectd>(fcl_mesh(map.mesh));
  impl_->body = std::make_unique<fcl::CollisionObjectd>(fcl_hull(impl_->grown));
}

FclBodyWorld::~FclBodyWorld() = default;
FclBodyWorld::FclBodyWorld(FclBodyWorld&&) noexcept = default;
FclBodyWorld& FclBodyWorld::operator=(FclBodyWorld&&) noexcept = default;

bool FclBodyWorld::free(const Vec3& p, const Mat3& R) const {
  ++queries_;
  // The bounds first: the cheapest test, and the one that fails most often near a wall.
  for (const Vec3& v : impl_->grown) {
    const Vec3 w = p + R * v;
    if (((w - impl_->lo).array() <= 0.0).any() || ((impl_->hi - w).array() <= 0.0).any())
      return false;
  }
  impl_->body->setTransform(fcl_pose(p, R));
  impl_->body->computeAABB();
  if (impl_->mesh) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(impl_->body.get(), impl_->mesh.get(), request, result) > 0) return false;
  }
  if (impl_->solids.empty()) return true;
  bool hit = false;
  impl_->manager.collide(impl_->body.get(), &hit, first_contact);
  return !hit;
}

}  // namespace omnitraj
