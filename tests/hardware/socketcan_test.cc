// Raw-socket transport tests against a real kernel CAN stack (vcan). They run inside qemu
// (scripts/qemu-can-test.sh, ctest hardware_vcan_qemu) where VSG_REQUIRE_SOCKETCAN=1 turns
// a missing CAN stack into a failure; elsewhere they skip, saying why.

#include "hardware/socketcan_bus.h"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "hardware/allegro_codec.h"
#include "hardware/can_log.h"
#include "hardware/clock.h"

namespace vsg::hardware {
namespace {

std::string Interface() {
  const char* e = std::getenv("VSG_VCAN");
  return e != nullptr ? e : "vcan0";
}

bool Required() {
  const char* e = std::getenv("VSG_REQUIRE_SOCKETCAN");
  return e != nullptr && std::string(e) == "1";
}

// Skips (or fails, inside qemu) when there is no CAN stack or no vcan interface.
#define VSG_REQUIRE_VCAN()                                                                   \
  do {                                                                                       \
    std::string why;                                                                         \
    if (!SocketCanAvailable(&why)) {                                                         \
      if (Required()) FAIL() << "raw CAN sockets required but unavailable: " << why;         \
      GTEST_SKIP() << "no CAN in this kernel (" << why                                       \
                   << "); the qemu test hardware_vcan_qemu runs this suite";                 \
    }                                                                                        \
    if (if_nametoindex(Interface().c_str()) == 0) {                                          \
      if (Required()) FAIL() << "interface " << Interface() << " missing";                   \
      GTEST_SKIP() << "no interface " << Interface()                                         \
                   << " (ip link add dev vcan0 type vcan && ip link set vcan0 up)";          \
    }                                                                                        \
  } while (0)

SocketCanOptions Options(CanNodeOptions node = {}) {
  SocketCanOptions o;
  o.interface_name = Interface();
  o.node = std::move(node);
  return o;
}

CanFrame Data(uint32_t id, uint8_t first = 0, uint8_t dlc = 8) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (int i = 0; i < dlc; ++i) f.data[i] = static_cast<uint8_t>(first + i);
  return f;
}

std::vector<CanFrame> Drain(CanBus& bus, int64_t timeout_ns = 20'000'000) {
  std::vector<CanFrame> out;
  CanFrame f;
  while (bus.Receive(&f, timeout_ns) == BusStatus::kOk) out.push_back(f);
  return out;
}

// Sends a frame through a plain kernel socket (to inject error frames our Send refuses).
void RawSend(uint32_t can_id, const std::vector<uint8_t>& data) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(fd, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(Interface().c_str()));
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << strerror(errno);
  can_frame k{};
  k.can_id = can_id;
  k.len = static_cast<uint8_t>(data.size());
  std::memcpy(k.data, data.data(), data.size());
  ASSERT_EQ(write(fd, &k, sizeof k), static_cast<ssize_t>(sizeof k)) << strerror(errno);
  close(fd);
}

TEST(SocketCanTest, OptionsValidateName) {
  SocketCanOptions o;
  o.interface_name = "";
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.interface_name = "can0 can1";
  try {
    o.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'can0 can1': must not contain"), std::string::npos);
  }
  o.interface_name = "a_very_long_interface_name";
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(SocketCanTest, OpenFailureNamesInterface) {
  std::string why;
  SocketCanOptions o;
  o.interface_name = "nocan7";
  try {
    SocketCanBus bus(o);
    FAIL() << "expected std::system_error";
  } catch (const std::system_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("SocketCAN interface 'nocan7'"), std::string::npos) << msg;
    if (SocketCanAvailable(&why)) {
      EXPECT_NE(msg.find("no such network interface"), std::string::npos) << msg;
    } else {
      EXPECT_NE(msg.find("socket(PF_CAN"), std::string::npos) << msg;
    }
  }
}

TEST(SocketCanTest, SendReceiveWithKernelTimestamps) {
  VSG_REQUIRE_VCAN();
  SocketCanBus rx(Options());
  SocketCanBus tx(Options());
  const int64_t before = DefaultWallClock().now_ns();
  ASSERT_EQ(tx.Send(Data(0x080, 0x10)), BusStatus::kOk);
  CanFrame ext = Data(0x1ABCDEF0, 1, 3);
  ext.extended = true;
  ASSERT_EQ(tx.Send(ext), BusStatus::kOk);
  CanFrame rtr = Data(0x200, 0, 0);
  rtr.rtr = true;
  ASSERT_EQ(tx.Send(rtr), BusStatus::kOk);
  const auto got = Drain(rx);
  const int64_t after = DefaultWallClock().now_ns();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_TRUE(SameContent(got[0], Data(0x080, 0x10)));
  EXPECT_TRUE(SameContent(got[1], ext));
  EXPECT_TRUE(SameContent(got[2], rtr));
  for (const CanFrame& f : got) {
    EXPECT_GE(f.timestamp_ns, before);
    EXPECT_LE(f.timestamp_ns, after);
  }
  EXPECT_EQ(rx.health().rx_dropped, 0u);
  EXPECT_TRUE(Drain(tx, 0).empty());  // no own frames by default
}

