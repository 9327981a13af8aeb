// Where the SE(3) search draws its samples (frontend/se3_search.hpp): points along a route, each
// with how far about it samples spread and, at the narrow ones, the attitudes at which the body
// is free there.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "frontend/convex_obstacles.hpp"
#include "frontend/fcl_body_world.hpp"
#include "frontend/obstacle_map.hpp"

namespace omnitraj {

struct Se3Guide {
  std::vector<Vec3> points;
  std::vector<double> spread;      // m, standard deviation of a sample about each point
  std::vector<double> cumulative;  // of the points' weights, ending at 1
  std::vector<std::vector<Vec4>> free_attitudes;  // empty where the point is not narrow
  // How a sample about a point with free attitudes is drawn: how often it takes one, how far
  // off the point (m) and how far turned from the attitude (rad), both standard deviations.
  double fit_share = 0.8, fit_spread = 0.05, fit_jitter = M_PI / 180.0;

  Se3Guide() = default;

  // The grid route: points every 0.1 m, each spreading its samples by the obstacles' distance
  // there (at most `max_spread`). Where obstacles are nearer than the body's radius, the body
  // is tried at upright_attitudes() (and, where none is free, at those in the local_frame()
  // of the surfaces there). A point where some but at most a third of the attitudes tried are
  // free is narrow for the body (an opening it passes only turned): it gets nine times the
  // samples of any other, and a sample about it takes one of its free attitudes most of the
  // time.
  Se3Guide(const ObstacleMap& map, const FclBodyWorld& world, const std::vector<Vec3>& route,
           double max_spread);

  // The tube about a path found with a smaller margin: points every 0.1 m of any body point's
  // motion (`radius` per radian of turn), each with the path's attitude there; every guided
  // sample takes it, turned by a few degrees and moved by a few centimetres, to find the poses
  // that keep the larger margin.
  Se3Guide(const std::vector<Vec3>& positions, const std::vector<Vec4>& attitudes, double radius);

  // The point a uniform number u in [0, 1) picks, by the weights.
  std::size_t pick(double u) const;

  // Level, rolled and pitched by 90 degrees, each at yaws 0, 15, ..., 345 degrees, in the
  // frame F (the world's axes for the identity): 72 attitudes.
  static std::vector<Vec4> upright_attitudes(const Mat3& F);

  // The frame of the surfaces near p: the principal axes of the directions from the solids
  // within `radius` to p (each weighted by the inverse of its distance), upright (its axis
  // nearest the world's vertical as z); nothing when they are the world's axes already (within
  // about 2 degrees) or fewer than two solids are near. A door's jambs, lintel and wall faces
  // give the door's own axes.
  static std::optional<Mat3> local_frame(const std::vector<ConvexObstacle>& solids, const Vec3& p,
                                         double radius);
};

}  // namespace omnitraj
