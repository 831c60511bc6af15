#include "hardware/in_process_bus.h"

#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace vsg::hardware {
namespace {

CanFrame Data(uint32_t id, uint8_t first = 0, uint8_t dlc = 8) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (int i = 0; i < dlc; ++i) f.data[i] = static_cast<uint8_t>(first + i);
  return f;
}

// The filter that matches standard frames with exactly identifier `id`.
CanFilter Exactly(uint32_t id) { return CanFilter{id, 0x7FF, false}; }

std::vector<CanFrame> Drain(CanBus& node) {
  std::vector<CanFrame> out;
  CanFrame f;
  while (node.Receive(&f, 0) == BusStatus::kOk) out.push_back(f);
  return out;
}

class InProcessBusTest : public ::testing::Test {
 protected:
  ManualClock clock_{1'000'000'000};
  InProcessBus bus_{InProcessBusOptions{64, 7, &clock_}};

  // A sender and then a receiver on can0.
  std::pair<std::unique_ptr<CanBus>, std::unique_ptr<CanBus>> OpenSenderAndReceiver() {
    auto tx = bus_.Open("can0");
    return {std::move(tx), bus_.Open("can0")};
  }
};

TEST_F(InProcessBusTest, DeliversToOthersWithFiltersAndTimestamps) {
  auto host = bus_.Open("can0");
  CanNodeOptions hand_opts;
  hand_opts.filters = {CanFilter{0x180, 0x7F3, false}};  // torque frames only
  auto hand = bus_.Open("can0", hand_opts);
  ASSERT_EQ(host->Send(Data(0x184, 1)), BusStatus::kOk);
  ASSERT_EQ(host->Send(Data(0x100, 0, 0)), BusStatus::kOk);
  ASSERT_EQ(hand->Send(Data(0x080, 5)), BusStatus::kOk);
  const auto at_hand = Drain(*hand);
  ASSERT_EQ(at_hand.size(), 1u);
  EXPECT_EQ(at_hand[0].id, 0x184u);
  EXPECT_EQ(at_hand[0].timestamp_ns, 1'000'000'000);
  EXPECT_EQ(at_hand[0].data[7], 8);
  const auto at_host = Drain(*host);  // not its own frames
  ASSERT_EQ(at_host.size(), 1u);
  EXPECT_EQ(at_host[0].id, 0x080u);
  EXPECT_STREQ(host->interface_name(), "can0");
}

TEST_F(InProcessBusTest, ReceiveOwnWhenAsked) {
  CanNodeOptions o;
  o.receive_own = true;
  auto node = bus_.Open("vcan0", o);
  ASSERT_EQ(node->Send(Data(0x123)), BusStatus::kOk);
  EXPECT_EQ(Drain(*node).size(), 1u);
}

TEST_F(InProcessBusTest, RejectsMalformedFrames) {
  auto a = bus_.Open("can0");
  CanFrame bad = Data(0x900);
  EXPECT_EQ(a->Send(bad), BusStatus::kInvalidFrame);
  EXPECT_EQ(a->health().tx_failed, 1u);
  try {
    bus_.Inject(bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("id 0x900 is not well formed"), std::string::npos)
        << e.what();
  }
}

TEST_F(InProcessBusTest, DropWithSkipAndCount) {
  auto [tx, rx] = OpenSenderAndReceiver();
  bus_.AddFault({.kind = FaultKind::kDrop, .match = Exactly(0x088), .skip = 2, .count = 3});
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(tx->Send(Data(0x088, static_cast<uint8_t>(i))), BusStatus::kOk);
    ASSERT_EQ(tx->Send(Data(0x084, static_cast<uint8_t>(i))), BusStatus::kOk);
  }
  std::vector<int> ring;
  int middle = 0;
  for (const CanFrame& f : Drain(*rx)) {
    if (f.id == 0x088) ring.push_back(f.data[0]);
    if (f.id == 0x084) ++middle;
  }
  EXPECT_EQ(ring, (std::vector<int>{0, 1, 5, 6, 7, 8, 9}));  // 2, 3, 4 dropped
  EXPECT_EQ(middle, 10);
  EXPECT_EQ(bus_.stats().dropped, 3u);
}

TEST_F(InProcessBusTest, DelayHoldsUntilClockAdvances) {
  auto [tx, rx] = OpenSenderAndReceiver();
  bus_.AddFault(
      {.kind = FaultKind::kDelay, .match = Exactly(0x080), .count = 1, .delay_ns = 5'000'000});
  ASSERT_EQ(tx->Send(Data(0x080, 1)), BusStatus::kOk);
  ASSERT_EQ(tx->Send(Data(0x084, 2)), BusStatus::kOk);
  auto now = Drain(*rx);
  ASSERT_EQ(now.size(), 1u);  // the later frame overtook the delayed one
  EXPECT_EQ(now[0].id, 0x084u);
  clock_.Advance(4'999'999);
  EXPECT_TRUE(Drain(*rx).empty());
  clock_.Advance(1);
  auto later = Drain(*rx);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].id, 0x080u);
  EXPECT_EQ(later[0].timestamp_ns, 1'005'000'000);
}

