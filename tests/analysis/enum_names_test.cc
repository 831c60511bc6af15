// The analysis enumerations on their name tables (model/enum_names.h): every entry is its
// ToString, unique and found again, FromString gives it back, a value outside the enumeration
// is "unknown" and a name of none is refused with the accepted names.
#include <gtest/gtest.h>

#include "analysis/coverage.h"
#include "analysis/tolerance_design.h"
#include "tests/enum_round_trip.h"
#include "tests/expect_throws.h"

namespace vsg::analysis {
namespace {

using vsg::testing::ExpectOneVocabulary;
using vsg::testing::ExpectRoundTrip;
using vsg::testing::ThrownMessage;

TEST(AnalysisEnumNamesTest, EveryTableRoundTripsThroughItsPublicConversions) {
  ExpectOneVocabulary(
      kDesignTargetNames, [](DesignTarget t) { return ToString(t); }, "DesignTarget");
  ExpectRoundTrip(
      kSearchAlgorithmNames, [](SearchAlgorithm a) { return ToString(a); },
      SearchAlgorithmFromString, "SearchAlgorithm");
  ExpectRoundTrip(
      kRecordTracksNames, [](RecordTracks m) { return ToString(m); }, RecordTracksFromString,
      "RecordTracks");
}

TEST(AnalysisEnumNamesTest, ABadNameIsRefusedNamingTheAcceptedOnes) {
  EXPECT_EQ(ThrownMessage([] { static_cast<void>(SearchAlgorithmFromString("LN_PRAXIS")); }),
            "search algorithm 'LN_PRAXIS': expected LN_SBPLX, LN_NELDERMEAD, LN_BOBYQA or "
            "LN_COBYLA");
  EXPECT_EQ(ThrownMessage([] { static_cast<void>(RecordTracksFromString("some")); }),
            "record tracks 'some' is unknown, expected 'all', 'boundary' or 'none'");
}

}  // namespace
}  // namespace vsg::analysis