TEST(SocketCanTest, KernelFiltersPassOnlyTheHandsFrames) {
  VSG_REQUIRE_VCAN();
  const AllegroCodec codec(0);
  CanNodeOptions node;
  const auto filters = codec.HandToHostFilters();
  node.filters.assign(filters.begin(), filters.end());
  SocketCanBus host(Options(node));
  SocketCanBus tx(Options());
  std::vector<uint32_t> expected;
  for (uint32_t id = 0; id <= 0x3FF; ++id) {
    CanFrame f = Data(id, 0, 1);
    ASSERT_EQ(tx.Send(f), BusStatus::kOk);
    const uint32_t msg = id >> 2;
    const bool hand_to_host = (id & 3) == 0 && (msg == 0x10 || (msg >= 0x20 && msg <= 0x23) ||
                                                msg == 0x30 || (msg >= 0x38 && msg <= 0x3B) ||
                                                msg == 0x80 || msg == 0x88);
    if (hand_to_host) expected.push_back(id);
    if (id % 64 == 63) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::vector<uint32_t> got;
  for (const CanFrame& f : Drain(host)) got.push_back(f.id);
  EXPECT_EQ(got, expected);
  // An extended frame with a matching low part does not pass a standard filter.
  CanFrame ext = Data(0x080, 0, 1);
  ext.extended = true;
  ASSERT_EQ(tx.Send(ext), BusStatus::kOk);
  EXPECT_TRUE(Drain(host).empty());
}

TEST(SocketCanTest, OwnMessagesAndLoopback) {
  VSG_REQUIRE_VCAN();
  CanNodeOptions own;
  own.receive_own = true;
  SocketCanBus self(Options(own));
  ASSERT_EQ(self.Send(Data(0x123)), BusStatus::kOk);
  EXPECT_EQ(Drain(self).size(), 1u);

  SocketCanOptions quiet = Options();
  quiet.loopback = false;
  SocketCanBus silent(quiet);
  SocketCanBus listener(Options());
  ASSERT_EQ(silent.Send(Data(0x124)), BusStatus::kOk);
  EXPECT_TRUE(Drain(listener).empty());  // vcan only loops back; without it nobody sees it
}

TEST(SocketCanTest, NonBlockingAndPollTiming) {
  VSG_REQUIRE_VCAN();
  SocketCanBus rx(Options());
  SocketCanBus tx(Options());
  CanFrame f;
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx.Receive(&f, 0), BusStatus::kTimeout);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(5));
  t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx.Receive(&f, 30'000'000), BusStatus::kTimeout);
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, std::chrono::milliseconds(29));
  EXPECT_LT(waited, std::chrono::milliseconds(500));
  std::thread sender([&tx] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(tx.Send(Data(0x080)), BusStatus::kOk);
  });
  t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(rx.Receive(&f, 2'000'000'000), BusStatus::kOk);
  const auto woke = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(woke, std::chrono::milliseconds(1000));
  EXPECT_GE(woke, std::chrono::milliseconds(15));
  sender.join();
}

TEST(SocketCanTest, ErrorFramesBecomeFaults) {
  VSG_REQUIRE_VCAN();
  SocketCanBus rx(Options());
  CanNodeOptions no_err;
  no_err.error_frames = false;
  SocketCanBus deaf(Options(no_err));
  // Error-passive with counters, then bus-off, as a controller driver reports them.
  RawSend(CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 135, 3});
  CanFrame f;
  ASSERT_EQ(rx.Receive(&f, 100'000'000), BusStatus::kOk);
  EXPECT_TRUE(f.error);
  EXPECT_EQ(rx.health().state, CanErrorState::kPassive);
  EXPECT_EQ(rx.health().tx_error_count, 135);
  RawSend(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_EQ(rx.Receive(&f, 100'000'000), BusStatus::kOk);
  EXPECT_EQ(DecodeErrorFrame(f).state, CanErrorState::kBusOff);
  EXPECT_EQ(rx.health().state, CanErrorState::kBusOff);
  EXPECT_EQ(rx.health().error_frames, 2u);
  RawSend(CAN_ERR_FLAG | CAN_ERR_RESTARTED, {0, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_EQ(rx.Receive(&f, 100'000'000), BusStatus::kOk);
  EXPECT_EQ(rx.health().state, CanErrorState::kActive);
  EXPECT_TRUE(Drain(deaf).empty());  // CAN_RAW_ERR_FILTER 0: no error frames
  EXPECT_EQ(deaf.health().state, CanErrorState::kActive);
  // Our own Send never puts an error frame on the bus.
  EXPECT_EQ(rx.Send(MakeErrorFrame(CanErrorState::kBusOff)), BusStatus::kInvalidFrame);
}

TEST(SocketCanTest, TenThousandFramesWithoutLoss) {
  VSG_REQUIRE_VCAN();
  SocketCanBus rx(Options());
  SocketCanBus tx(Options());
  int sent = 0;
  int full = 0;
  std::vector<int> got;
  got.reserve(10000);
  CanFrame f;
  auto take = [&](int64_t timeout_ns) {
    while (rx.Receive(&f, timeout_ns) == BusStatus::kOk) got.push_back(f.data[0] | (f.data[1] << 8));
  };
  // At most 32 frames in flight: loopback delivery can be deferred to ksoftirqd, and a
  // sender far ahead of its reader overflows the socket buffer (counted in rx_dropped).
  while (sent < 10000) {
    if (sent - static_cast<int>(got.size()) >= 32) {
      take(0);
      if (sent - static_cast<int>(got.size()) >= 32) {
        ASSERT_EQ(rx.Receive(&f, 1'000'000'000), BusStatus::kOk) << "frame " << got.size();
        got.push_back(f.data[0] | (f.data[1] << 8));
      }
      continue;
    }
    CanFrame d = Data(0x080 + 4 * (sent % 4), 0, 2);
    d.data[0] = static_cast<uint8_t>(sent);
    d.data[1] = static_cast<uint8_t>(sent >> 8);
    const BusStatus s = tx.Send(d);
    if (s == BusStatus::kOk) {
      ++sent;
    } else {
      ASSERT_EQ(s, BusStatus::kTxQueueFull) << ToString(s);
      ++full;
    }
    take(0);
  }
  take(50'000'000);
  int first_gap = -1;
  for (size_t i = 0; i < got.size(); ++i) {
    if (got[i] != static_cast<int>(i)) {
      first_gap = static_cast<int>(i);
      break;
    }
  }
  EXPECT_EQ(got.size(), 10000u) << "first gap at " << first_gap << ", socket drops "
                                << rx.health().rx_dropped << ", tx queue full " << full;
  EXPECT_EQ(first_gap, -1);
  EXPECT_EQ(rx.health().rx_dropped, 0u);
  RecordProperty("tx_queue_full_retries", full);
}

TEST(SocketCanTest, InterfaceStateOnVcanIsUnsupported) {
  VSG_REQUIRE_VCAN();
  const CanInterfaceState s = QueryCanInterface(Interface());
  EXPECT_EQ(s.status, BusStatus::kUnsupported);  // vcan has no CAN netlink data
  EXPECT_EQ(QueryCanInterface("nocan7").status, BusStatus::kIoError);
  SocketCanBus bus(Options());
  EXPECT_EQ(bus.Restart(), BusStatus::kUnsupported);
}

// Replays a recorded log with can-utils' canplayer (when the image has it) and checks that
// every frame arrives unchanged through our raw socket; otherwise reads it with our reader.
TEST(SocketCanTest, CanplayerReplaysRecordedLog) {
  VSG_REQUIRE_VCAN();
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("vsg_replay_" + std::to_string(getpid()) + ".log"))
                              .string();
  const AllegroCodec codec(0);
  std::vector<CanFrame> frames;
  {
    CandumpWriter w(log);
    int64_t t = 1'700'000'000'000'000'000;
    for (int cycle = 0; cycle < 50; ++cycle) {
      for (int finger = 0; finger < 4; ++finger) {
        CanFrame f;
        ASSERT_EQ(codec.EncodePosition(finger, {static_cast<int16_t>(cycle), 1, 2, 3}, &f),
                  CodecStatus::kOk);
        f.timestamp_ns = t;
        t += 100'000;
        w.Write(f, "can0");
        frames.push_back(f);
      }
      t += 2'600'000;
    }
    CanFrame off = codec.EncodeServoOff();
    off.timestamp_ns = t;
    w.Write(off, "can0");
    frames.push_back(off);
  }
  const char* player = std::getenv("VSG_CANPLAYER");
  if (player == nullptr || access(player, X_OK) != 0) {
    const auto records = ReadCandumpLog(log);
    ASSERT_EQ(records.size(), frames.size());
    for (size_t i = 0; i < frames.size(); ++i) EXPECT_TRUE(SameContent(records[i].frame, frames[i]));
    std::filesystem::remove(log);
    GTEST_SKIP() << "canplayer not available (VSG_CANPLAYER unset); the log was parsed with "
                    "the project's own reader instead";
  }
  SocketCanBus rx(Options());
  const std::string mapping = Interface() + "=can0";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(player, player, "-I", log.c_str(), mapping.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::vector<CanFrame> got;
  CanFrame f;
  while (got.size() < frames.size() && rx.Receive(&f, 2'000'000'000) == BusStatus::kOk) {
    got.push_back(f);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "canplayer status " << status;
  ASSERT_EQ(got.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_TRUE(SameContent(got[i], frames[i])) << i;
  }
  // canplayer keeps the recorded timing: 50 cycles of 3 ms ≈ 150 ms.
  const double span_s = (got.back().timestamp_ns - got.front().timestamp_ns) * 1e-9;
  EXPECT_GT(span_s, 0.10);
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace vsg::hardware
