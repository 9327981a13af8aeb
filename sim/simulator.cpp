#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include <fmt/format.h>

#include "attitude/quaternion_jet.hpp"
#include "state/actuators.hpp"

namespace omnitraj {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Beyond these the flight has run away: stop rather than integrate garbage.
constexpr double kRunawayPosition = 1e3;  // m of tracking error
constexpr double kRunawayRate = 1e3;      // rad/s of body rate

using jet::qmul;  // attitude/quaternion_jet.hpp

// exp of a rotation vector as a unit quaternion.
Vec4 quaternion_exp(const Vec3& r) {
  const double angle = r.norm();
  if (angle < 1e-12) return Vec4(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z()).normalized();
  const Vec3 axis = r / angle;
  const double s = std::sin(0.5 * angle);
  return Vec4(std::cos(0.5 * angle), s * axis.x(), s * axis.y(), s * axis.z());
}

// Angle of the rotation between two attitudes (q and -q are the same one). For unit a, d
// with a . d = cos(angle / 2): |a - d| = 2 sin(angle / 4), |a + d| = 2 cos(angle / 4); this
// form keeps full precision near 0, where acos does not.
double attitude_angle(const Vec4& a, const Vec4& b) {
  const Vec4 d = a.dot(b) < 0.0 ? Vec4(-b) : b;
  return 4.0 * std::atan2((a - d).norm(), (a + d).norm());
}

struct BodyState {
  Vec3 p, v;
  Vec4 q;  // body -> world
  Vec3 w;  // body frame
  VecX motors;  // the rotors' force components (empty without motors)
};

struct BodyRate {
  Vec3 dp, dv;
  Vec4 dq;
  Vec3 dw;
  VecX dmotors;
};

BodyState advance(const BodyState& x, const BodyRate& k, double h) {
  return {x.p + h * k.dp, x.v + h * k.dv, x.q + h * k.dq, x.w + h * k.dw,
          x.motors.size() ? VecX(x.motors + h * k.dmotors) : VecX()};
}

// The rotors of the simulation: what a commanded wrench asks of each, clamped to its ranges.
class Rotors {
 public:
  explicit Rotors(const Actuators& a) : a_(a), alloc_(a) {}
  int size() const { return static_cast<int>(alloc_.matrix().cols()); }
  double time_constant() const { return a_.motor_time_constant; }

  // x_sat for the wrench (f, tau); `saturated` when some rotor's command was clamped;
  // the commanded thrusts' extremes before clamping.
  VecX command(const Vec3& f, const Vec3& tau, bool& saturated, double& lo, double& hi) const {
    Eigen::Matrix<double, 6, 1> w;
    w << f, tau;
    VecX x = alloc_.pinv() * w;
    saturated = false;
    lo = kInf, hi = -kInf;
    for (int i = 0; i < alloc_.rotors(); ++i) {
      const Rotor& r = a_.rotors[i];
      if (!alloc_.tilting()) {
        lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
        const double c = std::clamp(x[i], r.f_min, r.f_max);
        saturated = saturated || c != x[i];
        x[i] = c;
        continue;
      }
      const double T = std::hypot(x[2 * i], x[2 * i + 1]);
      const double alpha = std::atan2(x[2 * i + 1], x[2 * i]);
      lo = std::min(lo, T), hi = std::max(hi, T);
      const double Tc = std::clamp(T, r.f_min, r.f_max);
      const double ac = std::clamp(alpha, r.tilt_min, r.tilt_max);
      saturated = saturated || Tc != T || ac != alpha;
      x[2 * i] = Tc * std::cos(ac);
      x[2 * i + 1] = Tc * std::sin(ac);
    }
    return x;
  }
  // The wrench the rotors give in state x.
  void wrench(const VecX& x, Vec3& f, Vec3& tau) const {
    const Eigen::Matrix<double, 6, 1> w = alloc_.matrix() * x;
    f = w.head<3>();
    tau = w.tail<3>();
  }
  std::vector<double> thrusts(const VecX& x) const {
    std::vector<double> t(static_cast<std::size_t>(alloc_.rotors()));
    for (int i = 0; i < alloc_.rotors(); ++i)
      t[i] = alloc_.tilting() ? std::hypot(x[2 * i], x[2 * i + 1]) : x[i];
    return t;
  }

