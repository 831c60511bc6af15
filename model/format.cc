#include "model/format.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

namespace vsg::model {

std::string FormatG(double x, int significant) {
  char buffer[64];  // 17 significant digits, a sign, a point and an exponent fit many times over
  const int n = std::snprintf(buffer, sizeof buffer, "%.*g", std::clamp(significant, 1, 40), x);
  return std::string(buffer, static_cast<std::size_t>(std::max(n, 0)));
}

std::string FormatFixed(double x, int decimals) {
  // %f of a large value has as many digits as the value: ask snprintf for the length first.
  const int p = std::max(decimals, 0);
  const int n = std::snprintf(nullptr, 0, "%.*f", p, x);
  if (n <= 0) return {};
  std::string out(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(out.data(), out.size(), "%.*f", p, x);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

std::string FormatShortest(double x) {
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

}  // namespace vsg::model
