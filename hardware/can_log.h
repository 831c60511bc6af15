#pragma once
/// @file
/// CAN session recording in the `candump -l` log format, so that can-utils (canplayer,
/// log2asc, …) can replay and inspect it:
///
///     (1436509052.249713) can0 080#0011223344556677
///     (1436509052.250001) can0 080#R
///     (1436509052.250100) can0 20000040#0000000000000000      (error frame: CAN_ERR_FLAG)
///
/// Standard identifiers have 3 hex digits, extended ones and error frames 8; payload bytes
/// are upper-case hex; a remote frame is `#R`, followed by its DLC digit when it is not 0.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "hardware/can_frame.h"

namespace vsg::hardware {

/// One line of a candump log: the frame (timestamp in frame.timestamp_ns, µs resolution) and
/// the interface it was seen on.
struct CanLogRecord {
  CanFrame frame;
  std::string interface_name;
};

/// Longest line FormatCandumpLine writes, including the terminating NUL.
inline constexpr size_t kCandumpLineMax = 64;

/// Writes `frame` as a candump -l line (no newline) into `buf` (kCandumpLineMax bytes).
/// Returns the length, or 0 when the frame is not well formed or the name is longer than 15
/// characters. @note real-time safe
size_t FormatCandumpLine(const CanFrame& frame, const char* interface_name, char* buf) noexcept;

/// Parses one candump -l line. Returns false and sets `*error` to the rule it breaks
/// ("identifier 'FFF' exceeds 0x7FF", …) for a malformed line. @note not real-time safe
[[nodiscard]] bool ParseCandumpLine(std::string_view line, CanLogRecord* out, std::string* error);

/// Reads a whole candump -l log; empty lines are skipped. Throws std::invalid_argument
/// "<path>:<line>: <rule>" for the first malformed line, std::runtime_error when the file
/// cannot be opened. @note not real-time safe
[[nodiscard]] std::vector<CanLogRecord> ReadCandumpLog(const std::string& path);

/// Writes a sequence of frames as a candump -l log file. @note not real-time safe
class CandumpWriter {
 public:
  /// Creates (truncates) `path`. Throws std::runtime_error naming the path when it cannot.
  explicit CandumpWriter(const std::string& path);
  ~CandumpWriter();
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;

  /// Appends one line. Throws std::invalid_argument for a malformed frame and
  /// std::runtime_error when the write fails.
  void Write(const CanFrame& frame, const char* interface_name);
  /// Flushes buffered lines to the file. Throws std::runtime_error when that fails.
  void Flush();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// Records a live session without blocking the real-time loop: Record() copies the frame
/// into a lock-free ring (single producer), a background thread writes candump lines. When
/// the ring is full the frame is counted in dropped() instead of blocking.
class CanRecorder {
 public:
  /// Opens `path` and starts the writer thread. `interface_name` is written on every line
  /// (≤ 15 characters). `capacity` frames (a power of two, ≥ 2) are buffered. Throws
  /// std::invalid_argument for a bad name or capacity, std::runtime_error for the file.
  CanRecorder(const std::string& path, std::string interface_name, size_t capacity = 8192);
  /// Stops the thread after writing everything recorded so far.
  ~CanRecorder();
  CanRecorder(const CanRecorder&) = delete;
  CanRecorder& operator=(const CanRecorder&) = delete;

  /// Queues one frame (its timestamp_ns must be set; 0 is written as the time of writing).
  /// Returns false if the ring was full. @note real-time safe (one producer thread)
  bool Record(const CanFrame& frame) noexcept;
  /// Frames lost because the ring was full.
  [[nodiscard]] uint64_t dropped() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }
  /// Lines that could not be written (malformed frame) and failed writes or flushes.
  [[nodiscard]] uint64_t write_errors() const noexcept {
    return write_errors_.load(std::memory_order_relaxed);
  }
  /// Frames written to the file so far.
  [[nodiscard]] uint64_t written() const noexcept {
    return written_.load(std::memory_order_relaxed);
  }
  /// Waits until every frame recorded before the call is written and flushed.
  /// @note not real-time safe
  void Flush();

 private:
  void Run();

  CandumpWriter writer_;
  std::string interface_name_;
  std::vector<CanFrame> ring_;
  size_t mask_ = 0;
  std::atomic<uint64_t> head_{0};  // next slot the producer writes
  std::atomic<uint64_t> tail_{0};  // next slot the consumer reads
  std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> written_{0};
  std::atomic<uint64_t> write_errors_{0};
  std::atomic<uint64_t> flushed_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace vsg::hardware