TEST_F(InProcessBusTest, DuplicateCorruptWrongDlc) {
  auto [tx, rx] = OpenSenderAndReceiver();
  bus_.AddFault({.kind = FaultKind::kDuplicate, .match = Exactly(0x084)});
  bus_.AddFault({.kind = FaultKind::kCorrupt, .match = Exactly(0x088)});
  bus_.AddFault({.kind = FaultKind::kWrongDlc, .match = Exactly(0x08C), .dlc = 5});
  const CanFrame original = Data(0x088, 0x10);
  ASSERT_EQ(tx->Send(Data(0x084)), BusStatus::kOk);
  ASSERT_EQ(tx->Send(original), BusStatus::kOk);
  ASSERT_EQ(tx->Send(Data(0x08C, 0x20)), BusStatus::kOk);
  ASSERT_EQ(tx->Send(Data(0x040, 0, 0)), BusStatus::kOk);
  const auto got = Drain(*rx);
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(got[0].id, 0x084u);
  EXPECT_EQ(got[1].id, 0x084u);
  // Exactly one payload bit flipped.
  int flipped = 0;
  for (int i = 0; i < 8; ++i)
    flipped += std::popcount(static_cast<unsigned>(got[2].data[i] ^ original.data[i]));
  EXPECT_EQ(flipped, 1);
  EXPECT_EQ(got[3].dlc, 5);
  EXPECT_EQ(got[3].data[5], 0);
  EXPECT_EQ(got[3].data[4], 0x24);
  EXPECT_EQ(got[4].dlc, 0);  // 0x040 matched no rule
}

TEST_F(InProcessBusTest, CorruptingAnEmptyFrameChangesItsLength) {
  auto [tx, rx] = OpenSenderAndReceiver();
  bus_.AddFault({.kind = FaultKind::kCorrupt});
  CanFrame rtr = Data(0x200, 0, 0);
  rtr.rtr = true;
  ASSERT_EQ(tx->Send(rtr), BusStatus::kOk);
  const auto got = Drain(*rx);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_GE(got[0].dlc, 1);
  EXPECT_FALSE(got[0].rtr);
}

TEST_F(InProcessBusTest, ReorderSwapsWithNextFrame) {
  auto [tx, rx] = OpenSenderAndReceiver();
  bus_.AddFault({.kind = FaultKind::kReorder, .match = Exactly(0x080), .count = 1});
  ASSERT_EQ(tx->Send(Data(0x080)), BusStatus::kOk);
  EXPECT_TRUE(Drain(*rx).empty());
  ASSERT_EQ(tx->Send(Data(0x084)), BusStatus::kOk);
  ASSERT_EQ(tx->Send(Data(0x088)), BusStatus::kOk);
  std::vector<uint32_t> ids;
  for (const CanFrame& f : Drain(*rx)) ids.push_back(f.id);
  EXPECT_EQ(ids, (std::vector<uint32_t>{0x084, 0x080, 0x088}));
  EXPECT_EQ(bus_.stats().reordered, 1u);
}

