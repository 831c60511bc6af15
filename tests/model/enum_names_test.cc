// The enumerations' name tables (model/enum_names.h): the table's own rules, and every table
// of the code base round-tripped through the public ToString / FromString functions that read
// it (one vocabulary: the file, flag and message names of each enumerator from one place).
#include "model/enum_names.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "datasets/mesh_io.h"
#include "executor/config.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/mesh.h"
#include "model/object.h"
#include "planner/collision.h"
#include "planner/ik.h"
#include "planner/plan.h"
#include "sim/plant.h"
#include "sim/plant_reference.h"
#include "sim/trial.h"
#include "tests/enum_round_trip.h"

namespace vsg::model {
namespace {

enum class Colour : unsigned char { kRed, kGreen, kBlue };
constexpr auto kColourNames = MakeEnumTable<Colour>(
    {{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}});

TEST(EnumNamesTest, NamesFindsAndListsTheEntries) {
  static_assert(kColourNames.Name(Colour::kGreen) == "green");
  static_assert(kColourNames.Find("blue") == Colour::kBlue);
  EXPECT_EQ(kColourNames.Name(Colour::kRed), "red");
  EXPECT_EQ(kColourNames.Find("green"), Colour::kGreen);
  EXPECT_EQ(kColourNames.Find("Green"), std::nullopt);  // exact names only
  EXPECT_EQ(kColourNames.Find(""), std::nullopt);
  EXPECT_EQ(kColourNames.List(), "red, green, blue");
  EXPECT_EQ(kColourNames.List(true), "\"red\", \"green\", \"blue\"");
}

TEST(EnumNamesTest, AValueOutsideTheEnumerationIsUnknown) {
  const auto cast = static_cast<Colour>(7);  // e.g. a corrupt byte read into the enum
  EXPECT_FALSE(kColourNames.Contains(cast));
  EXPECT_EQ(kColourNames.Name(cast), "unknown");
  EXPECT_TRUE(kColourNames.Contains(Colour::kBlue));
}

using vsg::testing::ExpectOneVocabulary;
using vsg::testing::ExpectRoundTrip;

TEST(EnumNamesTest, EveryTableRoundTripsThroughItsPublicConversions) {
  ExpectRoundTrip(
      kApproachNames, [](Approach a) { return ToString(a); }, ApproachFromString, "Approach");
  ExpectRoundTrip(
      kTorqueSensingNames, [](TorqueSensing t) { return ToString(t); }, TorqueSensingFromString,
      "TorqueSensing");
  ExpectOneVocabulary(
      kJointTypeNames, [](JointType t) { return ToString(t); }, "JointType");
  ExpectOneVocabulary(
      kMeshDefectNames, [](MeshDefect d) { return ToString(d); }, "MeshDefect");
  ExpectOneVocabulary(
      kPrimitiveKindNames, [](Primitive::Kind k) { return ToString(k); }, "Primitive::Kind");
  ExpectOneVocabulary(
      planner::kPlanStatusNames, [](planner::PlanStatus s) { return planner::ToString(s); },
      "PlanStatus");
  ExpectRoundTrip(
      planner::kFingerFormNames, [](planner::FingerForm f) { return planner::ToString(f); },
      planner::FingerFormFromString, "FingerForm");
  ExpectOneVocabulary(
      planner::kIkStatusNames, [](planner::IkStatus s) { return planner::ToString(s); },
      "IkStatus");
  ExpectOneVocabulary(
      planner::kCollisionBodyNames, [](planner::CollisionBody b) { return planner::ToString(b); },
      "CollisionBody");
  ExpectOneVocabulary(
      sim::internal::kCouplingModelNames,
      [](sim::internal::CouplingModel m) { return sim::internal::ToString(m); }, "CouplingModel");
  ExpectRoundTrip(
      sim::kTrialOutcomeNames, [](sim::TrialOutcome o) { return sim::ToString(o); },
      sim::TrialOutcomeFromString, "TrialOutcome");
  ExpectOneVocabulary(
      datasets::kMeshFormatNames, [](datasets::MeshFormat f) { return datasets::ToString(f); },
      "MeshFormat");
}

TEST(EnumNamesTest, TheApproachRequestAddsAutoToThePlansNames) {
  EXPECT_EQ(planner::ApproachRequestFromString("auto"), std::nullopt);
  for (const EnumName<Approach>& e : kApproachNames.entries()) {
    EXPECT_EQ(planner::ApproachRequestFromString(e.name), e.value);
  }
  EXPECT_THROW(planner::ApproachRequestFromString("below"), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::model
