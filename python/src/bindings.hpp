// The parts of the `omnitraj._omnitraj` extension module, one file each (docs/python.md).
#pragma once

#include <pybind11/pybind11.h>

namespace omnitraj::python {

void add_errors(pybind11::module_& m);      // InputError and the translation of ours
void add_problem(pybind11::module_& m);     // Problem: files, JSON, terms, settings, arrays
void add_trajectory(pybind11::module_& m);  // Trajectory: state(t), sample(ts), pieces
void add_plan(pybind11::module_& m);        // plan() and PlanResult
void add_registry(pybind11::module_& m);    // the registries and load_plugin
void add_penalty(pybind11::module_& m);     // terms written in Python, and check()
void add_frontend(pybind11::module_& m);    // maps and corridors

}  // namespace omnitraj::python
