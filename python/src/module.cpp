// The extension module behind the `omnitraj` Python package (python/omnitraj/__init__.py).
#include "bindings.hpp"

PYBIND11_MODULE(_omnitraj, m) {
  m.doc() = "omnitraj: collision-free 6-DoF trajectories for omnidirectional aerial vehicles";
  omnitraj::python::add_errors(m);
  omnitraj::python::add_registry(m);
  omnitraj::python::add_problem(m);
  omnitraj::python::add_trajectory(m);
  omnitraj::python::add_plan(m);
  omnitraj::python::add_penalty(m);
  omnitraj::python::add_frontend(m);
}
