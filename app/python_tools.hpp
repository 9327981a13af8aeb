// Finding what the figures need: an interpreter that imports matplotlib and numpy, and our
// plotting scripts in tools/ (the demo's trajectory figures, the study report's figures).
#pragma once

#include <string>
#include <vector>

namespace omnitraj::cli {

std::string shell_quoted(const std::string& s);  // for /bin/sh

// The first Python that imports matplotlib and numpy: $OMNITRAJ_PYTHON, Debian's
// /usr/bin/python3 (where python3-matplotlib installs), then python3 on PATH. Empty when none
// does; `tried` lists the candidates asked.
std::string find_python(std::vector<std::string>& tried);

// tools/<name>: $<env_var>, next to the build folder holding this program
// (build*/bin/omnitraj -> tools/), under $OMNITRAJ_SOURCE_DIR, or under the current directory.
// Empty when none is a file.
std::string find_tool_script(const std::string& name, const char* env_var);

}  // namespace omnitraj::cli
