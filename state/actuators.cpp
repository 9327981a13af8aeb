#include "state/actuators.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace omnitraj {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kUnitTolerance = 1e-6;

std::string rotor_path(std::size_t i, const char* field) {
  return "rotors[" + std::to_string(i) + "]." + field;
}

[[noreturn]] void refuse(const std::string& path, const std::string& problem) {
  throw std::invalid_argument(path + ": " + problem);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check_unit(const std::string& path, const Vec3& v) {
  if (!v.allFinite()) refuse(path, "not finite");
  if (std::abs(v.norm() - 1.0) > kUnitTolerance)
    refuse(path, "not a unit vector (norm " + num(v.norm()) + ", tolerance 1e-6)");
}

void check_finite(const std::string& path, double v) {
  if (!std::isfinite(v)) refuse(path, "not finite");
}

void validate(const Actuators& a) {
  if (a.rotors.empty()) refuse("rotors", "no rotors");
  check_finite("tilt_rate_limit", a.tilt_rate_limit);
  if (a.tilt_rate_limit < 0) refuse("tilt_rate_limit", "negative (" + num(a.tilt_rate_limit) + ")");
  check_finite("motor_time_constant", a.motor_time_constant);
  if (a.motor_time_constant < 0)
    refuse("motor_time_constant", "negative (" + num(a.motor_time_constant) + ")");
  for (std::size_t i = 0; i < a.rotors.size(); ++i) {
    const Rotor& r = a.rotors[i];
    if (!r.position.allFinite()) refuse(rotor_path(i, "position"), "not finite");
    if (r.position.norm() < 1e-3)
      refuse(rotor_path(i, "position"), "at the centre of mass (|position| < 1 mm)");
    check_unit(rotor_path(i, "direction"), r.direction);
    check_finite(rotor_path(i, "f_min"), r.f_min);
    check_finite(rotor_path(i, "f_max"), r.f_max);
    if (r.f_min < 0) refuse(rotor_path(i, "f_min"), "negative (" + num(r.f_min) + " N)");
    if (r.f_max <= r.f_min)
      refuse(rotor_path(i, "f_max"),
             "not above f_min (" + num(r.f_max) + " <= " + num(r.f_min) + " N)");
    check_finite(rotor_path(i, "thrust_coefficient"), r.thrust_coefficient);
    if (r.thrust_coefficient <= 0) refuse(rotor_path(i, "thrust_coefficient"), "not positive");
    check_finite(rotor_path(i, "drag_ratio"), r.drag_ratio);
    if (r.drag_ratio < 0) refuse(rotor_path(i, "drag_ratio"), "negative (" + num(r.drag_ratio) + ")");
    if (r.spin != 1 && r.spin != -1)
      refuse(rotor_path(i, "spin"), "must be +1 or -1, not " + std::to_string(r.spin));
    if (r.tilting != a.rotors[0].tilting)
      refuse(rotor_path(i, "tilting"),
             "every rotor must tilt or none (rotor 0 " +
                 std::string(a.rotors[0].tilting ? "tilts" : "does not") +
                 "); a mix is not supported");
    if (!r.tilting) continue;  // the tilt fields are unused
    check_unit(rotor_path(i, "tilt_axis"), r.tilt_axis);
    if (std::abs(r.tilt_axis.dot(r.direction)) > kUnitTolerance)
      refuse(rotor_path(i, "tilt_axis"),
             "not perpendicular to direction (dot " + num(r.tilt_axis.dot(r.direction)) + ")");
    check_finite(rotor_path(i, "tilt_min"), r.tilt_min);
    check_finite(rotor_path(i, "tilt_max"), r.tilt_max);
    if (r.tilt_min < -kPi || r.tilt_min > kPi)
      refuse(rotor_path(i, "tilt_min"), "outside [-pi, pi] (" + num(r.tilt_min) + ")");
    if (r.tilt_max < -kPi || r.tilt_max > kPi)
      refuse(rotor_path(i, "tilt_max"), "outside [-pi, pi] (" + num(r.tilt_max) + ")");
    if (r.tilt_min > r.tilt_max)
      refuse(rotor_path(i, "tilt_min"),
             "above tilt_max (" + num(r.tilt_min) + " > " + num(r.tilt_max) + ")");
  }
}

// The wrench column of a unit force along d from rotor r: [d; p x d - spin c d].
Eigen::Matrix<double, 6, 1> column(const Rotor& r, const Vec3& d) {
  Eigen::Matrix<double, 6, 1> c;
  c << d, r.position.cross(d) - r.spin * r.drag_ratio * d;
  return c;
}

Actuators hexarotor(bool tilting) {
  Actuators a;
  for (int i = 0; i < 6; ++i) {
    const double psi = i * kPi / 3;
    const Vec3 e(std::cos(psi), std::sin(psi), 0.0);  // the arm's outward axis
    Rotor r;
    r.position = 0.3 * e;
    r.f_min = 0.0;
    r.f_max = 15.0;
    r.spin = i % 2 == 0 ? 1 : -1;
    if (tilting) {
      r.direction = Vec3::UnitZ();
      r.tilting = true;
      r.tilt_axis = e;
      r.tilt_min = -kPi;
      r.tilt_max = kPi;
    } else {
      const double beta = r.spin * kPi / 6;  // +-30 deg about the arm, the sign of the spin
      r.direction = std::cos(beta) * Vec3::UnitZ() + std::sin(beta) * e.cross(Vec3::UnitZ());
    }
    a.rotors.push_back(r);
  }
  a.tilt_rate_limit = tilting ? 4.0 : 0.0;
  a.motor_time_constant = 0.03;
  a.preset = tilting ? "tilt_rotor_hexarotor" : "fixed_tilt_hexarotor";
  return a;
}

}  // namespace

