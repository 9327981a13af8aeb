// A test's attitude map that hands both passes and from_quaternion to a built-in map and says
// nothing else: no bound on |omega|, no third order (AttitudeMap's defaults), its own name.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "attitude/attitude_map.hpp"

namespace omnitraj {

class ForwardingMap final : public AttitudeMap {
 public:
  ForwardingMap(std::string name, const std::string& inner)
      : name_(std::move(name)), inner_(attitude_maps().create(inner)) {}
  std::string name() const override { return name_; }
  std::string description() const override { return "test: " + inner_->name() + "'s passes"; }
  void forward(const SigmaJet& jet, AttitudeOrder order, AttitudeState& out,
               AttitudeCache* cache) const override {
    inner_->forward(jet, order, out, cache);
  }
  void backward(const SigmaJet& jet, AttitudeOrder order, const AttitudeAdjoint& adjoint,
                const AttitudeCache* cache, SigmaJet& out) const override {
    inner_->backward(jet, order, adjoint, cache, out);
  }
  Vec3 from_quaternion(const Vec4& q, const Vec3& near) const override {
    return inner_->from_quaternion(q, near);
  }

 private:
  std::string name_;
  std::unique_ptr<AttitudeMap> inner_;
};

}  // namespace omnitraj
