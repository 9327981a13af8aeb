// Registry: names this build leaves out (an optional library not built in) stay unregistered,
// and asking for one says it is not built in and what it takes, instead of "unknown".
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "core/registry.hpp"

namespace omnitraj {
namespace {

struct Thing {
  virtual ~Thing() = default;
};
using Things = Registry<Thing>;

Things::Factory maker() {
  return [] { return std::make_unique<Thing>(); };
}

TEST(Registry, ALeftOutNameSaysWhatItTakes) {
  Things r("thing");
  r.add("a", maker(), "the first");
  r.add_left_out("b", "built without B; configure with -DWITH_B=ON");
  r.add_left_out("c", "built without B; configure with -DWITH_B=ON");
  r.add_left_out("d", "built without D");
  EXPECT_FALSE(r.contains("b"));
  EXPECT_EQ(r.entries().size(), 1u);
  EXPECT_EQ(r.unknown("b"), "thing 'b' is not built in: built without B; configure with -DWITH_B=ON");
  try {
    r.create("d");
    FAIL() << "expected UnknownNameError";
  } catch (const UnknownNameError& e) {
    EXPECT_EQ(std::string(e.what()), "thing 'd' is not built in: built without D");
  }
  // "known" lists the registered names, then the left-out ones grouped by what they take.
  EXPECT_EQ(r.known(),
            "a; not built in: b, c (built without B; configure with -DWITH_B=ON); d (built without D)");
  EXPECT_EQ(r.unknown("z"), "unknown thing 'z' (known: " + r.known() + ")");
}

TEST(Registry, WithoutLeftOutNamesNothingChanges) {
  Things r("thing");
  r.add("a", maker(), "the first");
  r.add("b", maker(), "the second");
  EXPECT_EQ(r.known(), "a, b");
  EXPECT_EQ(r.unknown("z"), "unknown thing 'z' (known: a, b)");
  EXPECT_TRUE(r.left_out().empty());
}

TEST(Registry, ANameIsRegisteredOrLeftOutNeverBoth) {
  Things r("thing");
  r.add("a", maker(), "the first");
  EXPECT_THROW(r.add_left_out("a", "x"), std::runtime_error);
  r.add_left_out("b", "x");
  EXPECT_THROW(r.add_left_out("b", "x"), std::runtime_error);
  // A plugin may provide a left-out name: then it is registered and no longer left out.
  r.add("b", maker(), "from a plugin");
  EXPECT_TRUE(r.contains("b"));
  EXPECT_TRUE(r.left_out().empty());
  EXPECT_NE(r.create("b"), nullptr);
}

}  // namespace
}  // namespace omnitraj