Actuators fixed_tilt_hexarotor() { return hexarotor(false); }
Actuators tilt_rotor_hexarotor() { return hexarotor(true); }

std::vector<std::string> actuator_preset_names() {
  return {"fixed_tilt_hexarotor", "tilt_rotor_hexarotor"};
}

Actuators actuator_preset(const std::string& name) {
  if (name == "fixed_tilt_hexarotor") return fixed_tilt_hexarotor();
  if (name == "tilt_rotor_hexarotor") return tilt_rotor_hexarotor();
  std::string known;
  for (const auto& n : actuator_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown actuator preset '" + name + "' (known: " + known + ")");
}

Allocation::Allocation(const Actuators& a) {
  validate(a);
  n_ = static_cast<int>(a.rotors.size());
  tilting_ = a.rotors[0].tilting;
  map_.resize(6, tilting_ ? 2 * n_ : n_);
  for (int i = 0; i < n_; ++i) {
    const Rotor& r = a.rotors[i];
    if (tilting_) {
      map_.col(2 * i) = column(r, r.direction);
      map_.col(2 * i + 1) = column(r, r.tilt_axis.cross(r.direction));
    } else {
      map_.col(i) = column(r, r.direction);
    }
  }
  // P = V S^-1 U^T; with rank 6 (checked) this is the minimum-norm right inverse.
  Eigen::JacobiSVD<MatX> svd(map_, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VecX& s = svd.singularValues();
  int rank = 0;
  for (int k = 0; k < s.size(); ++k) rank += s[k] > kRankTolerance * s[0];
  if (rank < 6)
    refuse("rotors", "the rotors cannot produce every wrench: rank " + std::to_string(rank) +
                         " of 6 (singular values <= " + num(kRankTolerance) +
                         " times the largest count as zero; smallest " +
                         num(s[s.size() - 1]) + ", largest " + num(s[0]) + ")");
  pinv_ = svd.matrixV() * s.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
}

VecX Allocation::solve(const Vec3& f, const Vec3& tau) const {
  return pinv_.leftCols<3>() * f + pinv_.rightCols<3>() * tau;
}

void Allocation::add_back(const VecX& g, Vec3& df, Vec3& dtau) const {
  df.noalias() += pinv_.leftCols<3>().transpose() * g;
  dtau.noalias() += pinv_.rightCols<3>().transpose() * g;
}

void Allocation::check_size(const char* what, std::size_t size, std::size_t expected) const {
  if (size != expected)
    throw std::invalid_argument(std::string("Allocation: ") + what + " has " +
                                std::to_string(size) + " entries, not " +
                                std::to_string(expected) + " (" + std::to_string(n_) + " " +
                                (tilting_ ? "tilting" : "fixed") + " rotors)");
}

RotorCommands Allocation::allocate(const Vec3& force_b, const Vec3& torque_b) const {
  const VecX x = solve(force_b, torque_b);
  RotorCommands c;
  if (!tilting_) {
    c.thrust.assign(x.data(), x.data() + n_);
    return c;
  }
  c.thrust.resize(n_);
  c.tilt.resize(n_);
  for (int i = 0; i < n_; ++i) {
    c.thrust[i] = std::hypot(x[2 * i], x[2 * i + 1]);
    c.tilt[i] = std::atan2(x[2 * i + 1], x[2 * i]);
  }
  return c;
}

void Allocation::wrench(const RotorCommands& c, Vec3& force_b, Vec3& torque_b) const {
  check_size("thrust", c.thrust.size(), n_);
  VecX x(map_.cols());
  if (tilting_) {
    check_size("tilt", c.tilt.size(), n_);
    for (int i = 0; i < n_; ++i) {
      x[2 * i] = c.thrust[i] * std::cos(c.tilt[i]);
      x[2 * i + 1] = c.thrust[i] * std::sin(c.tilt[i]);
    }
  } else {
    check_size("tilt", c.tilt.size(), 0);
    x = Eigen::Map<const VecX>(c.thrust.data(), n_);
  }
  const Eigen::Matrix<double, 6, 1> w = map_ * x;
  force_b = w.head<3>();
  torque_b = w.tail<3>();
}

// T = |(u, v)|: dT/du = u / T, dT/dv = v / T.
void Allocation::thrust_vjp(const Vec3& f, const Vec3& tau, const std::vector<double>& dthrust,
                            Vec3& df, Vec3& dtau) const {
  check_size("dthrust", dthrust.size(), n_);
  if (!tilting_) return add_back(Eigen::Map<const VecX>(dthrust.data(), n_), df, dtau);
  const VecX x = solve(f, tau);
  VecX g = VecX::Zero(2 * n_);
  for (int i = 0; i < n_; ++i) {
    const double T = std::hypot(x[2 * i], x[2 * i + 1]);
    if (T <= kZeroThrust) continue;
    g[2 * i] = dthrust[i] * x[2 * i] / T;
    g[2 * i + 1] = dthrust[i] * x[2 * i + 1] / T;
  }
  add_back(g, df, dtau);
}

// alpha = atan2(v, u): dalpha/du = -v / T^2, dalpha/dv = u / T^2.
void Allocation::tilt_vjp(const Vec3& f, const Vec3& tau, const std::vector<double>& dtilt,
                          Vec3& df, Vec3& dtau) const {
  if (!tilting_) {
    check_size("dtilt", dtilt.size(), 0);
    return;
  }
  check_size("dtilt", dtilt.size(), n_);
  const VecX x = solve(f, tau);
  VecX g = VecX::Zero(2 * n_);
  for (int i = 0; i < n_; ++i) {
    const double u = x[2 * i], v = x[2 * i + 1], T = std::hypot(u, v);
    if (T <= kZeroThrust) continue;
    g[2 * i] = -dtilt[i] * v / (T * T);
    g[2 * i + 1] = dtilt[i] * u / (T * T);
  }
  add_back(g, df, dtau);
}

std::vector<double> Allocation::tilt_rates(const Vec3& f, const Vec3& tau, const Vec3& df_dt,
                                           const Vec3& dtau_dt) const {
  if (!tilting_) return {};
  const VecX x = solve(f, tau), xd = solve(df_dt, dtau_dt);
  std::vector<double> rate(n_, 0.0);
  for (int i = 0; i < n_; ++i) {
    const double u = x[2 * i], v = x[2 * i + 1], D = u * u + v * v;
    if (std::sqrt(D) <= kZeroThrust) continue;
    rate[i] = (u * xd[2 * i + 1] - v * xd[2 * i]) / D;
  }
  return rate;
}

// rate = N / D with N = u v' - v u', D = u^2 + v^2:
//   d/du = v'/D - 2 u N/D^2, d/dv = -u'/D - 2 v N/D^2, d/du' = -v/D, d/dv' = u/D.
void Allocation::tilt_rate_vjp(const Vec3& f, const Vec3& tau, const Vec3& df_dt,
                               const Vec3& dtau_dt, const std::vector<double>& drate, Vec3& df,
                               Vec3& dtau, Vec3& ddf_dt, Vec3& ddtau_dt) const {
  if (!tilting_) {
    check_size("drate", drate.size(), 0);
    return;
  }
  check_size("drate", drate.size(), n_);
  const VecX x = solve(f, tau), xd = solve(df_dt, dtau_dt);
  VecX g = VecX::Zero(2 * n_), gd = VecX::Zero(2 * n_);
  for (int i = 0; i < n_; ++i) {
    const double u = x[2 * i], v = x[2 * i + 1], ud = xd[2 * i], vd = xd[2 * i + 1];
    const double D = u * u + v * v;
    if (std::sqrt(D) <= kZeroThrust) continue;
    const double r = drate[i] / D, N = u * vd - v * ud;
    g[2 * i] = r * (vd - 2 * u * N / D);
    g[2 * i + 1] = r * (-ud - 2 * v * N / D);
    gd[2 * i] = -r * v;
    gd[2 * i + 1] = r * u;
  }
  add_back(g, df, dtau);
  add_back(gd, ddf_dt, ddtau_dt);
}

}  // namespace omnitraj
