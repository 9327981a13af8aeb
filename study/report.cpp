#include "study/report.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "study/analysis.hpp"

namespace omnitraj::study {

namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median_of(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  return quartiles(std::move(v)).median;
}

double number(const RunRecord& r, const char* key) {
  const auto it = r.result.find(key);
  return it != r.result.end() && it->is_number() ? it->get<double>() : kNaN;
}

// The measures compared, per run (NaN where a run does not have one).
struct Measures {
  std::vector<double> solve, target, cost;
};

// [variant][problem] -> the median over the repeats of the verified runs' values.
using Table = std::vector<std::vector<double>>;

Table per_problem(const StudyReport& rep, const std::vector<RunRecord>& runs,
                  const std::vector<double>& value, const std::map<std::string, int>& vi,
                  const std::map<std::string, int>& pi) {
  std::vector<std::vector<std::vector<double>>> cells(
      rep.variants.size(), std::vector<std::vector<double>>(rep.problems.size()));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto v = vi.find(runs[k].variant);
    const auto p = pi.find(runs[k].problem);
    if (v == vi.end() || p == pi.end() || !runs[k].verified()) continue;
    cells[v->second][p->second].push_back(value[k]);
  }
  Table t(rep.variants.size(), std::vector<double>(rep.problems.size(), kNaN));
  for (std::size_t v = 0; v < t.size(); ++v)
    for (std::size_t p = 0; p < t[v].size(); ++p) t[v][p] = median_of(cells[v][p]);
  return t;
}

void compare(StudyReport& rep, const std::string& measure, const Table& t,
             const std::function<bool(std::size_t, std::size_t)>& comparable) {
  const std::size_t first = rep.comparisons.size();
  for (std::size_t a = 0; a < rep.variants.size(); ++a)
    for (std::size_t b = a + 1; b < rep.variants.size(); ++b) {
      if (!comparable(a, b)) continue;
      PairedComparison c;
      c.measure = measure;
      c.a = rep.variants[a];
      c.b = rep.variants[b];
      c.test = wilcoxon_signed_rank(t[a], t[b]);
      std::vector<double> ratios;
      for (std::size_t p = 0; p < rep.problems.size(); ++p)
        if (std::isfinite(t[a][p]) && std::isfinite(t[b][p]) && t[b][p] != 0.0)
          ratios.push_back(t[a][p] / t[b][p]);
      c.median_ratio = median_of(ratios);
      rep.comparisons.push_back(c);
    }
  std::vector<double> p;
  for (std::size_t k = first; k < rep.comparisons.size(); ++k) p.push_back(rep.comparisons[k].test.p_value);
  const std::vector<double> adjusted = holm_adjust(p);
  for (std::size_t k = first; k < rep.comparisons.size(); ++k) rep.comparisons[k].p_holm = adjusted[k - first];
}

ProfileSummary profile_of(const std::string& measure, const Table& t, std::size_t problems, bool may_shift) {
  ProfileSummary s;
  s.measure = measure;
  std::vector<std::vector<double>> cost(problems, std::vector<double>(t.size(), kNaN));
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < t.size(); ++v)
    for (std::size_t p = 0; p < problems; ++p) {
      cost[p][v] = t[v][p];
      if (std::isfinite(t[v][p])) lowest = std::min(lowest, t[v][p]);
    }
  // Ratios need positive values: a time of 0 (the initial guess was on target) counts as
  // 1 us; a cost <= 0 moves the whole table up so that the lowest is 1.
  if (std::isfinite(lowest) && lowest <= 0.0) {
    s.shift = may_shift ? 1.0 - lowest : 0.0;
    for (auto& row : cost)
      for (double& x : row)
        if (std::isfinite(x)) x = may_shift ? x + s.shift : std::max(x, 1e-3);
  }
  s.profile = performance_profile(cost);
  return s;
}

std::string num(double x, const char* f = "{:.3g}") {
  return std::isfinite(x) ? fmt::format(fmt::runtime(f), x) : "-";
}

std::string quart(const Quartiles& q) {
  if (!std::isfinite(q.median)) return "-";
  return fmt::format("{} [{}, {}]", num(q.median), num(q.q1), num(q.q3));
}

std::string percent(int k, int n) { return n ? fmt::format("{:.1f} %", 100.0 * k / n) : "-"; }

std::string interval(const Interval& i) { return fmt::format("[{:.1f}, {:.1f}] %", 100 * i.lo, 100 * i.hi); }

std::string p_text(double p) {
  if (!std::isfinite(p)) return "-";
  return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p);
}

