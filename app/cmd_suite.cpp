// omnitraj suite --out DIR: hard but feasible problems (bench/hard_suite.hpp), each written as
// an omnitraj-problem/1 file with a "name" and a "description" (family, difficulty, the
// parameters drawn and the feasibility witness that was checked). docs/suite.md.
#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "bench/hard_suite.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/problem_writer.hpp"

namespace omnitraj::cli {

Run add_suite_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "suite", "Write a suite of hard but feasible problems (omnitraj-problem/1), each with a "
               "checked feasibility witness: slot, walls, floor_hole, tilted_window, map");
  struct Args {
    std::string out, family = "all";
    std::uint64_t seed = 1;
    int count = 60;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--out", a->out, "folder to write the problem files into (created if missing)")
      ->required();
  cmd->add_option("--family", a->family,
                  "family or comma list: slot, walls, floor_hole, tilted_window, map, or all")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "random seed (same family, seed and count: same files)")
      ->capture_default_str();
  cmd->add_option("--count", a->count,
                  "problems in all, shared evenly among the families (the rest to floor_hole "
                  "first)")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "print nothing but errors");
  return [a]() {
    namespace fs = std::filesystem;
    // Every option is checked before anything is made or written.
    if (a->count < 1) throw InputError("", "--count", fmt::format("must be >= 1 (got {})", a->count));
    std::vector<std::string> families;
    try {
      families = parse_suite_families(a->family);
    } catch (const SuiteError& e) {
      throw InputError("", "--family", e.what());
    }
    if (a->out.empty()) throw InputError("", "--out", "must name a folder");
    std::error_code ec;
    if (fs::exists(a->out, ec) && !fs::is_directory(a->out, ec))
      throw InputError(a->out, "--out", "must be a folder (it exists and is not one)");

    std::vector<SuiteProblem> suite;
    try {
      suite = make_hard_suite(families, a->seed, a->count);
    } catch (const SuiteError& e) {
      // A draw refused too often: nothing unchecked is written, and nothing at all.
      std::cerr << "omnitraj suite: " << e.what() << "\n";
      return 1;
    }
    fs::create_directories(a->out, ec);
    if (ec || !fs::is_directory(a->out))
      throw InputError(a->out, "--out", "cannot create the folder: " + ec.message());
    for (const SuiteProblem& s : suite) {
      nlohmann::json j = problem_to_json(s.problem);
      j["name"] = s.name;
      j["description"] = s.description;
      const std::string path = (fs::path(a->out) / (s.name + ".json")).string();
      write_file_atomically(path, j.dump(1) + "\n");
      if (!a->quiet) std::cout << s.name << " " << path << "\n";
    }
    if (!a->quiet) {
      std::string shares;
      const std::vector<int> n = suite_shares(families, a->count);
      for (std::size_t f = 0; f < families.size(); ++f)
        if (n[f]) shares += fmt::format("{}{} {}", shares.empty() ? "" : ", ", families[f], n[f]);
      std::cout << fmt::format("omnitraj suite: {} problems ({}) -> {}\n", suite.size(), shares,
                               a->out);
    }
    return 0;
  };
}

OMNITRAJ_COMMAND(45, add_suite_command);

}  // namespace omnitraj::cli
