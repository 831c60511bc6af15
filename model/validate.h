#pragma once
/// @file
/// One validation helper for configuration fields: each check names the structure (`where`)
/// and the field, and throws std::invalid_argument in one message convention with the value in
/// FormatG form (model/format.h, 6 significant digits). The convention has two spellings, both
/// kept because users and tests read them:
///   CheckMessage::kAssign: "<where>: <field> = <value> must be finite and positive"
///   CheckMessage::kRule:   "<where>: <field>: must be finite and > 0 (got <value>)"
/// (C++17: the Simbody translation units of sim/ may include it.)

#include <string>
#include <string_view>

namespace vsg::model {

/// The spelling of a check's message (see the file comment).
enum class CheckMessage {
  kAssign,  ///< "<where>: <field> = <value> <rule>", rules in words ("positive")
  kRule,    ///< "<where>: <field>: <rule> (got <value>)", rules as relations ("> 0")
};

/// Which ends of a range belong to it.
enum class Interval {
  kClosed,     ///< [lo, hi]
  kOpen,       ///< (lo, hi)
  kLeftOpen,   ///< (lo, hi]
  kRightOpen,  ///< [lo, hi)
};

/// The message of `value` of `field` in `where` breaking `rule` ("must be finite"), spelled as
/// `style` says.
[[nodiscard]] std::string FieldMessage(std::string_view where, std::string_view field, double value,
                                       std::string_view rule,
                                       CheckMessage style = CheckMessage::kAssign);

/// Throws std::invalid_argument(FieldMessage(where, field, value, rule, style)).
[[noreturn]] void FailField(std::string_view where, std::string_view field, double value,
                            std::string_view rule, CheckMessage style = CheckMessage::kAssign);

/// @throws std::invalid_argument unless `value` is finite ("must be finite").
void RequireFinite(std::string_view where, std::string_view field, double value,
                   CheckMessage style = CheckMessage::kAssign);

/// @throws std::invalid_argument unless `value` is finite and > 0 ("must be finite and
/// positive" / "must be finite and > 0").
void RequirePositive(std::string_view where, std::string_view field, double value,
                     CheckMessage style = CheckMessage::kAssign);

/// @throws std::invalid_argument unless `value` is finite and >= 0 ("must be finite and
/// non-negative" / "must be finite and >= 0").
void RequireNonNegative(std::string_view where, std::string_view field, double value,
                        CheckMessage style = CheckMessage::kAssign);

/// @throws std::invalid_argument unless `value` lies in the range from `lo` to `hi` whose ends
/// `ends` says ("must be in [0, 1)", the bounds in FormatG form); NaN is never in a range.
void RequireInRange(std::string_view where, std::string_view field, double value, double lo,
                    double hi, Interval ends = Interval::kClosed,
                    CheckMessage style = CheckMessage::kAssign);

}  // namespace vsg::model