 private:
  const Actuators& a_;
  Allocation alloc_;
};

// Standard normal draws from the standardised mt19937_64 by Box-Muller, so that one seed gives
// the same flight with every standard library (std::normal_distribution is not specified).
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = uniform_open(), u2 = uniform_open();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  double uniform_open() {  // in (0, 1]
    return (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
  }
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

class Flight {
 public:
  Flight(const Trajectory& trajectory, const ProblemSpec& problem, const SimulationOptions& o)
      : traj_(trajectory), o_(o), m_(problem.vehicle.mass), J_(problem.vehicle.inertia),
        J_inv_(problem.vehicle.inertia.inverse()), g_(0.0, 0.0, -problem.gravity),
        shape_(problem.vehicle.shape.empty() ? std::vector<Vec3>{Vec3::Zero()}
                                             : problem.vehicle.shape) {
    if (o.motors && problem.vehicle.has_actuators()) rotors_.emplace(problem.vehicle.actuators);
    for (const PolytopeSpec& P : problem.corridor) {
      Planes A = P.A;
      VecX b = P.b;
      for (Eigen::Index r = 0; r < A.rows(); ++r) {
        const double n = A.row(r).norm();
        if (n > 0.0) A.row(r) /= n, b[r] /= n;
      }
      planes_.push_back(std::move(A));
      offsets_.push_back(std::move(b));
    }
    kp_ = o.position_frequency * o.position_frequency;
    kd_ = 2.0 * o.position_damping * o.position_frequency;
    kr_ = o.attitude_frequency * o.attitude_frequency;
    kw_ = 2.0 * o.attitude_damping * o.attitude_frequency;
  }

  // The body force and torque the controller commands at time t in state x.
  void control(const BodyState& x, const FlatState& ref, Vec3& f, Vec3& tau) const {
    f = ref.force;
    tau = ref.torque;
    if (!o_.feedback) return;
    const Mat3 R = rotation_matrix(x.q);
    const Vec3 ep = ref.position - x.p, ev = ref.velocity - x.v;
    f += m_ * R.transpose() * (kp_ * ep + kd_ * ev);
    const Mat3 Rd = ref.R;
    const Vec3 eR = 0.5 * vee(Rd.transpose() * R - R.transpose() * Rd);
    const Vec3 ew = x.w - R.transpose() * ref.angular_velocity;
    tau -= J_ * (kr_ * eR + kw_ * ew);
  }

  const Rotors* rotors() const { return rotors_ ? &*rotors_ : nullptr; }

  // What the motors are driven towards in state x at time t (rotors only).
  VecX motor_command(double t, const BodyState& x, bool& saturated, double& lo, double& hi) const {
    Vec3 f, tau;
    control(x, traj_.state(t), f, tau);
    return rotors_->command(f, tau, saturated, lo, hi);
  }

  BodyRate rate(double t, const BodyState& x) const {
    const FlatState ref = traj_.state(t);
    Vec3 f, tau;
    control(x, ref, f, tau);
    BodyRate k;
    if (rotors_) {
      // The body feels the motors; they follow the saturated command with their lag (or at
      // once when the time constant is 0).
      bool saturated = false;
      double lo = 0, hi = 0;
      const VecX target = rotors_->command(f, tau, saturated, lo, hi);
      const double tm = rotors_->time_constant();
      k.dmotors = tm > 0.0 ? VecX((target - x.motors) / tm) : VecX(VecX::Zero(target.size()));
      rotors_->wrench(tm > 0.0 ? x.motors : target, f, tau);
    }
    const Mat3 R = rotation_matrix(x.q);
    k.dp = x.v;
    k.dv = (R * f + o_.wind_force) / m_ + g_;
    k.dq = 0.5 * qmul(x.q, Vec4(0.0, x.w.x(), x.w.y(), x.w.z()));
    k.dw = J_inv_ * (tau + noise_ - x.w.cross(J_ * x.w));
    return k;
  }

  BodyState step(double t, const BodyState& x, double h) const {
    const BodyRate k1 = rate(t, x);
    const BodyRate k2 = rate(t + 0.5 * h, advance(x, k1, 0.5 * h));
    const BodyRate k3 = rate(t + 0.5 * h, advance(x, k2, 0.5 * h));
    const BodyRate k4 = rate(t + h, advance(x, k3, h));
    BodyState y;
    y.p = x.p + (h / 6.0) * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
    y.v = x.v + (h / 6.0) * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
    y.q = x.q + (h / 6.0) * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
    y.w = x.w + (h / 6.0) * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw);
    y.q.normalize();  // RK4 leaves |q| = 1 + O(h^5); keep it a rotation
    if (x.motors.size())
      y.motors = x.motors + (h / 6.0) * (k1.dmotors + 2.0 * k2.dmotors + 2.0 * k3.dmotors + k4.dmotors);
    return y;
  }

  double penetration(const BodyState& x) const {
    return corridor_penetration(planes_, offsets_, shape_, x.p, rotation_matrix(x.q));
  }

  void set_noise(const Vec3& n) { noise_ = n; }

 private:
  const Trajectory& traj_;
  const SimulationOptions& o_;
  const double m_;
  const Mat3 J_, J_inv_;
  const Vec3 g_;
  const std::vector<Vec3> shape_;
  std::vector<Planes> planes_;
  std::vector<VecX> offsets_;
  double kp_ = 0, kd_ = 0, kr_ = 0, kw_ = 0;
  Vec3 noise_ = Vec3::Zero();
  std::optional<Rotors> rotors_;
};

bool finite_state(const BodyState& x) {
  return x.p.allFinite() && x.v.allFinite() && x.q.allFinite() && x.w.allFinite() &&
         x.motors.allFinite();
}

}  // namespace

