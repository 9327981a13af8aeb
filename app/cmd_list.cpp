// omnitraj list [--json]: every registered penalty, attitude map and solver, the solvers this
// build leaves out, and what it was built with of the optional libraries.
#include <algorithm>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/build_info.hpp"
#include "app/commands.hpp"
#include "attitude/attitude_map.hpp"
#include "penalties/penalty.hpp"
#include "solvers/solver.hpp"

namespace omnitraj::cli {

namespace {

template <class Registry>
nlohmann::json entries_json(const Registry& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& e : r.entries()) a.push_back({{"name", e.name}, {"description", e.description}});
  return a;
}

template <class Registry>
void print_entries(const char* title, const Registry& r) {
  std::cout << title << ":\n";
  std::size_t width = 18;  // the longest name (plugins may add long ones) and a space
  for (const auto& e : r.entries()) width = std::max(width, e.name.size() + 1);
  for (const auto& e : r.entries())
    std::cout << fmt::format("  {:<{}} {}\n", e.name, width, e.description);
}

}  // namespace

Run add_list_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("list", "List the registered penalties, attitude maps and solvers");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print the lists as JSON");
  return [json]() {
    if (*json) {
      nlohmann::json left_out = nlohmann::json::array();
      for (const auto& [name, what_it_takes] : solvers().left_out())
        left_out.push_back({{"name", name}, {"what_it_takes", what_it_takes}});
      nlohmann::json j{{"penalties", entries_json(penalties())},
                       {"attitude_maps", entries_json(attitude_maps())},
                       {"solvers", entries_json(solvers())},
                       {"solvers_not_built_in", left_out}};
      j.update(built_with_json());
      std::cout << j.dump(2) << "\n";
    } else {
      print_entries("penalties", penalties());
      print_entries("attitude maps", attitude_maps());
      print_entries("solvers", solvers());
      std::string left_out;
      for (const auto& entry : solvers().left_out())
        left_out += (left_out.empty() ? "" : ", ") + entry.first;
      if (!left_out.empty()) std::cout << "solvers not built in: " << left_out << "\n";
      std::cout << built_with_text() << "\n";
    }
    return 0;
  };
}

OMNITRAJ_COMMAND(90, add_list_command);

}  // namespace omnitraj::cli
