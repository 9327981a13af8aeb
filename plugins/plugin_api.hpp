// The one header a plugin includes. A plugin is a shared library (build it with
// omnitraj_add_plugin from the installed CMake package) that defines its entry point with
// OMNITRAJ_PLUGIN and registers penalty terms, attitude maps or solvers through the host:
//
//   #include "plugins/plugin_api.hpp"
//   OMNITRAJ_PLUGIN("my_terms", host) {
//     host.add_penalty("altitude_floor", [](const omnitraj::Params& p,
//                                           const omnitraj::PenaltyContext&) { ... },
//                      "p_z >= min (m)");
//   }
//
// The host (plugins/plugin_loader.hpp) reads the plain C struct the entry point returns before it
// calls any C++ in the plugin, and refuses the plugin unless it was built against the same
// plugin ABI, the same omnitraj major.minor version and the same layout of the shared types
// (a plugin compiled with other flags, e.g. -march=native changing Eigen's alignment, would
// otherwise corrupt memory instead of failing). Names are staged: the loader adds them to the
// registries only when none clashes with a registered one. See docs/plugins.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "attitude/attitude_map.hpp"
#include "core/params.hpp"
#include "penalties/penalty.hpp"
#include "solvers/solver.hpp"

// The omnitraj version this header belongs to (CMake checks it against project(VERSION)).
#define OMNITRAJ_VERSION_MAJOR 0
#define OMNITRAJ_VERSION_MINOR 1
#define OMNITRAJ_VERSION_PATCH 0
#define OMNITRAJ_VERSION_STRING "0.1.0"

// Changes whenever anything a plugin sees changes in a binary-incompatible way (the classes in
// penalty.hpp, attitude_map.hpp, solver.hpp, registry.hpp, params.hpp, the PluginHost or the
// info struct below after its first member). Every omnitraj minor release may change it.
// (3: the Vehicle holds its actuators; 4: attitude maps may give the angular jerk, and the
// sampled state carries it; 5: an attitude map is two passes, forward and backward, over a
// SigmaJet at an AttitudeOrder; 6: penalties may bound their violation between samples and
// attitude maps |omega| over an interval, for the certificate. tests/plugins/CMakeLists.txt
// reads the number off the next line.)
#define OMNITRAJ_PLUGIN_ABI_VERSION 6

// The symbol the loader looks up.
#define OMNITRAJ_PLUGIN_ENTRY_NAME "omnitraj_plugin_entry"

namespace omnitraj {

// What a plugin registers; the loader commits it to the registries after checking the names.
class PluginHost {
 public:
  void add_penalty(std::string name, PenaltyRegistry::Factory factory, std::string description) {
    penalties_.push_back({std::move(name), std::move(description), std::move(factory)});
  }
  void add_attitude_map(std::string name, AttitudeMapRegistry::Factory factory,
                        std::string description) {
    attitude_maps_.push_back({std::move(name), std::move(description), std::move(factory)});
  }
  void add_solver(std::string name, SolverRegistry::Factory factory, std::string description) {
    solvers_.push_back({std::move(name), std::move(description), std::move(factory)});
  }

  const std::vector<PenaltyRegistry::Entry>& penalties() const { return penalties_; }
  const std::vector<AttitudeMapRegistry::Entry>& attitude_maps() const { return attitude_maps_; }
  const std::vector<SolverRegistry::Entry>& solvers() const { return solvers_; }

 private:
  std::vector<PenaltyRegistry::Entry> penalties_;
  std::vector<AttitudeMapRegistry::Entry> attitude_maps_;
  std::vector<SolverRegistry::Entry> solvers_;
};

namespace plugin_detail {

// The sizes of the types both sides share and the toolchain settings that change them, as
// text. `static` on purpose: each side must run its OWN copy (an inline function could be
// bound to the host's definition by the dynamic linker, which would make the check vacuous).
[[maybe_unused]] static const char* layout_text() {
  static char text[512];
  if (text[0] != '\0') return text;
#if defined(_GLIBCXX_USE_CXX11_ABI)
  const int cxx11_abi = _GLIBCXX_USE_CXX11_ABI;
#else
  const int cxx11_abi = -1;
#endif
  std::snprintf(
      text, sizeof text,
      "SampleState %zu/%zu, StateGradient %zu/%zu, PenaltyContext %zu, Vehicle %zu, "
      "AttitudeState %zu/%zu, AttitudeCache %zu, AttitudeBounds %zu, Params %zu, PluginHost %zu, string %zu, "
      "function %zu, json %zu, eigen %d.%d.%d align %d, json %d.%d, cxx11 abi %d",
      sizeof(SampleState), alignof(SampleState), sizeof(StateGradient), alignof(StateGradient),
      sizeof(PenaltyContext), sizeof(Vehicle), sizeof(AttitudeState), alignof(AttitudeState),
      sizeof(AttitudeCache), sizeof(AttitudeBounds), sizeof(Params), sizeof(PluginHost), sizeof(std::string),
      sizeof(PenaltyRegistry::Factory), sizeof(nlohmann::json), EIGEN_WORLD_VERSION,
      EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, static_cast<int>(EIGEN_MAX_STATIC_ALIGN_BYTES),
      NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, cxx11_abi);
  return text;
}

}  // namespace plugin_detail
}  // namespace omnitraj

extern "C" {

// What the entry point returns. `abi_version` stays the first member in every ABI version, so
// the loader can read it from any plugin; the rest is read only when it matches.
struct omnitraj_plugin_info {
  std::uint32_t abi_version;     // OMNITRAJ_PLUGIN_ABI_VERSION the plugin was built with
  const char* omnitraj_version;  // OMNITRAJ_VERSION_STRING the plugin was built against
  const char* layout;            // plugin_detail::layout_text() on the plugin's side
  const char* name;              // the plugin's name, for messages and `omnitraj list`
  void (*register_plugin)(omnitraj::PluginHost& host);
};

typedef const omnitraj_plugin_info* (*omnitraj_plugin_entry_fn)(void);
}

#if defined(_WIN32)
#define OMNITRAJ_PLUGIN_EXPORT __declspec(dllexport)
#else
#define OMNITRAJ_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

// Defines the entry point of a plugin called `plugin_name` (a string literal); the block that
// follows is the registration function, with `host` (a PluginHost&) in scope:
//   OMNITRAJ_PLUGIN("my_terms", host) { host.add_penalty(...); }
// Use it once per plugin library.
#define OMNITRAJ_PLUGIN(plugin_name, host)                                              \
  static void omnitraj_plugin_register_(::omnitraj::PluginHost& host);                 \
  extern "C" OMNITRAJ_PLUGIN_EXPORT const omnitraj_plugin_info* omnitraj_plugin_entry(  \
      void) {                                                                           \
    static const omnitraj_plugin_info info{                                             \
        OMNITRAJ_PLUGIN_ABI_VERSION, OMNITRAJ_VERSION_STRING,                            \
        ::omnitraj::plugin_detail::layout_text(), plugin_name, &omnitraj_plugin_register_}; \
    return &info;                                                                       \
  }                                                                                     \
  static void omnitraj_plugin_register_(::omnitraj::PluginHost& host)
