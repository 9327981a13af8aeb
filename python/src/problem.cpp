// omnitraj.Problem: a ProblemSpec. Read from a file or JSON text (the reader's checks and
// messages, as the CLI's), written back the same way; terms by name; settings through the
// reader's rules (a bad value raises the InputError the file would); numpy arrays for the
// body, the boundary states and the corridor.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "problem/problem_spec.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace omnitraj::python {
namespace {

// Python value -> JSON through the json module: dicts, lists, numbers, strings, numpy
// arrays (tolist) alike.
json to_json(const py::handle& value) {
  py::object v = py::reinterpret_borrow<py::object>(value);
  if (py::hasattr(v, "tolist")) v = v.attr("tolist")();
  const std::string text = py::module_::import("json").attr("dumps")(v).cast<std::string>();
  return json::parse(text);
}

py::object to_python(const json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

std::string name_of(const ProblemSpec& p) { return p.source.empty() ? "<problem>" : p.source; }

// The spec's settings with `changes`, by the reader's rules.
Settings settings_with(const ProblemSpec& p, const json& changes) {
  json settings = problem_to_json(p)["settings"];
  for (auto it = changes.begin(); it != changes.end(); ++it) settings[it.key()] = *it;
  return parse_settings(settings, name_of(p));
}

py::list polytopes_of(const ProblemSpec& p) {
  py::list out;
  for (const PolytopeSpec& poly : p.corridor) out.append(py::make_tuple(poly.A, poly.b));
  return out;
}

}  // namespace

void add_problem(py::module_& m) {
  py::class_<BoundaryState>(m, "BoundaryState",
                            "Start or goal: position, attitude [w, x, y, z], velocity, "
                            "acceleration, jerk, angular_velocity (world frame)")
      .def(py::init<>())
      .def_readwrite("position", &BoundaryState::position)
      .def_readwrite("attitude", &BoundaryState::attitude)
      .def_readwrite("velocity", &BoundaryState::velocity)
      .def_readwrite("acceleration", &BoundaryState::acceleration)
      .def_readwrite("jerk", &BoundaryState::jerk)
      .def_readwrite("angular_velocity", &BoundaryState::angular_velocity);

  py::class_<ProblemSpec>(m, "Problem",
                          "A planning problem (omnitraj-problem/1): vehicle, start and goal, "
                          "corridor, penalty terms, settings")
      .def(py::init<>())
      .def_static("from_file", &read_problem_file, py::arg("path"),
                  "Reads a problem file with the program's checks; loads none of its plugins "
                  "(plan() does). Raises InputError naming the file and field.")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& name, const std::string& base_dir) {
            return parse_problem(parse_json_text(text, name), name, base_dir);
          },
          py::arg("text"), py::arg("name") = "<string>", py::arg("base_dir") = "",
          "Parses a problem from JSON text; `name` names it in messages, relative plugin paths "
          "resolve against `base_dir`.")
      .def("to_json", [](const ProblemSpec& p) { return problem_to_json(p).dump(1); },
           "The problem as omnitraj-problem/1 JSON text (terms made in code are left out)")
      .def(
          "write", [](const ProblemSpec& p, const std::string& path) { write_problem(path, p); },
          py::arg("path"), "Writes the problem file (atomically)")
      .def_readwrite("source", &ProblemSpec::source, "the file name used in messages")
      .def_readwrite("gravity", &ProblemSpec::gravity)
      .def_readwrite("start", &ProblemSpec::start)
      .def_readwrite("goal", &ProblemSpec::goal)
      .def_property(
          "mass", [](const ProblemSpec& p) { return p.vehicle.mass; },
          [](ProblemSpec& p, double m) { p.vehicle.mass = m; })
      .def_property(
          "inertia", [](const ProblemSpec& p) { return Mat3(p.vehicle.inertia); },
          [](ProblemSpec& p, const Mat3& J) { p.vehicle.inertia = J; }, "body frame, kg m^2")
      .def_property(
          "shape",
          [](const ProblemSpec& p) {
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V(p.vehicle.shape.size(), 3);
            for (std::size_t i = 0; i < p.vehicle.shape.size(); ++i) V.row(i) = p.vehicle.shape[i];
            return V;
          },
          [](ProblemSpec& p, const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& V) {
            p.vehicle.shape.clear();
            for (int i = 0; i < V.rows(); ++i) p.vehicle.shape.push_back(V.row(i).transpose());
          },
          "the body's vertices, N x 3, body frame, m")
      .def_property(
          "corridor", &polytopes_of,
          [](ProblemSpec& p, const std::vector<std::pair<Planes, VecX>>& polytopes) {
            std::vector<PolytopeSpec> c;
            for (std::size_t k = 0; k < polytopes.size(); ++k) {
              if (polytopes[k].first.rows() != polytopes[k].second.size())
                throw InputError(name_of(p), fmt::format("corridor[{}]", k),
                                 fmt::format("A has {} rows but b {} entries",
                                             polytopes[k].first.rows(),
                                             polytopes[k].second.size()));
              c.push_back({polytopes[k].first, polytopes[k].second});
            }
            p.corridor = std::move(c);
          },
          "the polytopes {p : A p <= b}, as a list of (A (n x 3), b (n)) pairs")
      .def_readwrite("plugins", &ProblemSpec::plugins)
      // Terms.
      .def("term_names", [](const ProblemSpec& p) { return term_names(p.penalties); },
           "The terms' names, in order")
      .def(
          "terms",
          [](const ProblemSpec& p) {
            py::list out;
            const auto names = term_names(p.penalties);
            for (std::size_t i = 0; i < p.penalties.size(); ++i) {
              const TermSpec& t = p.penalties[i];
              py::dict d;
              d["name"] = names[i];
              d["type"] = t.type;
              d["weight"] = t.weight;
              d["enabled"] = t.enabled;
              d["params"] = to_python(t.params);
              out.append(d);
            }
            return out;
          },
          "The terms as [{name, type, weight, enabled, params}]")
      .def(
          "add_term",
          [](ProblemSpec& p, const std::string& type, double weight, const std::string& name,
             const py::kwargs& params) {
            json j = json::object();
            for (const auto& [k, v] : params) j[k.cast<std::string>()] = to_json(v);
            TermSpec& t = p.add_term(type, weight, j);
            if (!name.empty()) {
              if (p.has_term(name))
                throw InputError(name_of(p), "penalties.name",
                                 fmt::format("the name '{}' is taken", name));
              t.name = name;
            }
            return term_names(p.penalties).back();
          },
          py::arg("type"), py::arg("weight") = 1.0, py::arg("name") = "",
          "Adds a term of a registered type with its own parameters as keywords "
          "(add_term('velocity', 1e4, max=0.8)); returns its name. The type and parameters are "
          "checked when a Planner is made (plan()).")
      .def("remove_term", &ProblemSpec::remove_term, py::arg("name"))
      .def("set_weight", &ProblemSpec::set_weight, py::arg("name"), py::arg("weight"))
      .def("set_enabled", &ProblemSpec::set_enabled, py::arg("name"), py::arg("enabled"))
      // Settings.
      .def_property_readonly(
          "settings", [](const ProblemSpec& p) { return to_python(problem_to_json(p)["settings"]); },
          "The settings as a dict (a copy: change them with set())")
      .def(
          "set",
          [](ProblemSpec& p, const py::kwargs& values) {
            json changes = json::object();
            for (const auto& [k, v] : values) changes[k.cast<std::string>()] = to_json(v);
            p.settings = settings_with(p, changes);
          },
          "Changes settings by keyword (set(samples_per_piece=8, solver='ipopt')), checked by the "
          "problem reader's rules: a bad one raises InputError for settings.<key> and changes "
          "nothing.");
}

}  // namespace omnitraj::python
