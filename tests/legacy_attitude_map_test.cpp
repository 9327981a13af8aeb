// A map written against plugin ABI 4's interface (six passes with positional vectors) still
// builds, with a deprecation warning, by deriving from LegacyAttitudeMap, and behaves through
// today's two passes exactly as the map it computes with.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "attitude/attitude_map.hpp"
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"  // the point of the test
#endif
#include "attitude/legacy_attitude_map.hpp"

namespace omnitraj {
namespace {

// ABI 4's form, as a plugin wrote it: the stereographic map's numbers through the old passes.
class OldStyleMap final : public LegacyAttitudeMap {
 public:
  std::string name() const override { return "old_style"; }
  std::string description() const override { return "written against ABI 4"; }
  void forward(const Vec3& s, const Vec3& ds, const Vec3& dds,
               AttitudeState& out) const override {
    inner_->forward({s, ds, dds}, AttitudeOrder::second, out, nullptr);
  }
  void backward(const Vec3& s, const Vec3& ds, const Vec3& dds, const Mat3& gR,
                const Vec3& g_omega, const Vec3& g_omega_dot, Vec3& g_s, Vec3& g_ds,
                Vec3& g_dds) const override {
    AttitudeAdjoint a;
    a.R = gR, a.omega = g_omega, a.omega_dot = g_omega_dot;
    SigmaJet out{g_s, g_ds, g_dds};
    inner_->backward({s, ds, dds}, AttitudeOrder::second, a, nullptr, out);
    g_s = out.s, g_ds = out.ds, g_dds = out.dds;
  }
  bool has_angular_jerk() const override { return jerk_; }
  void forward_jerk(const Vec3& s, const Vec3& ds, const Vec3& dds, const Vec3& ddds,
                    AttitudeState& out, Vec3& omega_ddot) const override {
    inner_->forward({s, ds, dds, ddds}, AttitudeOrder::third, out, nullptr);
    omega_ddot = out.omega_ddot;
  }
  Vec3 from_quaternion(const Vec4& q, const Vec3& near) const override {
    return inner_->from_quaternion(q, near);
  }
  bool jerk_ = false;

 private:
  std::unique_ptr<AttitudeMap> inner_ = attitude_maps().create("stereographic");
};

Vec3 random_vec(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng));
}

TEST(LegacyAttitudeMap, TodaysPassesGiveTheOldOnesNumbers) {
  const OldStyleMap old_style;
  const AttitudeMap& old = old_style;  // as the core sees it
  const auto ref = attitude_maps().create("stereographic");
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const SigmaJet jet{random_vec(rng), random_vec(rng), random_vec(rng), random_vec(rng)};
    AttitudeState a, b;
    AttitudeCache cache;
    old.forward(jet, AttitudeOrder::second, a, &cache);
    ref->forward(jet, AttitudeOrder::second, b, nullptr);
    EXPECT_EQ(a.R, b.R);
    EXPECT_EQ(a.omega_dot, b.omega_dot);
    AttitudeAdjoint g;
    g.R = Mat3::Random(), g.omega = random_vec(rng), g.omega_dot = random_vec(rng);
    SigmaJet ga, gb;
    old.backward(jet, AttitudeOrder::second, g, &cache, ga);  // the defaults: no cache kept
    ref->backward(jet, AttitudeOrder::second, g, nullptr, gb);
    EXPECT_EQ(ga.s, gb.s);
    EXPECT_EQ(ga.dds, gb.dds);
  }
}

TEST(LegacyAttitudeMap, SaysHowFarItGoesAndRefusesTheThirdOrderItLacks) {
  OldStyleMap old;
  const AttitudeMap& as_today = old;
  EXPECT_FALSE(as_today.has_angular_jerk());
  EXPECT_EQ(as_today.highest_order(), AttitudeOrder::second);
  SigmaJet jet, out;
  AttitudeAdjoint g;
  EXPECT_THROW(as_today.backward(jet, AttitudeOrder::third, g, nullptr, out), std::logic_error);
  old.jerk_ = true;
  EXPECT_EQ(as_today.highest_order(), AttitudeOrder::third);
  AttitudeState a;
  as_today.forward({Vec3(0.1, 0.2, 0.3), Vec3(1, 0, 0)}, AttitudeOrder::third, a, nullptr);
  EXPECT_TRUE(a.omega_ddot.allFinite());
}

}  // namespace
}  // namespace omnitraj
