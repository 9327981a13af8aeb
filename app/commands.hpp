// The omnitraj subcommands. Each app/cmd_*.cpp registers itself with OMNITRAJ_COMMAND, so a new
// command is one new file. A command adds its options to the CLI11 app and returns the action,
// whose result is the process exit status: 0 success, 1 no acceptable result, 2 bad input.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace omnitraj::cli {

using Run = std::function<int()>;
using AddCommand = Run (*)(CLI::App&);

// (position in --help, adder), in registration order.
std::vector<std::pair<int, AddCommand>>& command_table();

struct CommandRegistrar {
  CommandRegistrar(int position, AddCommand add) { command_table().emplace_back(position, add); }
};

// Subcommands of a command (e.g. "bench paper", "bench robustness"), added to the parent's
// CLI11 app by the parent command itself (see add_subcommands_of).
struct Subcommand {
  std::string parent;
  int position;
  AddCommand add;
};
std::vector<Subcommand>& subcommand_table();

struct SubcommandRegistrar {
  SubcommandRegistrar(const char* parent, int position, AddCommand add) {
    subcommand_table().push_back({parent, position, add});
  }
};

// Adds every registered subcommand of `parent_name` to `parent`; returns (sub app, action)
// pairs so the parent can run the one that was parsed.
std::vector<std::pair<CLI::App*, Run>> add_subcommands_of(const std::string& parent_name,
                                                          CLI::App& parent);

// `omnitraj suite` (app/cmd_suite.cpp), registered there with OMNITRAJ_COMMAND like the others.
Run add_suite_command(CLI::App& app);

}  // namespace omnitraj::cli

#define OMNITRAJ_COMMAND(position, function) \
  static const ::omnitraj::cli::CommandRegistrar function##_registrar(position, function)
#define OMNITRAJ_SUBCOMMAND(parent, position, function) \
  static const ::omnitraj::cli::SubcommandRegistrar function##_registrar(parent, position, function)
