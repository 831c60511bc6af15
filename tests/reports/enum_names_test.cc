// The reports' enumeration on its name table (model/enum_names.h): every entry is its
// ToString, unique and found again, and a value outside the enumeration is "unknown".
#include <gtest/gtest.h>

#include "reports/report_data.h"
#include "tests/enum_round_trip.h"

namespace vsg::reports {
namespace {

TEST(ReportsEnumNamesTest, CellPaintsTableIsItsToString) {
  vsg::testing::ExpectOneVocabulary(
      kCellPaintNames, [](CellPaint p) { return ToString(p); }, "CellPaint");
  EXPECT_EQ(ToString(CellPaint::kNonAdaptiveOnly), "non-adaptive-only");  // in the report JSON
}

}  // namespace
}  // namespace vsg::reports
