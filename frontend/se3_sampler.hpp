// The SE(3) search's state sampler (frontend/se3_search.hpp): most samples about a guide
// (frontend/se3_guide.hpp), the rest uniform in the bounds; every random number from the
// sampler's own generator, seeded by the search. For the code that talks to OMPL itself.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "frontend/ompl_state.hpp"
#include "frontend/se3_guide.hpp"
#include "frontend/se3_search.hpp"

namespace omnitraj {

// Positions around the guide (or uniform in the bounds), attitudes uniform on SO(3); near and
// Gaussian samples as OMPL's SE(3) sampler draws them, from this sampler's own generator.
class GuidedSampler : public ompl::base::StateSampler {
 public:
  GuidedSampler(const ompl::base::StateSpace* space, const Se3Guide* guide, const Se3SearchOptions& o,
                std::uint32_t seed)
      : ompl::base::StateSampler(space), guide_(guide), share_(o.guide_share) {
    rng_.setLocalSeed(seed);
    const auto& b = space->as<ompl::base::SE3StateSpace>()->getBounds();
    for (int a = 0; a < 3; ++a) lo_[a] = b.low[a], hi_[a] = b.high[a];
  }
  void sampleUniform(ompl::base::State* s) override {
    Vec3 p;
    if (guide_ && rng_.uniform01() < share_) {
      const std::size_t k = guide_->pick(rng_.uniform01());
      p = guide_->points[k];
      const std::vector<Vec4>& fits = guide_->free_attitudes[k];
      // At a narrow point, mostly a free attitude there, a few centimetres off the route: the
      // openings leave the turned body about that much.
      const bool fit = !fits.empty() && rng_.uniform01() < guide_->fit_share;
      const double spread = fit ? guide_->fit_spread : guide_->spread[k];
      for (int a = 0; a < 3; ++a)
        p[a] = std::clamp(p[a] + rng_.gaussian(0.0, spread), lo_[a], hi_[a]);
      if (fit) {
        const Vec4& q = fits[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(fits.size()) - 1))];
        ompl_state::set(s, p, turned(q, std::abs(rng_.gaussian(0.0, guide_->fit_jitter))));
        return;
      }
    } else {
      for (int a = 0; a < 3; ++a) p[a] = rng_.uniformReal(lo_[a], hi_[a]);
    }
    ompl_state::set(s, p, attitude());
  }
  void sampleUniformNear(ompl::base::State* s, const ompl::base::State* near, double distance) override {
    Vec3 p = ompl_state::position(near);
    for (int a = 0; a < 3; ++a)
      p[a] = std::clamp(p[a] + rng_.uniformReal(-distance, distance), lo_[a], hi_[a]);
    ompl_state::set(s, p, turned(ompl_state::attitude(near), rng_.uniformReal(0.0, distance)));
  }
  void sampleGaussian(ompl::base::State* s, const ompl::base::State* mean, double sd) override {
    Vec3 p = ompl_state::position(mean);
    for (int a = 0; a < 3; ++a) p[a] = std::clamp(p[a] + rng_.gaussian(0.0, sd), lo_[a], hi_[a]);
    ompl_state::set(s, p, turned(ompl_state::attitude(mean), std::abs(rng_.gaussian(0.0, sd))));
  }

 private:
  // Half of the attitudes uniform on SO(3); the other half with one body axis vertical (level,
  // rolled or pitched by 90 degrees) at a yaw in 15 degree steps or uniform, jittered by about
  // a degree: a body passes a narrow opening in a building's wall at such attitudes, and a
  // uniform sample comes within a few degrees of one too rarely.
  Vec4 attitude() {
    if (rng_.uniform01() < 0.5) {
      double xyzw[4];
      rng_.quaternion(xyzw);
      return Vec4(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
    }
    const int up = rng_.uniformInt(0, 2);
    const Eigen::Quaterniond base =
        up == 0 ? Eigen::Quaterniond::Identity()
                : Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, up == 1 ? Vec3::UnitX() : Vec3::UnitY()));
    const double yaw = rng_.uniform01() < 0.5 ? rng_.uniformInt(0, 23) * M_PI / 12.0
                                              : rng_.uniformReal(-M_PI, M_PI);
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) * base;
    const Vec4 v(q.w(), q.x(), q.y(), q.z());
    return turned(v, std::abs(rng_.gaussian(0.0, M_PI / 180.0)));
  }
  // q turned by `angle` about a random axis.
  Vec4 turned(const Vec4& q, double angle) {
    Vec3 axis(rng_.gaussian01(), rng_.gaussian01(), rng_.gaussian01());
    if (axis.norm() < 1e-12) axis = Vec3::UnitZ();
    axis.normalize();
    const Eigen::Quaterniond d(Eigen::AngleAxisd(std::min(angle, M_PI), axis));
    const Eigen::Quaterniond r = d * Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    return Vec4(r.w(), r.x(), r.y(), r.z());
  }
  const Se3Guide* guide_;
  double share_;
  Vec3 lo_, hi_;
};

}  // namespace omnitraj
