// The registries as lists of {name, description}, and plugin loading.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "attitude/attitude_map.hpp"
#include "bindings.hpp"
#include "penalties/penalty.hpp"
#include "plugins/plugin_loader.hpp"
#include "solvers/solver.hpp"

namespace py = pybind11;

namespace omnitraj::python {
namespace {

template <class R>
py::list entries_of(const R& registry) {
  py::list out;
  for (const auto& e : registry.entries()) {
    py::dict d;
    d["name"] = e.name;
    d["description"] = e.description;
    out.append(d);
  }
  return out;
}

}  // namespace

void add_registry(py::module_& m) {
  m.def("penalties", [] { return entries_of(omnitraj::penalties()); },
        "The registered penalty term types (plugins' too), as [{name, description}]");
  m.def("attitude_maps", [] { return entries_of(attitude_maps()); },
        "The registered attitude maps, as [{name, description}]");
  m.def("solvers", [] { return entries_of(solvers()); },
        "The registered solver backends, as [{name, description}]");
  m.def(
      "load_plugin",
      [](const std::string& path) {
        const LoadedPlugin& p = load_plugin(path);
        py::dict d;
        d["name"] = p.name;
        d["path"] = p.canonical_path;
        d["omnitraj_version"] = p.omnitraj_version;
        d["penalties"] = p.penalties;
        d["attitude_maps"] = p.attitude_maps;
        d["solvers"] = p.solvers;
        return d;
      },
      py::arg("path"),
      "Loads a plugin (a shared library built against omnitraj/plugin.hpp) and registers what it "
      "provides; loading one again is a no-op. Returns what it registered; raises InputError when "
      "it cannot be loaded.");
}

}  // namespace omnitraj::python
