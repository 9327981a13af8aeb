#include "app/build_info.hpp"

#include "core/build_config.hpp"

namespace omnitraj::cli {

std::string built_with_text() {
  std::string with, without;
  for (const build::OptionalLibrary* lib : build::kOptionalLibraries) {
    std::string& list = lib->built_in ? with : without;
    list += (list.empty() ? "" : ", ") + std::string(lib->name);
    if (lib->built_in) with += std::string(" ") + lib->version;
  }
  std::string text = "built with: " + (with.empty() ? "none of the optional libraries" : with);
  if (!without.empty()) text += "\nwithout: " + without;
  return text;
}

nlohmann::json built_with_json() {
  nlohmann::json with = nlohmann::json::object(), without = nlohmann::json::array();
  for (const build::OptionalLibrary* lib : build::kOptionalLibraries) {
    if (lib->built_in)
      with[lib->name] = lib->version;
    else
      without.push_back(lib->name);
  }
  return {{"built_with", with}, {"without", without}};
}

std::string left_out_command(const std::string& command) {
  if (command == "study" && !build::kSqlite.built_in)
    return "the study commands are not built in: " + std::string(build::kSqlite.what_it_takes);
  return "";
}

}  // namespace omnitraj::cli
