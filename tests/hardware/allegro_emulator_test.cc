#include "hardware/allegro_emulator.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/hardware/hand_rig.h"

namespace vsg::hardware {
namespace {

using testing::AllegroHand;
using testing::DefaultRigOptions;

ModelAllegroPlantConfig WeightlessPlant() {
  ModelAllegroPlantConfig c = DefaultRigOptions().plant;
  c.g_H.setZero();
  return c;
}

class AllegroEmulatorTest : public ::testing::Test {
 protected:
  AllegroEmulatorTest()
      : bus_(InProcessBusOptions{4096, 1, &clock_}),
        host_(bus_.Open("can0")),
        hand_(bus_.Open("can0")),
        plant_(AllegroHand(), WeightlessPlant()),
        emu_(hand_.get(), &plant_, AllegroEmulatorConfig{}, &clock_) {}

  std::vector<AllegroMessage> Received() {
    std::vector<AllegroMessage> out;
    CanFrame f;
    while (host_->Receive(&f, 0) == BusStatus::kOk) {
      AllegroMessage m;
      EXPECT_EQ(codec_.Decode(f, &m), CodecStatus::kOk);
      out.push_back(m);
    }
    return out;
  }
  void Send(const CanFrame& f) { ASSERT_EQ(host_->Send(f), BusStatus::kOk); }

  ManualClock clock_{0};
  InProcessBus bus_;
  std::unique_ptr<CanBus> host_;
  std::unique_ptr<CanBus> hand_;
  ModelAllegroPlant plant_;
  AllegroEmulator emu_;
  AllegroCodec codec_{0};
};

TEST_F(AllegroEmulatorTest, AnswersRequests) {
  CanFrame r;
  for (auto what : {AllegroRequestKind::kInformation, AllegroRequestKind::kSerial,
                    AllegroRequestKind::kStatus, AllegroRequestKind::kImu}) {
    ASSERT_EQ(codec_.EncodeRequest(what, 0, &r), CodecStatus::kOk);
    Send(r);
  }
  ASSERT_EQ(codec_.EncodeRequest(AllegroRequestKind::kPosition, 2, &r), CodecStatus::kOk);
  Send(r);
  ASSERT_EQ(codec_.EncodeRequest(AllegroRequestKind::kTemperature, 1, &r), CodecStatus::kOk);
  Send(r);
  emu_.Step();
  const auto got = Received();
  ASSERT_EQ(got.size(), 6u);
  EXPECT_EQ(std::get<AllegroInformation>(got[0]).hardware_version, 0x0400);
  EXPECT_EQ(std::get<AllegroSerial>(got[1]).text[0], 'V');
  EXPECT_EQ(std::get<AllegroStatus>(got[2]).bits, 0);
  EXPECT_EQ(std::get<AllegroImu>(got[3]).wxyz[0], 16384);
  const auto& p = std::get<AllegroPosition>(got[4]);
  EXPECT_EQ(p.finger, 2);
  EXPECT_NEAR(AllegroCountsToRadians(p.counts[1]), plant_.q(9), kAllegroRadPerCount);
  EXPECT_EQ(std::get<AllegroTemperature>(got[5]).joint_C[0], 35);
  EXPECT_EQ(emu_.stats().requests, 6u);
}

TEST_F(AllegroEmulatorTest, StreamsAtTheRequestedPeriod) {
  AllegroPeriodicRead p;
  p.position_ms = 3;
  p.temperature_ms = 30;
  Send(codec_.EncodePeriodicRead(p));
  emu_.Step();
  int positions = 0, temperatures = 0;
  for (int i = 0; i < 300; ++i) {  // 300 ms in 1 ms steps
    clock_.Advance(1'000'000);
    emu_.Step();
    for (const AllegroMessage& m : Received()) {
      positions += std::holds_alternative<AllegroPosition>(m);
      temperatures += std::holds_alternative<AllegroTemperature>(m);
    }
  }
  EXPECT_EQ(positions, 4 * 100);
  EXPECT_EQ(temperatures, 4 * 10);
  emu_.SilenceFinger(0, true);
  clock_.Advance(3'000'000);
  emu_.Step();
  EXPECT_EQ(Received().size(), 3u);
}

TEST_F(AllegroEmulatorTest, TorqueMovesTheFingerOnlyWithServoOn) {
  const double q0 = plant_.q(1);
  CanFrame t;
  ASSERT_EQ(codec_.EncodeSetTorque(0, {0, 200, 0, 0}, AllegroPwmCaps{}, &t), CodecStatus::kOk);
  Send(t);
  for (int i = 0; i < 100; ++i) {
    clock_.Advance(1'000'000);
    emu_.Step();
  }
  const double moved_off = plant_.q(1) - q0;
  EXPECT_EQ(emu_.stats().torque_while_servo_off, 1u);
  Send(codec_.EncodeServoOn());
  Send(t);
  for (int i = 0; i < 100; ++i) {
    clock_.Advance(1'000'000);
    emu_.Step();
  }
  const double moved_on = plant_.q(1) - q0 - moved_off;
  // 200 counts = 0.117 N·m against friction: the joint flexes noticeably.
  EXPECT_GT(moved_on, 0.05);
  EXPECT_EQ(moved_off, 0.0);  // servo off: no torque reaches the (weightless) finger
  EXPECT_EQ(emu_.stats().max_abs_pwm[1], 200);
  Send(codec_.EncodeServoOff());
  emu_.Step();
  EXPECT_FALSE(emu_.servo_on());
  EXPECT_EQ(emu_.pwm()[1], 0);
}

TEST_F(AllegroEmulatorTest, CountsBadFramesAndConfigWrites) {
  CanFrame bad;
  bad.id = 0x180;
  bad.dlc = 3;
  Send(bad);
  CanFrame cfg;
  cfg.id = 0x1A0;
  cfg.dlc = 6;
  Send(cfg);
  emu_.Step();
  EXPECT_EQ(emu_.stats().bad_frames, 1u);
  EXPECT_EQ(emu_.stats().config_writes, 1u);
}

TEST(ModelAllegroPlantTest, LimitsActAsStops) {
  ModelAllegroPlantConfig c = DefaultRigOptions().plant;
  c.initial_q_rad[1] = 100.0;  // clamped into the limits
  ModelAllegroPlant plant(AllegroHand(), c);
  const auto k = AllegroHand().FindCoordinate("index_j1");
  ASSERT_TRUE(k);
  EXPECT_EQ(plant.q(1), AllegroHand().upper_limits()[*k]);
  AllegroJointArray tau{};
  tau[1] = 0.5;
  for (int i = 0; i < 200; ++i) plant.Step(0.0005, tau);
  EXPECT_LE(plant.q(1), AllegroHand().upper_limits()[*k]);
  EXPECT_LE(plant.qd(1), 0.0);
  c.joint_names[0] = "nope";
  EXPECT_THROW(ModelAllegroPlant(AllegroHand(), c), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::hardware
