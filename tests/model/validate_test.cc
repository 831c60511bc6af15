// The one validation helper (model/validate.h): each check accepts what its rule allows (the
// boundary included or not as the rule says), refuses NaN and infinities, and throws
// std::invalid_argument with the message of the convention, spelled out here in full.
#include "model/validate.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "tests/expect_throws.h"

namespace vsg::model {
namespace {

using vsg::testing::ThrownMessage;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ValidateTest, PositiveAcceptsOnlyFiniteValuesAboveZero) {
  EXPECT_NO_THROW(RequirePositive("S", "x_m", 1e-300));
  EXPECT_NO_THROW(RequirePositive("S", "x_m", 1e300));
  EXPECT_EQ(ThrownMessage([] { RequirePositive("PlanRequest", "timeout_s", 0.0); }),
            "PlanRequest: timeout_s = 0 must be finite and positive");
  EXPECT_EQ(ThrownMessage([] { RequirePositive("PlanRequest", "timeout_s", -0.25); }),
            "PlanRequest: timeout_s = -0.25 must be finite and positive");
  EXPECT_EQ(ThrownMessage([] { RequirePositive("S", "x_m", kNaN); }),
            "S: x_m = nan must be finite and positive");
  EXPECT_EQ(ThrownMessage([] { RequirePositive("S", "x_m", kInf); }),
            "S: x_m = inf must be finite and positive");
  EXPECT_EQ(ThrownMessage([] {
              RequirePositive("executor config", "impedance.stiffness_N_per_m", 0.0,
                              CheckMessage::kRule);
            }),
            "executor config: impedance.stiffness_N_per_m: must be finite and > 0 (got 0)");
}

TEST(ValidateTest, NonNegativeAcceptsZero) {
  EXPECT_NO_THROW(RequireNonNegative("S", "x_m", 0.0));
  EXPECT_NO_THROW(RequireNonNegative("S", "x_m", -0.0));
  EXPECT_EQ(ThrownMessage([] { RequireNonNegative("SpringRequest", "d", -1.0); }),
            "SpringRequest: d = -1 must be finite and non-negative");
  EXPECT_EQ(ThrownMessage([] { RequireNonNegative("S", "d", -kInf, CheckMessage::kRule); }),
            "S: d: must be finite and >= 0 (got -inf)");
}

TEST(ValidateTest, FiniteRefusesNanAndInfinities) {
  EXPECT_NO_THROW(RequireFinite("S", "x", -1e308));
  EXPECT_EQ(
      ThrownMessage([] { RequireFinite("trial spec", "error_x_m", kNaN, CheckMessage::kRule); }),
      "trial spec: error_x_m: must be finite (got nan)");
  EXPECT_EQ(ThrownMessage([] { RequireFinite("S", "x", -kInf); }), "S: x = -inf must be finite");
}

TEST(ValidateTest, RangeEndsBelongAsTheIntervalSays) {
  EXPECT_NO_THROW(RequireInRange("S", "f", 0.0, 0.0, 1.0, Interval::kRightOpen));
  EXPECT_EQ(ThrownMessage([] {
              RequireInRange("trial config", "mass_spread", 1.0, 0.0, 1.0, Interval::kRightOpen,
                             CheckMessage::kRule);
            }),
            "trial config: mass_spread: must be in [0, 1) (got 1)");
  EXPECT_NO_THROW(RequireInRange("S", "f", 1.0, 0.0, 1.0, Interval::kLeftOpen));
  EXPECT_EQ(ThrownMessage([] { RequireInRange("S", "f", 0.0, 0.0, 1.0, Interval::kLeftOpen); }),
            "S: f = 0 must be in (0, 1]");
  EXPECT_NO_THROW(RequireInRange("S", "f", -2.5, -2.5, 2.5));  // closed by default
  EXPECT_EQ(ThrownMessage([] { RequireInRange("S", "f", 2.5, -2.5, 2.5, Interval::kOpen); }),
            "S: f = 2.5 must be in (-2.5, 2.5)");
  EXPECT_EQ(ThrownMessage([] { RequireInRange("S", "f", kNaN, -kInf, kInf); }),
            "S: f = nan must be in [-inf, inf]");
}

TEST(ValidateTest, FailFieldThrowsTheMessageOfEitherSpelling) {
  EXPECT_EQ(FieldMessage("S", "x", 1.5, "must be <= 1"), "S: x = 1.5 must be <= 1");
  EXPECT_EQ(FieldMessage("S", "x", 1.5, "must be <= 1", CheckMessage::kRule),
            "S: x: must be <= 1 (got 1.5)");
  EXPECT_THROW(FailField("S", "x", 1.5, "must be <= 1"), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::model
