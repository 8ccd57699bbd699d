// Tests of Signal / SignalList: validation messages, Anonymous, IndexOf,
// equality and CheckCompatible's messages (first differing position, both
// values).
#include "lpv/model/signal.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "tests/support/input_error_of.h"

namespace lpv {
namespace {

using ::testing::HasSubstr;
using testing_support::InputErrorOf;

// Braced lists of signals are ambiguous for SignalList's constructor (a pair
// of {"a", "b"} could also build a std::vector from two const char*), so the
// tests build lists through a function taking the vector.
SignalList Signals(std::vector<Signal> signals, const std::string& what = "signal list") {
  return SignalList(std::move(signals), what);
}

const SignalList kStates = Signals({{"q", "rad/s"}, {"theta", "rad"}, {"v", "m/s"}}, "states");

TEST(SignalListTest, ValidationNamesSourceFieldAndValue) {
  EXPECT_EQ(InputErrorOf([] {
              Signals({{"a", "1"}, {"", "m"}}, "plant states");
            }),
            "plant states: [1].name: empty signal name");
  EXPECT_EQ(InputErrorOf([] {
              Signals({{"a", "1"}, {"b", ""}, {"a", "m"}}, "plant states");
            }),
            "plant states: [2].name: duplicate signal name (got 'a')");
  // The default source.
  EXPECT_THAT(InputErrorOf([] {
                SignalList(std::vector<Signal>{{"", ""}});
              }),
              HasSubstr("signal list: [0].name"));
  // Same name with different units is still a duplicate; empty units are fine.
  EXPECT_THAT(InputErrorOf([] {
                Signals({{"x", "m"}, {"x", "ft"}});
              }),
              HasSubstr("duplicate signal name (got 'x')"));
  EXPECT_EQ(InputErrorOf([] { Signals({{"x", ""}, {"y", ""}}); }), "<no error>");
}

TEST(SignalListTest, AccessorsAndIndexOf) {
  EXPECT_EQ(kStates.size(), 3u);
  EXPECT_FALSE(kStates.empty());
  EXPECT_EQ(kStates[1].name, "theta");
  EXPECT_EQ(kStates[1].unit, "rad");
  EXPECT_EQ(kStates.signals().size(), 3u);
  EXPECT_EQ(kStates.IndexOf("q"), 0);
  EXPECT_EQ(kStates.IndexOf("v"), 2);
  EXPECT_EQ(kStates.IndexOf("w"), -1);
  EXPECT_EQ(kStates.IndexOf("Theta"), -1) << "names are case-sensitive";
  EXPECT_EQ(kStates.IndexOf(""), -1);
  EXPECT_TRUE(SignalList().empty());
  EXPECT_EQ(SignalList().IndexOf("q"), -1);
}

TEST(SignalListTest, AnonymousNamesArePrefixAndIndex) {
  const SignalList u = SignalList::Anonymous(3, "u");
  ASSERT_EQ(u.size(), 3u);
  EXPECT_EQ(u[0], (Signal{"u0", ""}));
  EXPECT_EQ(u[2], (Signal{"u2", ""}));
  EXPECT_EQ(u.IndexOf("u1"), 1);
  EXPECT_TRUE(SignalList::Anonymous(0, "x").empty());
}

TEST(SignalListTest, EqualityNeedsSameNamesUnitsAndOrder) {
  EXPECT_TRUE(kStates == Signals({{"q", "rad/s"}, {"theta", "rad"}, {"v", "m/s"}}));
  EXPECT_TRUE(kStates != Signals({{"q", "rad/s"}, {"theta", "deg"}, {"v", "m/s"}}));
  EXPECT_TRUE(kStates != Signals({{"theta", "rad"}, {"q", "rad/s"}, {"v", "m/s"}}));
  EXPECT_TRUE(kStates != Signals({{"q", "rad/s"}, {"theta", "rad"}}));
  EXPECT_TRUE((Signal{"a", "m"}) != (Signal{"a", ""}));
}

TEST(CheckCompatibleTest, AcceptsIdenticalLists) {
  EXPECT_EQ(InputErrorOf([] {
              CheckCompatible(kStates, "plant",
                              Signals({{"q", "rad/s"}, {"theta", "rad"}, {"v", "m/s"}}), "table",
                              "states");
            }),
            "<no error>");
}

TEST(CheckCompatibleTest, MessagesNameBothSourcesThePositionAndTheValues) {
  EXPECT_EQ(InputErrorOf([] {
              CheckCompatible(kStates, "plant", Signals({{"q", "rad/s"}, {"theta", "rad"}}),
                              "table 'pitch' v2", "states");
            }),
            "plant vs table 'pitch' v2: states: different numbers of signals (got 3 vs 2)");
  // Unit differs at position 1.
  EXPECT_EQ(InputErrorOf([] {
              CheckCompatible(kStates, "plant",
                              Signals({{"q", "rad/s"}, {"theta", "deg"}, {"v", "m/s"}}), "table",
                              "states");
            }),
            "plant vs table: states[1]: signals differ in name, order or unit (got 'theta' [rad] "
            "vs 'theta' [deg])");
  // Order differs: the first position that differs is reported.
  EXPECT_EQ(InputErrorOf([] {
              CheckCompatible(kStates, "plant",
                              Signals({{"theta", "rad"}, {"q", "rad/s"}, {"v", "m/s"}}), "table",
                              "states");
            }),
            "plant vs table: states[0]: signals differ in name, order or unit (got 'q' [rad/s] vs "
            "'theta' [rad])");
  // A missing unit is shown as such.
  EXPECT_EQ(InputErrorOf([] {
              CheckCompatible(Signals({{"u", ""}}), "model", Signals({{"u", "N"}}), "controller",
                              "inputs");
            }),
            "model vs controller: inputs[0]: signals differ in name, order or unit (got 'u' [no "
            "unit] vs 'u' [N])");
}

}  // namespace
}  // namespace lpv
