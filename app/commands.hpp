// The omnitraj subcommands. Each app/cmd_*.cpp registers itself with OMNITRAJ_COMMAND, so a new
// command is one new file. A command adds its options to the CLI11 app and returns the action,
// whose result is the process exit status: 0 success, 1 no acceptable result, 2 bad input.
#pragma once

#include <functional>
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

}  // namespace omnitraj::cli

#define OMNITRAJ_COMMAND(position, function) \
  static const ::omnitraj::cli::CommandRegistrar function##_registrar(position, function)
