// The problem as the user stated it (read from an omnitraj-problem/1 file or built in code).
// Plain data: validation happens where it is read (io/problem_reader) and in Planner.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.hpp"
#include "penalties/penalty.hpp"
#include "solvers/solver.hpp"
#include "state/vehicle.hpp"

namespace omnitraj {

struct BoundaryState {
  Vec3 position = Vec3::Zero();
  Vec4 attitude = Vec4(1.0, 0.0, 0.0, 0.0);  // [w, x, y, z]
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
  Vec3 jerk = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();      // world frame
};

// Where a front end's path crosses the overlap of two consecutive polytopes, and the body's
// attitude there: the initial guess starts that joint at this pose.
struct CorridorJoint {
  Vec3 position = Vec3::Zero();
  Vec4 attitude = Vec4(1.0, 0.0, 0.0, 0.0);  // [w, x, y, z]
};

// {p : A p <= b} exactly as given (rows need not be unit length).
struct PolytopeSpec {
  Planes A;
  VecX b;
};

// Makes a term object once the problem's corridor is known (for terms added in code that need
// the PenaltyContext).
using TermMaker = std::function<std::unique_ptr<Penalty>(const PenaltyContext&)>;

// One weighted term of the objective. Its name, type, weight and switch live here and only
// here; `params` holds the term's own parameters (e.g. "max"), which the term reads.
struct TermSpec {
  // Unique per problem; "" means the default: the type, or type_2, type_3, ... for a second
  // and third term of one type (term_names()).
  std::string name;
  std::string type;
  double weight = 1.0;
  bool enabled = true;
  nlohmann::json params = nlohmann::json::object();
  // A term made in code (add_term with an object or a maker) instead of by the registry's
  // `type`. Copies of the spec share the object; terms are immutable during a solve.
  std::shared_ptr<const Penalty> object;
  TermMaker maker;
  std::string field;  // where it came from, e.g. "penalties[2]", for error messages
};

// The effective names of `terms`, in order (see TermSpec::name). Repeated explicit names are
// not resolved here: check_term_names refuses them.
std::vector<std::string> term_names(const std::vector<TermSpec>& terms);

// InputError(file, "<field>.name", "the name 'x' is taken by <field>") at the first term whose
// name repeats an earlier one's (the reader and the Planner both ask).
void check_term_names(const std::vector<TermSpec>& terms, const std::string& file);

// The solver's limits and tolerances (max_iterations, time_limit, gradient_tolerance,
// function_tolerance, memory) are the base, solvers/solver.hpp's SolverLimits.
struct Settings : SolverLimits {
  int order = 4;                         // MINCO s; polynomial degree 2s - 1
  int samples_per_piece = 16;            // kappa
  std::string attitude_map = "stereographic";
  std::string solver = "lbfgs";
  double time_weight = 16.0;             // k_rho, cost per second of trajectory
  double piece_length = 1.0;             // m of path per piece, see docs/method.md
  int min_pieces_per_polytope = 2;
  double safety_margin = 0.03;           // m the corridor is shrunk by for the optimiser
  double waypoint_norm_weight = 1.0;     // keeps |xi| near 1, see math/waypoint_map.hpp
  // The joints inside one polytope: "free" (plain positions; the corridor term keeps the body
  // inside there, as at every sample) or "hull" (the paper's: convex weights over the
  // polytope's vertices). Joints in an overlap always take the overlap's hull.
  std::string inner_waypoints = "free";
  // Hard-constrained form only: the largest residual max_k c_k that counts as feasible, in
  // the residuals' own units (m, m/s, ...; see docs/solvers.md).
  double constraint_tolerance = 1e-4;
  // Tolerances of the dense-sample check behind exit status 0.
  double check_corridor_tolerance = 0.01;  // m
  double check_limit_tolerance = 0.05;     // fraction of each limit
  // The feasibility loop (planner/feasibility.hpp, docs/method.md): when the dense check
  // fails, re-solve up to feasibility_rounds more times (0 = off), each time multiplying the
  // weight of every violated (term, piece) by feasibility_growth (> 1, checked by Planner),
  // starting no new round after feasibility_time s.
  int feasibility_rounds = 6;
  double feasibility_growth = 10.0;
  double feasibility_time = 30.0;
  // Where the dense check finds a violation on a piece that the optimiser's samples there do
  // not show (less than half of it), the loop also doubles that piece's samples, at most
  // feasibility_refinement times (0..3; 0 = never, 3 = up to 8 x samples_per_piece).
  int feasibility_refinement = 3;
  // Threads that evaluate the pieces' terms in the penalty form (1 = the calling thread only,
  // 0 = one per core). The result is bit-identical for every value (problem/piece_pool.hpp).
  int threads = 1;
};

// The values settings.inner_waypoints takes, for the reader's and the programs' checks.
inline bool is_inner_waypoints_mode(const std::string& mode) {
  return mode == "free" || mode == "hull";
}

// The paper's four terms with its weights and limits.
std::vector<TermSpec> default_penalties();

struct ProblemSpec {
  std::string source;  // file name for messages ("" when built in code)
  Vehicle vehicle;
  double gravity = 9.81;
  BoundaryState start, goal;
  std::vector<PolytopeSpec> corridor;
  // Optional (an SE(3) front end writes them): one per overlap of consecutive polytopes, in
  // order. Without them the initial guess starts each overlap's joint at its centre and the
  // attitudes on the slerp from start to goal, turned where the body does not fit.
  std::vector<CorridorJoint> corridor_joints;
  // The terms, by default the paper's four; an empty list is a problem without terms (the
  // dense check still requires the body inside the corridor).
  std::vector<TermSpec> penalties = default_penalties();
  // Shared libraries that register the terms, maps or solvers this problem names. Reading a
  // file only records them: whoever plans loads them (load_plugins, plugins/plugin_loader.hpp),
  // as the command line does.
  std::vector<std::string> plugins;  // resolved paths
  Settings settings;

  // Terms by name (see TermSpec::name). Each returns the new term, whose name it sets.
  // A registered type with its own parameters (as in a problem file's "penalties" entry,
  // without "type" and "weight"):
  TermSpec& add_term(const std::string& type, double weight,
                     nlohmann::json params = nlohmann::json::object());
  // A term object made in code, or a maker for one that needs the corridor:
  TermSpec& add_term(const std::string& name, std::unique_ptr<Penalty> term, double weight);
  TermSpec& add_term(const std::string& name, TermMaker maker, double weight);
  // The term of that name; std::out_of_range listing the names when there is none.
  TermSpec& term(const std::string& name);
  const TermSpec& term(const std::string& name) const;
  bool has_term(const std::string& name) const;
  void remove_term(const std::string& name);
  void set_weight(const std::string& name, double weight) { term(name).weight = weight; }
  void set_enabled(const std::string& name, bool on) { term(name).enabled = on; }
};

}  // namespace omnitraj
