// Tests of lpv/core/error: the canonical InputError message and FormatNumber
// (shortest text that round-trips; no exponent for moderate magnitudes).
#include "lpv/core/error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace lpv {
namespace {

using ::testing::HasSubstr;

// The bits of a double (so that -0.0 and 0.0 differ).
std::uint64_t Bits(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

TEST(InputErrorMessageTest, HasSourceFieldProblemAndValue) {
  EXPECT_EQ(InputErrorMessage("plant.json", "parameters[0].grid[2]", "grid point outside the range",
                              "1.5"),
            "plant.json: parameters[0].grid[2]: grid point outside the range (got 1.5)");
}

TEST(InputErrorMessageTest, OmitsEmptyParts) {
  EXPECT_EQ(InputErrorMessage("plant.json", "A", "missing required key"),
            "plant.json: A: missing required key");
  EXPECT_EQ(InputErrorMessage("plant.json", "", "cannot open", "x"),
            "plant.json: cannot open (got x)");
  EXPECT_EQ(InputErrorMessage("", "dt", "must be > 0", "0"), "input: dt: must be > 0 (got 0)");
  EXPECT_EQ(InputErrorMessage("", "", "bad"), "input: bad");
}

TEST(ThrowInputErrorTest, ThrowsInputErrorWithTheCanonicalMessage) {
  try {
    ThrowInputError("gain table 'pitch' v3", "nodes[3].K[1][0]", "entry is not finite", "NaN");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "gain table 'pitch' v3: nodes[3].K[1][0]: entry is not finite (got NaN)");
  }
  // An InputError is a std::runtime_error (callers may catch either).
  EXPECT_THROW(ThrowInputError("s", "f", "p"), std::runtime_error);
}

TEST(FormatNumberTest, SpecialValues) {
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "NaN");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(-0.0), "-0");
}

TEST(FormatNumberTest, ShortestFormThatRoundTrips) {
  EXPECT_EQ(FormatNumber(1.5), "1.5");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(-2.25), "-2.25");
  EXPECT_EQ(FormatNumber(123456.789), "123456.789");
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatNumber(1.0 / 3.0), "0.3333333333333333");  // 16 digits suffice
  EXPECT_EQ(FormatNumber(2.0 / 3.0), "0.6666666666666666");
}

TEST(FormatNumberTest, NoExponentForModerateMagnitudes) {
  // [1e-4, 1e16): plain decimal even where %g would pick an exponent.
  EXPECT_EQ(FormatNumber(10.0), "10");
  EXPECT_EQ(FormatNumber(100.0), "100");
  EXPECT_EQ(FormatNumber(-5000.0), "-5000");
  EXPECT_EQ(FormatNumber(1e6), "1000000");
  EXPECT_EQ(FormatNumber(1e15), "1000000000000000");
  EXPECT_EQ(FormatNumber(9999999999999998.0), "9999999999999998");
  EXPECT_EQ(FormatNumber(1e-4), "0.0001");
  EXPECT_EQ(FormatNumber(0.00025), "0.00025");
  // Outside that range the exponent form is allowed (and shorter).
  EXPECT_EQ(FormatNumber(1e16), "1e+16");
  EXPECT_EQ(FormatNumber(1e-5), "1e-05");
  EXPECT_EQ(FormatNumber(-2.5e300), "-2.5e+300");
  EXPECT_EQ(FormatNumber(1e300), "1e+300");
}

TEST(FormatNumberTest, RandomDoublesRoundTripBitExactly) {
  std::mt19937_64 engine(2024);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-320, 308);
  std::uniform_int_distribution<std::uint64_t> any_bits;
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    // Half with arbitrary bit patterns (every exponent, subnormals), half
    // with decimal-ish magnitudes.
    double value;
    if (i % 2 == 0) {
      const std::uint64_t bits = any_bits(engine);
      std::memcpy(&value, &bits, sizeof(value));
      if (!std::isfinite(value)) continue;
    } else {
      value = mantissa(engine) * std::pow(10.0, exponent(engine));
      if (!std::isfinite(value)) continue;
    }
    const std::string text = FormatNumber(value);
    ASSERT_EQ(Bits(std::strtod(text.c_str(), nullptr)), Bits(value)) << text;
    const double magnitude = std::fabs(value);
    if (magnitude >= 1e-4 && magnitude < 1e16) {
      ASSERT_EQ(text.find('e'), std::string::npos) << text;
    }
    ++checked;
  }
  EXPECT_GT(checked, 19000);
  // The extremes.
  for (const double value :
       {std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
        std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::max(),
        std::numeric_limits<double>::epsilon(), 1e-4, 1e16}) {
    const std::string text = FormatNumber(value);
    EXPECT_EQ(Bits(std::strtod(text.c_str(), nullptr)), Bits(value)) << text;
  }
}

TEST(FormatNumberTest, TextIsUsableInMessages) {
  EXPECT_THAT(InputErrorMessage("s", "f", "p", FormatNumber(0.5)), HasSubstr("(got 0.5)"));
}

}  // namespace
}  // namespace lpv
