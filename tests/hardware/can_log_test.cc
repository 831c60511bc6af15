#include "hardware/can_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace vsg::hardware {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("vsg_can_log_" + std::to_string(getpid()) + "_" + name))
      .string();
}

std::string Format(const CanFrame& f, const char* iface = "can0") {
  char buf[kCandumpLineMax];
  const size_t n = FormatCandumpLine(f, iface, buf);
  return std::string(buf, n);
}

CanFrame Data(uint32_t id, std::vector<uint8_t> bytes, int64_t t_ns) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<uint8_t>(bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  f.timestamp_ns = t_ns;
  return f;
}

TEST(CanLogTest, FormatsLikeCandump) {
  // The reference example line.
  EXPECT_EQ(Format(Data(0x080, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77},
                        1436509052249713000)),
            "(1436509052.249713) can0 080#0011223344556677");
  CanFrame rtr = Data(0x080, {}, 5'000'001'999);
  rtr.rtr = true;
  EXPECT_EQ(Format(rtr), "(0000000005.000001) can0 080#R");
  rtr.dlc = 8;
  EXPECT_EQ(Format(rtr), "(0000000005.000001) can0 080#R8");
  CanFrame ext = Data(0x12345678, {0xAB, 0xcd}, 0);
  ext.extended = true;
  EXPECT_EQ(Format(ext, "vcan0"), "(0000000000.000000) vcan0 12345678#ABCD");
  EXPECT_EQ(Format(Data(0x100, {}, 1'000'000'000)), "(0000000001.000000) can0 100#");
  CanFrame err = MakeErrorFrame(CanErrorState::kBusOff);
  err.timestamp_ns = 2'000'000'000;
  EXPECT_EQ(Format(err), "(0000000002.000000) can0 20000240#0000000000000000");
  // Not written: malformed frames, bad names.
  char buf[kCandumpLineMax];
  EXPECT_EQ(FormatCandumpLine(Data(0x800, {}, 0), "can0", buf), 0u);
  EXPECT_EQ(FormatCandumpLine(Data(0x100, {}, 0), "a_name_that_is_too_long", buf), 0u);
  EXPECT_EQ(FormatCandumpLine(Data(0x100, {}, 0), "", buf), 0u);
}

TEST(CanLogTest, ParsesCandumpLines) {
  CanLogRecord r;
  std::string err;
  ASSERT_TRUE(ParseCandumpLine("(1436509052.249713) can0 080#0011223344556677", &r, &err)) << err;
  EXPECT_EQ(r.frame.id, 0x080u);
  EXPECT_EQ(r.frame.dlc, 8);
  EXPECT_EQ(r.frame.data[7], 0x77);
  EXPECT_EQ(r.frame.timestamp_ns, 1436509052249713000);
  EXPECT_EQ(r.interface_name, "can0");

  ASSERT_TRUE(ParseCandumpLine("(1.5) vcan0 200#R\r\n", &r, &err)) << err;
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.frame.dlc, 0);
  EXPECT_EQ(r.frame.timestamp_ns, 1'500'000'000);
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can1 123#R3", &r, &err)) << err;
  EXPECT_EQ(r.frame.dlc, 3);
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 123#11.22.33", &r, &err)) << err;
  EXPECT_EQ(r.frame.dlc, 3);
  EXPECT_EQ(r.frame.data[2], 0x33);
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 1FFFFFFF#", &r, &err)) << err;
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x1FFFFFFFu);
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 20000040#0000000000000000", &r, &err)) << err;
  EXPECT_TRUE(r.frame.error);
  EXPECT_EQ(DecodeErrorFrame(r.frame).state, CanErrorState::kBusOff);
  ASSERT_TRUE(ParseCandumpLine("(1.000000) can0 080#00 T", &r, &err)) << err;  // annotation
}

TEST(CanLogTest, RejectsMalformedLinesWithReason) {
  struct Case {
    const char* line;
    const char* reason;
  };
  const Case cases[] = {
      {"080#00", "starts with '(seconds.microseconds)'"},
      {"(12 can0 080#00", "without ')'"},
      {"(12) can0 080#00", "seconds.fraction"},
      {"(1.x) can0 080#00", "bad fraction"},
      {"(1.0)can0 080#00", "missing interface"},
      {"(1.0) can0", "interface name and a frame"},
      {"(1.0) can0 08000", "'<id>#<data>'"},
      {"(1.0) can0 80#00", "3 (standard) or 8 (extended)"},
      {"(1.0) can0 FFF#00", "exceeds 0x7FF"},
      {"(1.0) can0 0G0#00", "not hex"},
      {"(1.0) can0 080#001", "odd number"},
      {"(1.0) can0 080#001122334455667788", "exceeds 8 bytes"},
      {"(1.0) can0 080##1001122", "CAN FD"},
      {"(1.0) can0 080#R9", "'#R' or '#R<0..8>'"},
      {"(1.0) can0 080#ZZ", "not hex"},
      {"(1.0) can0 20000040#R", "error frame cannot be a remote"},
  };
  for (const Case& k : cases) {
    CanLogRecord r;
    std::string err;
    EXPECT_FALSE(ParseCandumpLine(k.line, &r, &err)) << k.line;
    EXPECT_NE(err.find(k.reason), std::string::npos) << k.line << " → " << err;
  }
}

TEST(CanLogTest, WriterReaderRoundTripRandomFrames) {
  std::mt19937_64 rng(99);
  std::vector<CanFrame> frames;
  for (int i = 0; i < 2000; ++i) {
    CanFrame f;
    f.extended = rng() % 4 == 0;
    f.id = static_cast<uint32_t>(rng()) & (f.extended ? kCanExtendedIdMask : kCanStandardIdMask);
    f.rtr = rng() % 8 == 0;
    f.dlc = static_cast<uint8_t>(rng() % 9);
    if (!f.rtr) {
      for (int k = 0; k < f.dlc; ++k) f.data[k] = static_cast<uint8_t>(rng());
    }
    f.timestamp_ns = 1'700'000'000'000'000'000 + static_cast<int64_t>(i) * 3'000'000 +
                     static_cast<int64_t>(rng() % 1000) * 1000;  // µs resolution
    frames.push_back(f);
  }
  frames.push_back(MakeErrorFrame(CanErrorState::kPassive, 130, 2));
  frames.back().timestamp_ns = 1'800'000'000'000'000'000;
  const std::string path = TempPath("roundtrip.log");
  {
    CandumpWriter w(path);
    for (const CanFrame& f : frames) w.Write(f, "can0");
  }
  const auto records = ReadCandumpLog(path);
  ASSERT_EQ(records.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_TRUE(SameContent(records[i].frame, frames[i])) << i;
    EXPECT_EQ(records[i].frame.timestamp_ns, frames[i].timestamp_ns) << i;
    EXPECT_EQ(records[i].interface_name, "can0");
  }
  std::filesystem::remove(path);
}

TEST(CanLogTest, ReadReportsFileAndLine) {
  const std::string path = TempPath("bad.log");
  {
    std::ofstream o(path);
    o << "(1.000000) can0 080#00\n\n(2.000000) can0 080#0\n";
  }
  try {
    (void)ReadCandumpLog(path);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3: payload '0' has an odd number"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THROW((void)ReadCandumpLog(path), std::runtime_error);
  EXPECT_THROW(CandumpWriter("/nonexistent-dir/x.log"), std::runtime_error);
}

TEST(CanLogTest, RecorderWritesEverythingWithoutBlocking) {
  const std::string path = TempPath("recorder.log");
  std::vector<CanFrame> frames;
  {
    CanRecorder rec(path, "can0", 1024);
    for (int i = 0; i < 5000; ++i) {
      CanFrame f = Data(0x080 + 4 * (i % 4), {static_cast<uint8_t>(i), 1, 2, 3, 4, 5, 6, 7},
                        1'700'000'000'000'000'000 + static_cast<int64_t>(i) * 1000);
      // Back off when the ring is full, the way the loop would simply count the drop.
      while (!rec.Record(f)) std::this_thread::yield();
      frames.push_back(f);
    }
    rec.Flush();
    EXPECT_EQ(rec.written(), 5000u);
    EXPECT_EQ(rec.write_errors(), 0u);
  }
  const auto records = ReadCandumpLog(path);
  ASSERT_EQ(records.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    ASSERT_TRUE(SameContent(records[i].frame, frames[i])) << i;
  }
  std::filesystem::remove(path);
  EXPECT_THROW(CanRecorder(path, "can0", 1000), std::invalid_argument);
}

TEST(CanLogTest, RecorderCountsDropsWhenFull) {
  const std::string path = TempPath("drops.log");
  {
    CanRecorder rec(path, "can0", 2);
    int dropped = 0;
    for (int i = 0; i < 100000; ++i) {
      if (!rec.Record(Data(0x080, {1}, 1))) ++dropped;
    }
    EXPECT_EQ(rec.dropped(), static_cast<uint64_t>(dropped));
    EXPECT_GT(dropped, 0);
  }
  std::filesystem::remove(path);
}

// An independent reader: can-utils' log2asc must accept the file and see the same frames.
TEST(CanLogTest, Log2ascReadsOurLogs) {
  if (access("/usr/bin/log2asc", X_OK) != 0) {
    GTEST_SKIP() << "can-utils' log2asc not installed (scripts/install-deps.sh --test)";
  }
  const std::string path = TempPath("log2asc.log");
  {
    CandumpWriter w(path);
    w.Write(Data(0x080, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77}, 1'436'509'052'249'713'000),
            "can0");
    CanFrame rtr = Data(0x200, {}, 1'436'509'052'250'001'000);
    rtr.rtr = true;
    w.Write(rtr, "can0");
    w.Write(Data(0x18C, {0x0D, 0x02}, 1'436'509'052'350'100'000), "can0");
  }
  const std::string cmd = "log2asc -I '" + path + "' can0";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, p) != nullptr) out += buf;
  ASSERT_EQ(pclose(p), 0) << out;
  EXPECT_NE(out.find("0.000000 1  80              Rx   d 8 00 11 22 33 44 55 66 77"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("0.000288 1  200             Rx   r 0"), std::string::npos) << out;
  EXPECT_NE(out.find("0.100387 1  18C             Rx   d 2 0D 02"), std::string::npos) << out;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace vsg::hardware
