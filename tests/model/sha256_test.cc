#include "model/sha256.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace vsg::model {
namespace {

// FIPS 180-4 example values (NIST CSRC "Examples with Intermediate Values", SHA256.pdf and
// SHA2_Additional.pdf).
TEST(Sha256Test, NistEmptyMessage) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256Test, NistOneBlockMessageAbc) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256Test, NistTwoBlockMessage448Bits) {
  const std::string message = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  ASSERT_EQ(message.size() * 8, 448u);
  EXPECT_EQ(Sha256Hex(message), "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256Test, Nist896BitMessage) {
  const std::string message =
      "abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlm"
      "nopqrsmnopqrstnopqrstu";
  ASSERT_EQ(message.size() * 8, 896u);
  EXPECT_EQ(Sha256Hex(message), "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
}

TEST(Sha256Test, NistOneMillionA) {
  EXPECT_EQ(Sha256Hex(std::string(1'000'000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256Test, IncrementalEqualsOneShotAtEverySplit) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  std::string message(300, '\0');
  for (char& c : message) c = static_cast<char>(byte(rng));
  const std::string one_shot = Sha256Hex(message);
  for (std::size_t split = 0; split <= message.size(); ++split) {
    Sha256 sha;
    sha.Update(std::string_view(message).substr(0, split));
    sha.Update(std::string_view(message).substr(split));
    ASSERT_EQ(sha.FinishHex(), one_shot) << "split at " << split;
  }
  // Byte by byte, and the object resets after Finish().
  Sha256 sha;
  for (const char c : message) sha.Update(std::string_view(&c, 1));
  EXPECT_EQ(sha.FinishHex(), one_shot);
  sha.Update("abc");
  EXPECT_EQ(sha.FinishHex(), Sha256Hex("abc"));
}

TEST(Sha256Test, DigestBytesMatchHex) {
  Sha256 sha;
  sha.Update("abc");
  const Sha256::Digest digest = sha.Finish();
  EXPECT_EQ(digest[0], 0xba);
  EXPECT_EQ(digest[31], 0xad);
  EXPECT_EQ(ToHex(digest), Sha256Hex("abc"));
}

// Cross-check against the coreutils `sha256sum` program: every length around the block and
// padding boundaries (0…200 bytes), and a 1 MiB file, all of random bytes.
TEST(Sha256Test, AgreesWithSha256sumProgram) {
  if (std::system("sha256sum --version > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "the sha256sum program is not installed";
  }
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("vsg_sha256_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::size_t> lengths;
  for (std::size_t n = 0; n <= 200; ++n) lengths.push_back(n);
  lengths.push_back(1 << 20);
  std::map<std::string, std::string> expected;  // file name → our digest
  std::string command = "cd '" + folder.string() + "' && sha256sum";
  for (const std::size_t n : lengths) {
    std::string bytes(n, '\0');
    for (char& c : bytes) c = static_cast<char>(byte(rng));
    const std::string name = "f" + std::to_string(n) + ".bin";
    std::ofstream(folder / name, std::ios::binary) << bytes;
    expected[name] = Sha256Hex(bytes);
    command += " " + name;
  }
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  for (std::size_t got; (got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
    output.append(buffer, got);
  }
  ASSERT_EQ(::pclose(pipe), 0) << output;
  std::filesystem::remove_all(folder);

  std::istringstream lines(output);
  std::string digest, name;
  std::size_t checked = 0;
  while (lines >> digest >> name) {
    ASSERT_TRUE(expected.count(name)) << name;
    EXPECT_EQ(expected[name], digest) << name;
    ++checked;
  }
  EXPECT_EQ(checked, lengths.size());
}

}  // namespace
}  // namespace vsg::model
