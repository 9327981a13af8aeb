#include "plugins/plugin_loader.hpp"

#include <dlfcn.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "plugins/builtins.hpp"
#include "core/error.hpp"
#include "plugins/plugin_api.hpp"

namespace omnitraj {
namespace {

namespace fs = std::filesystem;

struct LoaderState {
  std::mutex mutex;
  std::vector<std::unique_ptr<LoadedPlugin>> plugins;
  std::map<std::string, std::string> origin;  // "<kind> <name>" -> who registered it
};

LoaderState& state() {
  static LoaderState s;
  return s;
}

// "major.minor" of a version string, or "" when it is not one.
std::string major_minor(const char* version) {
  if (!version) return "";
  const std::string v(version);
  const auto first = v.find('.');
  if (first == std::string::npos) return "";
  const auto second = v.find('.', first + 1);
  return v.substr(0, second);
}

std::vector<std::string> split_items(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find(", ", start);
    items.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 2;
  }
  return items;
}

// The items of two layout texts that differ, as "plugin X vs omnitraj Y; ...".
std::string layout_difference(const std::string& plugin, const std::string& host) {
  const auto a = split_items(plugin), b = split_items(host);
  std::string out;
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i] : "-", y = i < b.size() ? b[i] : "-";
    if (x != y) out += (out.empty() ? "" : "; ") + fmt::format("plugin '{}' vs omnitraj '{}'", x, y);
  }
  return out;
}

// Stages a plugin's entries of one kind: no name twice, none already registered.
template <class Registry, class Entries>
void check_names(const Registry& registry, const Entries& entries, const LoaderState& s,
                 const std::function<void(const std::string&)>& fail) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string& name = entries[i].name;
    if (name.empty()) fail(fmt::format("it registers a {} with an empty name", registry.kind()));
    for (std::size_t k = 0; k < i; ++k)
      if (entries[k].name == name) fail(fmt::format("it registers {} '{}' twice", registry.kind(), name));
    if (registry.contains(name)) {
      auto it = s.origin.find(registry.kind() + " " + name);
      fail(fmt::format("{} '{}' is already registered ({}); a plugin cannot replace a registered "
                       "name, choose another one",
                       registry.kind(), name, it == s.origin.end() ? "built in" : it->second));
    }
  }
}

template <class Registry, class Entries>
std::vector<std::string> commit(Registry& registry, const Entries& entries,
                                const std::string& plugin_name, const std::string& who,
                                LoaderState& s) {
  std::vector<std::string> names;
  for (const auto& e : entries) {
    registry.add(e.name, e.factory, e.description + " [plugin " + plugin_name + "]");
    s.origin[registry.kind() + " " + e.name] = who;
    names.push_back(e.name);
  }
  return names;
}

}  // namespace

const LoadedPlugin& load_plugin(const std::string& path, const std::string& file,
                                const std::string& field) {
  register_builtins();
  const auto fail = [&](const std::string& why) {
    throw InputError(file, field, "cannot load plugin '" + path + "': " + why);
  };
  LoaderState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);

  if (path.empty()) fail("the path is empty");
  std::error_code ec;
  const fs::path p(path);
  if (!fs::exists(p, ec)) fail("the file does not exist");
  if (fs::is_directory(p, ec)) fail("it is a directory, not a shared library");
  const fs::path canonical = fs::canonical(p, ec);
  if (ec) fail("cannot resolve the path: " + ec.message());
  for (const auto& loaded : s.plugins)
    if (loaded->canonical_path == canonical.string()) return *loaded;

  // Never closed: once any of its code ran (static constructors included), the registries may
  // point into it. RTLD_NOW so that a missing symbol fails here, with a message, not later.
  void* handle = ::dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    fail(std::string("not a loadable shared library (") + (why ? why : "unknown error") + ")");
  }
  ::dlerror();
  void* symbol = ::dlsym(handle, OMNITRAJ_PLUGIN_ENTRY_NAME);
  if (!symbol) {
    fail("it is not an omnitraj plugin: it has no '" OMNITRAJ_PLUGIN_ENTRY_NAME
         "' entry point (a plugin defines it with OMNITRAJ_PLUGIN from plugins/plugin_api.hpp)");
  }
  const auto entry = reinterpret_cast<omnitraj_plugin_entry_fn>(symbol);
  const omnitraj_plugin_info* info = entry();
  if (!info) fail("its entry point returned no plugin information");

  // Only the first member is common to every ABI: read the rest once it matches.
  if (info->abi_version != OMNITRAJ_PLUGIN_ABI_VERSION) {
    fail(fmt::format("it was built for omnitraj plugin ABI {}, but this omnitraj ({}) has plugin "
                     "ABI {}: rebuild the plugin against this omnitraj",
                     info->abi_version, OMNITRAJ_VERSION_STRING, OMNITRAJ_PLUGIN_ABI_VERSION));
  }
  const std::string host_version = major_minor(OMNITRAJ_VERSION_STRING);
  if (major_minor(info->omnitraj_version) != host_version) {
    fail(fmt::format("it was built against omnitraj {}, but this is omnitraj {} (a plugin needs "
                     "the same major.minor version): rebuild the plugin against this omnitraj",
                     info->omnitraj_version ? info->omnitraj_version : "(unknown)",
                     OMNITRAJ_VERSION_STRING));
  }
  const std::string host_layout = plugin_detail::layout_text();
  const std::string plugin_layout = info->layout ? info->layout : "";
  if (plugin_layout != host_layout) {
    fail("it was compiled with a different layout of the types it shares with omnitraj (" +
         layout_difference(plugin_layout, host_layout) +
         "): build it with the same compiler, Eigen, nlohmann-json and flags as omnitraj "
         "(for example no -march=native unless omnitraj has it)");
  }
  if (!info->register_plugin) fail("its entry point has no registration function");
  const std::string name = info->name && *info->name ? info->name : canonical.filename().string();

  // The plugin registers into a staging host; nothing reaches the registries unless all of it
  // is acceptable, so a failed plugin leaves no half of itself behind.
  PluginHost host;
  std::string error;
  try {
    info->register_plugin(host);
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "an exception that is not a std::exception";
  }
  if (!error.empty()) fail("its registration failed: " + error);
  check_names(penalties(), host.penalties(), s, fail);
  check_names(attitude_maps(), host.attitude_maps(), s, fail);
  check_names(solvers(), host.solvers(), s, fail);

  auto loaded = std::make_unique<LoadedPlugin>();
  loaded->path = path;
  loaded->canonical_path = canonical.string();
  loaded->name = name;
  loaded->omnitraj_version = info->omnitraj_version;
  const std::string who = fmt::format("by plugin '{}' from {}", name, canonical.string());
  loaded->penalties = commit(penalties(), host.penalties(), name, who, s);
  loaded->attitude_maps = commit(attitude_maps(), host.attitude_maps(), name, who, s);
  loaded->solvers = commit(solvers(), host.solvers(), name, who, s);
  s.plugins.push_back(std::move(loaded));
  return *s.plugins.back();
}

void load_plugins(const std::vector<std::string>& paths, const std::string& file,
                  const std::string& field_prefix) {
  for (std::size_t i = 0; i < paths.size(); ++i)
    load_plugin(paths[i], file, field_prefix + "[" + std::to_string(i) + "]");
}

std::vector<LoadedPlugin> loaded_plugins() {
  LoaderState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  std::vector<LoadedPlugin> out;
  for (const auto& p : s.plugins) out.push_back(*p);
  return out;
}

}  // namespace omnitraj
