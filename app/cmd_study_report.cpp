// omnitraj study report DB -o DIR: the study's report (study/report.hpp) as DIR/report.md,
// the figures' data as CSV and, where a Python with matplotlib is found, the figures
// (tools/plot_study.py). The numbers come from the database alone.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/python_tools.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "study/report.hpp"
#include "study/results_db.hpp"

namespace omnitraj::cli {

namespace {

namespace fs = std::filesystem;
using namespace omnitraj::study;

int report(const std::string& db_path, const std::string& out, bool figures) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw InputError(out, "-o/--out", "must be a folder (it exists and is not one)");
  ResultsDb db = ResultsDb::open_existing(db_path);
  const StudyReport rep = analyse(db);
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw InputError(out, "-o/--out", "cannot create the folder: " + ec.message());
  for (const auto& [name, text] : figure_data(rep)) write_file_atomically((fs::path(out) / name).string(), text);

  std::string note = "not drawn (--no-figures)";
  bool drawn = false;
  if (figures) {
    std::vector<std::string> tried;
    const std::string py = find_python(tried);
    const std::string script = find_tool_script("plot_study.py", "OMNITRAJ_STUDY_PLOT_SCRIPT");
    if (py.empty()) {
      std::string list;
      for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
      note = fmt::format("not drawn: no Python with matplotlib and numpy (tried {}); install "
                         "python3-matplotlib and run tools/plot_study.py {}", list, out);
    } else if (script.empty()) {
      note = "not drawn: tools/plot_study.py not found (set OMNITRAJ_STUDY_PLOT_SCRIPT)";
    } else {
      drawn = std::system((shell_quoted(py) + " " + shell_quoted(script) + " " + shell_quoted(out)).c_str()) == 0;
      note = drawn ? fmt::format("drawn by {} with {}", script, py)
                   : fmt::format("{} failed (its message is above); the CSV files are there", script);
    }
  }
  const std::string md = (fs::path(out) / "report.md").string();
  write_file_atomically(md, to_markdown(rep, drawn, note));
  std::cout << fmt::format("omnitraj study report: '{}', {} runs of {} -> {} (figures {})\n", rep.info.name,
                           rep.runs, rep.expected, md, drawn ? "drawn" : note);
  return figures && !drawn ? 1 : 0;
}

}  // namespace

Run add_study_report_command(CLI::App& study) {
  auto* cmd = study.add_subcommand(
      "report", "Write a study's report: success rates with Wilson intervals, paired Wilcoxon "
                "tests, performance profiles, success within a budget, per family");
  struct Args {
    std::string db, out;
    bool no_figures = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("db", a->db, "the study's database")->required();
  cmd->add_option("-o,--out", a->out, "folder for report.md, the figures and their CSV data")->required();
  cmd->add_flag("--no-figures", a->no_figures, "write the Markdown and the CSV data only");
  return [a]() {
    try {
      return report(a->db, a->out, !a->no_figures);
    } catch (const SqliteError& e) {
      throw InputError(a->db, "", std::string("database: ") + e.what());
    }
  };
}

OMNITRAJ_SUBCOMMAND("study", 40, add_study_report_command);

}  // namespace omnitraj::cli
