#include "io/trajectory_writer.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/json_vector.hpp"
#include "problem/rotor_outputs.hpp"

namespace omnitraj {
namespace {

nlohmann::json vec(const Eigen::Ref<const VecX>& v) { return json_array(v); }

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

// The feasibility loop's rounds, by term name (names are unique; types need not be).
nlohmann::json feasibility_to_json(const FeasibilityReport& f, const ProblemModel& model) {
  // Only when the loop re-solved or its budget or a stop ended it: a file verified by the
  // first solve stays as it was.
  if (f.rounds.size() <= 1 && !f.exhausted && !f.stopped) return nullptr;
  nlohmann::json rounds = nlohmann::json::array();
  for (const FeasibilityRound& r : f.rounds) {
    nlohmann::json viol = nlohmann::json::object();
    for (std::size_t k = 0; k < model.terms.size() && k < r.violation.size(); ++k)
      if (model.terms[k].enabled) viol[model.terms[k].name] = number_or_null(r.violation[k]);
    rounds.push_back({{"max_violation", viol},
                      {"body_outside_m", number_or_null(r.body_outside)},
                      {"iterations", r.iterations},
                      {"raised", r.raised},
                      {"refined", r.refined},
                      {"verified", r.verified},
                      {"certified", r.certified},
                      {"time_ms", r.time_ms}});
  }
  nlohmann::json mult = nlohmann::json::object();
  for (std::size_t k = 0; k < model.terms.size() && k < f.max_multiplier.size(); ++k)
    mult[model.terms[k].name] = f.max_multiplier[k];
  nlohmann::json out = {
      {"rounds", f.rounds.size()},
      {"returned_round", f.returned_round + 1},
      {"per_round", rounds},
      {"max_multiplier", mult},
      {"budget_exhausted", f.exhausted},
      {"budget", f.budget.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.budget)},
      {"stopped", f.stopped},
      {"refuted", f.refuted}};
  // The pieces whose samples the loop raised, and to what (only when it raised any).
  if (f.refined()) {
    nlohmann::json refined = nlohmann::json::array();
    for (std::size_t i = 0; i < f.piece_samples.size(); ++i)
      if (f.piece_samples[i] != model.spec.settings.samples_per_piece)
        refined.push_back({{"piece", i}, {"samples", f.piece_samples[i]}});
    out["refined_pieces"] = std::move(refined);
  }
  return out;
}



nlohmann::json certificate_to_json(const Certificate& c, const ProblemModel& model) {
  nlohmann::json claims = nlohmann::json::object();
  for (const ClaimCertificate& k : c.claims)
    claims[k.name] = {{"certified", k.certified},
                      {"min_clearance_m", k.certified ? number_or_null(k.min_clearance)
                                                      : nlohmann::json(nullptr)}};
  nlohmann::json terms = nlohmann::json::object();
  for (std::size_t k = 0; k < c.terms.size() && k < model.terms.size(); ++k) {
    const TermCertificate& t = c.terms[k];
    if (!t.enabled) continue;
    terms[t.name] = !t.bounded ? "sampled only" : t.certified ? "certified" : "not certified";
  }
  return {{"certified", c.certified},
          {"claims", claims},
          {"terms", terms},
          {"reason", c.reason},
          {"refuted_at", c.refuted_at >= 0.0 ? nlohmann::json(c.refuted_at) : nlohmann::json(nullptr)},
          {"intervals", c.intervals},
          {"halvings", c.halvings}};
}

void check_sample_dt(double dt, const std::string& field) {
  if (!(std::isfinite(dt) && dt >= 1e-4 && dt <= 10.0))
    throw InputError("", field, fmt::format("must be in [1e-4, 10] s (got {})", dt));
}

nlohmann::json trajectory_to_json(const PlanResult& r, const ProblemModel& model,
                                  double sample_dt) {
  const Trajectory& traj = r.trajectory;
  nlohmann::json j;
  j["format"] = kTrajectoryFormat;
  j["status"] = to_string(r.summary.status);
  j["verified"] = r.check.ok;
  // Beside "verified" (dense samples): every instant, by a bound (problem/certificate.hpp).
  j["certified"] = r.certified();
  j["message"] = r.summary.message;
  j["solver"] = r.solver;
  j["attitude_map"] = r.attitude_map;
  j["iterations"] = r.summary.iterations;
  j["evaluations"] = r.summary.evaluations;
  j["solve_time_ms"] = r.summary.time_ms;
  j["duration"] = traj.duration();
  nlohmann::json cost;
  cost["total"] = r.cost.total;
  cost["energy"] = r.cost.energy;
  cost["time"] = r.cost.time;
  nlohmann::json viol = nlohmann::json::object();
  for (size_t i = 0; i < model.terms.size(); ++i) {
    // Duplicated types (two velocity terms, say) add up in "cost" and keep the worst violation.
    const std::string& type = model.terms[i].type;
    cost[type] = cost.value(type, 0.0) + r.cost.terms[i];
    // Non-finite values become null (JSON has no infinity), never a number that looks safe.
    const double v = r.check.terms[i].max_violation;
    const double before = viol.contains(type) && viol[type].is_number() ? viol[type].get<double>()
                                                                          : -HUGE_VAL;
    const bool broken = !std::isfinite(v) || (viol.contains(type) && viol[type].is_null());
    viol[type] = broken ? nlohmann::json(nullptr) : nlohmann::json(std::max(before, v));
  }
  j["cost"] = cost;
  j["max_violation"] = viol;
  // Judged whatever the terms: m by which the body is outside the corridor at worst.
  j["body_outside_m"] = std::isfinite(r.check.body_outside) ? nlohmann::json(r.check.body_outside)
                                                            : nlohmann::json(nullptr);
  nlohmann::json warnings = nlohmann::json::array();
  for (const std::string& w : model.warnings) warnings.push_back(w);
  if (!r.check.warning.empty()) warnings.push_back(r.check.warning);

  // Samples every sample_dt, both ends included; at most kMaxWrittenSamples + 1 of them. A
  // longer flight (an unconverged run can stand for hours) is sampled more coarsely and the
  // file says so, rather than growing without bound; a non-finite one gets none.
  const double T = traj.duration();
  double dt = sample_dt;
  int n = 0;  // intervals
  if (!std::isfinite(T)) {
    warnings.push_back("the trajectory's duration is not finite: no samples written");
    n = -1;
  } else if (const double steps = std::ceil(T / dt - 1e-9); steps > kMaxWrittenSamples) {
    n = kMaxWrittenSamples;
    dt = T / n;
    warnings.push_back(fmt::format(
        "the trajectory lasts {:.4g} s: samples {:.4g} s apart instead of {:g} s (at most {} "
        "samples are written)", T, dt, sample_dt, kMaxWrittenSamples + 1));
  } else {
    n = std::max(1, static_cast<int>(steps));
  }
  j["sample_dt"] = n >= 0 ? nlohmann::json(dt) : nlohmann::json(nullptr);
  if (!warnings.empty()) j["warnings"] = warnings;
  if (nlohmann::json f = feasibility_to_json(r.feasibility, model); !f.is_null())
    j["feasibility"] = std::move(f);
  if (r.certificate.computed) j["certificate"] = certificate_to_json(r.certificate, model);

  const int s = traj.order();
  nlohmann::json pieces = nlohmann::json::array();
  for (int i = 0; i < traj.pieces(); ++i) {
    nlohmann::json rows = nlohmann::json::array();
    for (int k = 0; k < 2 * s; ++k) rows.push_back(vec(traj.coefficients().row(2 * s * i + k).transpose()));
    pieces.push_back({{"duration", traj.durations()[i]},
                      {"polytope", traj.piece_polytope()[i]},
                      {"coefficients", rows}});
  }
  j["pieces"] = pieces;

  nlohmann::json samples = nlohmann::json::array();
  // q and -q are the same attitude: keep the samples' sign continuous and starting in the
  // start attitude's hemisphere, so files compare element by element with the problem.
  Vec4 previous = model.spec.start.attitude;
  // With actuators every sample also carries what the rotors must do (minimum-norm allocation
  // of the sample's force and torque; docs/file-formats.md).
  const RotorOutputs rotors(traj);
  if (rotors.any()) {
    // The ranges beside the values, so that a reader (tools/plot_trajectory.py) needs no
    // presets of its own.
    nlohmann::json thrust = nlohmann::json::array(), tilt = nlohmann::json::array();
    for (const Rotor& r : model.spec.vehicle.actuators.rotors) {
      thrust.push_back({r.f_min, r.f_max});
      if (r.tilting) tilt.push_back({r.tilt_min, r.tilt_max});
    }
    j["rotor_limits"] = {{"thrust_range", thrust}};
    if (!tilt.empty()) j["rotor_limits"]["tilt_range"] = tilt;
    if (!tilt.empty() && model.spec.vehicle.actuators.tilt_rate_limit > 0.0)
      j["rotor_limits"]["tilt_rate_limit"] = model.spec.vehicle.actuators.tilt_rate_limit;
  }
  for (int k = 0; k <= n; ++k) {
    const double t = k == n ? T : k * dt;
    FlatState f = traj.state(t);
    if (f.attitude.dot(previous) < 0.0) f.attitude = -f.attitude;
    previous = f.attitude;
    samples.push_back({{"t", t},
                       {"position", vec(f.position)},
                       {"attitude", vec(f.attitude)},
                       {"velocity", vec(f.velocity)},
                       {"acceleration", vec(f.acceleration)},
                       {"jerk", vec(f.jerk)},
                       {"angular_velocity", vec(f.angular_velocity)},
                       {"angular_acceleration", vec(f.angular_acceleration)},
                       {"force", vec(f.force)},
                       {"torque", vec(f.torque)}});
    if (rotors.any()) {
      std::vector<double> rates;
      const RotorCommands c = rotors.at(t, f, &rates);
      samples.back()["rotor_thrust"] = c.thrust;
      if (!c.tilt.empty()) samples.back()["rotor_tilt"] = c.tilt;
      if (rotors.tilt_rates()) samples.back()["rotor_tilt_rate"] = rates;
    }
  }
  j["samples"] = samples;
  return j;
}

void write_trajectory(const std::string& path, const PlanResult& result,
                      const ProblemModel& model, double sample_dt) {
  write_file_atomically(path, trajectory_to_json(result, model, sample_dt).dump(1) + "\n");
}

}  // namespace omnitraj
