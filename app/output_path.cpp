#include "app/output_path.hpp"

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
}

}  // namespace omnitraj::cli