std::string SimulationOptions::validate() const {
  auto bad = [](const char* name, double v, const char* rule) {
    return fmt::format("{} must be {} (got {})", name, rule, v);
  };
  if (!(std::isfinite(dt) && dt > 0.0 && dt <= 0.1)) return bad("dt", dt, "in (0, 0.1] s");
  if (!(std::isfinite(output_dt) && output_dt > 0.0 && output_dt <= 10.0))
    return bad("output_dt", output_dt, "in (0, 10] s");
  if (!(std::isfinite(hold) && hold >= 0.0 && hold <= 1e4)) return bad("hold", hold, "in [0, 1e4] s");
  const std::pair<const char*, double> gains[] = {{"position_frequency", position_frequency},
                                                  {"position_damping", position_damping},
                                                  {"attitude_frequency", attitude_frequency},
                                                  {"attitude_damping", attitude_damping}};
  for (const auto& [name, v] : gains)
    if (!(std::isfinite(v) && v >= 0.0 && v <= 1e3)) return bad(name, v, "in [0, 1e3]");
  if (!wind_force.allFinite()) return "wind_force must be finite";
  if (!(std::isfinite(torque_noise) && torque_noise >= 0.0))
    return bad("torque_noise", torque_noise, "finite and >= 0 N m");
  if (!(std::isfinite(torque_noise_interval) && torque_noise_interval > 0.0))
    return bad("torque_noise_interval", torque_noise_interval, "finite and > 0 s");
  if (!initial_position_offset.allFinite()) return "initial_position_offset must be finite";
  if (!initial_attitude_offset.allFinite()) return "initial_attitude_offset must be finite";
  if (!initial_velocity_offset.allFinite()) return "initial_velocity_offset must be finite";
  if (!initial_angular_velocity_offset.allFinite())
    return "initial_angular_velocity_offset must be finite";
  if (!std::isfinite(until)) return "until must be finite";
  if (!(std::isfinite(from) && from >= 0.0)) return "from must be >= 0";
  return "";
}

double corridor_penetration(const std::vector<Planes>& planes, const std::vector<VecX>& offsets,
                            const std::vector<Vec3>& shape, const Vec3& p, const Mat3& R) {
  double best = kInf;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    double worst = -kInf;
    for (const Vec3& vertex : shape) {
      const Vec3 x = p + R * vertex;
      for (Eigen::Index r = 0; r < planes[i].rows(); ++r)
        worst = std::max(worst, planes[i].row(r).dot(x) - offsets[i][r]);
    }
    best = std::min(best, worst);
  }
  return std::isnan(best) ? kInf : best;
}

