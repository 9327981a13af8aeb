// A receding-horizon flight in simulation: the world is hidden; at every replan the range
// sensor scans from the simulated body, the revealed voxels around the vehicle become the local
// map, the front end grows a corridor toward a local goal (the goal itself once it is within
// the horizon), and the planner replans from the current plan's state at the switch time,
// warm-started from the current plan. The rigid-body simulation (sim/simulator.hpp) flies the
// current plan between replans; at the end the flown body is checked against the hidden world.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fly/range_sensor.hpp"
#include "frontend/map_check.hpp"
#include "frontend/pipeline.hpp"
#include "sim/simulator.hpp"

namespace omnitraj {

struct FlyOptions {
  RangeSensorOptions sensor;
  double replan_period = 0.5;  // s of flight between replans (the plan switches then)
  double budget = 0.25;        // s of wall time per replan (planner/replan.hpp)
  double horizon = 10.0;       // m: the local map is the box of this half-width in x and y
  double voxel = 0.1;          // m, of the revealed map
  double goal_tolerance = 0.3; // m: reached when the flown body is this close, at rest
  // m the optimiser keeps inside each polytope (settings.safety_margin; the corridor
  // problems' default is 0.05). The revealed map grows as the vehicle passes an obstacle
  // (returns from its flanks), so a plan that grazed it leaves no start for the next replan:
  // the extra margin is kept for that.
  double safety_margin = 0.25;
  double time_limit = 0.0;     // s of flight; 0: 60 s + 4 x the straight distance / 1 m/s
  bool warm = true;            // warm-start the replans (false: cold, for comparison)
  bool compare_cold = false;   // also replan cold at every replan, for the iteration counts
  FrontendOptions front;       // the front end on the local map (its settings go into plans)
  SimulationOptions sim;       // controller and step; from/until are set per segment
  // Empty when valid, else the first problem.
  std::string validate() const;
};

struct ReplanRecord {
  double t = 0.0;              // s of flight when it started (the plan switches at t + period,
                               // or t + 0.1 s when urgent)
  double latency_ms = 0.0;     // front end + replan, wall time
  double frontend_ms = 0.0;
  double plan_ms = 0.0;
  int iterations = 0;          // the flown (warm, unless options.warm is false) replan's
  int cold_iterations = -1;    // with compare_cold: the same problem started cold
  bool cold_verified = false;
  int warm_joints = 0, joints = 0;
  bool verified = false, certified = false;
  bool switched = false;       // the vehicle flies the new plan from t + period
  bool late = false;           // latency over the period: the switch came late in real time
  bool reduced_clearance = false;  // the start was blocked at the front end's clearance
  bool se3 = false;                // ... at every clearance: the SE(3) front end served
  bool urgent = false;             // ... one period ahead: retried for a switch 0.1 s ahead
  std::string failure;         // why not switched ("" when switched)
  double distance_to_goal = 0.0;
  int revealed_voxels = 0;
};

struct FlightLog {
  bool reached = false;
  bool collision_free = false;  // the flown body against the hidden world (MapChecker)
  std::string outcome;          // "reached", or why not
  double flight_time = 0.0;     // s
  double path_length = 0.0;     // m flown
  std::vector<ReplanRecord> replans;
  std::vector<double> t;        // the flown body, every sim.output_dt
  std::vector<Vec3> p;
  std::vector<Vec4> q;
  MapCheckReport hidden_check;  // of those poses
  ObstacleMap revealed;         // every revealed voxel, as boxes
  bool success() const { return reached && collision_free; }
};

// Flies `vehicle` from `start` to `goal` (hover at both, level) through `world`, which only the
// sensor and the final check see. `progress` (optional) sees each replan as it ends.
FlightLog fly(const ObstacleMap& world, const Vec3& start, const Vec3& goal,
              const Vehicle& vehicle, const FlyOptions& options,
              const std::function<void(const ReplanRecord&, const FlightLog&)>& progress = {});

}  // namespace omnitraj
