#pragma once
/// @file
/// One table per enumeration gives its names in files, flags and messages, both ways: ToString
/// and FromString read the same table, so they cannot disagree, and a test round-trips every
/// entry (tests/model/enum_names_test.cc). A table lists the enumerators in their declaration
/// order from 0 (EnumTable checks that at compile time: a table with an enumerator skipped or
/// out of order does not compile).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace vsg::model {

/// One enumerator and its name.
template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

/// The names of enumeration E, entry i naming the enumerator of value i (C++17: the Simbody
/// translation units of sim/ include the headers that hold tables).
template <typename E, std::size_t N>
class EnumTable {
 public:
  static_assert(std::is_enum_v<E>);
  constexpr explicit EnumTable(const std::array<EnumName<E>, N>& entries) : entries_(entries) {
    for (std::size_t i = 0; i < N; ++i) {
      if (static_cast<std::size_t>(entries_[i].value) != i || entries_[i].name.empty()) {
        // Not a constant expression: a table out of declaration order fails to compile.
        throw "EnumTable: entries must list the enumerators in order from 0, each named";
      }
    }
  }

  /// The name of `value` ("unknown" for a value outside the enumeration, e.g. a cast integer).
  [[nodiscard]] constexpr std::string_view Name(E value) const {
    return Contains(value) ? entries_[static_cast<std::size_t>(value)].name : "unknown";
  }
  /// Whether `value` is one of the enumerators.
  [[nodiscard]] constexpr bool Contains(E value) const {
    return static_cast<std::size_t>(value) < N;
  }
  /// The enumerator named `text` exactly, or nullopt.
  [[nodiscard]] constexpr std::optional<E> Find(std::string_view text) const {
    for (const EnumName<E>& e : entries_) {
      if (e.name == text) return e.value;
    }
    return std::nullopt;
  }
  /// The names for a message: `"a", "b", "c"` (quote = true) or `a, b, c`.
  [[nodiscard]] std::string List(bool quote = false) const {
    std::string out;
    for (const EnumName<E>& e : entries_) {
      if (!out.empty()) out += ", ";
      out += quote ? "\"" + std::string(e.name) + "\"" : std::string(e.name);
    }
    return out;
  }
  [[nodiscard]] constexpr const std::array<EnumName<E>, N>& entries() const { return entries_; }

 private:
  std::array<EnumName<E>, N> entries_;
};

/// The table of E from its entries, e.g.
///   inline constexpr auto kColourNames = MakeEnumTable<Colour>({{Colour::kRed, "red"}, …});
/// (C++17 as well: the Simbody translation units include these headers.)
template <typename E, std::size_t N>
constexpr EnumTable<E, N> MakeEnumTable(const EnumName<E> (&entries)[N]) {
  std::array<EnumName<E>, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = entries[i];
  return EnumTable<E, N>(a);
}

}  // namespace vsg::model
