#include "app/front_end_options.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/build_config.hpp"
#include "core/error.hpp"

namespace omnitraj::cli {

void add_front_end_options(CLI::App* cmd, FrontEndArgs& args, FrontendOptions& options,
                           const std::string& default_front_end) {
  args.front_end = default_front_end;
  cmd->add_option("--front-end", args.front_end,
                  "grid (the inflated grid's path), se3 (the whole body's path in SE(3), "
                  "OMPL) or auto (the grid, then SE(3) where the grid finds no path or no "
                  "corridor that holds the body)")
      ->capture_default_str();
#if OMNITRAJ_WITH_OMPL
  const std::string planners = fmt::format("{}", fmt::join(se3_planner_names(), ", "));
#else
  const std::string planners = "none: built without OMPL";
#endif
  cmd->add_option("--se3-planner", options.se3.planner,
                  fmt::format("OMPL planner of the SE(3) search: {}", planners))
      ->capture_default_str();
  cmd->add_option("--se3-seed", options.se3.seed, "seed of the SE(3) search")->capture_default_str();
  cmd->add_option("--se3-budget", options.se3.time_budget, "s the SE(3) search may take")
      ->capture_default_str();
}

void resolve_front_end(const FrontEndArgs& args, FrontendOptions& options) {
  try {
    options.front_end = parse_front_end(args.front_end);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "--front-end", e.what());
  }
  if (options.front_end != FrontEnd::grid && !se3_front_end_built())
    throw InputError("", "--front-end", build::kOmpl.what_it_takes);
#if OMNITRAJ_WITH_OMPL
  const auto& names = se3_planner_names();
  if (std::find(names.begin(), names.end(), options.se3.planner) == names.end())
    throw InputError("", "--se3-planner",
                     fmt::format("unknown planner '{}' (known: {})", options.se3.planner,
                                 fmt::join(names, ", ")));
#endif
  if (!(options.se3.time_budget > 0.0 && options.se3.time_budget <= 3600.0))
    throw InputError("", "--se3-budget", "must be in (0, 3600] s");
}

std::string describe_front_end(const FrontendResult& r) {
  if (r.front_end == "se3")
    return fmt::format("SE(3) path ({}{}): {:.2f} m, {} turn{} ({:.0f} degrees in all), {} "
                       "collision tests",
                       r.se3->planner, r.se3->guided ? ", guided" : "", r.se3->length, r.se3->turns,
                       r.se3->turns == 1 ? "" : "s", r.se3->rotation * 180.0 / M_PI, r.se3->checks);
  return fmt::format("grid path: {:.2f} m", polyline_length(r.path));
}

}  // namespace omnitraj::cli
