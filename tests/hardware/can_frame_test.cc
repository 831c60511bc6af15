#include "hardware/can_frame.h"

#include <gtest/gtest.h>

#include <string>

namespace vsg::hardware {
namespace {

CanFrame ErrorFrame(uint32_t cls, uint8_t ctrl = 0, uint8_t tx = 0, uint8_t rx = 0) {
  CanFrame f;
  f.error = true;
  f.id = cls;
  f.dlc = 8;
  f.data[1] = ctrl;
  f.data[6] = tx;
  f.data[7] = rx;
  return f;
}

TEST(CanFrameTest, WellFormedChecksDlcAndIdRange) {
  CanFrame f;
  f.id = 0x7FF;
  EXPECT_TRUE(IsWellFormed(f));
  f.id = 0x800;
  EXPECT_FALSE(IsWellFormed(f));
  f.extended = true;
  EXPECT_TRUE(IsWellFormed(f));
  f.id = 0x20000000;
  EXPECT_FALSE(IsWellFormed(f));
  f.id = 0x123;
  f.extended = false;
  f.dlc = 9;
  EXPECT_FALSE(IsWellFormed(f));
}

TEST(CanFrameTest, SameContentIgnoresTimestampAndPadding) {
  CanFrame a;
  a.id = 0x80;
  a.dlc = 2;
  a.data = {1, 2, 0, 0, 0, 0, 0, 0};
  CanFrame b = a;
  b.timestamp_ns = 12345;
  b.data[5] = 9;  // past the DLC
  EXPECT_TRUE(SameContent(a, b));
  b.data[1] = 3;
  EXPECT_FALSE(SameContent(a, b));
  CanFrame r = a;
  r.rtr = true;
  EXPECT_FALSE(SameContent(a, r));
}

TEST(CanFrameTest, FilterSemanticsLikeKernel) {
  const CanFilter position{0x080, 0x7F3, false};  // 0x080, 0x084, 0x088, 0x08C
  CanFrame f;
  for (uint32_t id : {0x080u, 0x084u, 0x088u, 0x08Cu}) {
    f.id = id;
    EXPECT_TRUE(Matches(position, f)) << id;
  }
  for (uint32_t id : {0x081u, 0x090u, 0x180u, 0x000u}) {
    f.id = id;
    EXPECT_FALSE(Matches(position, f)) << id;
  }
  f.id = 0x080;
  f.rtr = true;  // remote frames pass like data frames
  EXPECT_TRUE(Matches(position, f));
  f.extended = true;  // but the format must match
  EXPECT_FALSE(Matches(position, f));
  CanFrame e = ErrorFrame(kCanErrBusOff);
  EXPECT_FALSE(Matches(CanFilter{0, 0, false}, e));
}

TEST(CanFrameTest, DecodesBusOffAndPassive) {
  const CanErrorInfo off = DecodeErrorFrame(ErrorFrame(kCanErrBusOff));
  EXPECT_TRUE(off.valid);
  ASSERT_TRUE(off.has_state);
  EXPECT_EQ(off.state, CanErrorState::kBusOff);

  const CanErrorInfo pas =
      DecodeErrorFrame(ErrorFrame(kCanErrController | kCanErrCounters, kCanCtrlTxPassive, 130, 5));
  ASSERT_TRUE(pas.has_state);
  EXPECT_EQ(pas.state, CanErrorState::kPassive);
  ASSERT_TRUE(pas.has_counters);
  EXPECT_EQ(pas.tx_error_count, 130);
  EXPECT_EQ(pas.rx_error_count, 5);

  // Warning and passive bits together: the worse one wins.
  const CanErrorInfo both = DecodeErrorFrame(
      ErrorFrame(kCanErrController, kCanCtrlRxWarning | kCanCtrlRxPassive | kCanCtrlRxOverflow));
  EXPECT_EQ(both.state, CanErrorState::kPassive);
  EXPECT_TRUE(both.rx_overflow);

  const CanErrorInfo back = DecodeErrorFrame(ErrorFrame(kCanErrController, kCanCtrlActive));
  ASSERT_TRUE(back.has_state);
  EXPECT_EQ(back.state, CanErrorState::kActive);

  const CanErrorInfo restarted = DecodeErrorFrame(ErrorFrame(kCanErrRestarted));
  EXPECT_TRUE(restarted.restarted);
  EXPECT_EQ(restarted.state, CanErrorState::kActive);

  const CanErrorInfo ack = DecodeErrorFrame(ErrorFrame(kCanErrNoAck | kCanErrProtocol));
  EXPECT_FALSE(ack.has_state);
  EXPECT_TRUE(ack.no_ack);
  EXPECT_TRUE(ack.protocol);

  CanFrame data;
  data.id = kCanErrBusOff;  // a data frame with the same bits is not an error frame
  EXPECT_FALSE(DecodeErrorFrame(data).valid);
}

TEST(CanFrameTest, MakeErrorFrameRoundTrips) {
  for (CanErrorState s : {CanErrorState::kActive, CanErrorState::kWarning,
                          CanErrorState::kPassive, CanErrorState::kBusOff}) {
    const CanFrame f = MakeErrorFrame(s, 200, 7);
    EXPECT_TRUE(IsWellFormed(f));
    const CanErrorInfo info = DecodeErrorFrame(f);
    ASSERT_TRUE(info.has_state) << ToString(s);
    EXPECT_EQ(info.state, s) << ToString(s);
    EXPECT_EQ(info.tx_error_count, 200);
    EXPECT_EQ(info.rx_error_count, 7);
  }
  EXPECT_EQ(std::string(ToString(CanErrorState::kBusOff)), "bus-off");
  EXPECT_EQ(std::string(ToString(CanErrorState::kPassive)), "error-passive");
}

}  // namespace
}  // namespace vsg::hardware
