#pragma once
// The checks of an enumeration's name table (model/enum_names.h) through its public ToString and
// FromString, for the tests of every module: each entry's name is ToString's, unique in the
// table and found again; a value outside the enumeration is "unknown"; a FromString gives every
// entry back and refuses a name of none.

#include <gtest/gtest.h>

#include <cstddef>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "model/enum_names.h"

namespace vsg::testing {

/// Every entry of `table`: to_string(value) is its name (a `const char*` result must end where
/// the name ends, i.e. the table's names are null-terminated), unique in the table, and
/// table.Find gives the value back; the value one past the last enumerator names "unknown".
template <typename E, std::size_t N, typename ToStringFn>
void ExpectOneVocabulary(const model::EnumTable<E, N>& table, ToStringFn to_string,
                         const char* what) {
  std::set<std::string> seen;
  for (const model::EnumName<E>& e : table.entries()) {
    EXPECT_EQ(std::string_view(to_string(e.value)), e.name) << what;
    EXPECT_TRUE(seen.insert(std::string(e.name)).second) << what << ": '" << e.name << "' twice";
    EXPECT_EQ(table.Find(e.name), e.value) << what;
  }
  EXPECT_EQ(table.Find("no such name"), std::nullopt) << what;
  // E.g. a corrupt byte cast into the enumeration.
  const auto outside = static_cast<E>(static_cast<std::underlying_type_t<E>>(N));
  EXPECT_EQ(std::string_view(to_string(outside)), "unknown") << what;
}

/// ExpectOneVocabulary, and from_string(to_string(v)) == v for every entry; from_string of a
/// name of no entry throws std::invalid_argument.
template <typename E, std::size_t N, typename ToStringFn, typename FromStringFn>
void ExpectRoundTrip(const model::EnumTable<E, N>& table, ToStringFn to_string,
                     FromStringFn from_string, const char* what) {
  ExpectOneVocabulary(table, to_string, what);
  for (const model::EnumName<E>& e : table.entries()) {
    EXPECT_EQ(from_string(to_string(e.value)), e.value) << what;
  }
  EXPECT_THROW(static_cast<void>(from_string("no such name")), std::invalid_argument) << what;
}

}  // namespace vsg::testing
