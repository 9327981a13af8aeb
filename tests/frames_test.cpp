// The frames of the exports (flight/frames.hpp): each change is an involution on vectors and
// on quaternions (sign included), agrees with its rotation matrices, and maps a setpoint's
// quantities consistently (the attitude turns the body-frame thrust into the world-frame one
// in either frame).
#include <random>

#include <gtest/gtest.h>

#include "flight/frames.hpp"
#include "flight/setpoint.hpp"

namespace omnitraj {
namespace {

Vec4 random_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Vec4 q(n(rng), n(rng), n(rng), n(rng));
  return q / q.norm();
}

Mat3 matrix(const Vec4& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
}

TEST(Frames, AreInvolutions) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 v(n(rng), n(rng), n(rng));
    EXPECT_EQ(enu_ned(enu_ned(v)), v);
    EXPECT_EQ(flu_frd(flu_frd(v)), v);
    const Vec4 q = random_quaternion(rng);
    EXPECT_LT((enu_flu_ned_frd(enu_flu_ned_frd(q)) - q).norm(), 1e-15);
  }
}

TEST(Frames, QuaternionAgreesWithTheMatrices) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n;
  for (int i = 0; i < 1000; ++i) {
    const Vec4 q = random_quaternion(rng);
    const Mat3 R = matrix(q);
    EXPECT_LT((matrix(enu_flu_ned_frd(q)) - enu_flu_ned_frd(R)).norm(), 1e-12);
    // A body vector turned into the world is the same vector in either pair of frames.
    const Vec3 b(n(rng), n(rng), n(rng));
    EXPECT_LT((enu_ned(R * b) - enu_flu_ned_frd(R) * flu_frd(b)).norm(), 1e-12);
  }
}

TEST(Frames, KnownAxes) {
  // East (ENU x) is NED y; up is -down.
  EXPECT_EQ(enu_ned(Vec3(1, 0, 0)), Vec3(0, 1, 0));
  EXPECT_EQ(enu_ned(Vec3(0, 0, 1)), Vec3(0, 0, -1));
  EXPECT_EQ(flu_frd(Vec3(0, 1, 0)), Vec3(0, -1, 0));
  // Level and facing east in ENU (identity) is level, yawed +90 degrees in NED.
  const Vec4 q = enu_flu_ned_frd(Vec4(1, 0, 0, 0));
  const Mat3 R = matrix(q);
  EXPECT_LT((R * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);  // nose to east
  EXPECT_LT((R * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 1e-12);  // FRD down is NED down
}

TEST(Frames, ParseNamesTheChoices) {
  EXPECT_EQ(parse_frame("enu"), Frame::kEnuFlu);
  EXPECT_EQ(parse_frame("ned"), Frame::kNedFrd);
  try {
    (void)parse_frame("nwu");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("choose enu or ned"), std::string::npos);
  }
}

TEST(Setpoints, ConvertRoundTripsAndKeepsThrustConsistent) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n;
  for (int i = 0; i < 200; ++i) {
    Setpoint s;
    s.t = 1.5;
    s.position = Vec3(n(rng), n(rng), n(rng));
    s.velocity = Vec3(n(rng), n(rng), n(rng));
    s.acceleration = Vec3(n(rng), n(rng), n(rng));
    s.jerk = Vec3(n(rng), n(rng), n(rng));
    s.attitude = random_quaternion(rng);
    s.angular_velocity = Vec3(n(rng), n(rng), n(rng));
    s.angular_acceleration = Vec3(n(rng), n(rng), n(rng));
    s.thrust_body = Vec3(n(rng), n(rng), n(rng));
    s.torque_body = Vec3(n(rng), n(rng), n(rng));
    s.rotor_thrust = {1.0, 2.0};
    const Setpoint ned = convert(s, Frame::kEnuFlu, Frame::kNedFrd);
    const Setpoint back = convert(ned, Frame::kNedFrd, Frame::kEnuFlu);
    EXPECT_LT((back.position - s.position).norm(), 1e-15);
    EXPECT_LT((back.attitude - s.attitude).norm(), 1e-15);
    EXPECT_LT((back.angular_velocity - s.angular_velocity).norm(), 1e-15);
    EXPECT_EQ(back.rotor_thrust, s.rotor_thrust);
    // The world-frame thrust R f_b is the same force in both frames.
    EXPECT_LT((enu_ned(matrix(s.attitude) * s.thrust_body) -
               matrix(ned.attitude) * ned.thrust_body).norm(), 1e-12);
    // World angular velocity likewise.
    EXPECT_LT((enu_ned(matrix(s.attitude) * s.angular_velocity) -
               matrix(ned.attitude) * ned.angular_velocity).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace omnitraj
