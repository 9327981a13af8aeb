// Penalty terms written in Python (omnitraj.Penalty, python/omnitraj/__init__.py). A class
// registered with register_penalty(name, cls) becomes a factory of the penalty registry like
// any C++ term: the Planner makes the term from the problem's parameters, and PythonTerm
// calls the instance's methods, taking the GIL for each sample (the solve runs without it).
// Each call costs a few microseconds: a term in Python is for trying an idea, a C++ plugin
// (docs/plugins.md) for using it. Whatever Python raises, and a value or gradient that is not
// finite, becomes an InputError naming the term that stops the solve; the planner reports it.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "bindings.hpp"
#include "core/error.hpp"
#include "penalties/penalty.hpp"
#include "verify/gradient_checker.hpp"
#include "planner/planner.hpp"

namespace py = pybind11;

namespace omnitraj::python {
namespace {

using Rows3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

py::list polytopes(const std::vector<ConvexPolytope>& list) {
  py::list out;
  for (const ConvexPolytope& p : list) out.append(py::make_tuple(p.normals, p.offsets));
  return out;
}

// What a Python term may know of the problem (PenaltyContext) as a plain object.
py::object context_object(const PenaltyContext& c) {
  py::object ns = py::module_::import("types").attr("SimpleNamespace")();
  Rows3 shape(c.vehicle.shape.size(), 3);
  for (std::size_t i = 0; i < c.vehicle.shape.size(); ++i) shape.row(i) = c.vehicle.shape[i];
  ns.attr("shape") = shape;
  ns.attr("mass") = c.vehicle.mass;
  ns.attr("inertia") = Mat3(c.vehicle.inertia);
  ns.attr("gravity") = c.gravity;
  ns.attr("corridor") = polytopes(c.corridor);
  ns.attr("shrunk") = polytopes(c.shrunk);
  ns.attr("safety_margin") = c.safety_margin;
  return ns;
}

unsigned needs_of(const py::object& instance, const std::string& name) {
  const py::object needs = instance.attr("needs");
  unsigned bits = 0;
  for (const py::handle& n : needs) {
    const std::string s = py::str(n);
    if (s == "attitude") bits |= kNeedAttitude;
    else if (s == "angular_velocity") bits |= kNeedAngularVelocity;
    else if (s == "angular_acceleration") bits |= kNeedAngularAcceleration;
    else if (s == "jerk") bits |= kNeedJerk;
    else if (s == "angular_jerk") bits |= kNeedAngularJerk;
    else
      throw InputError("", "penalty " + name + ".needs",
                       fmt::format("unknown need '{}' (known: attitude, angular_velocity, "
                                   "angular_acceleration, jerk, angular_jerk)", s));
  }
  return bits;
}

// The gradient fields a Python term may return, and where they go.
struct Field {
  const char* key;
  int rows, cols;
};
constexpr Field kFields[] = {{"p", 3, 1}, {"v", 3, 1}, {"a", 3, 1}, {"j", 3, 1},
                             {"R", 3, 3}, {"omega", 3, 1}, {"omega_dot", 3, 1},
                             {"omega_ddot", 3, 1}};
constexpr int kFieldCount = static_cast<int>(sizeof kFields / sizeof kFields[0]);

double* field_data(StateGradient& g, int k) {
  switch (k) {
    case 0: return g.p.data();
    case 1: return g.v.data();
    case 2: return g.a.data();
    case 3: return g.j.data();
    case 4: return g.R.data();
    case 5: return g.omega.data();
    case 6: return g.omega_dot.data();
    default: return g.omega_ddot.data();
  }
}

class PythonTerm final : public Penalty {
 public:
  PythonTerm(py::object instance, std::string name)
      : instance_(std::move(instance)), name_(std::move(name)) {
    needs_ = needs_of(instance_, name_);
    unit_ = py::str(instance_.attr("unit"));
    limit_ = instance_.attr("limit").cast<double>();
  }
  ~PythonTerm() override {
    py::gil_scoped_acquire gil;
    instance_ = py::object();
  }

