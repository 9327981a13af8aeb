// omnitraj: collision-free 6-DoF trajectories for omnidirectional multirotors.
#include <cstdio>
#include <exception>
#include <iostream>
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "app/build_info.hpp"
#include "app/commands.hpp"
#include "plugins/builtins.hpp"
#include "plugins/plugin_api.hpp"  // OMNITRAJ_VERSION_STRING
#include "core/error.hpp"
#include "plugins/plugin_loader.hpp"

namespace omnitraj::cli {
std::vector<std::pair<int, AddCommand>>& command_table() {
  static std::vector<std::pair<int, AddCommand>> table;
  return table;
}
std::vector<Subcommand>& subcommand_table() {
  static std::vector<Subcommand> table;
  return table;
}
std::vector<std::pair<CLI::App*, Run>> add_subcommands_of(const std::string& parent_name,
                                                          CLI::App& parent) {
  std::vector<Subcommand> subs;
  for (const auto& s : subcommand_table())
    if (s.parent == parent_name) subs.push_back(s);
  std::stable_sort(subs.begin(), subs.end(),
                   [](const auto& a, const auto& b) { return a.position < b.position; });
  std::vector<std::pair<CLI::App*, Run>> out;
  for (const auto& s : subs) {
    Run run = s.add(parent);
    out.emplace_back(parent.get_subcommands({}).back(), std::move(run));
  }
  return out;
}

namespace {
// The command word: the first argument that is neither an option nor --plugin's value.
std::string command_word(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--plugin") {
      ++i;
    } else if (arg.empty() || arg[0] != '-') {
      return arg;
    }
  }
  return "";
}
}  // namespace
}  // namespace omnitraj::cli

int main(int argc, char** argv) {
  CLI::App app{"omnitraj: collision-free 6-DoF trajectory generation for omnidirectional "
               "multirotor aerial vehicles"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("omnitraj ") + OMNITRAJ_VERSION_STRING + "\n" +
                                        omnitraj::cli::built_with_text());
  // --plugin is global and may follow any subcommand (`omnitraj plan p.json --plugin x.so`):
  // fallthrough lets a subcommand hand options it does not know to this app. Subcommands
  // inherit the setting when they are created, so it is set before the commands are added.
  app.fallthrough();
  std::vector<std::string> plugin_paths;
  app.add_option("--plugin", plugin_paths,
                 "shared library with more penalties, attitude maps or solvers, loaded before the "
                 "command runs (repeatable)")
      ->allow_extra_args(false)
      ->type_name("PATH");
  std::map<CLI::App*, omnitraj::cli::Run> runs;
  auto table = omnitraj::cli::command_table();
  std::stable_sort(table.begin(), table.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& entry : table) {
    omnitraj::cli::Run run = entry.second(app);
    runs[app.get_subcommands({}).back()] = std::move(run);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A command this build leaves out is not unknown: say why it is missing.
    const std::string missing =
        omnitraj::cli::left_out_command(omnitraj::cli::command_word(argc, argv));
    if (!missing.empty()) {
      std::cerr << "omnitraj: error: " << missing << "\n";
      return 2;
    }
    app.exit(e);
    return 2;  // usage errors are bad input
  }
  try {
    omnitraj::register_builtins();
    for (const std::string& path : plugin_paths) omnitraj::load_plugin(path, "", "--plugin");
    for (auto& [sub, run] : runs)
      if (sub->parsed()) {
        const int status = run();
        // What a command printed is part of its result (list --json, check): a standard
        // output that could not take it (a full disk, /dev/full) is a failure, not exit 0.
        std::cout.flush();
        if (!std::cout || std::fflush(stdout) != 0) {
          std::cerr << "omnitraj: error: cannot write to standard output\n";
          return status == 0 ? 2 : status;
        }
        return status;
      }
  } catch (const omnitraj::InputError& e) {
    std::cerr << "omnitraj: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "omnitraj: internal error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
