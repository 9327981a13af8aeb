// The problem as the user stated it (read from an omnitraj-problem/1 file or built in code).
// Plain data: validation happens where it is read (io/problem_reader) and in Planner.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.hpp"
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

// {p : A p <= b} exactly as given (rows need not be unit length).
struct PolytopeSpec {
  Planes A;
  VecX b;
};

// One weighted term of the objective. `params` is the term's whole JSON object, so a term
// (built-in or plugin) reads its own parameters from it.
struct TermSpec {
  std::string type;
  double weight = 1.0;
  bool enabled = true;
  nlohmann::json params = nlohmann::json::object();
  std::string field;  // where it came from, e.g. "penalties[2]", for error messages
};

struct Settings {
  int order = 4;                         // MINCO s; polynomial degree 2s - 1
  int samples_per_piece = 16;            // kappa
  std::string attitude_map = "stereographic";
  std::string solver = "lbfgs";
  double time_weight = 16.0;             // k_rho, cost per second of trajectory
  double piece_length = 1.0;             // m of path per piece, see docs/method.md
  int min_pieces_per_polytope = 2;
  double safety_margin = 0.03;           // m the corridor is shrunk by for the optimiser
  int max_iterations = 2000;
  double time_limit = 10.0;              // s of solver time
  double gradient_tolerance = 1e-6;      // relative, see SolverOptions
  double function_tolerance = 1e-5;      // relative decrease over 3 iterations (see docs)
  int memory = 16;                       // L-BFGS history
  double waypoint_norm_weight = 1.0;     // keeps |xi| near 1, see math/waypoint_map.hpp
  // Hard-constrained form only: the largest residual max_k c_k that counts as feasible, in
  // the residuals' own units (m, m/s, ...; see docs/solvers.md).
  double constraint_tolerance = 1e-4;
  // Tolerances of the dense-sample check behind exit status 0.
  double check_corridor_tolerance = 0.01;  // m
  double check_limit_tolerance = 0.05;     // fraction of each limit
};

struct ProblemSpec {
  std::string source;  // file name for messages ("" when built in code)
  Vehicle vehicle;
  double gravity = 9.81;
  BoundaryState start, goal;
  std::vector<PolytopeSpec> corridor;
  std::vector<TermSpec> penalties;   // empty = the paper's four terms with their defaults
  std::vector<std::string> plugins;  // resolved paths
  Settings settings;
};

// The paper's four terms with its weights and limits.
std::vector<TermSpec> default_penalties();

}  // namespace omnitraj
