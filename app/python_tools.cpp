#include "app/python_tools.hpp"

#include <cstdlib>
#include <filesystem>

namespace omnitraj::cli {

namespace fs = std::filesystem;

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string find_python(std::vector<std::string>& tried) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("OMNITRAJ_PYTHON")) candidates.emplace_back(env);
  candidates.insert(candidates.end(), {"/usr/bin/python3", "python3"});
  for (const auto& py : candidates) {
    tried.push_back(py);
    const std::string probe = shell_quoted(py) + " -c 'import matplotlib, numpy' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return py;
  }
  return "";
}

std::string find_tool_script(const std::string& name, const char* env_var) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv(env_var)) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path().parent_path() / "tools" / name);
  if (const char* src = std::getenv("OMNITRAJ_SOURCE_DIR")) candidates.push_back(fs::path(src) / "tools" / name);
  candidates.push_back(fs::path("tools") / name);
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return c.string();
  return "";
}

}  // namespace omnitraj::cli
