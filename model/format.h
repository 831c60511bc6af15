#pragma once
/// @file
/// One number formatter for messages, reports and files: printf's %g and %f forms and the
/// shortest text that reads back exactly, each written once (C++17: the Simbody translation
/// units of sim/ may include it).

#include <string>

namespace vsg::model {

/// `x` in printf's "%.*g" form with `significant` significant digits (1 if less), which is also
/// std::ostream's default form at that precision: FormatG(0.1) == "0.1",
/// FormatG(2.0 / 3.0, 3) == "0.667", FormatG(1e-7) == "1e-07", FormatG(NaN) == "nan".
[[nodiscard]] std::string FormatG(double x, int significant = 6);

/// `x` in printf's "%.*f" form with `decimals` digits after the point (0 if less):
/// FormatFixed(3.14159, 2) == "3.14", FormatFixed(2.5, 0) == "2"; a value that rounds to zero
/// keeps its sign ("-0.00").
[[nodiscard]] std::string FormatFixed(double x, int decimals);

/// The shortest text that reads back as exactly `x` (std::to_chars): FormatShortest(0.1) ==
/// "0.1", FormatShortest(1e-7) == "1e-07", FormatShortest(0.30000000000000004) ==
/// "0.30000000000000004".
[[nodiscard]] std::string FormatShortest(double x);

}  // namespace vsg::model