// A CSV field in quotes (variant names hold spaces and '=').
std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// profile_time_to_target, profile_cost: what tools/plot_study.py reads and writes.
std::string profile_file(const std::string& measure) {
  return measure == "cost" ? "profile_cost" : "profile_time_to_target";
}

const char* measure_title(const std::string& m) {
  return m == "solve_time_ms" ? "solve time" : m == "time_to_target_ms" ? "time to target" : "cost";
}

}  // namespace

StudyReport analyse(ResultsDb& db) {
  StudyReport rep;
  rep.info = db.info();
  const json& id = rep.info.identity;
  if (id.contains("variants"))
    for (const json& v : id["variants"]) rep.variants.push_back(v["name"].get<std::string>());
  if (id.contains("problems"))
    for (const json& p : id["problems"]) rep.problems.push_back(p["name"].get<std::string>());
  rep.expected = static_cast<int>(rep.variants.size() * rep.problems.size()) * id.value("repeats", 1);
  for (const auto& [name, family] : db.problems()) rep.family_of[name] = family;
  std::map<std::string, int> vi, pi;
  for (std::size_t k = 0; k < rep.variants.size(); ++k) vi[rep.variants[k]] = static_cast<int>(k);
  for (std::size_t k = 0; k < rep.problems.size(); ++k) pi[rep.problems[k]] = static_cast<int>(k);

  const std::vector<RunRecord> runs = db.runs(true);
  rep.runs = static_cast<int>(runs.size());
  const std::map<std::string, std::string> settings_of = db.variant_settings();
  Measures m;
  m.target = times_to_target(runs, settings_of, rep.info.target_gap);
  for (const RunRecord& r : runs) {
    m.solve.push_back(number(r, "solve_time_ms"));
    m.cost.push_back(number(r, "cost"));
  }

  // Per variant.
  rep.summaries.resize(rep.variants.size());
  std::vector<std::vector<double>> solve(rep.variants.size()), target(rep.variants.size()),
      cost(rep.variants.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto it = vi.find(runs[k].variant);
    if (it == vi.end()) continue;
    VariantSummary& s = rep.summaries[it->second];
    const std::string& o = runs[k].outcome;
    ++s.runs;
    s.verified += o == "verified";
    if (!runs[k].result.contains("certified")) ++s.uncertain;
    else s.certified += o == "verified" && runs[k].result["certified"].get<bool>();
    s.crashes += o == "crash";
    s.hangs += o == "hang";
    s.errors += o == "error";
    s.no_problem += o == "no_problem";
    if (o == "verified") {
      solve[it->second].push_back(m.solve[k]);
      target[it->second].push_back(m.target[k]);
      cost[it->second].push_back(m.cost[k]);
    }
  }
  for (std::size_t v = 0; v < rep.variants.size(); ++v) {
    VariantSummary& s = rep.summaries[v];
    s.name = rep.variants[v];
    s.success = wilson_interval(s.verified, s.runs);
    s.solve_ms = quartiles(solve[v]);
    s.target_ms = quartiles(target[v]);
    s.cost = quartiles(cost[v]);
  }

  // Paired comparisons and profiles on per-problem medians.
  const Table t_solve = per_problem(rep, runs, m.solve, vi, pi);
  const Table t_target = per_problem(rep, runs, m.target, vi, pi);
  const Table t_cost = per_problem(rep, runs, m.cost, vi, pi);
  // Costs are of one objective only within one attitude map and settings.
  std::vector<std::string> objective(rep.variants.size());
  if (id.contains("variants"))
    for (std::size_t v = 0; v < rep.variants.size(); ++v) {
      const json& j = id["variants"][v];
      objective[v] = j.value("attitude_map", std::string()) + "|" + j["settings"].dump();
    }
  const auto always = [](std::size_t, std::size_t) { return true; };
  compare(rep, "solve_time_ms", t_solve, always);
  compare(rep, "time_to_target_ms", t_target, always);
  compare(rep, "cost", t_cost, [&](std::size_t a, std::size_t b) { return objective[a] == objective[b]; });
  rep.profiles.push_back(profile_of("time_to_target_ms", t_target, rep.problems.size(), false));
  rep.profiles.push_back(profile_of("cost", t_cost, rep.problems.size(), true));

  // Success within a budget: decades spanning the verified solve times.
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (runs[k].verified() && std::isfinite(m.solve[k]) && m.solve[k] > 0.0)
      lo = std::min(lo, m.solve[k]), hi = std::max(hi, m.solve[k]);
  if (std::isfinite(lo))
    for (double b = std::pow(10.0, std::floor(std::log10(lo))); b < 10.0 * hi; b *= 10.0) rep.budgets_ms.push_back(b);
  for (std::size_t v = 0; v < rep.variants.size(); ++v) {
    std::vector<double> time;
    std::vector<bool> ok;
    for (std::size_t k = 0; k < runs.size(); ++k)
      if (runs[k].variant == rep.variants[v]) {
        time.push_back(m.solve[k]);
        ok.push_back(runs[k].verified());
      }
    rep.within_budget.push_back(success_within(time, ok, rep.budgets_ms));
    std::vector<double> steps = solve[v];
    steps.erase(std::remove_if(steps.begin(), steps.end(), [](double x) { return !std::isfinite(x); }), steps.end());
    std::sort(steps.begin(), steps.end());
    rep.solve_steps.push_back(std::move(steps));
  }

  // Per family.
  std::set<std::string> families;
  for (const auto& [p, f] : rep.family_of) families.insert(f);
  for (const std::string& f : families)
    for (std::size_t v = 0; v < rep.variants.size(); ++v) {
      FamilySummary s;
      s.family = f;
      s.variant = rep.variants[v];
      std::vector<double> times;
      for (std::size_t k = 0; k < runs.size(); ++k) {
        const auto it = rep.family_of.find(runs[k].problem);
        if (runs[k].variant != s.variant || it == rep.family_of.end() || it->second != f) continue;
        ++s.runs;
        if (runs[k].verified()) {
          ++s.verified;
          times.push_back(m.solve[k]);
        }
      }
      if (s.runs == 0) continue;
      s.success = wilson_interval(s.verified, s.runs);
      s.solve_ms = quartiles(times);
      rep.families.push_back(s);
    }
  return rep;
}

