// --front-end grid|se3|auto and the SE(3) search's options, shared by `corridor`, `demo`,
// `bench paper`, `bench worlds` and `study` (frontend/pipeline.hpp has what each front end does).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "frontend/pipeline.hpp"

namespace omnitraj::cli {

struct FrontEndArgs {
  std::string front_end = "grid";
};

// `default_front_end`: what the command uses when the option is not given.
void add_front_end_options(CLI::App* cmd, FrontEndArgs& args, FrontendOptions& options,
                           const std::string& default_front_end = "grid");

// Checks the choices (InputError naming the option) and sets options.front_end.
void resolve_front_end(const FrontEndArgs& args, FrontendOptions& options);

// One line for the terminal: which front end served, its path's length and turns, its time.
std::string describe_front_end(const FrontendResult& r);

}  // namespace omnitraj::cli
