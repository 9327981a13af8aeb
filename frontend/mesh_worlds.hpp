// Seeded test worlds made of triangles: buildings of rooms, a shaft between two floors, a
// cluttered warehouse and rooms behind walls 1-2 cm thick. Every solid is an axis-aligned box
// written as a closed 12-triangle surface; a wall with a door or window is split into boxes
// around the hole. Each world comes with start/goal pairs labelled by what a box-shaped body
// needs to fly between them, computed from the generator's own openings:
//   passable    every opening on the route is at least the body's circumscribed diameter
//               + 2 margin in width and height: the body passes at any attitude;
//   needs_turn  the best route has an opening narrower than that, but at least the body's
//               thickness + 2 margin across and its middle width + 2 margin along: the
//               body passes only turned edge-on;
//   blocked     every route has an opening narrower still: the rooms are not joined.
// The same options and seed give the same world on every platform (the random numbers are
// random_map's: std::mt19937_64 and our own conversion to doubles).
//
// Every coordinate the generators choose is a multiple of 0.01 m plus 0.003 m (or 0), so no
// face of the world lies on a face of a grid of 0.1 m (or 0.05, 0.02, 0.01 m) cells: a file
// that stores floats rounds a vertex by far less than 0.003 m and leaves the same cells
// occupied.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "frontend/obstacle_map.hpp"

namespace omnitraj {

// The flying body as a box centred on its position.
struct WorldBody {
  Vec3 half = Vec3(0.5, 0.5, 0.175);  // half-extents, m (the paper's 1.0 x 1.0 x 0.35 m)
  double margin = 0.05;               // m kept from every surface

