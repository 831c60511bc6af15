// The one number formatter (model/format.h): literal texts for the cases messages and files rely
// on, and cross-checks against the forms it replaced (std::ostream at a precision, printf's %f,
// a std::from_chars read-back) over random values of every magnitude.
#include "model/format.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ios>
#include <limits>
#include <random>
#include <sstream>
#include <string>

namespace vsg::model {
namespace {

TEST(FormatTest, GeneralFormMatchesPrintfsG) {
  EXPECT_EQ(FormatG(0.1), "0.1");
  EXPECT_EQ(FormatG(-1.0), "-1");
  EXPECT_EQ(FormatG(0.0), "0");
  EXPECT_EQ(FormatG(-0.0), "-0");
  EXPECT_EQ(FormatG(1e-7), "1e-07");
  EXPECT_EQ(FormatG(123456789.0), "1.23457e+08");
  EXPECT_EQ(FormatG(2.0 / 3.0, 3), "0.667");
  EXPECT_EQ(FormatG(0.0049999, 4), "0.005");
  EXPECT_EQ(FormatG(1.0 / 3.0, 17), "0.33333333333333331");
  EXPECT_EQ(FormatG(5.0, 0), "5");  // fewer than 1 digit: 1
  EXPECT_EQ(FormatG(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatG(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatG(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatG(-std::numeric_limits<double>::max()), "-1.79769e+308");
}

TEST(FormatTest, FixedFormMatchesPrintfsF) {
  EXPECT_EQ(FormatFixed(3.14159, 2), "3.14");
  EXPECT_EQ(FormatFixed(2.5, 0), "2");  // round half to even, as printf
  EXPECT_EQ(FormatFixed(-0.001, 2), "-0.00");
  EXPECT_EQ(FormatFixed(12.0, 3), "12.000");
  EXPECT_EQ(FormatFixed(1.5, -1), "2");  // fewer than 0 decimals: 0
  EXPECT_EQ(FormatFixed(std::numeric_limits<double>::quiet_NaN(), 1), "nan");
  // A value wider than any small buffer: all 309 integer digits.
  EXPECT_EQ(FormatFixed(std::numeric_limits<double>::max(), 1).size(), 309u + 2u);
}

TEST(FormatTest, ShortestFormReadsBackExactly) {
  EXPECT_EQ(FormatShortest(0.1), "0.1");
  EXPECT_EQ(FormatShortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatShortest(1e-7), "1e-07");
  EXPECT_EQ(FormatShortest(250.0), "250");
  EXPECT_EQ(FormatShortest(-0.0), "-0");
}

// The forms the local formatters had (std::ostream at a precision; printf's %.*f; to_chars),
// against the one formatter, for values of every magnitude and sign.
TEST(FormatTest, AgreesWithTheStreamAndPrintfFormsOverRandomValues) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (int i = 0; i < 20000; ++i) {
    const double x = mantissa(rng) * std::pow(10.0, exponent(rng));
    for (int precision : {3, 4, 6, 9, 17}) {
      std::ostringstream s;
      s.precision(precision);
      s << x;
      ASSERT_EQ(FormatG(x, precision), s.str()) << x;
    }
    for (int decimals : {0, 1, 2, 3}) {
      std::ostringstream s;
      s.setf(std::ios::fixed);
      s.precision(decimals);
      s << x;
      ASSERT_EQ(FormatFixed(x, decimals), s.str()) << x;
    }
    const std::string shortest = FormatShortest(x);
    double back = 0.0;
    std::from_chars(shortest.data(), shortest.data() + shortest.size(), back);
    ASSERT_EQ(back, x) << shortest;
    ASSERT_LE(shortest.size(), FormatG(x, 17).size()) << x;  // never longer than 17 digits
  }
}

}  // namespace
}  // namespace vsg::model