TEST_F(InProcessBusTest, InjectsUnknownFramesAfterMatches) {
  auto [tx, rx] = OpenSenderAndReceiver();
  bus_.AddFault({.kind = FaultKind::kUnknownFrame, .match = Exactly(0x080), .inject_id = 0x555});
  ASSERT_EQ(tx->Send(Data(0x080)), BusStatus::kOk);
  const auto got = Drain(*rx);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].id, 0x080u);
  EXPECT_EQ(got[1].id, 0x555u);
  EXPECT_LE(got[1].dlc, 8);
  EXPECT_EQ(Drain(*tx).size(), 1u);  // the sender sees the foreign frame too
}

TEST_F(InProcessBusTest, ErrorFramesAndBusOff) {
  auto tx = bus_.Open("can0");
  CanNodeOptions no_err;
  no_err.error_frames = false;
  auto quiet = bus_.Open("can0", no_err);
  bus_.AddFault({.kind = FaultKind::kErrorFrame, .count = 1, .state = CanErrorState::kPassive});
  ASSERT_EQ(tx->Send(Data(0x080)), BusStatus::kOk);
  auto got = Drain(*tx);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].error);
  EXPECT_EQ(DecodeErrorFrame(got[0]).state, CanErrorState::kPassive);
  EXPECT_EQ(tx->health().state, CanErrorState::kPassive);
  EXPECT_EQ(tx->health().error_frames, 1u);
  EXPECT_EQ(tx->health().tx_error_count, 128);
  // A node without error frames gets the data frame only, but knows the state.
  const auto q = Drain(*quiet);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_FALSE(q[0].error);
  EXPECT_EQ(quiet->health().state, CanErrorState::kPassive);

  bus_.ClearFaults();
  bus_.AddFault({.kind = FaultKind::kBusOff, .skip = 1});
  ASSERT_EQ(tx->Send(Data(0x084)), BusStatus::kOk);
  ASSERT_EQ(tx->Send(Data(0x088)), BusStatus::kOk);  // goes out, then the bus is off
  EXPECT_EQ(tx->Send(Data(0x08C)), BusStatus::kBusOff);
  EXPECT_EQ(quiet->Send(Data(0x08C)), BusStatus::kBusOff);
  EXPECT_EQ(bus_.state(), CanErrorState::kBusOff);
  got = Drain(*tx);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(DecodeErrorFrame(got[0]).state, CanErrorState::kBusOff);
  bus_.ClearFaults();
  ASSERT_EQ(tx->Restart(), BusStatus::kOk);
  got = Drain(*tx);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(DecodeErrorFrame(got[0]).restarted);
  EXPECT_EQ(tx->health().state, CanErrorState::kActive);
  EXPECT_EQ(tx->Send(Data(0x08C)), BusStatus::kOk);
}

TEST_F(InProcessBusTest, SetStateAndInjectErrorFrame) {
  auto node = bus_.Open("can0");
  bus_.SetState(CanErrorState::kWarning);
  EXPECT_EQ(node->health().state, CanErrorState::kWarning);
  bus_.Inject(MakeErrorFrame(CanErrorState::kBusOff));
  EXPECT_EQ(node->Send(Data(0x100, 0, 0)), BusStatus::kBusOff);
  const auto got = Drain(*node);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_TRUE(got[0].error && got[1].error);
}

TEST_F(InProcessBusTest, QueueOverflowIsCounted) {
  auto [tx, rx] = OpenSenderAndReceiver();  // capacity 64
  for (int i = 0; i < 100; ++i) ASSERT_EQ(tx->Send(Data(0x080)), BusStatus::kOk);
  EXPECT_EQ(rx->health().rx_dropped, 36u);
  EXPECT_EQ(Drain(*rx).size(), 64u);
  EXPECT_EQ(bus_.stats().queue_overflows, 36u);
}

