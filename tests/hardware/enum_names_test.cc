// The hardware enumerations on their name tables (model/enum_names.h): every entry is its
// ToString (a null-terminated `const char*` for the real-time path and printf), unique and
// found again, and a value outside the enumeration is "unknown".
#include <gtest/gtest.h>

#include <cstring>

#include "hardware/allegro_codec.h"
#include "hardware/can_bus.h"
#include "hardware/can_frame.h"
#include "hardware/can_hand_driver.h"
#include "hardware/hand_protocol.h"
#include "hardware/in_process_bus.h"
#include "tests/enum_round_trip.h"

namespace vsg::hardware {
namespace {

using vsg::testing::ExpectOneVocabulary;

TEST(HardwareEnumNamesTest, EveryTableIsItsToString) {
  ExpectOneVocabulary(
      kCanErrorStateNames, [](CanErrorState s) { return ToString(s); }, "CanErrorState");
  ExpectOneVocabulary(
      kBusStatusNames, [](BusStatus s) { return ToString(s); }, "BusStatus");
  ExpectOneVocabulary(
      kFaultKindNames, [](FaultKind k) { return ToString(k); }, "FaultKind");
  ExpectOneVocabulary(
      kDriverStateNames, [](DriverState s) { return ToString(s); }, "DriverState");
  ExpectOneVocabulary(
      kHandMessageKindNames, [](HandMessageKind k) { return ToString(k); }, "HandMessageKind");
  ExpectOneVocabulary(
      kCodecStatusNames, [](CodecStatus s) { return ToString(s); }, "CodecStatus");
}

TEST(HardwareEnumNamesTest, TheTextsInMessagesStayAsTheyWere) {
  // Messages and logs carry these texts: spelled out here, not read from the tables.
  EXPECT_STREQ(ToString(CanErrorState::kBusOff), "bus-off");
  EXPECT_STREQ(ToString(BusStatus::kNoDevice), "the interface vanished (no such device)");
  EXPECT_STREQ(ToString(FaultKind::kWrongDlc), "wrong-dlc");
  EXPECT_STREQ(ToString(DriverState::kUnconfigured), "unconfigured");
  EXPECT_STREQ(ToString(HandMessageKind::kHostCommand), "host command");
  EXPECT_STREQ(ToString(CodecStatus::kWrongDlc), "payload length (DLC) wrong for the message");
  // The C string ends where the table's name ends.
  EXPECT_EQ(std::strlen(ToString(BusStatus::kIoError)),
            kBusStatusNames.Name(BusStatus::kIoError).size());
}

}  // namespace
}  // namespace vsg::hardware
