#include "problem/plan_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace omnitraj {

CheckReport check_trajectory(const ProblemModel& model, const Trajectory& trajectory,
                             double dt, std::vector<double>* piece_worst) {
  const Settings& S = model.spec.settings;
  CheckReport report;
  if (piece_worst) piece_worst->clear();
  for (const Term& term : model.terms) {
    TermReport r;
    r.type = term.type;
    r.unit = term.penalty->unit();
    r.enabled = term.enabled;
    r.max_violation = -std::numeric_limits<double>::infinity();
    const double limit = term.penalty->limit();
    r.allowed = limit > 0.0 ? S.check_limit_tolerance * limit : S.check_corridor_tolerance;
    report.terms.push_back(r);
  }
  const double T = trajectory.duration();
  const double steps = std::ceil(T / dt - 1e-9);
  if (!std::isfinite(T) || !(steps <= kMaxCheckSamples)) {
    for (auto& r : report.terms) {
      r.max_violation = std::numeric_limits<double>::infinity();
      r.ok = !r.enabled;
    }
    report.ok = report.body_inside = false;
    report.body_outside = std::numeric_limits<double>::infinity();
    report.warning = fmt::format(
        "the trajectory lasts {:.4g} s: more than {:.0e} samples {:g} s apart, so it was not "
        "checked (not verified)", T, kMaxCheckSamples, dt);
    return report;
  }
  const int n = std::max(1, static_cast<int>(steps));
  report.samples = n + 1;
  const std::size_t pieces = static_cast<std::size_t>(trajectory.pieces());
  if (piece_worst)
    piece_worst->assign(model.terms.size() * pieces, -std::numeric_limits<double>::infinity());
  report.min_singularity_margin = std::numeric_limits<double>::infinity();
  report.body_outside = -std::numeric_limits<double>::infinity();
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(T, k * dt);
    Vec3 sigma;
    const SampleState s = trajectory.sample(t, &sigma);
    const ConvexPolytope& P = model.corridor.given[s.polytope];
    double d = P.signed_distance(model.spec.vehicle.shape, s.p, s.R);
    if (std::isnan(d)) d = std::numeric_limits<double>::infinity();
    if (d > report.body_outside) report.body_outside = d, report.body_outside_time = t;
    for (size_t i = 0; i < model.terms.size(); ++i) {
      double v = model.terms[i].penalty->violation(s);
      if (std::isnan(v)) v = std::numeric_limits<double>::infinity();  // never "satisfied"
      if (piece_worst) {
        double& w = (*piece_worst)[i * pieces + static_cast<std::size_t>(s.piece)];
        w = std::max(w, v);
      }
      if (v > report.terms[i].max_violation) {
        report.terms[i].max_violation = v;
        report.terms[i].at_time = t;
      }
    }
    const double margin = model.attitude->singularity_margin(sigma);
    if (margin < report.min_singularity_margin) {
      report.min_singularity_margin = margin;
      report.singularity_time = t;
    }
  }
  for (auto& r : report.terms) {
    r.ok = !r.enabled || r.max_violation <= r.allowed;
    report.ok = report.ok && r.ok;
  }
  report.body_inside = report.body_outside <= S.check_corridor_tolerance;
  report.ok = report.ok && report.body_inside;
  if (report.min_singularity_margin < model.attitude->singularity_threshold())
    report.warning = fmt::format("{}: {} at t = {:.2f} s (margin {:.3g})",
                                 model.attitude->name(), model.attitude->singularity_note(),
                                 report.singularity_time, report.min_singularity_margin);
  return report;
}

std::vector<double> optimiser_sample_worst(const ProblemModel& model,
                                           const Trajectory& trajectory,
                                           const std::vector<int>& kappa) {
  const std::size_t terms = model.terms.size();
  const std::size_t pieces = static_cast<std::size_t>(trajectory.pieces());
  std::vector<double> worst(terms * pieces, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < pieces && i < kappa.size(); ++i) {
    const double T = trajectory.durations()[static_cast<Eigen::Index>(i)];
    for (int j = 0; j <= kappa[i]; ++j) {
      const SampleState s =
          trajectory.sample_piece(static_cast<int>(i), T * j / kappa[i]);
      for (std::size_t k = 0; k < terms; ++k) {
        double v = model.terms[k].penalty->violation(s);
        if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
        worst[k * pieces + i] = std::max(worst[k * pieces + i], v);
      }
    }
  }
  return worst;
}

}  // namespace omnitraj
