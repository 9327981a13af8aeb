#include "app/summary.hpp"

#include <chrono>
#include <iostream>

#include <fmt/format.h>

#include "planner/diagnosis.hpp"

namespace omnitraj::cli {

void print_summary(std::ostream& out, const PlanResult& r, const ProblemModel& model,
                   double check_dt) {
  const Settings& S = model.spec.settings;
  out << fmt::format("  solver {}, attitude map {}, {} pieces (order {}, {} samples/piece)\n",
                     r.solver, r.attitude_map, r.trajectory.pieces(), S.order,
                     S.samples_per_piece);
  out << fmt::format("  status {}: {}\n", to_string(r.summary.status), r.summary.message);
  out << fmt::format("  {} iterations, {} evaluations, {:.1f} ms ({:.3f} ms per piece)\n",
                     r.summary.iterations, r.summary.evaluations, r.summary.time_ms,
                     r.summary.time_ms / std::max(1, r.trajectory.pieces()));
  std::string parts = fmt::format("energy {:.4g}, time {:.4g}", r.cost.energy, r.cost.time);
  for (size_t i = 0; i < model.terms.size(); ++i)
    parts += fmt::format(", {} {:.3g}", model.terms[i].type, r.cost.terms[i]);
  out << fmt::format("  duration {:.2f} s, cost {:.6g} ({})\n", r.trajectory.duration(),
                     r.cost.total, parts);
  out << fmt::format("  worst violation on {} samples {} s apart (<= 0 means satisfied):\n",
                     r.check.samples, check_dt);
  for (const TermReport& t : r.check.terms) {
    const char* verdict = !t.enabled ? "off" : t.ok ? "ok" : "EXCEEDED";
    out << fmt::format("    {:<18} {:>+10.4f} {:<7} at t = {:6.2f} s  (allowed {:.4g})  {}\n",
                       t.type, t.max_violation, t.unit, t.at_time, t.allowed, verdict);
  }
  bool corridor_term = false;
  for (const TermReport& t : r.check.terms) corridor_term = corridor_term || (t.enabled && t.type == "corridor");
  if (!corridor_term)  // judged anyway: no term asked for it, but "verified" promises it
    out << fmt::format("    {:<18} {:>+10.4f} {:<7} at t = {:6.2f} s  (allowed {:.4g})  {}\n",
                       "body in corridor", r.check.body_outside, "m", r.check.body_outside_time,
                       S.check_corridor_tolerance, r.check.body_inside ? "ok" : "OUTSIDE");
  for (const std::string& w : model.warnings) out << "  warning: " << w << "\n";
  if (!r.check.warning.empty()) out << "  warning: " << r.check.warning << "\n";
  if (r.usable())
    out << "  verified: the body is inside the corridor and every enabled term within its "
           "tolerance on the dense samples\n";
  else if (!r.summary.usable())
    out << "  NOT usable: the solver did not return a trajectory\n";
  else
    out << (r.check.body_inside
                ? "  NOT verified: at least one term exceeds its tolerance (see above)\n"
                : "  NOT verified: the body leaves the corridor (see above)\n");
  const Diagnosis why = diagnose(r, model);
  if (!why.summary.empty()) {
    out << "  why: " << why.summary << "\n";
    for (const std::string& fact : why.details) out << "       " << fact << "\n";
  }
}

std::function<bool(const IterationInfo&)> progress_printer(bool enabled) {
  if (!enabled) return {};
  auto last = std::make_shared<double>(0.0);
  return [last](const IterationInfo& info) {
    if (info.elapsed_s - *last >= 1.0) {
      *last = info.elapsed_s;
      std::cerr << fmt::format("  ... iteration {}, cost {:.6g}, |g| {:.3g}, {:.1f} s\n",
                               info.iteration, info.cost, info.gradient_norm, info.elapsed_s);
    }
    return true;
  };
}

}  // namespace omnitraj::cli