  // Smallest opening side through which the body passes at any attitude.
  double passable_size() const { return 2.0 * half.norm() + 2.0 * margin; }
  // Smallest sides (across, along) through which it passes turned edge-on: its thickness and
  // its middle width, each with the margin.
  double turn_across() const;
  double turn_along() const;
  double largest_width() const { return 2.0 * half.maxCoeff(); }
  // Radius of the sphere the body sweeps at any attitude, with the margin.
  double radius() const { return half.norm() + margin; }
};

enum class Passage { blocked = 0, needs_turn = 1, passable = 2 };  // ordered: worse first
const char* passage_name(Passage p);  // "blocked", "needs_turn", "passable"

// The label of a rectangular opening of sides `width` and `height` for `body` (see above).
Passage classify_opening(double width, double height, const WorldBody& body);

// A free region of the world: a box of space bounded by walls (a room, an aisle, the lower
// or upper part of a shaft). Start and goal points are drawn from its `core` (the room less
// the body's radius and 0.1 m on every side) when `endpoints` is set.
struct WorldRoom {
  std::string name;
  Vec3 lo, hi;          // the room's free box
  bool endpoints = true;
};

// A rectangular hole through a wall or a slab, joining two rooms.
struct WorldOpening {
  std::string name;     // "door", "window", "slot", "gap", "shaft"
  int room_a = 0, room_b = 0;
  Box hole;             // the hole's box: its extent across the wall is the wall's thickness
  int axis = 0;         // the wall's normal (0 x, 1 y, 2 z)
  double width = 0.0;   // the hole's sides: horizontal along the wall (x for a slab) ...
  double height = 0.0;  // ... and vertical (y for a slab)
  Passage passage = Passage::blocked;
};

struct WorldPair {
  Vec3 start, goal;
  int start_room = 0, goal_room = 0;
  Passage label = Passage::blocked;
  std::vector<int> route;  // openings crossed in order on the best route (empty when blocked)
};

struct MeshWorld {
  std::string kind;
  std::uint64_t seed = 0;
  WorldBody body;
  // The map: bounds, the triangles in `mesh` (no other obstacles), start/goal = the first
  // passable pair, and `generator` = the parameters, openings and labelled pairs.
  ObstacleMap map;
  std::vector<Box> solids;  // the boxes the mesh is made of, 12 triangles each, in order
  std::vector<WorldRoom> rooms;
  std::vector<WorldOpening> openings;
  std::vector<WorldPair> pairs;
  // turned_world(): x_now = turn_centre + turn (x_before - turn_centre) for the rooms,
  // openings and solids above, which keep the frame before the turn.
  Mat3 turn = Mat3::Identity();
  Vec3 turn_centre = Vec3::Zero();
};

// A grid of rooms (columns x rows, at least 4), each room_min..room_max across, with a door
// and sometimes a window in every wall between two rooms. One corner room is sealed (its
// openings are narrower than the body's thickness), one room beside the rest is reached only
// through openings that need a turn; the others are joined by passable doors. A pair for
// every two rooms.
struct RoomsOptions {
  int columns = 3, rows = 2;
  double room_min = 4.0, room_max = 6.0;  // m, each room's width and depth
  double height = 3.0;                    // m
  double wall = 0.15;                     // m, wall thickness
  std::uint64_t seed = 1;
  WorldBody body;
};
MeshWorld rooms_world(const RoomsOptions& options);

// Two floors (length x width, each level_height high, a slab between them) joined by a
// vertical shaft of shaft_min..shaft_max across in the middle, entered from the side: on the
// lower floor from the west through a passable door; on the upper floor a passable door
// opens east and a door that needs a turn opens west. A partition with slots narrower than
// the body's thickness splits each floor into west and east. A pair for every two of the
// four floor rooms.
struct ShaftOptions {
  double length = 10.0, width = 6.0;  // m, the building's footprint
  double level_height = 3.0;          // m, each floor's clear height
  double slab = 0.25;                 // m, the slab between the floors
  double shaft_min = 1.9, shaft_max = 2.5;  // m, the shaft's inside width (drawn)
  double wall = 0.15;
  std::uint64_t seed = 1;
  WorldBody body;
};
MeshWorld shaft_world(const ShaftOptions& options);

// A hall of `racks` rows of shelving along x (floor to roof, abutting units of about 3 m),
// the aisles between them of several widths (aisle_min..aisle_max, all passable beside the
// clutter), each rack row broken by one or two gaps of a class (passable, needs a turn,
// blocked; cycling through a seeded shuffle), with pillars and low crates at seeded places in
// the aisles, kept off the gaps. A pair for every two aisles and one along each aisle.
struct WarehouseOptions {
  double length = 20.0, height = 5.0;   // m; the hall's depth follows from the aisles
  int racks = 3;
  double rack_depth = 1.0;              // m
  double aisle_min = 2.4, aisle_max = 4.0;  // m
  int pillars = 8, crates = 10;
  double pillar_size = 0.4;             // m, square
  double wall = 0.2;
  std::uint64_t seed = 1;
  WorldBody body;
};
MeshWorld warehouse_world(const WarehouseOptions& options);

// A row of rooms behind walls wall_min..wall_max thick (1-2 cm: thinner than a grid cell),
// the building standing `outside` m inside the map's bounds so that a leak through an outer
// wall reaches free space. Each wall between rooms has the openings of a class (a passable
// door and a window that needs a turn; a window that needs a turn and a slot; or slots only),
// the classes shuffled by the seed. A pair for every two rooms.
struct ThinWallsOptions {
  int rooms = 4;
  double room_min = 4.0, room_max = 5.0;
  double height = 3.0;
  double wall_min = 0.01, wall_max = 0.02;
  double outside = 0.5;
  std::uint64_t seed = 1;
  WorldBody body;
};
MeshWorld thin_walls_world(const ThinWallsOptions& options);

// "rooms", "shaft", "warehouse", "thin_walls".
const std::vector<std::string>& world_kinds();
// The kind's world with its default options and `seed`; std::invalid_argument for an
// unknown kind.
MeshWorld make_world(const std::string& kind, std::uint64_t seed);
// The same for another body (its labels computed for it; the box that holds a vehicle's shape
// is a body that is never labelled more passable than the vehicle is).
MeshWorld make_world(const std::string& kind, std::uint64_t seed, const WorldBody& body);
WorldBody world_body_of(const std::vector<Vec3>& shape, double margin = 0.05);

// The world turned as a whole about its bounds' centre: by `tilt` degrees about x, then by
// `yaw` degrees about z, so that its walls, doors and windows stand at those angles to the
// axes (and to the grid). The bounds' box is added to the mesh as a closed surface and turned
// with it, and the new bounds hold it: nothing outside the building's old bounds is reachable,
// so the labels still hold. The pairs' points are turned; rooms, openings and solids (and the
// openings in map.generator) stay in the world's frame before the turn (`turn`, `turn_centre`
// map them). (0, 0) returns the world as it is; a world is turned once.
MeshWorld turned_world(const MeshWorld& world, double yaw_degrees, double tilt_degrees);

// {"format": "omnitraj-world-pairs/1", "kind", "seed", "body", "pairs": [{"start", "goal",
// "label", "start_room", "goal_room", "route": [opening names]}]}.
nlohmann::json world_pairs_json(const MeshWorld& world);

// The 12 triangles of a box's surface, outward (appended to mesh).
void append_box(TriangleMesh& mesh, const Box& box);

}  // namespace omnitraj
