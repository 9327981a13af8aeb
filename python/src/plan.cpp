// omnitraj.plan() and PlanResult: the CLI's `plan` as a function. The problem's plugins are
// loaded and the names checked as `omnitraj plan` does; the solve runs without the GIL (other
// Python threads go on), and Ctrl-C stops it after the current iteration with the best
// trajectory so far, as in the CLI (the result says `interrupted`).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <memory>
#include <mutex>

#include <signal.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "attitude/attitude_map.hpp"
#include "bindings.hpp"
#include "core/error.hpp"
#include "io/problem_reader.hpp"
#include "io/trajectory_writer.hpp"
#include "planner/planner.hpp"
#include "solvers/solver.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace omnitraj::python {
namespace {

struct PyPlanResult {
  std::shared_ptr<Planner> planner;  // the model the result refers to
  PlanResult result;
  bool interrupted = false;
};

py::object to_python(const json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// Ctrl-C during a solve: our SIGINT handler sets a flag the iteration callback reads, so the
// solve never waits for the GIL (taking it from a busy Python thread costs up to the switch
// interval, 5 ms, each time). Installed for the solves in progress, the previous handler (Python's
// KeyboardInterrupt) restored after the last one; a Ctrl-C stops every solve in progress.
std::atomic<bool> interrupt_requested{false};
extern "C" void on_interrupt(int) { interrupt_requested.store(true); }

class InterruptGuard {
 public:
  InterruptGuard() {
    std::lock_guard<std::mutex> lock(mutex());
    if (users()++ > 0) return;
    interrupt_requested.store(false);
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous());
  }
  ~InterruptGuard() {
    std::lock_guard<std::mutex> lock(mutex());
    if (--users() == 0) sigaction(SIGINT, &previous(), nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& users() {
    static int n = 0;
    return n;
  }
  static struct sigaction& previous() {
    static struct sigaction p {};
    return p;
  }
};

PyPlanResult plan(ProblemSpec spec, const std::string& solver, const std::string& attitude_map) {
  load_problem_plugins(spec);
  override_solver_and_map(spec, solver, attitude_map, "solver", "attitude_map");
  PyPlanResult out;
  out.planner = std::make_shared<Planner>(std::move(spec));
  {
    py::gil_scoped_release nogil;
    InterruptGuard guard;
    out.result = out.planner->plan(
        [](const IterationInfo&) { return !interrupt_requested.load(); });
    out.interrupted = interrupt_requested.load();
  }
  return out;
}

}  // namespace

void add_plan(py::module_& m) {
  py::class_<PyPlanResult>(m, "PlanResult", "What plan() returns")
      .def_property_readonly("status",
                             [](const PyPlanResult& r) { return to_string(r.result.summary.status); })
      .def_property_readonly("verified", [](const PyPlanResult& r) { return r.result.usable(); },
                             "the dense check passed (the CLI's exit status 0)")
      .def_property_readonly("certified",
                             [](const PyPlanResult& r) { return r.result.certified(); },
                             "verified, and certified between samples: the body in the corridor "
                             "and every enabled term within its tolerance at every instant")
      .def_property_readonly(
          "certificate",
          [](const PyPlanResult& r) -> py::object {
            if (!r.result.certificate.computed) return py::none();
            return to_python(certificate_to_json(r.result.certificate, r.planner->model()));
          },
          "the certificate as in the trajectory file, or None when it was not computed (the "
          "plan was not verified)")
      .def_property_readonly("message",
                             [](const PyPlanResult& r) { return r.result.summary.message; })
      .def_property_readonly("solver", [](const PyPlanResult& r) { return r.result.solver; })
      .def_property_readonly("attitude_map",
                             [](const PyPlanResult& r) { return r.result.attitude_map; })
      .def_property_readonly("iterations",
                             [](const PyPlanResult& r) { return r.result.summary.iterations; })
      .def_property_readonly("evaluations",
                             [](const PyPlanResult& r) { return r.result.summary.evaluations; })
      .def_property_readonly("solve_time_ms",
                             [](const PyPlanResult& r) { return r.result.summary.time_ms; })
      .def_property_readonly("interrupted", [](const PyPlanResult& r) { return r.interrupted; },
                             "Ctrl-C stopped the solve; this is the best trajectory so far")
      .def_property_readonly("body_outside",
                             [](const PyPlanResult& r) { return r.result.check.body_outside; },
                             "m by which the body is outside the corridor at worst (<= 0 inside)")
      .def_property_readonly(
          "cost",
          [](const PyPlanResult& r) {
            py::dict d;
            d["total"] = r.result.cost.total;
            d["energy"] = r.result.cost.energy;
            d["time"] = r.result.cost.time;
            d["regulariser"] = r.result.cost.regulariser;
            const auto& terms = r.planner->model().terms;
            for (std::size_t i = 0; i < terms.size(); ++i)
              d[py::str(terms[i].name)] = r.result.cost.terms[i];
            return d;
          },
          "the cost's parts: total, energy, time, regulariser (|xi| near 1) and each term by name")
      .def_property_readonly(
          "violations",
          [](const PyPlanResult& r) {
            py::dict d;
            const auto& terms = r.planner->model().terms;
            for (std::size_t i = 0; i < terms.size(); ++i) {
              const TermReport& t = r.result.check.terms[i];
              py::dict e;
              e["max_violation"] = t.max_violation;
              e["at_time"] = t.at_time;
              e["allowed"] = t.allowed;
              e["unit"] = t.unit;
              e["enabled"] = t.enabled;
              e["ok"] = t.ok;
              d[py::str(terms[i].name)] = e;
            }
            return d;
          },
          "each term's worst violation on the dense samples (<= 0 satisfied), by name")
      .def_property_readonly(
          "warnings",
          [](const PyPlanResult& r) {
            std::vector<std::string> w = r.planner->model().warnings;
            if (!r.result.check.warning.empty()) w.push_back(r.result.check.warning);
            return w;
          })
      .def_property_readonly(
          "feasibility",
          [](const PyPlanResult& r) -> py::object {
            const json f = feasibility_to_json(r.result.feasibility, r.planner->model());
            return f.is_null() ? py::none() : to_python(f);
          },
          "the feasibility loop's rounds as in the trajectory file, or None when the first "
          "solve passed")
      .def_property_readonly("trajectory",
                             [](const PyPlanResult& r) { return r.result.trajectory; })
      .def(
          "to_json",
          [](const PyPlanResult& r, double sample_dt) {
            check_sample_dt(sample_dt, "sample_dt");
            return trajectory_to_json(r.result, r.planner->model(), sample_dt).dump(1) + "\n";
          },
          py::arg("sample_dt") = 0.01, "The trajectory file's text (omnitraj-trajectory/1)")
      .def(
          "write",
          [](const PyPlanResult& r, const std::string& path, double sample_dt) {
            check_sample_dt(sample_dt, "sample_dt");
            write_trajectory(path, r.result, r.planner->model(), sample_dt);
          },
          py::arg("path"), py::arg("sample_dt") = 0.01,
          "Writes the trajectory file (atomically), byte for byte what `omnitraj plan` writes");

  m.def("plan", &plan, py::arg("problem"), py::arg("solver") = "", py::arg("attitude_map") = "",
        "Plans `problem` as `omnitraj plan` does (its plugins loaded, solver and attitude_map "
        "overriding its settings when given). Raises InputError on bad input; an unverified "
        "result is returned, not raised: look at .verified.");
}

}  // namespace omnitraj::python
