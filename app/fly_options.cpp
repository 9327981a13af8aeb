#include "app/fly_options.hpp"

#include "core/error.hpp"

namespace omnitraj::cli {

void add_fly_options(CLI::App* cmd, FlyArgs& a) {
  FlyOptions& o = a.options;
  cmd->add_option("--range", o.sensor.range, "sensor range, m")->capture_default_str();
  cmd->add_option("--fov-horizontal", a.horizontal_fov_deg, "sensor's horizontal field of view, deg")
      ->capture_default_str();
  cmd->add_option("--fov-vertical", a.vertical_fov_deg, "sensor's vertical field of view, deg")
      ->capture_default_str();
  cmd->add_option("--rays-horizontal", o.sensor.horizontal_rays, "rays across the horizontal field")
      ->capture_default_str();
  cmd->add_option("--rays-vertical", o.sensor.vertical_rays, "rays across the vertical field")
      ->capture_default_str();
  cmd->add_option("--noise", o.sensor.noise, "standard deviation of a return's range, m")
      ->capture_default_str();
  cmd->add_option("--sensor-seed", o.sensor.seed, "seed of the sensor's noise")->capture_default_str();
  cmd->add_option("--period", o.replan_period, "s of flight between replans")->capture_default_str();
  cmd->add_option("--budget", o.budget, "s of wall time per replan (anytime)")->capture_default_str();
  cmd->add_option("--horizon", o.horizon, "half-width of the local map, m")->capture_default_str();
  cmd->add_option("--safety-margin", o.safety_margin,
                  "m the optimiser keeps inside each polytope (room for what the next scans reveal)")
      ->capture_default_str();
  cmd->add_option("--voxel", o.voxel, "voxel edge of the revealed map, m")->capture_default_str();
  cmd->add_option("--time-limit", o.time_limit,
                  "s of flight before giving up (0: 60 s + 4 s per metre of straight distance)")
      ->capture_default_str();
  cmd->add_flag("--cold", a.cold, "replan cold (the problem's own initial guess), not warm");
  cmd->add_flag("--compare-cold", o.compare_cold,
                "also replan cold at every replan and report both iteration counts");
}

FlyOptions resolve_fly_options(const FlyArgs& a) {
  FlyOptions o = a.options;
  o.sensor.horizontal_fov = a.horizontal_fov_deg * M_PI / 180.0;
  o.sensor.vertical_fov = a.vertical_fov_deg * M_PI / 180.0;
  o.warm = !a.cold;
  if (const std::string why = o.validate(); !why.empty()) throw InputError("", "options", why);
  return o;
}

}  // namespace omnitraj::cli
