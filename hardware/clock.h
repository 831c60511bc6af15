#pragma once
/// @file
/// Time sources of the hardware layer: the wall clock (what kernel receive timestamps and
/// candump logs use), the monotonic clock (deadlines, watchdogs) and a manual clock for
/// deterministic tests.

#include <atomic>
#include <cstdint>

namespace vsg::hardware {

/// A source of time [ns]. Implementations are thread-safe.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time [ns]. @note real-time safe
  [[nodiscard]] virtual int64_t now_ns() const noexcept = 0;
};

/// CLOCK_REALTIME [ns since the Unix epoch], the clock of SO_TIMESTAMPNS and candump logs.
class WallClock final : public Clock {
 public:
  [[nodiscard]] int64_t now_ns() const noexcept override;
};

/// CLOCK_MONOTONIC [ns since an arbitrary origin], for deadlines and latencies.
class MonotonicClock final : public Clock {
 public:
  [[nodiscard]] int64_t now_ns() const noexcept override;
};

/// A clock that moves only when told to (tests).
class ManualClock final : public Clock {
 public:
  explicit ManualClock(int64_t start_ns = 0) noexcept : now_(start_ns) {}
  [[nodiscard]] int64_t now_ns() const noexcept override {
    return now_.load(std::memory_order_acquire);
  }
  /// Moves the clock forward by dt_ns (≥ 0). @note real-time safe
  void Advance(int64_t dt_ns) noexcept { now_.fetch_add(dt_ns, std::memory_order_acq_rel); }
  /// Sets the clock. @note real-time safe
  void Set(int64_t t_ns) noexcept { now_.store(t_ns, std::memory_order_release); }

 private:
  std::atomic<int64_t> now_;
};

/// Process-wide wall clock instance.
[[nodiscard]] const Clock& DefaultWallClock() noexcept;
/// Process-wide monotonic clock instance.
[[nodiscard]] const Clock& DefaultMonotonicClock() noexcept;

}  // namespace vsg::hardware