std::string to_markdown(const StudyReport& rep, bool with_figures, const std::string& figures_note) {
  std::ostringstream md;
  std::set<std::string> families;
  for (const auto& [p, f] : rep.family_of) families.insert(f);
  md << fmt::format("# Study report: {}\n\n", rep.info.name);
  md << fmt::format(
      "Study hash `{}`: {} runs of {} ({}), {} problems in {} families, {} variants, {} "
      "repeat(s). Target gap {:g} %. A run counts as verified when the planner's dense check, "
      "the independent dense check and (on maps) the obstacle check all pass.\n\n",
      rep.info.hash, rep.runs, rep.expected, rep.runs == rep.expected ? "complete" : "INCOMPLETE",
      rep.problems.size(), families.size(), rep.variants.size(),
      rep.info.identity.value("repeats", 1), 100.0 * rep.info.target_gap);

  md << "## Per variant\n\n"
        "Success: verified runs of all runs, with the 95 % Wilson interval. Times (ms) and "
        "cost: median [first quartile, third quartile] over the verified runs. Time to target: "
        "until the cost came within the target gap of the best verified cost of the same "
        "problem, attitude map and settings (penalty form only).\n\n"
        "Certified: verified runs that the certificate between samples also shows at every "
        "instant (docs/method.md#the-certificate).\n\n"
        "| variant | runs | verified | 95 % interval | certified | crash | hang | error | no problem | solve ms | to target ms | cost |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const VariantSummary& s : rep.summaries)
    md << fmt::format("| {} | {} | {} ({}) | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", s.name,
                      s.runs, s.verified, percent(s.verified, s.runs), interval(s.success),
                      s.uncertain == s.runs ? std::string("not recorded")
                                            : fmt::format("{} ({})", s.certified,
                                                          percent(s.certified, s.runs)),
                      s.crashes, s.hangs, s.errors, s.no_problem, quart(s.solve_ms),
                      quart(s.target_ms), quart(s.cost));

  md << "\n## Paired comparisons\n\n"
        "Per problem the median over the repeats of the verified runs; each pair of variants on "
        "the problems both verified. Wilcoxon signed-rank test, two-sided (exact for up to 30 "
        "pairs without ties, else the normal approximation with tie correction); p adjusted by "
        "Holm within each measure. Effect: the matched-pairs rank-biserial correlation, > 0 when "
        "A is lower (faster, cheaper). Costs are compared only between variants of the same "
        "attitude map and settings (others optimise different objectives).\n\n"
        "| measure | A | B | problems | A lower | B lower | ties | median A/B | effect | p | p (Holm) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const PairedComparison& c : rep.comparisons)
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:+.2f} | {} | {} |\n",
                      measure_title(c.measure), c.a, c.b, c.test.pairs, c.test.wins_a,
                      c.test.wins_b, c.test.ties, num(c.median_ratio), c.test.effect_size,
                      p_text(c.test.p_value), p_text(c.p_holm));
  if (rep.comparisons.empty()) md << "| (one variant: nothing to compare) |||||||||||\n";

  md << "\n## Performance profiles (Dolan and More)\n\n"
        "rho(tau): the share of problems on which a variant is within a factor tau of the best "
        "variant on that problem (per-problem medians of verified runs; a problem no verified "
        "run of a variant solved counts against it at every tau). Costs of variants with different "
        "attitude maps or settings are of different objectives: read the cost profile across "
        "the solvers of one map.\n\n";
  for (const ProfileSummary& p : rep.profiles) {
    const std::string file = profile_file(p.measure) + ".png";
    md << fmt::format("### {}\n\n", measure_title(p.measure) == std::string("cost") ? "Cost" : "Time to target");
    if (with_figures) md << fmt::format("![{}]({})\n\n", measure_title(p.measure), file);
    if (p.shift != 0.0) md << fmt::format("(costs shifted by {:g} so that all are positive)\n\n", p.shift);
    md << "| variant | rho(1) | rho(1.5) | rho(2) | rho(5) | rho(10) | solved |\n|---|---|---|---|---|---|---|\n";
    for (std::size_t v = 0; v < rep.variants.size(); ++v)
      md << fmt::format("| {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |\n", rep.variants[v],
                        p.profile.at(v, 1.0), p.profile.at(v, 1.5), p.profile.at(v, 2.0),
                        p.profile.at(v, 5.0), p.profile.at(v, 10.0),
                        p.profile.at(v, std::numeric_limits<double>::infinity()));
    md << "\n";
  }

  md << "## Success within a time budget\n\n"
        "The share of a variant's runs that were verified with a solve time within the budget.\n\n";
  if (with_figures) md << "![success within a time budget](success_budget.png)\n\n";
  md << "| variant |";
  for (double b : rep.budgets_ms) md << fmt::format(" <= {:g} ms |", b);
  md << "\n|---|";
  for (std::size_t k = 0; k < rep.budgets_ms.size(); ++k) md << "---|";
  md << "\n";
  for (std::size_t v = 0; v < rep.variants.size(); ++v) {
    md << "| " << rep.variants[v] << " |";
    for (double s : rep.within_budget[v]) md << fmt::format(" {:.3f} |", s);
    md << "\n";
  }

  md << "\n## Per problem family\n\n"
        "| family | variant | runs | verified | 95 % interval | solve ms |\n|---|---|---|---|---|---|\n";
  for (const FamilySummary& f : rep.families)
    md << fmt::format("| {} | {} | {} | {} ({}) | {} | {} |\n", f.family, f.variant, f.runs,
                      f.verified, percent(f.verified, f.runs), interval(f.success), quart(f.solve_ms));
  md << "\nFigures: " << figures_note << "\n";
  return md.str();
}

