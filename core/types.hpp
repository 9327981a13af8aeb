// Small fixed-size types shared by every module.
#pragma once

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

}  // namespace omnitraj
