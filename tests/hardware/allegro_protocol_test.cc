// The Allegro V4 protocol behind the HandProtocol interface, against the protocol facts
// (Allegro Hand V4 User's Manual 1.1, CAN chapter; the vendor drivers): wire ids, scaling,
// status rules, dry-run substitution, unknown-frame reporting.

#include "hardware/allegro_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace vsg::hardware {
namespace {

CanFrame Frame(uint32_t id, std::initializer_list<uint8_t> data, bool rtr = false) {
  CanFrame f;
  f.id = id;
  f.rtr = rtr;
  f.dlc = static_cast<uint8_t>(data.size());
  int i = 0;
  for (uint8_t b : data) f.data[i++] = b;
  return f;
}

TEST(AllegroV4ProtocolTest, LayoutNamesAndCaps) {
  const AllegroV4Protocol p;
  EXPECT_EQ(p.groups(), 4);
  EXPECT_EQ(p.joints_per_group(), 4);
  EXPECT_EQ(p.joints(), 16);
  EXPECT_STREQ(p.group_name(3), "thumb");
  EXPECT_EQ(p.default_joint_name(13), "thumb_j1");
  EXPECT_EQ(p.default_joint_name(6), "middle_j2");
  EXPECT_DOUBLE_EQ(p.position_period_s(), 0.003);
  // Vendor caps × 0.70 N·m / 1200: index roll 375, thumb roll 525, thumb far 270.
  EXPECT_DOUBLE_EQ(p.max_torque_N_m(0), 375 * 0.70 / 1200);
  EXPECT_DOUBLE_EQ(p.max_torque_N_m(12), 525 * 0.70 / 1200);
  EXPECT_DOUBLE_EQ(p.max_torque_N_m(15), 270 * 0.70 / 1200);
  EXPECT_EQ(p.max_torque_N_m(16), 0.0);
}

TEST(AllegroV4ProtocolTest, DecodesPositionsWithTheDriversScale) {
  const AllegroV4Protocol p;
  // Finger 2 (ring) position: wire id (0x22 << 2) | 0 = 0x088; counts 4500, -4500, 0, 32767.
  const CanFrame f = Frame(0x088, {0x94, 0x11, 0x6C, 0xEE, 0x00, 0x00, 0xFF, 0x7F});
  HandMessage m;
  p.Decode(f, &m);
  ASSERT_EQ(m.kind, HandMessageKind::kJointPositions);
  EXPECT_EQ(m.group, 2);
  EXPECT_EQ(m.count, 4);
  const double rad_per_count = 333.3 / 65536.0 * std::numbers::pi / 180.0;
  EXPECT_DOUBLE_EQ(m.values[0], 4500 * rad_per_count);
  EXPECT_DOUBLE_EQ(m.values[1], -4500 * rad_per_count);
  EXPECT_DOUBLE_EQ(m.values[2], 0.0);
  EXPECT_DOUBLE_EQ(m.values[3], 32767 * rad_per_count);
}

TEST(AllegroV4ProtocolTest, StatusAndIdentityFaultRules) {
  const AllegroV4Protocol p;
  HandMessage m;
  p.Decode(Frame(0x040, {0x01}), &m);  // servo on only
  ASSERT_EQ(m.kind, HandMessageKind::kStatus);
  EXPECT_EQ(m.fault, ReportedFault::kNone);
  p.Decode(Frame(0x040, {0x05}), &m);  // throttling is not a fault
  EXPECT_EQ(m.fault, ReportedFault::kNone);
  p.Decode(Frame(0x040, {0x02}), &m);
  EXPECT_EQ(m.fault, ReportedFault::kOverTemperature);
  p.Decode(Frame(0x040, {0x10}), &m);
  EXPECT_EQ(m.fault, ReportedFault::kOverTemperature);
  p.Decode(Frame(0x040, {0x08}), &m);
  EXPECT_EQ(m.fault, ReportedFault::kCommunication);
  EXPECT_NE(std::string(m.fault_text).find("communication timeout"), std::string::npos);
  // Information reply: hw 0x0400, fw 0x0123, left, palm 31 C, status 0.
  p.Decode(Frame(0x200, {0x00, 0x04, 0x23, 0x01, 0x01, 31, 0x00}), &m);
  ASSERT_EQ(m.kind, HandMessageKind::kIdentity);
  EXPECT_EQ(m.hardware_version, 0x0400u);
  EXPECT_EQ(m.firmware_version, 0x0123u);
  EXPECT_TRUE(m.left_hand);
  EXPECT_DOUBLE_EQ(m.board_temperature_C, 31.0);
  EXPECT_EQ(m.fault, ReportedFault::kNone);
  p.Decode(Frame(0x200, {0x00, 0x04, 0x23, 0x01, 0x00, 31, 0x10}), &m);
  EXPECT_EQ(m.fault, ReportedFault::kOverTemperature);
}

TEST(AllegroV4ProtocolTest, UnknownMalformedForeignAndOtherDevice) {
  const AllegroV4Protocol p;
  HandMessage m;
  p.Decode(Frame(0x7F0, {1, 2, 3}), &m);
  EXPECT_EQ(m.kind, HandMessageKind::kUnknown);
  EXPECT_NE(std::string(m.reason), "");
  CanFrame ext = Frame(0x088, {0, 0, 0, 0, 0, 0, 0, 0});
  ext.extended = true;
  p.Decode(ext, &m);
  EXPECT_EQ(m.kind, HandMessageKind::kUnknown);
  p.Decode(Frame(0x088, {0, 0, 0, 0, 0, 0}), &m);  // position with DLC 6
  EXPECT_EQ(m.kind, HandMessageKind::kMalformed);
  p.Decode(Frame(0x089, {0, 0, 0, 0, 0, 0, 0, 0}), &m);  // device 1's ring position
  EXPECT_EQ(m.kind, HandMessageKind::kOtherDevice);
  p.Decode(Frame(0x100, {}), &m);  // servo on from another host
  EXPECT_EQ(m.kind, HandMessageKind::kHostCommand);
  p.Decode(Frame(0x0C0, {0, 0, 0, 0, 0, 0, 0, 0}), &m);  // IMU
  EXPECT_EQ(m.kind, HandMessageKind::kIgnored);
}

TEST(AllegroV4ProtocolTest, TorqueEncodingRoundsAndClampsToTheCaps) {
  const AllegroV4Protocol p;
  const double per = 0.70 / 1200;
  // Index (caps 375, 675, 450, 285): 100.4 counts, -100.6 counts, over cap, under -cap.
  const double tau[4] = {100.4 * per, -100.6 * per, 500 * per, -300 * per};
  CanFrame f;
  double applied[4];
  EXPECT_TRUE(p.EncodeTorque(0, tau, &f, applied));
  EXPECT_EQ(f.id, 0x180u);
  EXPECT_EQ(f.dlc, 8);
  const int16_t want[4] = {100, -101, 450, -285};
  for (int j = 0; j < 4; ++j) {
    const auto got = static_cast<int16_t>(f.data[2 * j] | (f.data[2 * j + 1] << 8));
    EXPECT_EQ(got, want[j]) << j;
    EXPECT_DOUBLE_EQ(applied[j], want[j] * per) << j;
  }
  const double small[4] = {10 * per, 0, 0, 0};
  EXPECT_FALSE(p.EncodeTorque(3, small, &f, applied));
  EXPECT_EQ(f.id, 0x18Cu);
}

TEST(AllegroV4ProtocolTest, DryRunWithholdsServoOnAndZeroesTorque) {
  AllegroV4ProtocolConfig c;
  c.device_id = 2;
  const AllegroV4Protocol p(c);
  CanFrame r;
  EXPECT_EQ(p.DryRun(p.EncodeServo(true), &r), DryRunAction::kWithhold);
  EXPECT_EQ(p.EncodeServo(true).id, 0x102u);
  EXPECT_EQ(p.DryRun(p.EncodeServo(false), &r), DryRunAction::kPass);
  const double tau[4] = {0.1, 0.1, 0.1, 0.1};
  CanFrame t;
  double applied[4];
  (void)p.EncodeTorque(2, tau, &t, applied);
  ASSERT_EQ(p.DryRun(t, &r), DryRunAction::kReplace);
  EXPECT_EQ(r.id, 0x18Au);
  EXPECT_EQ(r.dlc, 8);
  for (int b = 0; b < 8; ++b) EXPECT_EQ(r.data[b], 0) << b;
  // Device 0's torque id is not this hand's: passes.
  EXPECT_EQ(p.DryRun(Frame(0x188, {0, 0, 0, 0, 0, 0, 0, 0}), &r), DryRunAction::kPass);
  EXPECT_THROW(AllegroV4Protocol(AllegroV4ProtocolConfig{4, {}, {}}), std::invalid_argument);
}

TEST(AllegroV4ProtocolTest, StreamsAndRequests) {
  const AllegroV4Protocol p;
  const CanFrame on = p.EncodeStreams(true, 100);
  EXPECT_EQ(on.id, 0x204u);
  EXPECT_EQ(on.dlc, 6);
  EXPECT_EQ(on.data[0], 3);    // position every 3 ms
  EXPECT_EQ(on.data[2], 0);    // IMU off
  EXPECT_EQ(on.data[4], 100);  // temperature every 100 ms
  const CanFrame off = p.EncodeStreams(false, 100);
  for (int b = 0; b < 6; ++b) EXPECT_EQ(off.data[b], 0) << b;
  CanFrame r;
  ASSERT_TRUE(p.EncodeIdentityRequest(&r));
  EXPECT_TRUE(r.rtr);
  EXPECT_EQ(r.id, 0x200u);
  ASSERT_TRUE(p.EncodeSerialRequest(&r));
  EXPECT_EQ(r.id, 0x220u);
  ASSERT_TRUE(p.EncodeStatusRequest(&r));
  EXPECT_EQ(r.id, 0x040u);
  EXPECT_EQ(p.HandToHostFilters().size(), 6u);
}

}  // namespace
}  // namespace vsg::hardware
