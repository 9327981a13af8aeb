#include "flight/frames.hpp"

#include <cmath>
#include <stdexcept>

namespace omnitraj {

Frame parse_frame(const std::string& name) {
  if (name == "enu") return Frame::kEnuFlu;
  if (name == "ned") return Frame::kNedFrd;
  throw std::invalid_argument("unknown frame '" + name + "' (choose enu or ned)");
}

const char* frame_name(Frame frame) { return frame == Frame::kEnuFlu ? "enu" : "ned"; }

Vec3 enu_ned(const Vec3& w) { return Vec3(w.y(), w.x(), -w.z()); }

Vec3 flu_frd(const Vec3& b) { return Vec3(b.x(), -b.y(), -b.z()); }

namespace {
// Hamilton product of [w, x, y, z] quaternions.
Vec4 multiply(const Vec4& a, const Vec4& b) {
  return Vec4(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
              a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
              a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
              a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}
}  // namespace

Vec4 enu_flu_ned_frd(const Vec4& q) {
  const double h = std::sqrt(0.5);
  const Vec4 world(0.0, h, h, 0.0);   // half turn about (1, 1, 0) / sqrt 2
  const Vec4 body(0.0, 1.0, 0.0, 0.0);  // half turn about x
  // Applied twice: q_w q_w q q_b q_b = (-1) q (-1) = q, so the map is its own inverse on
  // quaternions too, sign included (an exported stream keeps the input's sign continuity).
  return multiply(multiply(world, q), body);
}

Mat3 enu_flu_ned_frd(const Mat3& R) {
  Mat3 Cw;
  Cw << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Mat3 Cb = Vec3(1.0, -1.0, -1.0).asDiagonal();
  return Cw * R * Cb;
}

}  // namespace omnitraj
