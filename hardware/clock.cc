#include "hardware/clock.h"

#include <time.h>

namespace vsg::hardware {
namespace {
int64_t Read(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

int64_t WallClock::now_ns() const noexcept { return Read(CLOCK_REALTIME); }
int64_t MonotonicClock::now_ns() const noexcept { return Read(CLOCK_MONOTONIC); }

const Clock& DefaultWallClock() noexcept {
  static const WallClock clock;
  return clock;
}
const Clock& DefaultMonotonicClock() noexcept {
  static const MonotonicClock clock;
  return clock;
}

}  // namespace vsg::hardware