SimulationReport simulate(const Trajectory& trajectory, const ProblemSpec& problem,
                          const SimulationOptions& o) {
  SimulationReport rep;
  rep.corridor_tolerance = problem.settings.check_corridor_tolerance;
  Flight flight(trajectory, problem, o);
  const double T = trajectory.duration();
  const double begin = std::clamp(o.from, 0.0, T);
  const double total = std::max(begin, o.until >= 0.0 ? std::min(o.until, T + o.hold) : T + o.hold);
  rep.duration = total - begin;

  // Start on the plan, displaced by the initial offsets.
  const FlatState r0 = trajectory.state(begin);
  BodyState x;
  x.p = r0.position + o.initial_position_offset;
  x.v = r0.velocity + o.initial_velocity_offset;
  x.q = qmul(r0.attitude, quaternion_exp(o.initial_attitude_offset)).normalized();
  x.w = rotation_matrix(x.q).transpose() * r0.angular_velocity + o.initial_angular_velocity_offset;
  const Rotors* rotors = flight.rotors();
  // The motors start where the first command puts them.
  const auto note_command = [&](double t, const BodyState& s, double h) {
    bool saturated = false;
    double lo = 0, hi = 0;
    VecX c = flight.motor_command(t, s, saturated, lo, hi);
    if (saturated) rep.saturated_time += h;
    rep.max_commanded_thrust = std::max(rep.max_commanded_thrust, hi);
    rep.min_commanded_thrust = std::min(rep.min_commanded_thrust, lo);
    return c;
  };
  if (rotors) {
    rep.motors = true;
    rep.motor_time_constant = rotors->time_constant();
    rep.max_commanded_thrust = -kInf;
    rep.min_commanded_thrust = kInf;
    x.motors = note_command(begin, x, 0.0);
  }

  Gaussian gauss(o.seed);
  long noise_interval = -1;
  Vec4 previous_q = x.q, previous_ref_q = r0.attitude;
  double sum_p2 = 0.0, sum_a2 = 0.0;
  int seen = 0;

  auto record = [&](double t, const BodyState& s, bool as_sample) {
    const FlatState ref = trajectory.state(t);
    const double ep = (ref.position - s.p).norm();
    const double ea = attitude_angle(ref.attitude, s.q);
    const double pen = flight.penetration(s);
    if (seen == 0 || ep > rep.position_error.value) rep.position_error = {ep, t};
    if (seen == 0 || ea > rep.attitude_error.value) rep.attitude_error = {ea, t};
    if (seen == 0 || pen > rep.penetration.value) rep.penetration = {pen, t};
    sum_p2 += ep * ep;
    sum_a2 += ea * ea;
    ++seen;
    rep.final_position_error = ep;
    rep.final_attitude_error = ea;
    if (!as_sample) return;
    SimulationSample out;
    out.t = t;
    out.position = s.p;
    out.velocity = s.v;
    out.angular_velocity = s.w;
    out.attitude = s.q.dot(previous_q) < 0.0 ? Vec4(-s.q) : s.q;
    previous_q = out.attitude;
    out.reference_position = ref.position;
    out.reference_velocity = ref.velocity;
    out.reference_attitude = ref.attitude.dot(previous_ref_q) < 0.0 ? Vec4(-ref.attitude)
                                                                     : ref.attitude;
    previous_ref_q = out.reference_attitude;
    out.position_error = ep;
    out.attitude_error = ea;
    flight.control(s, ref, out.force, out.torque);
    if (rotors) out.rotor_thrust = rotors->thrusts(s.motors);
    out.penetration = pen;
    rep.samples.push_back(out);
  };

  // Output instants k * output_dt and the end; each interval between two is split into
  // equal steps no longer than dt, so the samples fall on the integration grid.
  const long outputs =
      std::max(1L, static_cast<long>(std::ceil((total - begin) / o.output_dt - 1e-9)));
  rep.samples.reserve(static_cast<std::size_t>(outputs) + 1);
  record(begin, x, true);
  double t = begin;
  for (long k = 1; k <= outputs && rep.completed; ++k) {
    const double t_next = k == outputs ? total : begin + k * o.output_dt;
    const long steps = std::max(1L, static_cast<long>(std::ceil((t_next - t) / o.dt - 1e-9)));
    const double h = (t_next - t) / static_cast<double>(steps);
    for (long i = 0; i < steps; ++i) {
      if (o.torque_noise > 0.0) {
        // A new noise value whenever the step starts in a new hold interval.
        const long interval = static_cast<long>(std::floor(t / o.torque_noise_interval + 1e-9));
        while (noise_interval < interval) {
          const Vec3 n(gauss(), gauss(), gauss());
          flight.set_noise(o.torque_noise * n);
          ++noise_interval;
        }
      }
      if (rotors) (void)note_command(t, x, h);  // saturation is counted per step
      x = flight.step(t, x, h);
      if (rotors && !(rotors->time_constant() > 0.0)) {
        bool saturated = false;
        double lo = 0, hi = 0;
        x.motors = flight.motor_command(t + h, x, saturated, lo, hi);  // no lag: the command
      }
      t = i + 1 == steps ? t_next : t + h;
      ++rep.steps;
      const bool last = i + 1 == steps;
      if (!finite_state(x)) {
        rep.completed = false;
        rep.message = fmt::format("the simulated state became non-finite at t = {:.3f} s", t);
        break;
      }
      record(t, x, last);
      if (rep.final_position_error > kRunawayPosition || x.w.norm() > kRunawayRate) {
        rep.completed = false;
        rep.message = fmt::format(
            "the flight ran away at t = {:.3f} s (position error {:.3g} m, body rate {:.3g} "
            "rad/s)",
            t, rep.final_position_error, x.w.norm());
        break;
      }
    }
  }
  rep.rms_position_error = std::sqrt(sum_p2 / std::max(1, seen));
  rep.rms_attitude_error = std::sqrt(sum_a2 / std::max(1, seen));
  rep.inside_corridor = rep.completed && rep.penetration.value <= rep.corridor_tolerance;
  return rep;
}

}  // namespace omnitraj
