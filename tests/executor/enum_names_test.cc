// The executor's enumerations on their name tables (model/enum_names.h): every entry is its
// ToString, unique and found again, and a value outside the enumeration is "unknown".
#include <gtest/gtest.h>

#include "executor/executor.h"
#include "executor/hand_interface.h"
#include "tests/enum_round_trip.h"

namespace vsg::executor {
namespace {

using vsg::testing::ExpectOneVocabulary;

TEST(ExecutorEnumNamesTest, EveryTableIsItsToString) {
  ExpectOneVocabulary(
      kHandIoStatusNames, [](HandIoStatus s) { return ToString(s); }, "HandIoStatus");
  ExpectOneVocabulary(
      kHandFaultNames, [](HandFault f) { return ToString(f); }, "HandFault");
  ExpectOneVocabulary(
      kExecutorStatusNames, [](ExecutorStatus s) { return ToString(s); }, "ExecutorStatus");
  ExpectOneVocabulary(
      kHandPhaseNames, [](HandPhase p) { return ToString(p); }, "HandPhase");
  ExpectOneVocabulary(
      kFingerPhaseNames, [](FingerPhase p) { return ToString(p); }, "FingerPhase");
}

TEST(ExecutorEnumNamesTest, TheNamesInLogsStayAsTheyWere) {
  // Logs and the recorded runs carry these names: spelled out here, not read from the tables.
  EXPECT_EQ(ToString(HandIoStatus::kNoNewSample), "no_new_sample");
  EXPECT_EQ(ToString(HandFault::kOverTemperature), "over_temperature");
  EXPECT_EQ(ToString(ExecutorStatus::kFaultTorqueKindMismatch), "fault_torque_kind_mismatch");
  EXPECT_EQ(ToString(ExecutorStatus::kFaultNonFiniteOutput), "fault_non_finite_output");
  EXPECT_EQ(ToString(HandPhase::kGraspComplete), "grasp_complete");
  EXPECT_EQ(ToString(FingerPhase::kReactive), "reactive");
}

}  // namespace
}  // namespace vsg::executor
