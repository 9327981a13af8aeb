// What this omnitraj was built with of the optional libraries (NLopt, Ipopt, Ceres, SQLite;
// cmake/omnitrajOptionalDeps.cmake), for `omnitraj --version` and `omnitraj list`, and the
// error for a command that is not built in.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace omnitraj::cli {

// "built with: nlopt 2.7.1, ipopt 3.11.9, ceres 2.1.0, sqlite 3.40.1", and when some library
// is not built in, a second line "without: ceres, sqlite". No trailing newline.
std::string built_with_text();

// {"built_with": {"nlopt": "2.7.1", ...}, "without": ["ceres", ...]}
nlohmann::json built_with_json();

// The error for the command word `command` when this build leaves that command out ("study"
// without SQLite), or "" when it does not.
std::string left_out_command(const std::string& command);

}  // namespace omnitraj::cli
