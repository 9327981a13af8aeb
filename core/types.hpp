// Small fixed-size types shared by every module.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omnitraj {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;  // a quaternion stored as [w, x, y, z] (Hamilton, unit)
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
// Plane rows [n_x n_y n_z] and offsets d of {p : n . p <= d}.
using Planes = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

inline Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

inline Vec3 vee(const Mat3& m) { return Vec3(m(2, 1), m(0, 2), m(1, 0)); }

// R (body -> world) of the quaternion [w, x, y, z], normalised first (so a quaternion that
// drifted off the unit sphere, as an integrated one does, still gives a rotation).
inline Mat3 rotation_matrix(const Vec4& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// The attitude the fraction u of the way from a to b along the shorter rotation ([w, x, y, z]).
inline Vec4 quaternion_slerp(const Vec4& a, const Vec4& b, double u) {
  const Eigen::Quaterniond qa(a[0], a[1], a[2], a[3]), qb(b[0], b[1], b[2], b[3]);
  const Eigen::Quaterniond q = qa.normalized().slerp(u, qb.normalized());
  return Vec4(q.w(), q.x(), q.y(), q.z());
}

// The angle of the rotation from a to b, in [0, pi].
inline double rotation_between(const Vec4& a, const Vec4& b) {
  const double d = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(d);
}

}  // namespace omnitraj
