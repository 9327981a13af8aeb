#include "io/vehicle_file.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/problem_reader.hpp"

namespace omnitraj {

Vehicle read_vehicle_file(const std::string& path) {
  const nlohmann::json doc = read_json_file(path);
  const std::string base = std::filesystem::path(path).parent_path().string();
  if (doc.is_object() && doc.contains("format")) return read_problem_file(path).vehicle;
  if (doc.is_object() && doc.contains("vehicle")) {
    if (doc.size() != 1)
      throw InputError(path, "", "a vehicle file with \"vehicle\" holds nothing else");
    return parse_vehicle(doc["vehicle"], path, base);
  }
  return parse_vehicle(doc, path, base);
}

}  // namespace omnitraj