  unsigned needs() const override { return needs_; }
  std::string unit() const override { return unit_; }
  double limit() const override { return limit_; }

  double evaluate(const SampleState& s, double scale, StateGradient& grad) const override {
    py::gil_scoped_acquire gil;
    double f = 0.0;
    try {
      const py::object r = instance_.attr("evaluate")(py::cast(s));
      const py::tuple pair = r.cast<py::tuple>();
      if (pair.size() != 2) fail(s, "evaluate must return (value, gradient dict)");
      f = pair[0].cast<double>();
      add_gradient(s, pair[1].cast<py::dict>(), scale, grad);
    } catch (const py::error_already_set& e) {
      fail(s, std::string("raised ") + e.what());
    } catch (const py::cast_error& e) {
      fail(s, std::string("returned something else than (value, {field: array}): ") + e.what());
    }
    if (!std::isfinite(f)) fail(s, fmt::format("returned the value {}", f));
    return f;
  }

  // The hard-constrained form: residual_count(polytope) and residuals(state) -> (r, rows)
  // with rows[k] a gradient dict of r[k] (the base class has none).
  int residual_count(int polytope) const override {
    py::gil_scoped_acquire gil;
    try {
      return instance_.attr("residual_count")(polytope).cast<int>();
    } catch (const py::error_already_set& e) {
      throw InputError("", "penalty " + name_, std::string("residual_count raised ") + e.what());
    }
  }

  void residuals(const SampleState& s, double* r, StateGradient* rows) const override {
    py::gil_scoped_acquire gil;
    try {
      const int n = instance_.attr("residual_count")(s.polytope).cast<int>();
      const py::tuple out = instance_.attr("residuals")(py::cast(s)).cast<py::tuple>();
      if (out.size() != 2) fail(s, "residuals must return (values, [gradient dict per value])");
      const VecX values = out[0].cast<VecX>();
      if (values.size() != n)
        fail(s, fmt::format("residuals returned {} values, residual_count says {}",
                            values.size(), n));
      if (!values.allFinite()) fail(s, "returned a residual that is not finite");
      for (int k = 0; k < n; ++k) r[k] = values[k];
      if (!rows) return;
      const py::list grads = out[1].cast<py::list>();
      if (static_cast<int>(grads.size()) != n)
        fail(s, fmt::format("residuals returned {} gradients for {} values", grads.size(), n));
      for (int k = 0; k < n; ++k) add_gradient(s, grads[k].cast<py::dict>(), 1.0, rows[k]);
    } catch (const py::error_already_set& e) {
      fail(s, std::string("residuals raised ") + e.what());
    } catch (const py::cast_error& e) {
      fail(s, std::string("residuals returned something else than (values, [{field: array}]): ") +
                  e.what());
    }
  }

  double violation(const SampleState& s) const override {
    py::gil_scoped_acquire gil;
    double v = 0.0;
    try {
      v = instance_.attr("violation")(py::cast(s)).cast<double>();
    } catch (const py::error_already_set& e) {
      fail(s, std::string("violation raised ") + e.what());
    }
    return v;
  }

 private:
  // grad += scale * the dict's fields.
  void add_gradient(const SampleState& s, const py::dict& g, double scale,
                    StateGradient& grad) const {
    for (const auto& [key, value] : g) {
      const std::string k = py::str(key);
      int field = -1;
      for (int i = 0; i < kFieldCount; ++i)
        if (k == kFields[i].key) field = i;
      if (field < 0)
        fail(s, fmt::format("returned an unknown gradient field '{}' (known: p, v, a, j, R, "
                            "omega, omega_dot, omega_ddot)", k));
      if (kFields[field].cols == 3) {
        const Mat3 d = value.cast<Mat3>();
        if (!d.allFinite()) fail(s, fmt::format("returned a gradient '{}' that is not finite", k));
        grad.R += scale * d;
      } else {
        const Vec3 d = value.cast<Vec3>();
        if (!d.allFinite()) fail(s, fmt::format("returned a gradient '{}' that is not finite", k));
        Eigen::Map<Vec3>(field_data(grad, field)) += scale * d;
      }
    }
  }

