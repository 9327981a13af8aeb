// The subcommands of `omnitraj study` that read databases: merge (shards into one), export
// (CSV, JSON lines) and diff (two databases' runs, timings aside). docs/studies.md.
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/output_path.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "study/export.hpp"
#include "study/results_db.hpp"

namespace omnitraj::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace omnitraj::study;

// SQLite's failures while reading or writing `path` as the one clear line of bad input.
template <class F>
int on_database(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const SqliteError& e) {
    throw InputError(path, "", std::string("database: ") + e.what());
  }
}

int merge(const std::string& out, const std::vector<std::string>& parts, bool quiet) {
  if (parts.empty()) throw InputError("", "parts", "name at least one database to merge");
  // A new file (so never one of the parts), written as a temporary one and renamed at the
  // end: a refused part leaves no output at all.
  std::error_code ec;
  if (fs::exists(out, ec)) throw InputError(out, "", "exists already (merge writes a new database)");
  const std::string tmp = out + ".merging";
  fs::remove(tmp, ec);
  ResultsDb first = ResultsDb::open_existing(parts.front());
  int added = 0, repeated = 0;
  try {
    ResultsDb db = ResultsDb::create(tmp, first.info());
    for (const std::string& p : parts) {
      const auto [a, r] = db.merge_from(p);
      added += a;
      repeated += r;
      if (!quiet) std::cerr << fmt::format("  {}: {} runs added, {} already there\n", p, a, r);
    }
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(out, "", "cannot write: " + ec.message());
  }
  const int expected = first.info().identity.contains("problems")
                           ? static_cast<int>(first.info().identity["problems"].size() *
                                              first.info().identity["variants"].size()) *
                                 first.info().identity["repeats"].get<int>()
                           : 0;
  std::cout << fmt::format("omnitraj study merge: {} runs of study '{}' from {} parts ({} in "
                           "more than one, kept once) -> {}; {} of {} runs{}\n",
                           added, first.info().name, parts.size(), repeated, out, added, expected,
                           added == expected ? ", complete" : "");
  return 0;
}

void write_output(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return;
  }
  write_file_atomically(path, text);
}

// The runs of two databases compared on the fields a rerun reproduces.
int diff(const std::string& a_path, const std::string& b_path, int show) {
  ResultsDb a = ResultsDb::open_existing(a_path), b = ResultsDb::open_existing(b_path);
  if (a.info().hash != b.info().hash) {
    std::cout << fmt::format("different studies: {} holds '{}' (hash {}), {} holds '{}' (hash {})\n",
                             a_path, a.info().name, a.info().hash, b_path, b.info().name, b.info().hash);
    return 1;
  }
  std::map<std::string, RunRecord> in_b;
  for (RunRecord& r : b.runs()) in_b.emplace(r.key, std::move(r));
  std::vector<std::string> lines;
  std::set<std::string> seen;
  int only_a = 0, only_b = 0, differ = 0, same = 0;
  for (const RunRecord& r : a.runs()) {
    seen.insert(r.key);
    const auto it = in_b.find(r.key);
    if (it == in_b.end()) {
      ++only_a;
      lines.push_back(fmt::format("only in {}: {}", a_path, r.key));
      continue;
    }
    const RunRecord& s = it->second;
    std::string fields;
    for (const std::string& f : deterministic_fields()) {
      const json x = f == "outcome" ? json(r.outcome) : r.result.value(f, json(nullptr));
      const json y = f == "outcome" ? json(s.outcome) : s.result.value(f, json(nullptr));
      if (x != y) fields += fmt::format("{}{} {} vs {}", fields.empty() ? "" : "; ", f, x.dump(), y.dump());
    }
    if (fields.empty()) {
      ++same;
    } else {
      ++differ;
      lines.push_back(fmt::format("differs: {}: {}", r.key, fields));
    }
  }
  for (const auto& [key, r] : in_b)
    if (!seen.count(key)) {
      ++only_b;
      lines.push_back(fmt::format("only in {}: {}", b_path, key));
    }
  for (int i = 0; i < static_cast<int>(lines.size()) && i < show; ++i) std::cout << lines[i] << "\n";
  if (static_cast<int>(lines.size()) > show) std::cout << fmt::format("... and {} more\n", lines.size() - show);
  std::cout << fmt::format("study '{}': {} runs identical (timings aside), {} differ, {} only in "
                           "{}, {} only in {}\n",
                           a.info().name, same, differ, only_a, a_path, only_b, b_path);
  return differ == 0 && only_a == 0 && only_b == 0 ? 0 : 1;
}

}  // namespace

Run add_study_merge_command(CLI::App& study) {
  auto* cmd = study.add_subcommand("merge", "Merge the databases of shards of one study into a new one");
  struct Args {
    std::string out;
    std::vector<std::string> parts;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("out", a->out, "the merged database (must not exist)")->required();
  cmd->add_option("parts", a->parts, "the shards' databases")->required();
  cmd->add_flag("-q,--quiet", a->quiet, "only the summary line");
  return [a]() { return on_database(a->out, [&] { return merge(a->out, a->parts, a->quiet); }); };
}

Run add_study_export_command(CLI::App& study) {
  auto* cmd = study.add_subcommand("export", "Write a study database's runs as CSV or JSON lines");
  struct Args {
    std::string db, csv, jsonl;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("db", a->db, "the study's database")->required();
  cmd->add_option("--csv", a->csv, "write one row per run to this file ('-': standard output)");
  cmd->add_option("--jsonl", a->jsonl, "write one JSON object per run, with its trace, to this file ('-': standard output)");
  return [a]() {
    if (a->csv.empty() && a->jsonl.empty()) throw InputError("", "--csv/--jsonl", "name at least one output");
    if (!a->csv.empty() && a->csv != "-") check_output_path(a->csv, "--csv");
    if (!a->jsonl.empty() && a->jsonl != "-") check_output_path(a->jsonl, "--jsonl");
    return on_database(a->db, [&] {
      ResultsDb db = ResultsDb::open_existing(a->db);
      if (!a->csv.empty()) write_output(a->csv, export_csv(db));
      if (!a->jsonl.empty()) write_output(a->jsonl, export_jsonl(db));
      return 0;
    });
  };
}

Run add_study_diff_command(CLI::App& study) {
  auto* cmd = study.add_subcommand(
      "diff", "Compare the runs of two databases of one study, timings aside (exit 0: identical)");
  struct Args {
    std::string a, b;
    int show = 20;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("a", a->a, "a study database")->required();
  cmd->add_option("b", a->b, "another database of the same study")->required();
  cmd->add_option("--show", a->show, "differences listed at most")->capture_default_str();
  return [a]() { return on_database(a->a, [&] { return diff(a->a, a->b, a->show); }); };
}

OMNITRAJ_SUBCOMMAND("study", 10, add_study_merge_command);
OMNITRAJ_SUBCOMMAND("study", 20, add_study_export_command);
OMNITRAJ_SUBCOMMAND("study", 30, add_study_diff_command);

}  // namespace omnitraj::cli
