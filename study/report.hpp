// The report of a study database (`omnitraj study report`, docs/studies.md): per variant the
// success rate with its 95 % Wilson interval and the median and IQR of solve time, time to
// target and cost; paired comparisons of every two variants on the problems both solved
// (Wilcoxon signed-rank, Holm-adjusted per measure, effect sizes, wins); Dolan-More
// performance profiles of time to target and of cost; success within a time budget; and the
// same per problem family. analyse() computes every number (tests check them against hand
// computations); to_markdown() and figure_data() only lay them out.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "study/results_db.hpp"
#include "study/statistics.hpp"

namespace omnitraj::study {

struct VariantSummary {
  std::string name;
  int runs = 0, verified = 0, crashes = 0, hangs = 0, errors = 0, no_problem = 0;
  // Verified runs also certified between samples; uncertain: runs that have no certificate
  // on record (a database of schema 1, written before there was one).
  int certified = 0, uncertain = 0;
  Interval success;                 // 95 % Wilson interval of verified / runs
  Quartiles solve_ms, target_ms, cost;  // over the verified runs
};

struct PairedComparison {
  std::string measure;  // "solve_time_ms", "time_to_target_ms" or "cost"
  std::string a, b;     // variants
  WilcoxonResult test;  // on per-problem medians over the repeats (verified runs only)
  double p_holm = 1.0;  // Holm-adjusted among the comparisons of the same measure
  double median_ratio = 0.0;  // median over the paired problems of a / b (NaN if none)
};

struct ProfileSummary {
  std::string measure;  // "time_to_target_ms" or "cost"
  Profile profile;      // [problem][variant], variants in the report's order
  double shift = 0.0;   // added to every value first (cost only, when some cost is <= 0)
};

struct FamilySummary {
  std::string family, variant;
  int runs = 0, verified = 0;
  Interval success;
  Quartiles solve_ms;
};

struct StudyReport {
  StudyInfo info;
  int runs = 0, expected = 0;
  std::vector<std::string> variants, problems;  // the study's order
  std::map<std::string, std::string> family_of;  // problem -> family
  std::vector<VariantSummary> summaries;
  std::vector<PairedComparison> comparisons;
  std::vector<ProfileSummary> profiles;
  std::vector<double> budgets_ms;                 // for the success-within-budget table
  std::vector<std::vector<double>> within_budget;  // [variant][budget]: share of its runs
  std::vector<std::vector<double>> solve_steps;    // [variant]: verified solve times, sorted
  std::vector<FamilySummary> families;
};

StudyReport analyse(ResultsDb& db);

// `figures` says how the figures came out: the Markdown links them when `with_figures`.
std::string to_markdown(const StudyReport& report, bool with_figures, const std::string& figures_note);

// The data behind the figures, as CSV files (name -> text) for tools/plot_study.py:
// profile_time_to_target.csv, profile_cost.csv (tau, then one column per variant) and
// success_budget.csv (variant, solve_time_ms, share: the steps of each curve).
std::map<std::string, std::string> figure_data(const StudyReport& report);

}  // namespace omnitraj::study
