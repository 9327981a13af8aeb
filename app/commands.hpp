// The omnitraj subcommands. Each registers its options on the CLI11 app and returns the
// process exit status: 0 success, 1 no acceptable result, 2 bad input.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace omnitraj::cli {

using Run = std::function<int()>;

Run add_plan_command(CLI::App& app);
Run add_list_command(CLI::App& app);
Run add_demo_command(CLI::App& app);

}  // namespace omnitraj::cli
