// vehicle.actuators in problem files (io/actuators_json): the three ways of writing it, the
// round trip through the writer, the field named in every refusal, and the rotor thrusts and
// tilts in trajectory samples.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/problem_reader.hpp"
#include "io/problem_writer.hpp"
#include "support/run_binary.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;

json slot() {
  std::ifstream in(testing::source_dir() + "/examples/slot.json");
  return json::parse(in);
}

json slot_with(const json& actuators) {
  json doc = slot();
  doc["vehicle"]["actuators"] = actuators;
  return doc;
}

std::string refusal(const json& actuators) {
  try {
    parse_problem(slot_with(actuators), "p.json", "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ActuatorsIo, APresetByNameWithOverridesOrRotorByRotor) {
  const ProblemSpec none = parse_problem(slot(), "p.json", "");
  EXPECT_FALSE(none.vehicle.has_actuators());
  EXPECT_FALSE(problem_to_json(none)["vehicle"].contains("actuators"));
  const ProblemSpec named = parse_problem(slot_with("tilt_rotor_hexarotor"), "p.json", "");
  ASSERT_TRUE(named.vehicle.has_actuators());
  EXPECT_EQ(named.vehicle.actuators.rotors.size(), 6u);
  EXPECT_TRUE(named.vehicle.actuators.rotors[0].tilting);
  EXPECT_EQ(named.vehicle.actuators.preset, "tilt_rotor_hexarotor");

  const ProblemSpec tuned = parse_problem(
      slot_with({{"preset", "tilt_rotor_hexarotor"}, {"f_max", 8}, {"tilt_min", -1.5}, {"tilt_max", 1.5},
                 {"tilt_rate_limit", 2}}),
      "p.json", "");
  for (const Rotor& r : tuned.vehicle.actuators.rotors) {
    EXPECT_EQ(r.f_max, 8);
    EXPECT_EQ(r.tilt_min, -1.5);
    EXPECT_EQ(r.tilt_max, 1.5);
  }
  EXPECT_EQ(tuned.vehicle.actuators.tilt_rate_limit, 2);

  // Written rotor by rotor (with the preset as a label), read back to the same model.
  const json written = problem_to_json(tuned);
  ASSERT_TRUE(written["vehicle"]["actuators"].contains("rotors"));
  EXPECT_EQ(written["vehicle"]["actuators"]["preset"], "tilt_rotor_hexarotor");
  const ProblemSpec again = parse_problem(written, "w.json", "");
  ASSERT_EQ(again.vehicle.actuators.rotors.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const Rotor &a = tuned.vehicle.actuators.rotors[i], &b = again.vehicle.actuators.rotors[i];
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.direction, b.direction);
    EXPECT_EQ(a.tilt_axis, b.tilt_axis);
    EXPECT_EQ(a.tilting, b.tilting);
    EXPECT_EQ(a.f_max, b.f_max);
    EXPECT_EQ(a.tilt_min, b.tilt_min);
    EXPECT_EQ(a.spin, b.spin);
    EXPECT_EQ(a.drag_ratio, b.drag_ratio);
  }
  EXPECT_EQ(problem_to_json(again), written);
}

TEST(ActuatorsIo, EveryRefusalNamesItsField) {
  EXPECT_NE(refusal(nullptr).find("p.json: vehicle.actuators: must be a preset name or an object"), std::string::npos);
  EXPECT_NE(refusal("octocopter").find("p.json: vehicle.actuators: "), std::string::npos) << refusal("octocopter");
  EXPECT_NE(refusal({{"preset", "tilt_rotor_hexarotor"}, {"f_max", -1}}).find("p.json: vehicle.actuators.rotors[0].f_max"),
            std::string::npos)
      << refusal({{"preset", "tilt_rotor_hexarotor"}, {"f_max", -1}});
  EXPECT_NE(refusal({{"preset", "fixed_tilt_hexarotor"}, {"tilt_min", -1}}).find("vehicle.actuators.tilt_min: the preset's rotors do not tilt"),
            std::string::npos);
  EXPECT_NE(refusal({{"preset", "fixed_tilt_hexarotor"}, {"thrust"}}).find("vehicle.actuators"), std::string::npos);
  json rotors = json::array();
  for (int i = 0; i < 6; ++i) {
    const double psi = i * M_PI / 3;
    rotors.push_back({{"position", {0.3 * std::cos(psi), 0.3 * std::sin(psi), 0}},
                      {"direction", {0, 0, 1}}, {"thrust_range", {0, 10}}, {"spin", i % 2 ? -1 : 1}});
  }
  // Six parallel rotors in a plane cannot push sideways.
  const std::string flat = refusal({{"rotors", rotors}});
  EXPECT_NE(flat.find("p.json: vehicle.actuators.rotors: the rotors cannot produce every wrench: rank 4 of 6"),
            std::string::npos)
      << flat;
  json centred = rotors;
  centred[2]["position"] = {0, 0, 0};
  EXPECT_NE(refusal({{"rotors", centred}}).find("vehicle.actuators.rotors[2].position"), std::string::npos)
      << refusal({{"rotors", centred}});
  json reversed = rotors;
  reversed[1]["thrust_range"] = {5, 1};
  EXPECT_NE(refusal({{"rotors", reversed}}).find("vehicle.actuators.rotors[1]."), std::string::npos)
      << refusal({{"rotors", reversed}});
  json spun = rotors;
  spun[3]["spin"] = 2;
  EXPECT_NE(refusal({{"rotors", spun}}).find("vehicle.actuators.rotors[3].spin: must be 1"), std::string::npos);
  json odd = rotors;
  odd[0]["tilt_range"] = {-1, 1};
  EXPECT_NE(refusal({{"rotors", odd}}).find("vehicle.actuators.rotors[0].tilt_range: needs tilt_axis"), std::string::npos);
  EXPECT_NE(refusal({{"rotors", rotors}, {"f_max", 3}}).find("vehicle.actuators.f_max: overrides a preset's rotors"),
            std::string::npos);
  EXPECT_NE(refusal(json::object()).find("vehicle.actuators: needs \"preset\" or \"rotors\""), std::string::npos);
}

// Through the program: the samples carry the rotors' thrusts and tilts.
TEST(ActuatorsIo, TrajectorySamplesCarryRotorThrustsAndTilts) {
  testing::TempDir dir;
  std::ofstream(dir.file("p.json")) << slot_with("tilt_rotor_hexarotor").dump();
  const testing::CliRun r = testing::run_omnitraj(dir, "plan " + testing::shell_quote(dir.file("p.json")) + " -o " +
                                                           testing::shell_quote(dir.file("t.json")));
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  const json t = testing::read_json(dir.file("t.json"));
  ASSERT_FALSE(t["samples"].empty());
  for (const json& s : t["samples"]) {
    ASSERT_EQ(s["rotor_thrust"].size(), 6u);
    ASSERT_EQ(s["rotor_tilt"].size(), 6u);
  }
  // Hovering at the start (level, at rest) each rotor carries m g / 6 straight up.
  const json& first = t["samples"][0];
  const double m = slot()["vehicle"]["mass"].get<double>();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(first["rotor_thrust"][i].get<double>(), m * 9.81 / 6, 0.05 * m * 9.81 / 6) << i;
  }
  ASSERT_EQ(t["rotor_limits"]["thrust_range"].size(), 6u);
  EXPECT_EQ(t["rotor_limits"]["thrust_range"][0], json::array({0.0, 15.0}));
  EXPECT_EQ(t["rotor_limits"]["tilt_range"].size(), 6u);
  // The figure of the rotors, where a Python with matplotlib is there.
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib (Debian: python3-matplotlib)";
  const std::string cmd = "/usr/bin/python3 " + testing::shell_quote(testing::source_dir() + "/tools/plot_trajectory.py") +
                          " --problem " + testing::shell_quote(dir.file("p.json")) + " --trajectory " +
                          testing::shell_quote(dir.file("t.json")) + " --out " + testing::shell_quote(dir.file("fig")) +
                          " --quiet";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_GT(std::filesystem::file_size(dir.file("fig/rotors.png")), 1000u);
}

}  // namespace
}  // namespace omnitraj
