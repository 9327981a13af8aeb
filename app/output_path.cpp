#include "app/output_path.hpp"

#include <unistd.h>

#include <filesystem>

#include "core/error.hpp"

namespace omnitraj::cli {

void check_output_path(const std::string& path, const char* option) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("", option, "must name a file");
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw InputError(path, option, "the directory '" + dir.string() + "' does not exist");
  if (fs::is_directory(p)) throw InputError(path, option, "is a directory");
  // Permissions are known now; a full disk is found only when writing (and reported then,
  // nothing claimed). An existing file that is no regular one (/dev/null) is written into.
  std::error_code ec;
  if (fs::exists(p, ec)) {
    if (::access(path.c_str(), W_OK) != 0)
      throw InputError(path, option, "cannot be written (permission denied)");
  } else if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError(path, option, "the directory '" + dir.string() + "' is not writable");
  }
}

}  // namespace omnitraj::cli
