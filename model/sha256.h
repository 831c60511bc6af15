#pragma once
/// @file
/// SHA-256 (FIPS 180-4) of a byte string, used to identify the hand and object files a plan
/// was made for.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace vsg::model {

/// Incremental SHA-256 per FIPS 180-4 §6.2: feed the message in any number of pieces with
/// Update(), then read the digest with Finish() or FinishHex(). Messages up to 2^61 − 1 bytes.
class Sha256 {
 public:
  /// A 256-bit digest, most significant byte first.
  using Digest = std::array<std::uint8_t, 32>;

  Sha256() { Reset(); }

  /// Appends `bytes` to the message.
  void Update(std::string_view bytes);

  /// Pads the message (§5.1.1), returns its digest and resets the object to the empty message.
  Digest Finish();

  /// Finish() as 64 lowercase hexadecimal characters.
  std::string FinishHex();

 private:
  void Reset();
  void Compress(const std::uint8_t* block);

  std::array<std::uint32_t, 8> state_{};
  std::array<std::uint8_t, 64> block_{};
  std::size_t block_size_{0};
  std::uint64_t message_bytes_{0};
};

/// Lowercase hexadecimal SHA-256 digest (64 characters) of `bytes`.
std::string Sha256Hex(std::string_view bytes);

/// Lowercase hexadecimal form of a digest (64 characters).
std::string ToHex(const Sha256::Digest& digest);

}  // namespace vsg::model