  [[noreturn]] void fail(const SampleState& s, const std::string& what) const {
    throw InputError("", "penalty " + name_,
                     fmt::format("the Python term {} at t = {:.3f} s (piece {})", what, s.t,
                                 s.piece));
  }

  py::object instance_;
  std::string name_;
  unsigned needs_ = 0;
  std::string unit_;
  double limit_ = 0.0;
};

}  // namespace

void add_penalty(py::module_& m) {
  py::class_<SampleState>(m, "SampleState",
                          "One sampled state as a term sees it (world frame, SI units)")
      .def_readonly("t", &SampleState::t)
      .def_readonly("piece", &SampleState::piece)
      .def_readonly("polytope", &SampleState::polytope)
      .def_readonly("p", &SampleState::p)
      .def_readonly("v", &SampleState::v)
      .def_readonly("a", &SampleState::a)
      .def_readonly("j", &SampleState::j, "only when the term needs 'jerk'")
      .def_readonly("q", &SampleState::q, "[w, x, y, z]; only when it needs 'attitude'")
      .def_readonly("R", &SampleState::R, "body -> world; only when it needs 'attitude'")
      .def_readonly("omega", &SampleState::omega, "only when it needs 'angular_velocity'")
      .def_readonly("omega_dot", &SampleState::omega_dot,
                    "only when it needs 'angular_acceleration'")
      .def_readonly("omega_ddot", &SampleState::omega_ddot,
                    "angular jerk; only when it needs 'angular_jerk'");

  m.def(
      "_register_penalty",
      [](const std::string& name, py::object cls, const std::string& description) {
        if (omnitraj::penalties().contains(name))
          throw InputError("", "name", fmt::format("a penalty '{}' is already registered", name));
        // The registry lives as long as the process: so does the class it calls.
        auto* keep = new py::object(std::move(cls));
        omnitraj::penalties().add(
            name,
            [keep, name](const Params& params, const PenaltyContext& context)
                -> std::unique_ptr<Penalty> {
              py::gil_scoped_acquire gil;
              try {
                const py::object instance =
                    (*keep)(py::module_::import("json").attr("loads")(params.json().dump()),
                            context_object(context));
                return std::make_unique<PythonTerm>(instance, name);
              } catch (const py::error_already_set& e) {
                throw InputError(params.file(), params.path(),
                                 fmt::format("the Python term '{}' could not be made: {}", name,
                                             e.what()));
              }
            },
            description);
      },
      py::arg("name"), py::arg("cls"), py::arg("description"));

  m.def(
      "check",
      [](const ProblemSpec& spec, int along, int random, unsigned seed, double tolerance) {
        Planner planner(spec);
        testing::ProblemCheckOptions options;
        options.along = along;
        options.random = random;
        options.seed = seed;
        options.tolerance = tolerance;
        const testing::ProblemCheck report = testing::check_problem(planner, options);
        py::dict out;
        out["ok"] = report.ok();
        out["attitude_map"] = report.attitude_map;
        py::dict terms;
        const auto names = term_names(spec.penalties);
        for (std::size_t i = 0; i < report.terms.size(); ++i) {
          const auto& t = report.terms[i];
          py::dict d;
          d["type"] = t.term;
          d["ok"] = t.ok();
          d["exercised"] = t.exercised();
          d["worst_relative_error"] = t.worst_error;
          d["where"] = t.worst_where;
          d["analytic"] = t.worst_analytic;
          d["numeric"] = t.worst_numeric;
          d["active"] = t.active;
          d["states"] = t.points;
          d["faults"] = t.faults;
          terms[py::str(i < names.size() ? names[i] : t.term)] = d;
        }
        out["terms"] = terms;
        return out;
      },
      py::arg("problem"), py::arg("along") = 48, py::arg("random") = 48, py::arg("seed") = 1,
      py::arg("tolerance") = 1e-5,
      "`omnitraj check`: every term's gradient against finite differences on states along the "
      "initial guess and near them (Python terms too); {ok, terms: {name: {...}}}");
}

}  // namespace omnitraj::python
