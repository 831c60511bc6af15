// Golden-byte tests of the Allegro V4 codec. Every expected byte string below was written by
// hand from reference/allegro-v4-can.md (ID = msg_id << 2 | device, little-endian payloads),
// not produced by the code under test.

#include "hardware/allegro_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace vsg::hardware {
namespace {

CanFrame Frame(uint32_t id, std::vector<uint8_t> bytes, bool rtr = false) {
  CanFrame f;
  f.id = id;
  f.rtr = rtr;
  f.dlc = static_cast<uint8_t>(bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

void ExpectFrame(const CanFrame& f, uint32_t id, std::vector<uint8_t> bytes, bool rtr = false) {
  EXPECT_EQ(f.id, id) << std::hex << "id 0x" << f.id;
  EXPECT_EQ(f.rtr, rtr);
  EXPECT_FALSE(f.extended);
  EXPECT_FALSE(f.error);
  ASSERT_EQ(f.dlc, bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) {
    EXPECT_EQ(f.data[i], bytes[i]) << "byte " << i;
  }
  for (size_t i = bytes.size(); i < 8; ++i) EXPECT_EQ(f.data[i], 0) << "padding byte " << i;
}

template <typename T>
T DecodeAs(const AllegroCodec& codec, const CanFrame& f) {
  AllegroMessage m;
  const CodecStatus s = codec.Decode(f, &m);
  EXPECT_EQ(s, CodecStatus::kOk) << ToString(s);
  const T* t = std::get_if<T>(&m);
  EXPECT_NE(t, nullptr) << "decoded to the wrong message type (index " << m.index() << ")";
  return t != nullptr ? *t : T{};
}

TEST(AllegroCodecTest, RejectsDeviceIdOutsideTwoBits) {
  try {
    AllegroCodec c(4);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("device id 4 outside 0..3"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(AllegroCodec(-1), std::invalid_argument);
}

TEST(AllegroCodecTest, ServoOnOffGoldenBytes) {
  const AllegroCodec c0(0);
  ExpectFrame(c0.EncodeServoOn(), 0x100, {});
  ExpectFrame(c0.EncodeServoOff(), 0x104, {});
  const AllegroCodec c2(2);
  ExpectFrame(c2.EncodeServoOn(), 0x102, {});
  ExpectFrame(c2.EncodeServoOff(), 0x106, {});
  DecodeAs<AllegroServoOn>(c0, Frame(0x100, {}));
  DecodeAs<AllegroServoOff>(c2, Frame(0x106, {}));
}

TEST(AllegroCodecTest, SetTorqueGoldenBytesAllFingers) {
  const AllegroCodec c(0);
  const AllegroPwmCaps caps;
  CanFrame f;
  // Finger 2 (ring): 100, -100, 1, -1 → 64 00 | 9C FF | 01 00 | FF FF.
  ASSERT_EQ(c.EncodeSetTorque(2, {100, -100, 1, -1}, caps, &f), CodecStatus::kOk);
  ExpectFrame(f, 0x188, {0x64, 0x00, 0x9C, 0xFF, 0x01, 0x00, 0xFF, 0xFF});
  const uint32_t ids[] = {0x180, 0x184, 0x188, 0x18C};
  for (int finger = 0; finger < 4; ++finger) {
    ASSERT_EQ(c.EncodeSetTorque(finger, {0x0102, 0, 0, -0x0102}, caps, &f), CodecStatus::kOk);
    ExpectFrame(f, ids[finger], {0x02, 0x01, 0, 0, 0, 0, 0xFE, 0xFE});
    const auto t = DecodeAs<AllegroSetTorque>(c, f);
    EXPECT_EQ(t.finger, finger);
    EXPECT_EQ(t.pwm[0], 258);
    EXPECT_EQ(t.pwm[3], -258);
  }
  // Device 3: 0x18C | 3 = 0x18F for the thumb.
  ASSERT_EQ(AllegroCodec(3).EncodeZeroTorque(3, &f), CodecStatus::kOk);
  ExpectFrame(f, 0x18F, {0, 0, 0, 0, 0, 0, 0, 0});
}

TEST(AllegroCodecTest, SetTorqueClampsToPerJointCaps) {
  const AllegroCodec c(0);
  const AllegroPwmCaps caps;
  CanFrame f;
  // Thumb caps 525 / 405 / 270 / 270: 1000 → 525 (0x020D), -1000 → -405 (0xFE6B),
  // 270 stays, 271 → 270 (0x010E).
  ASSERT_EQ(c.EncodeSetTorque(3, {1000, -1000, 270, 271}, caps, &f), CodecStatus::kClamped);
  ExpectFrame(f, 0x18C, {0x0D, 0x02, 0x6B, 0xFE, 0x0E, 0x01, 0x0E, 0x01});
  // Index near joint cap 675 = 0x02A3; int16 extremes are clamped too.
  ASSERT_EQ(c.EncodeSetTorque(0, {-32768, 32767, 0, 0}, caps, &f), CodecStatus::kClamped);
  ExpectFrame(f, 0x180, {0x89, 0xFE, 0xA3, 0x02, 0, 0, 0, 0});
  // A cap above the global 1200 is limited to 1200 (0x04B0).
  AllegroPwmCaps wide;
  wide.counts.fill(32767);
  ASSERT_EQ(c.EncodeSetTorque(1, {2000, 0, 0, 0}, wide, &f), CodecStatus::kClamped);
  ExpectFrame(f, 0x184, {0xB0, 0x04, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(c.EncodeSetTorque(4, {0, 0, 0, 0}, caps, &f), CodecStatus::kBadFinger);
}

TEST(AllegroCodecTest, PwmCapsValidateNamesJoint) {
  AllegroPwmCaps caps;
  EXPECT_NO_THROW(caps.Validate());
  caps.counts[13] = 1300;
  try {
    caps.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("counts[13] (thumb joint 1) = 1300"),
              std::string::npos)
        << e.what();
  }
}

TEST(AllegroCodecTest, VendorPwmCapsPerJoint) {
  const AllegroPwmCaps caps;
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(caps.counts[4 * f + 0], 375);
    EXPECT_EQ(caps.counts[4 * f + 1], 675);
    EXPECT_EQ(caps.counts[4 * f + 2], 450);
    EXPECT_EQ(caps.counts[4 * f + 3], 285);
  }
  EXPECT_EQ(caps.counts[12], 525);
  EXPECT_EQ(caps.counts[13], 405);
  EXPECT_EQ(caps.counts[14], 270);
  EXPECT_EQ(caps.counts[15], 270);
}

TEST(AllegroCodecTest, TorqueToPwmScalingAndSafety) {
  const AllegroPwmCaps caps;
  const AllegroTorqueScaling scaling;  // 0.70 N·m at 1200 counts
  std::array<int16_t, 4> pwm{};
  // 0.1 N·m → 171.43 → 171; -0.05 → -85.7 → -86; 0.2 → 342.86 → 343 (< cap 450);
  // 0.3 N·m → 514 > far cap 285 → 285.
  EXPECT_EQ(AllegroTorqueToPwm(0, {0.1, -0.05, 0.2, 0.3}, caps, scaling, &pwm),
            CodecStatus::kClamped);
  EXPECT_EQ(pwm, (std::array<int16_t, 4>{171, -86, 343, 285}));
  EXPECT_EQ(AllegroTorqueToPwm(1, {0.1, -0.05, 0.2, 0.1}, caps, scaling, &pwm),
            CodecStatus::kOk);
  EXPECT_EQ(pwm, (std::array<int16_t, 4>{171, -86, 343, 171}));
  // Any non-finite value zeroes the finger.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(AllegroTorqueToPwm(2, {0.1, nan, 0.1, 0.1}, caps, scaling, &pwm),
            CodecStatus::kClamped);
  EXPECT_EQ(pwm, (std::array<int16_t, 4>{0, 0, 0, 0}));
  EXPECT_EQ(AllegroTorqueToPwm(3, {-inf, 0.0, 0.0, 0.0}, caps, scaling, &pwm),
            CodecStatus::kClamped);
  EXPECT_EQ(pwm, (std::array<int16_t, 4>{0, 0, 0, 0}));
  // Huge finite values clamp without integer overflow.
  EXPECT_EQ(AllegroTorqueToPwm(3, {1e300, -1e300, 0.0, 0.0}, caps, scaling, &pwm),
            CodecStatus::kClamped);
  EXPECT_EQ(pwm, (std::array<int16_t, 4>{525, -405, 0, 0}));
  EXPECT_EQ(AllegroTorqueToPwm(5, {0.1, 0.1, 0.1, 0.1}, caps, scaling, &pwm),
            CodecStatus::kBadFinger);
  AllegroTorqueScaling bad;
  bad.full_scale_torque_Nm = -0.7;
  EXPECT_EQ(AllegroTorqueToPwm(0, {0.1, 0.1, 0.1, 0.1}, caps, bad, &pwm),
            CodecStatus::kClamped);
  EXPECT_EQ(pwm, (std::array<int16_t, 4>{0, 0, 0, 0}));
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(AllegroCodecTest, PositionScalingMatchesDrivers) {
  // rad = raw × 333.3/65536 × π/180; 16384 counts = 83.325° = 1.454295599224275 rad.
  EXPECT_NEAR(AllegroCountsToRadians(16384), 1.454295599224275, 1e-14);
  EXPECT_NEAR(AllegroCountsToRadians(-1000), -0.08876315913234101, 1e-15);
  EXPECT_EQ(AllegroCountsToRadians(0), 0.0);
  // Inverse: 1 rad = 11265.94 counts → 11266.
  bool clamped = true;
  EXPECT_EQ(AllegroRadiansToCounts(1.0, &clamped), 11266);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(AllegroRadiansToCounts(10.0, &clamped), 32767);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(AllegroRadiansToCounts(-10.0, &clamped), -32768);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(AllegroRadiansToCounts(std::numeric_limits<double>::quiet_NaN(), &clamped), 0);
  EXPECT_TRUE(clamped);
  // Round trip is exact on counts.
  for (int raw = -32768; raw <= 32767; raw += 97) {
    EXPECT_EQ(AllegroRadiansToCounts(AllegroCountsToRadians(static_cast<int16_t>(raw))), raw);
  }
}

TEST(AllegroCodecTest, PeriodicReadGoldenBytes) {
  const AllegroCodec c(0);
  AllegroPeriodicRead p;
  p.position_ms = 3;
  ExpectFrame(c.EncodePeriodicRead(p), 0x204, {0x03, 0x00, 0x00, 0x00, 0x00, 0x00});
  p.imu_ms = 10;
  p.temperature_ms = 100;
  p.status_ms = 50;
  p.include_status = true;
  ExpectFrame(c.EncodePeriodicRead(p), 0x204,
              {0x03, 0x00, 0x0A, 0x00, 0x64, 0x00, 0x32, 0x00});
  const auto d = DecodeAs<AllegroPeriodicRead>(c, Frame(0x204, {0x03, 0, 0x0A, 0, 0x00, 0x01}));
  EXPECT_EQ(d.position_ms, 3);
  EXPECT_EQ(d.imu_ms, 10);
  EXPECT_EQ(d.temperature_ms, 256);
  EXPECT_FALSE(d.include_status);
  const auto d8 = DecodeAs<AllegroPeriodicRead>(
      c, Frame(0x204, {0x03, 0, 0x0A, 0, 0x64, 0, 0x32, 0}));
  EXPECT_TRUE(d8.include_status);
  EXPECT_EQ(d8.status_ms, 50);
  // Off: all zero (the hazardous vendor "shutdown" — the driver uses servo off instead).
  ExpectFrame(c.EncodePeriodicRead(AllegroPeriodicRead{}), 0x204, {0, 0, 0, 0, 0, 0});
}

TEST(AllegroCodecTest, RemoteRequestsGoldenIds) {
  const AllegroCodec c(0);
  struct Case {
    AllegroRequestKind what;
    int finger;
    uint32_t id;
  };
  const Case cases[] = {
      {AllegroRequestKind::kInformation, 0, 0x200}, {AllegroRequestKind::kSerial, 0, 0x220},
      {AllegroRequestKind::kPosition, 0, 0x080},    {AllegroRequestKind::kPosition, 3, 0x08C},
      {AllegroRequestKind::kImu, 0, 0x0C0},         {AllegroRequestKind::kTemperature, 1, 0x0E4},
      {AllegroRequestKind::kTemperature, 3, 0x0EC}, {AllegroRequestKind::kStatus, 0, 0x040},
  };
  for (const Case& k : cases) {
    CanFrame f;
    ASSERT_EQ(c.EncodeRequest(k.what, k.finger, &f), CodecStatus::kOk);
    ExpectFrame(f, k.id, {}, /*rtr=*/true);
    const auto r = DecodeAs<AllegroRequest>(c, f);
    EXPECT_EQ(r.what, k.what);
    if (k.what == AllegroRequestKind::kPosition || k.what == AllegroRequestKind::kTemperature) {
      EXPECT_EQ(r.finger, k.finger);
    }
  }
  CanFrame f;
  ASSERT_EQ(AllegroCodec(1).EncodeRequest(AllegroRequestKind::kInformation, 0, &f),
            CodecStatus::kOk);
  ExpectFrame(f, 0x201, {}, true);
  EXPECT_EQ(c.EncodeRequest(AllegroRequestKind::kPosition, 4, &f), CodecStatus::kBadFinger);
  EXPECT_EQ(c.EncodeRequest(AllegroRequestKind::kTemperature, -1, &f), CodecStatus::kBadFinger);
}

TEST(AllegroCodecTest, InformationReplyGoldenBytes) {
  const AllegroCodec c(0);
  AllegroInformation info;
  info.hardware_version = 0x0401;
  info.firmware_version = 0x0210;
  info.hand_side = 1;
  info.palm_temperature_C = 35;
  info.status = kAllegroStatusServoOn;
  ExpectFrame(c.EncodeInformation(info), 0x200, {0x01, 0x04, 0x10, 0x02, 0x01, 0x23, 0x01});
  // A right hand at -3 °C (0xFD) with a palm over-temperature fault (b4).
  const auto d = DecodeAs<AllegroInformation>(
      c, Frame(0x200, {0x34, 0x12, 0x78, 0x56, 0x00, 0xFD, 0x10}));
  EXPECT_EQ(d.hardware_version, 0x1234);
  EXPECT_EQ(d.firmware_version, 0x5678);
  EXPECT_FALSE(d.is_left());
  EXPECT_EQ(d.palm_temperature_C, -3);
  EXPECT_EQ(d.status, kAllegroStatusPalmOverTemperature);
}

TEST(AllegroCodecTest, SerialReplyGoldenBytes) {
  const AllegroCodec c(0);
  AllegroSerial s;
  const char text[] = "AH4L0123";
  for (int i = 0; i < 8; ++i) s.text[i] = text[i];
  ExpectFrame(c.EncodeSerial(s), 0x220, {0x41, 0x48, 0x34, 0x4C, 0x30, 0x31, 0x32, 0x33});
  const auto d = DecodeAs<AllegroSerial>(c, Frame(0x220, {'S', 'N', '4', '2', 0, 0, 0, 0}));
  EXPECT_EQ(std::string(d.text.data(), 4), "SN42");
  EXPECT_EQ(d.text[4], '\0');
}

TEST(AllegroCodecTest, PositionReplyGoldenBytes) {
  const AllegroCodec c(0);
  CanFrame f;
  // 0, 1000 (0x03E8), -1000 (0xFC18), 32767 (0x7FFF) for the middle finger.
  ASSERT_EQ(c.EncodePosition(1, {0, 1000, -1000, 32767}, &f), CodecStatus::kOk);
  ExpectFrame(f, 0x084, {0x00, 0x00, 0xE8, 0x03, 0x18, 0xFC, 0xFF, 0x7F});
  const auto p = DecodeAs<AllegroPosition>(
      c, Frame(0x08C, {0x00, 0x40, 0x00, 0x80, 0x01, 0x00, 0xFF, 0xFF}));
  EXPECT_EQ(p.finger, 3);
  EXPECT_EQ(p.counts, (std::array<int16_t, 4>{16384, -32768, 1, -1}));
  EXPECT_NEAR(AllegroCountsToRadians(p.counts[0]), 1.454295599224275, 1e-14);
  EXPECT_EQ(c.EncodePosition(-1, {0, 0, 0, 0}, &f), CodecStatus::kBadFinger);
}

TEST(AllegroCodecTest, ImuTemperatureStatusGoldenBytes) {
  const AllegroCodec c(0);
  AllegroImu imu;
  imu.wxyz = {16384, -2, 0, 0x0102};
  ExpectFrame(c.EncodeImu(imu), 0x0C0, {0x00, 0x40, 0xFE, 0xFF, 0x00, 0x00, 0x02, 0x01});
  EXPECT_EQ(DecodeAs<AllegroImu>(c, c.EncodeImu(imu)).wxyz, imu.wxyz);

  CanFrame f;
  ASSERT_EQ(c.EncodeTemperature(3, {25, -5, 60, 0}, &f), CodecStatus::kOk);
  ExpectFrame(f, 0x0EC, {0x19, 0xFB, 0x3C, 0x00});
  const auto t = DecodeAs<AllegroTemperature>(c, Frame(0x0E8, {0x50, 0x80, 0x00, 0x7F}));
  EXPECT_EQ(t.finger, 2);
  EXPECT_EQ(t.joint_C, (std::array<int8_t, 4>{80, -128, 0, 127}));

  ExpectFrame(c.EncodeStatus(0x1B), 0x040, {0x1B});
  const auto s = DecodeAs<AllegroStatus>(c, Frame(0x040, {0x05}));
  EXPECT_TRUE(s.servo_on());
  EXPECT_TRUE(s.throttling());
  EXPECT_FALSE(s.fault());  // throttling is a warning, not a fault
}

TEST(AllegroCodecTest, StatusBitsFromManual) {
  EXPECT_EQ(kAllegroStatusServoOn, 0x01);
  EXPECT_EQ(kAllegroStatusJointOverTemperature, 0x02);
  EXPECT_EQ(kAllegroStatusJointThrottling, 0x04);
  EXPECT_EQ(kAllegroStatusJointCommTimeout, 0x08);
  EXPECT_EQ(kAllegroStatusPalmOverTemperature, 0x10);
  for (uint8_t b : {uint8_t{0x02}, uint8_t{0x08}, uint8_t{0x10}, uint8_t{0x1F}}) {
    EXPECT_TRUE(AllegroStatus{b}.fault()) << int{b};
  }
  for (uint8_t b : {uint8_t{0x00}, uint8_t{0x01}, uint8_t{0x04}, uint8_t{0x05}}) {
    EXPECT_FALSE(AllegroStatus{b}.fault()) << int{b};
  }
}

TEST(AllegroCodecTest, SetPositionAndConfigGoldenBytes) {
  const AllegroCodec c(0);
  CanFrame f;
  ASSERT_EQ(c.EncodeSetPosition(2, {1, 2, -2, 0x1234}, &f), CodecStatus::kOk);
  ExpectFrame(f, 0x388, {0x01, 0x00, 0x02, 0x00, 0xFE, 0xFF, 0x34, 0x12});
  EXPECT_EQ(DecodeAs<AllegroSetPosition>(c, f).counts, (std::array<int16_t, 4>{1, 2, -2, 0x1234}));
  // Config (0x68 << 2 = 0x1A0): recognised, never encoded.
  const auto cfg = DecodeAs<AllegroConfigWrite>(c, Frame(0x1A0, {1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(cfg.bytes, (std::array<uint8_t, 6>{1, 2, 3, 4, 5, 6}));
}

TEST(AllegroCodecTest, DecodeRejectsWithClearStatus) {
  const AllegroCodec c(0);
  AllegroMessage m = AllegroStatus{0x42};
  struct Case {
    CanFrame frame;
    CodecStatus expected;
    const char* text;
  };
  CanFrame ext = Frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0});
  ext.extended = true;
  CanFrame err;
  err.error = true;
  err.id = kCanErrBusOff;
  err.dlc = 8;
  CanFrame big = Frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0});
  big.dlc = 9;
  const Case cases[] = {
      {Frame(0x080, {0, 0, 0, 0, 0, 0, 0}), CodecStatus::kWrongDlc, "DLC"},  // position DLC 7
      {Frame(0x040, {}), CodecStatus::kWrongDlc, "DLC"},                     // status DLC 0
      {Frame(0x0E0, {1, 2, 3, 4, 5}), CodecStatus::kWrongDlc, "DLC"},        // temperature 5
      {Frame(0x200, {1, 2, 3, 4, 5, 6, 7, 8}), CodecStatus::kWrongDlc, "DLC"},
      {Frame(0x204, {3, 0, 0, 0, 0, 0, 0}), CodecStatus::kWrongDlc, "DLC"},  // periodic 7
      {Frame(0x100, {1}), CodecStatus::kWrongDlc, "DLC"},                    // servo on + byte
      {Frame(0x180, {0, 0, 0, 0, 0, 0}), CodecStatus::kWrongDlc, "DLC"},     // torque 6
      {big, CodecStatus::kWrongDlc, "DLC"},
      {Frame(0x7F0, {1, 2}), CodecStatus::kUnknownId, "identifier"},
      {Frame(0x000, {}), CodecStatus::kUnknownId, "identifier"},
      {Frame(0x090, {0, 0, 0, 0, 0, 0, 0, 0}), CodecStatus::kUnknownId, "identifier"},
      {Frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0}), CodecStatus::kOtherDevice, "another device"},
      {ext, CodecStatus::kExtendedId, "29-bit"},
      {err, CodecStatus::kErrorFrame, "error frame"},
      {Frame(0x100, {}, true), CodecStatus::kUnexpectedRtr, "remote"},
      {Frame(0x180, {}, true), CodecStatus::kUnexpectedRtr, "remote"},
      {Frame(0x080, std::vector<uint8_t>(8, 0), true), CodecStatus::kWrongDlc, "DLC"},
  };
  for (const Case& k : cases) {
    const CodecStatus s = c.Decode(k.frame, &m);
    EXPECT_EQ(s, k.expected) << std::hex << "id 0x" << k.frame.id << ": " << ToString(s);
    EXPECT_NE(std::string(ToString(s)).find(k.text), std::string::npos) << ToString(s);
    // A failed decode leaves the output untouched.
    ASSERT_TRUE(std::holds_alternative<AllegroStatus>(m));
    EXPECT_EQ(std::get<AllegroStatus>(m).bits, 0x42);
  }
}

TEST(AllegroCodecTest, StatusTextsAreDistinct) {
  std::set<std::string> texts;
  for (int s = 0; s <= static_cast<int>(CodecStatus::kUnexpectedRtr); ++s) {
    texts.insert(ToString(static_cast<CodecStatus>(s)));
  }
  EXPECT_EQ(texts.size(), static_cast<size_t>(CodecStatus::kUnexpectedRtr) + 1);
}

TEST(AllegroCodecTest, HandToHostFiltersPassExactlyTheHandMessages) {
  for (int device = 0; device < 4; ++device) {
    const AllegroCodec c(device);
    const auto filters = c.HandToHostFilters();
    for (uint32_t id = 0; id <= kCanStandardIdMask; ++id) {
      CanFrame f;
      f.id = id;
      const bool pass = std::any_of(filters.begin(), filters.end(),
                                    [&f](const CanFilter& flt) { return Matches(flt, f); });
      // The oracle: decode as a hand → host message type of this device.
      bool hand_to_host = false;
      if ((id & 3) == static_cast<uint32_t>(device)) {
        const uint32_t msg = id >> 2;
        hand_to_host = msg == 0x10 || (msg >= 0x20 && msg <= 0x23) || msg == 0x30 ||
                       (msg >= 0x38 && msg <= 0x3B) || msg == 0x80 || msg == 0x88;
      }
      EXPECT_EQ(pass, hand_to_host) << "device " << device << std::hex << " id 0x" << id;
    }
  }
}

TEST(AllegroCodecTest, RandomFramesNeverCrashAndRoundTrip) {
  std::mt19937 rng(20240611);
  const AllegroCodec c(0);
  int ok = 0;
  for (int i = 0; i < 200000; ++i) {
    // Half the frames use an Allegro message id (any device), half any 11-bit id; lengths
    // favour the ones the protocol uses so that many frames decode.
    static constexpr uint32_t kMsgIds[] = {0x10, 0x20, 0x21, 0x22, 0x23, 0x30, 0x38, 0x39,
                                           0x3A, 0x3B, 0x40, 0x41, 0x60, 0x61, 0x62, 0x63,
                                           0x68, 0x80, 0x81, 0x88, 0xE0, 0xE1, 0xE2, 0xE3};
    static constexpr uint8_t kDlcs[] = {0, 1, 4, 6, 7, 8, 2, 3, 5, 9};
    CanFrame f;
    f.id = (rng() % 2 == 0) ? ((kMsgIds[rng() % 24] << 2) | (rng() % 4 == 0 ? 1u : 0u))
                            : (rng() & 0x7FF);
    f.rtr = (rng() % 8) == 0;
    f.dlc = kDlcs[rng() % 10];  // includes the invalid 9
    for (auto& b : f.data) b = static_cast<uint8_t>(rng());
    if (f.rtr || f.dlc <= 8) {
      for (int k = f.rtr ? 0 : f.dlc; k < 8; ++k) f.data[k] = 0;
    }
    AllegroMessage m;
    if (c.Decode(f, &m) != CodecStatus::kOk) continue;
    ++ok;
    // Re-encode what was decoded and compare with the original frame.
    CanFrame g;
    bool encoded = true;
    std::visit(
        [&](const auto& msg) {
          using T = std::decay_t<decltype(msg)>;
          AllegroPwmCaps wide;
          wide.counts.fill(1200);
          if constexpr (std::is_same_v<T, AllegroServoOn>) g = c.EncodeServoOn();
          else if constexpr (std::is_same_v<T, AllegroServoOff>) g = c.EncodeServoOff();
          else if constexpr (std::is_same_v<T, AllegroPosition>)
            encoded = c.EncodePosition(msg.finger, msg.counts, &g) == CodecStatus::kOk;
          else if constexpr (std::is_same_v<T, AllegroSetPosition>)
            encoded = c.EncodeSetPosition(msg.finger, msg.counts, &g) == CodecStatus::kOk;
          else if constexpr (std::is_same_v<T, AllegroImu>) g = c.EncodeImu(msg);
          else if constexpr (std::is_same_v<T, AllegroTemperature>)
            encoded = c.EncodeTemperature(msg.finger, msg.joint_C, &g) == CodecStatus::kOk;
          else if constexpr (std::is_same_v<T, AllegroStatus>) g = c.EncodeStatus(msg.bits);
          else if constexpr (std::is_same_v<T, AllegroInformation>) g = c.EncodeInformation(msg);
          else if constexpr (std::is_same_v<T, AllegroSerial>) g = c.EncodeSerial(msg);
          else if constexpr (std::is_same_v<T, AllegroPeriodicRead>) g = c.EncodePeriodicRead(msg);
          else if constexpr (std::is_same_v<T, AllegroRequest>)
            encoded = c.EncodeRequest(msg.what, msg.finger, &g) == CodecStatus::kOk;
          else if constexpr (std::is_same_v<T, AllegroSetTorque>) {
            // Only counts within ±1200 survive re-encoding unchanged.
            bool in_range = true;
            for (int16_t v : msg.pwm) in_range = in_range && v >= -1200 && v <= 1200;
            encoded = in_range && c.EncodeSetTorque(msg.finger, msg.pwm, wide, &g) ==
                                      CodecStatus::kOk;
          } else {
            encoded = false;  // config writes are never encoded
          }
        },
        m);
    if (encoded) {
      EXPECT_TRUE(SameContent(f, g)) << std::hex << "id 0x" << f.id;
    }
  }
  EXPECT_GT(ok, 5000);  // the generator does reach valid messages
}

}  // namespace
}  // namespace vsg::hardware