TEST_F(InProcessBusTest, TapSeesEveryFrameOnTheWire) {
  std::vector<uint32_t> seen;
  bus_.SetTap([&seen](const CanFrame& f) { seen.push_back(f.error ? 0xFFFFFFFF : f.id); });
  auto tx = bus_.Open("can0");
  bus_.AddFault({.kind = FaultKind::kDuplicate, .match = Exactly(0x084)});
  bus_.AddFault({.kind = FaultKind::kDrop, .match = Exactly(0x088)});
  ASSERT_EQ(tx->Send(Data(0x080)), BusStatus::kOk);
  ASSERT_EQ(tx->Send(Data(0x084)), BusStatus::kOk);
  ASSERT_EQ(tx->Send(Data(0x088)), BusStatus::kOk);
  EXPECT_EQ(seen, (std::vector<uint32_t>{0x080, 0x084, 0x084}));
  bus_.SetTap(nullptr);
}

TEST(InProcessBusProbabilityTest, RateAndDeterminismFromSeed) {
  auto pattern = [](uint64_t seed) {
    ManualClock clock;
    InProcessBus bus(InProcessBusOptions{20000, seed, &clock});
    auto tx = bus.Open("can0");
    auto rx = bus.Open("can0");
    bus.AddFault({.kind = FaultKind::kDrop, .probability = 0.2});
    for (int i = 0; i < 10000; ++i) {
      CanFrame f;
      f.id = 0x080;
      f.dlc = 2;
      f.data[0] = static_cast<uint8_t>(i);
      f.data[1] = static_cast<uint8_t>(i >> 8);
      EXPECT_EQ(tx->Send(f), BusStatus::kOk);
    }
    std::vector<int> kept;
    CanFrame f;
    while (rx->Receive(&f, 0) == BusStatus::kOk) kept.push_back(f.data[0] | (f.data[1] << 8));
    return kept;
  };
  const auto a = pattern(42);
  const auto b = pattern(42);
  const auto c = pattern(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // Binomial(10000, 0.8): mean 8000, σ = 40; 5σ bounds.
  EXPECT_NEAR(static_cast<double>(a.size()), 8000.0, 200.0);
}

TEST(InProcessBusThreadTest, ReceiveWaitsForAnotherThreadAndTimesOut) {
  InProcessBus bus;
  auto tx = bus.Open("can0");
  auto rx = bus.Open("can0");
  CanFrame f;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx->Receive(&f, 20'000'000), BusStatus::kTimeout);
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, std::chrono::milliseconds(19));
  std::thread sender([&tx] {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    CanFrame g;
    g.id = 0x42;
    EXPECT_EQ(tx->Send(g), BusStatus::kOk);
  });
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx->Receive(&f, 2'000'000'000), BusStatus::kOk);
  EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::seconds(1));
  EXPECT_EQ(f.id, 0x42u);
  EXPECT_GT(f.timestamp_ns, 1'600'000'000'000'000'000);  // wall clock, after 2020
  sender.join();
}

TEST(FaultRuleTest, ValidateNamesTheField) {
  FaultRule r;
  r.probability = 1.5;
  try {
    r.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FaultRule (drop): probability 1.5"), std::string::npos)
        << e.what();
  }
  FaultRule d;
  d.kind = FaultKind::kDelay;
  try {
    d.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("delay_ns must be > 0"), std::string::npos);
  }
  InProcessBus bus;
  FaultRule w;
  w.kind = FaultKind::kWrongDlc;
  w.dlc = 9;
  EXPECT_THROW(bus.AddFault(w), std::invalid_argument);
  EXPECT_THROW(InProcessBus(InProcessBusOptions{0, 1, nullptr}), std::invalid_argument);
}

}  // namespace
}  // namespace vsg::hardware
