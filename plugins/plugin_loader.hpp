// Loading plugins (shared libraries with an OMNITRAJ_PLUGIN entry point, plugins/plugin_api.hpp)
// into the process-wide registries. Every failure is an InputError that names the plugin file:
// a missing file, a file that is not a loadable library, a library without the entry point, a
// plugin built for another omnitraj (ABI, version or type layout), a registration that throws,
// and a name that is already registered (built in or by another plugin). A plugin that fails
// registers nothing. Libraries are never unloaded: their code backs registered factories.
#pragma once

#include <string>
#include <vector>

namespace omnitraj {

struct LoadedPlugin {
  std::string path;              // as given
  std::string canonical_path;    // the file it resolved to (loading it again is a no-op)
  std::string name;              // the plugin's own name
  std::string omnitraj_version;  // the version it was built against
  std::vector<std::string> penalties, attitude_maps, solvers;  // the names it registered
};

// Loads the plugin at `path` once per process (a second call with the same file returns the
// first load). Errors are InputError(file, field, "cannot load plugin '<path>': ..."), with
// `file` and `field` saying where the path came from: ("", "--plugin") for the command line,
// (problem file, "plugins[2]") for a problem. Calls register_builtins() first, so built-in
// names are known when clashes are checked. Thread-safe.
const LoadedPlugin& load_plugin(const std::string& path, const std::string& file = "",
                                const std::string& field = "--plugin");

// Loads each path in turn; path i is named by field "<field_prefix>[i]".
void load_plugins(const std::vector<std::string>& paths, const std::string& file,
                  const std::string& field_prefix);

// Every plugin loaded so far, in loading order.
std::vector<LoadedPlugin> loaded_plugins();

}  // namespace omnitraj
