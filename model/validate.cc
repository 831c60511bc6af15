#include "model/validate.h"

#include <cmath>
#include <stdexcept>

#include "model/format.h"

namespace vsg::model {

std::string FieldMessage(std::string_view where, std::string_view field, double value,
                         std::string_view rule, CheckMessage style) {
  std::string out(where);
  out += ": ";
  out += field;
  if (style == CheckMessage::kAssign) {
    out += " = " + FormatG(value) + " ";
    out += rule;
  } else {
    out += ": ";
    out += rule;
    out += " (got " + FormatG(value) + ")";
  }
  return out;
}

void FailField(std::string_view where, std::string_view field, double value, std::string_view rule,
               CheckMessage style) {
  throw std::invalid_argument(FieldMessage(where, field, value, rule, style));
}

void RequireFinite(std::string_view where, std::string_view field, double value,
                   CheckMessage style) {
  if (!std::isfinite(value)) FailField(where, field, value, "must be finite", style);
}

void RequirePositive(std::string_view where, std::string_view field, double value,
                     CheckMessage style) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    FailField(
        where, field, value,
        style == CheckMessage::kAssign ? "must be finite and positive" : "must be finite and > 0",
        style);
  }
}

void RequireNonNegative(std::string_view where, std::string_view field, double value,
                        CheckMessage style) {
  if (!std::isfinite(value) || !(value >= 0.0)) {
    FailField(where, field, value,
              style == CheckMessage::kAssign ? "must be finite and non-negative"
                                             : "must be finite and >= 0",
              style);
  }
}

void RequireInRange(std::string_view where, std::string_view field, double value, double lo,
                    double hi, Interval ends, CheckMessage style) {
  const bool closed_lo = ends == Interval::kClosed || ends == Interval::kRightOpen;
  const bool closed_hi = ends == Interval::kClosed || ends == Interval::kLeftOpen;
  const bool above_lo = closed_lo ? value >= lo : value > lo;  // false for NaN
  const bool below_hi = closed_hi ? value <= hi : value < hi;
  if (above_lo && below_hi) return;
  const std::string rule = std::string("must be in ") + (closed_lo ? "[" : "(") + FormatG(lo) +
                           ", " + FormatG(hi) + (closed_hi ? "]" : ")");
  FailField(where, field, value, rule, style);
}

}  // namespace vsg::model
