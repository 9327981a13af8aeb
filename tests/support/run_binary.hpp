// Running the real `omnitraj` program from a test: a temporary folder, the binary's path, and
// one call that captures exit status, stdout and stderr.
#pragma once

#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "support/temp_dir.hpp"

namespace omnitraj::testing {

// $OMNITRAJ_BIN_DIR/omnitraj, else next to this test executable (both land in build/bin).
inline std::string omnitraj_binary() {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("OMNITRAJ_BIN_DIR"); dir && *dir)
    return (fs::path(dir) / "omnitraj").string();
  return (fs::read_symlink("/proc/self/exe").parent_path() / "omnitraj").string();
}

// The repository root (ctest sets OMNITRAJ_SOURCE_DIR; else relative to the build folder).
inline std::string source_dir() {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("OMNITRAJ_SOURCE_DIR"); dir && *dir) return dir;
  return (fs::read_symlink("/proc/self/exe").parent_path() / ".." / "..").string();
}

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs `[env] omnitraj <args>` through the shell with stdout and stderr captured in `dir`.
inline CliRun run_omnitraj(const TempDir& dir, const std::string& args,
                           const std::string& env = "") {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const std::string cmd = (env.empty() ? "" : env + " ") + shell_quote(omnitraj_binary()) + " " +
                          args + " >" + shell_quote(out) + " 2>" + shell_quote(err);
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace omnitraj::testing