std::map<std::string, std::string> figure_data(const StudyReport& rep) {
  std::map<std::string, std::string> files;
  for (const ProfileSummary& p : rep.profiles) {
    std::ostringstream csv;
    csv << "tau";
    for (const std::string& v : rep.variants) csv << "," << quoted(v);
    csv << "\n";
    for (std::size_t k = 0; k < p.profile.taus.size(); ++k) {
      csv << fmt::format("{:.17g}", p.profile.taus[k]);
      for (std::size_t v = 0; v < rep.variants.size(); ++v) csv << fmt::format(",{:.17g}", p.profile.rho[v][k]);
      csv << "\n";
    }
    files[profile_file(p.measure) + ".csv"] = csv.str();
  }
  // The steps of each success-within-budget curve: after the k-th fastest verified run, k of
  // the variant's runs have succeeded.
  std::ostringstream csv;
  csv << "variant,solve_time_ms,share\n";
  for (std::size_t v = 0; v < rep.variants.size(); ++v) {
    const int n = rep.summaries[v].runs;
    for (std::size_t k = 0; k < rep.solve_steps[v].size(); ++k)
      csv << fmt::format("{},{:.17g},{:.17g}\n", quoted(rep.variants[v]), rep.solve_steps[v][k],
                         n ? static_cast<double>(k + 1) / n : 0.0);
  }
  files["success_budget.csv"] = csv.str();
  return files;
}

}  // namespace omnitraj::study
