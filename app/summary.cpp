#include "app/summary.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "planner/diagnosis.hpp"

namespace omnitraj::cli {
namespace {

// Terms of the same type, in the order of their first appearance. With many terms (a
// generated or hostile problem may have hundreds) the summary shows one entry per type,
// like the trajectory file's "cost" and "max_violation".
struct TermGroup {
  std::string type;
  int count = 0;
  double cost = 0.0;
  std::size_t worst = 0;  // the term shown: failing before passing before off, then by violation
};

std::vector<TermGroup> group_terms(const PlanResult& r, const ProblemModel& model) {
  std::vector<TermGroup> groups;
  for (std::size_t i = 0; i < model.terms.size(); ++i) {
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const TermGroup& x) { return x.type == model.terms[i].type; });
    if (g == groups.end()) {
      groups.push_back({model.terms[i].type, 0, 0.0, i});
      g = groups.end() - 1;
    }
    ++g->count;
    g->cost += r.cost.terms[i];
    if (i < r.check.terms.size()) {
      const TermReport& a = r.check.terms[i];
      const TermReport& b = r.check.terms[g->worst];
      const auto rank = [](const TermReport& t) {
        return std::make_pair(!t.ok && t.enabled, t.enabled);
      };
      if (rank(a) > rank(b) || (rank(a) == rank(b) && a.max_violation > b.max_violation))
        g->worst = i;
    }
  }
  return groups;
}

}  // namespace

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
  const bool condensed = model.terms.size() > kSummaryTermLines;
  const std::vector<TermGroup> groups =
      condensed ? group_terms(r, model) : std::vector<TermGroup>{};
  const std::size_t shown_groups = std::min(groups.size(), kSummaryTermLines);
  const std::string more_types =
      groups.size() > shown_groups
          ? fmt::format("... and {} more term types (listed in the trajectory file)",
                        groups.size() - shown_groups)
          : "";
  if (!condensed) {
    for (size_t i = 0; i < model.terms.size(); ++i)
      parts += fmt::format(", {} {:.3g}", model.terms[i].type, r.cost.terms[i]);
  } else {
    for (std::size_t k = 0; k < shown_groups; ++k)
      parts += fmt::format(", {} {:.3g} ({} terms)", groups[k].type, groups[k].cost,
                           groups[k].count);
    if (!more_types.empty()) parts += ", " + more_types;
  }
  out << fmt::format("  duration {:.2f} s, cost {:.6g} ({})\n", r.trajectory.duration(),
                     r.cost.total, parts);
  out << fmt::format("  worst violation on {} samples {} s apart (<= 0 means satisfied):\n",
                     r.check.samples, check_dt);
  auto print_check = [&](const TermReport& t, const std::string& label, std::size_t width) {
    const char* verdict = !t.enabled ? "off" : t.ok ? "ok" : "EXCEEDED";
    out << fmt::format("    {:<{}} {:>+10.4f} {:<7} at t = {:6.2f} s  (allowed {:.4g})  {}\n",
                       label, width, t.max_violation, t.unit, t.at_time, t.allowed, verdict);
  };
  if (!condensed) {
    for (const TermReport& t : r.check.terms) print_check(t, t.type, 18);
  } else {
    std::vector<std::string> labels;
    std::size_t width = 18;
    for (std::size_t k = 0; k < shown_groups; ++k) {
      labels.push_back(fmt::format("{} (worst of {})", groups[k].type, groups[k].count));
      width = std::max(width, labels.back().size());
    }
    for (std::size_t k = 0; k < shown_groups; ++k)
      if (groups[k].worst < r.check.terms.size())
        print_check(r.check.terms[groups[k].worst], labels[k], width);
    if (!more_types.empty()) out << "    " << more_types << "\n";
  }
  bool corridor_term = false;
  for (const TermReport& t : r.check.terms) corridor_term = corridor_term || (t.enabled && t.type == "corridor");
  if (!corridor_term)  // judged anyway: no term asked for it, but "verified" promises it
    out << fmt::format("    {:<18} {:>+10.4f} {:<7} at t = {:6.2f} s  (allowed {:.4g})  {}\n",
                       "body in corridor", r.check.body_outside, "m", r.check.body_outside_time,
                       S.check_corridor_tolerance, r.check.body_inside ? "ok" : "OUTSIDE");
  // Warnings may come one per polytope; the trajectory file keeps them all.
  for (std::size_t i = 0; i < model.warnings.size() && i < kSummaryWarnings; ++i)
    out << "  warning: " << model.warnings[i] << "\n";
  if (model.warnings.size() > kSummaryWarnings)
    out << fmt::format("  ... and {} more warnings (listed in the trajectory file)\n",
                       model.warnings.size() - kSummaryWarnings);
  if (!r.check.warning.empty()) out << "  warning: " << r.check.warning << "\n";
  const FeasibilityReport& F = r.feasibility;
  if (F.rounds.size() > 1 || F.exhausted || F.stopped) {
    out << fmt::format("  feasibility loop: {} rounds, returned round {}{}\n", F.rounds.size(),
                       F.returned_round + 1,
                       F.exhausted ? fmt::format(", budget ({}) exhausted", F.budget)
                       : F.stopped ? ", stopped"
                                   : "");
    for (std::size_t n = 0; n < F.rounds.size(); ++n) {
      const FeasibilityRound& fr = F.rounds[n];
      // The term furthest beyond its tolerance this round, relative to it.
      std::string worst = "none";
      double ratio = -HUGE_VAL;
      for (std::size_t k = 0; k < fr.violation.size() && k < r.check.terms.size(); ++k) {
        const TermReport& t = r.check.terms[k];
        if (!t.enabled || !(t.allowed > 0.0)) continue;
        if (fr.violation[k] / t.allowed > ratio) {
          ratio = fr.violation[k] / t.allowed;
          worst = fmt::format("{} {:+.4f} {}", model.terms[k].name, fr.violation[k], t.unit);
        }
      }
      out << fmt::format("    round {}: {:5} iterations, {:8.1f} ms, {} pairs raised{}, worst {}{}\n",
                         n + 1, fr.iterations, fr.time_ms, fr.raised,
                         fr.refined > 0 ? fmt::format(", {} pieces refined", fr.refined) : "",
                         worst,
                         !fr.verified   ? ""
                         : fr.certified ? "  verified, certified"
                                        : "  verified");
    }
    if (F.refined()) {
      std::string list;
      for (std::size_t i = 0; i < F.piece_samples.size(); ++i)
        if (F.piece_samples[i] != S.samples_per_piece)
          list += fmt::format("{}piece {} ({})", list.empty() ? "" : ", ", i + 1,
                              F.piece_samples[i]);
      out << fmt::format("    sampled more finely where the samples missed a violation "
                         "(samples per piece, else {}): {}\n", S.samples_per_piece, list);
    }
  }
  if (r.usable())
    out << "  verified: the body is inside the corridor and every enabled term within its "
           "tolerance on the dense samples\n";
  if (r.usable() && r.certificate.computed) {
    const Certificate& c = r.certificate;
    if (c.certified)
      out << fmt::format("  certified: so at every instant, not only at samples (least depth "
                         "inside the corridor {:.4f} m; {} intervals, {:.1f} ms)\n",
                         c.corridor_clearance(), c.intervals, c.time_ms);
    else
      out << fmt::format("  NOT certified: {}\n", c.reason);
  }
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
