#include "hardware/allegro_replay.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace vsg::hardware {
namespace {

class AllegroReplayTest : public ::testing::Test {
 protected:
  void Add(CanFrame f, int64_t t_ns) {
    f.timestamp_ns = t_ns;
    records_.push_back(CanLogRecord{f, "can0"});
  }

  // A scripted session: servo on, 10 cycles of four position frames every 3 ms (the ring
  // finger misses one cycle) with four torque frames each, an unknown frame, a frame with a
  // wrong DLC, an error frame, a status fault, then servo off.
  void BuildSession() {
    const int64_t t0 = 1'700'000'000'000'000'000;
    Add(codec_.EncodeServoOn(), t0);
    for (int cycle = 0; cycle < 10; ++cycle) {
      const int64_t t = t0 + 1'000'000 + cycle * 3'000'000;
      for (int finger = 0; finger < 4; ++finger) {
        if (finger == 2 && cycle == 5) continue;
        CanFrame f;
        EXPECT_EQ(codec_.EncodePosition(finger, {static_cast<int16_t>(100 * cycle), 0, 0, 0}, &f),
                  CodecStatus::kOk);
        Add(f, t + finger * 100'000);
      }
      for (int finger = 0; finger < 4; ++finger) {
        CanFrame f;
        EXPECT_EQ(codec_.EncodeSetTorque(finger, {10, -20, 30, static_cast<int16_t>(cycle)},
                                         caps_, &f),
                  CodecStatus::kOk);
        Add(f, t + 500'000 + finger * 10'000);
      }
    }
    // A torque frame beyond the cap, as a foreign tool might have sent it (not our codec).
    CanFrame over;
    over.id = 0x18C;
    over.dlc = 8;
    over.data = {0xE8, 0x03, 0, 0, 0, 0, 0, 0};  // thumb roll 1000 > 525
    Add(over, t0 + 31'000'000);
    CanFrame unknown;
    unknown.id = 0x7F0;
    unknown.dlc = 1;
    Add(unknown, t0 + 31'100'000);
    CanFrame short_pos;
    short_pos.id = 0x080;
    short_pos.dlc = 6;
    Add(short_pos, t0 + 31'200'000);
    Add(MakeErrorFrame(CanErrorState::kPassive), t0 + 31'300'000);
    Add(codec_.EncodeStatus(kAllegroStatusServoOn | kAllegroStatusJointOverTemperature),
        t0 + 31'400'000);
    Add(codec_.EncodeServoOff(), t0 + 32'000'000);
  }

  AllegroCodec codec_{0};
  AllegroPwmCaps caps_;
  std::vector<CanLogRecord> records_;
};

TEST_F(AllegroReplayTest, SummarisesSession) {
  BuildSession();
  std::ostringstream listing;
  const AllegroLogReport r = ReplayAllegroLog(records_, codec_, caps_, &listing);
  EXPECT_EQ(r.frames, records_.size());
  EXPECT_EQ(r.position_frames, 39u);
  EXPECT_EQ(r.torque_frames, 41u);
  EXPECT_EQ(r.servo_on, 1u);
  EXPECT_EQ(r.servo_off, 1u);
  EXPECT_EQ(r.error_frames, 1u);
  EXPECT_EQ(r.by_status[static_cast<int>(CodecStatus::kUnknownId)], 1u);
  EXPECT_EQ(r.by_status[static_cast<int>(CodecStatus::kWrongDlc)], 1u);
  EXPECT_EQ(r.status_faults, 1u);
  EXPECT_EQ(r.torque_over_cap, 1u);
  EXPECT_EQ(r.max_abs_pwm[12], 1000);
  EXPECT_EQ(r.max_abs_pwm[3], 9);
  EXPECT_TRUE(r.last_command_servo_off);
  EXPECT_NEAR(r.duration_s, 0.032, 1e-9);
  EXPECT_NEAR(r.position_period_mean_s[0], 0.003, 1e-9);
  EXPECT_NEAR(r.position_gap_max_s[0], 0.003, 1e-9);
  EXPECT_NEAR(r.position_gap_max_s[2], 0.006, 1e-9);  // the missed cycle
  EXPECT_NEAR(r.position_period_mean_s[2], 0.027 / 8, 1e-9);

  const std::string text = listing.str();
  EXPECT_NE(text.find("can0 100#  -> servo on"), std::string::npos) << text;
  EXPECT_NE(text.find("can0 084#6400000000000000  -> position middle [rad] 0.0089 0.0000"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("-> set torque thumb [PWM] 1000 0 0 0"), std::string::npos);
  EXPECT_NE(text.find("7F0#00  -> not decoded: identifier of no Allegro V4 message"),
            std::string::npos);
  EXPECT_NE(text.find("-> not decoded: payload length (DLC) wrong"), std::string::npos);
  EXPECT_NE(text.find("-> error frame error-passive"), std::string::npos);
  EXPECT_NE(text.find("-> status servo-on,JOINT-OVER-TEMPERATURE"), std::string::npos);

  const std::string summary = FormatAllegroLogReport(r);
  EXPECT_NE(summary.find("ring   position period mean 3.375 ms, largest gap 6.000 ms"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("session ends with servo off"), std::string::npos);
  EXPECT_EQ(summary.find("WARNING"), std::string::npos);
}

TEST_F(AllegroReplayTest, FlagsSessionWithoutServoOff) {
  BuildSession();
  records_.pop_back();  // drop the servo off
  CanFrame f;
  ASSERT_EQ(codec_.EncodeZeroTorque(0, &f), CodecStatus::kOk);
  Add(f, records_.back().frame.timestamp_ns + 1000);
  const AllegroLogReport r = ReplayAllegroLog(records_, codec_, caps_, nullptr);
  EXPECT_FALSE(r.last_command_servo_off);
  EXPECT_NE(FormatAllegroLogReport(r).find("WARNING: session does not end with servo off"),
            std::string::npos);
}

TEST_F(AllegroReplayTest, ReplaysThroughAFile) {
  BuildSession();
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("vsg_replay_" + std::to_string(getpid()) + ".log"))
                               .string();
  {
    CandumpWriter w(path);
    for (const CanLogRecord& r : records_) w.Write(r.frame, r.interface_name.c_str());
  }
  const auto read = ReadCandumpLog(path);
  const AllegroLogReport a = ReplayAllegroLog(records_, codec_, caps_, nullptr);
  const AllegroLogReport b = ReplayAllegroLog(read, codec_, caps_, nullptr);
  EXPECT_EQ(FormatAllegroLogReport(a), FormatAllegroLogReport(b));
  std::filesystem::remove(path);
}

TEST(AllegroReplayDescribeTest, DescribesEveryMessageKind) {
  EXPECT_EQ(DescribeAllegroMessage(AllegroServoOff{}), "servo off");
  EXPECT_EQ(DescribeAllegroMessage(AllegroRequest{AllegroRequestKind::kTemperature, 3}),
            "request temperature thumb");
  AllegroPeriodicRead p;
  p.position_ms = 3;
  EXPECT_EQ(DescribeAllegroMessage(p), "set periodic read [ms] position 3 imu 0 temperature 0");
  AllegroSerial s;
  s.text = {'A', 'H', '\x01', '4', '\0', 'x', 'x', 'x'};
  EXPECT_EQ(DescribeAllegroMessage(s), "serial 'AH?4'");
  AllegroInformation info;
  info.hardware_version = 4;
  info.firmware_version = 7;
  info.hand_side = 1;
  info.palm_temperature_C = -2;
  EXPECT_EQ(DescribeAllegroMessage(info), "information hw 4 fw 7 left palm -2 C status servo-off");
  EXPECT_EQ(DescribeAllegroMessage(AllegroTemperature{1, {20, -1, 0, 99}}),
            "temperature middle [C] 20 -1 0 99");
  EXPECT_EQ(DescribeAllegroMessage(AllegroConfigWrite{}), "CONFIG WRITE (non-volatile memory)");
}

}  // namespace
}  // namespace vsg::hardware
