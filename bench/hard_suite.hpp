// The problems of `omnitraj suite` (docs/suite.md): hard but feasible corridor problems, each
// with a witness of its feasibility that is checked before the problem is handed out.
//
// Families:
//  - "slot": one wall, a slot at 0 to 90 degrees from vertical, down to 2 cm wider than the
//    body's thinnest extent plus twice the safety margin;
//  - "walls": 2 to 4 walls in succession, openings of different orientations;
//  - "floor_hole": a hole in a floor, flown up or down: a flat body stands on edge (pitch near
//    90 degrees, where ZYX Euler angles are singular);
//  - "tilted_window": one rectangular window whose wall is turned about two axes;
//  - "map": small random maps through the front end (frontend/pipeline).
//
// A witness is a sequence of poses the body can take one after the other: between two poses
// of equal attitude the body translates along the segment joining them, between two poses of
// equal position it turns in place. check_witness verifies it (vertices on points <= 1 cm
// apart inside the corridor shrunk by safety_margin + 5 mm, the circumscribed sphere at every
// turn), so a problem that leaves this file has a collision-free path by construction.
//
// Everything depends on (family, seed, index) only, through std::mt19937_64 and our own
// conversion to doubles: the same arguments give the same problems, bit for bit.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "problem/problem_spec.hpp"

namespace omnitraj {

// Why a suite cannot be made: an unknown family, a count < 1, or a draw refused too often.
class SuiteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct WitnessPose {
  Vec3 position = Vec3::Zero();
  Vec4 attitude = Vec4(1, 0, 0, 0);  // [w, x, y, z]
  int polytope = 0;                  // the corridor polytope the body is in at this pose
};

struct Witness {
  std::vector<WitnessPose> poses;  // from the start pose to the goal pose
  std::string summary;             // one line for the description
};

struct WitnessCheck {
  bool ok = false;
  std::string message;       // why not, or what was checked
  double margin = 0.0;       // m: safety_margin + 5 mm
  double min_spare = 0.0;    // m: the tightest vertex-plane or sphere-plane gap beyond margin
  int points = 0;            // poses on the segments whose vertices were checked
  int turns = 0;             // sphere checks
};

// The check (see above); `extra_margin` is added to the problem's safety_margin.
WitnessCheck check_witness(const ProblemSpec& problem, const Witness& witness,
                           double extra_margin = 0.005);

struct SuiteProblem {
  std::string family;
  std::uint64_t seed = 0;
  int index = 0;              // within its family
  std::string label;          // generous | tight | very_tight (map: "d" + obstacle density)
  std::string name;           // "<family>-s<seed>-<index>-<label>": the file's stem
  std::string description;    // family, label, the parameters drawn, the witness and check
  ProblemSpec problem;
  Witness witness;
  WitnessCheck check;         // ok for every problem these functions return
  int attempts = 1;           // draws until one passed the check
};

// "slot", "walls", "floor_hole", "tilted_window", "map", in this order.
const std::vector<std::string>& suite_families();

// Parses "all" or a comma list into known families (canonical order, no repeats); throws
// SuiteError naming the unknown one and listing the families.
std::vector<std::string> parse_suite_families(const std::string& list);

// Problem `index` of `family` for `seed`. A draw whose witness fails the check is redrawn
// from the same engine (up to 25 times); then SuiteError says why.
SuiteProblem make_suite_problem(const std::string& family, std::uint64_t seed, int index);

// `count` problems over `families` (count / F each, the remainder to floor_hole first, then
// in order), families in canonical order, indices 0.. within each. Throws SuiteError for
// count < 1 or an empty or unknown family list.
std::vector<SuiteProblem> make_hard_suite(const std::vector<std::string>& families,
                                          std::uint64_t seed, int count);
// How many of `count` each family gets (same order as the families).
std::vector<int> suite_shares(const std::vector<std::string>& families, int count);

// For tests: one slot problem with the opening given instead of drawn (paper vehicle, the
// slot's across direction `angle_deg` from horizontal, centred, 0.3 m deep, free boxes
// `box_half` m to each side), built and checked like the generator's own. A problem that
// fails the check is refused: SuiteError with the check's message.
SuiteProblem make_fixed_slot(double width, double length, double angle_deg,
                             double box_half = 1.5);

}  // namespace omnitraj
