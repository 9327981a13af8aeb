// The problems the microbenchmarks time: a long, gently winding corridor of overlapping boxes
// whose corners are chamfered (12 planes each, the size of a typical convex-decomposition
// cell), flown by the paper's vehicle with the paper's four terms. The piece settings are
// chosen so that every box gets exactly two pieces, so the piece count is 2 x boxes.
#pragma once

#include <cmath>
#include <string>

#include "problem/scenarios.hpp"

namespace omnitraj::bench {

constexpr double kBoxPitch = 3.0;   // m between box centres along x
constexpr double kBoxLength = 5.0;  // m; consecutive boxes overlap by 2 m (the body is 1 m)
constexpr double kHalfWidth = 0.7;  // m (y); the level body is 1 m wide
constexpr double kHalfHeight = 0.45;  // m (z); the body is 0.35 m tall
constexpr double kChamfer = 0.25;   // m cut from each edge at a chamfered corner
constexpr int kPlanesPerBox = 12;   // 6 faces + 6 chamfered corners

// Centre of box k: the corridor winds a little in y and z so the planes are not all parallel
// to the path and the overlaps differ from box to box.
inline Vec3 box_centre(int k) {
  return Vec3(kBoxPitch * k, 0.08 * std::sin(0.9 * k), 1.5 + 0.04 * std::sin(0.6 * k));
}

// An axis-aligned box with 6 of its 8 corners cut off by a plane through the points `cut` away
// from the corner along its three edges. Which two opposite corners stay sharp varies with
// `k`, so neighbouring boxes (and so their overlaps) are not mirror images.
inline PolytopeSpec chamfered_box(const Vec3& centre, const Vec3& half, double cut, int k) {
  const PolytopeSpec faces = box(centre - half, centre + half);
  PolytopeSpec p;
  p.A.resize(kPlanesPerBox, 3);
  p.b.resize(kPlanesPerBox);
  p.A.topRows(6) = faces.A;
  p.b.head(6) = faces.b;
  const int sharp = k % 8;
  int row = 6;
  for (int corner = 0; corner < 8; ++corner) {
    if (corner == sharp || corner == 7 - sharp) continue;
    const Vec3 sign((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0,
                    (corner & 4) ? 1.0 : -1.0);
    const Vec3 vertex = centre + sign.cwiseProduct(half);
    // sign . x <= sign . vertex - cut passes through vertex - cut * sign_a e_a for each axis a.
    p.A.row(row) = sign.transpose();
    p.b[row] = sign.dot(vertex) - cut;
    ++row;
  }
  return p;
}

// Every box gets exactly two pieces: each segment of the initial path (start -> centre of
// overlap 0 -> ... -> goal) is kBoxPitch long up to the winding (< 3.2 m), and piece_length
// 1.6 m gives ceil(length / 1.6) = 2 = min_pieces_per_polytope. The caller checks the count.
inline ProblemSpec corridor_problem(int pieces, const std::string& attitude_map, int order = 4,
                                    int samples_per_piece = 16) {
  const int boxes = pieces / 2;
  ProblemSpec p;
  p.source = "<bench corridor>";
  p.vehicle = paper_vehicle();
  p.penalties = default_penalties();
  p.settings.order = order;
  p.settings.samples_per_piece = samples_per_piece;
  p.settings.attitude_map = attitude_map;
  p.settings.piece_length = 1.6;
  p.settings.min_pieces_per_polytope = 2;
  // Every joint a hull map (the default frees the inner ones): the workload, and the xi
  // perturbation of the objective benchmark, as measured since 2026-12-16, so that the
  // tables in bench/README.md stay comparable.
  p.settings.inner_waypoints = "hull";
  const Vec3 half(kBoxLength / 2, kHalfWidth, kHalfHeight);
  for (int k = 0; k < boxes; ++k)
    p.corridor.push_back(chamfered_box(box_centre(k), half, kChamfer, k));
  // Start and goal half a pitch inside the end boxes, so their segments are a pitch long too.
  p.start.position = box_centre(0) - Vec3(kBoxPitch / 2, 0.0, 0.0);
  p.goal.position = box_centre(boxes - 1) + Vec3(kBoxPitch / 2, 0.0, 0.0);
  return p;
}

}  // namespace omnitraj::bench
