// Hardware benchmarks. The budget (DESIGN.md): position frames in → torque frames out
// ≤ 100 µs p99 on this machine, measured here over 10,000 cycles on the in-process bus:
// the four position frames of a period are queued at the driver, then Read (decode, watchdog,
// velocity filter, momentum observer), the hold controller and Write (clamp, encode, four
// sends) run; the counters report p50, p99 and max of that time.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "datasets/catalogue.h"
#include "hardware/allegro_codec.h"

#if __has_include("hardware/allegro_driver.h")
#include "hardware/allegro_driver.h"
#include "hardware/in_process_bus.h"
#include "hardware/rt_loop.h"
#define VSG_HAVE_DRIVER 1
#endif

namespace vsg::hardware {
namespace {

void BM_AllegroDecodePosition(benchmark::State& state) {
  const AllegroCodec codec(0);
  CanFrame f;
  (void)codec.EncodePosition(2, {100, -200, 300, -400}, &f);
  AllegroMessage m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(codec.Decode(f, &m));
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_AllegroDecodePosition);

void BM_AllegroEncodeTorque(benchmark::State& state) {
  const AllegroCodec codec(0);
  const AllegroPwmCaps caps;
  const AllegroTorqueScaling scaling;
  CanFrame f;
  std::array<int16_t, 4> pwm{};
  for (auto _ : state) {
    (void)AllegroTorqueToPwm(1, {0.05, -0.1, 0.2, 0.01}, caps, scaling, &pwm);
    benchmark::DoNotOptimize(codec.EncodeSetTorque(1, pwm, caps, &f));
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_AllegroEncodeTorque);

#ifdef VSG_HAVE_DRIVER
// Position frames in → torque frames out, one cycle per iteration.
void BM_HardwareCycle_FramesInTorqueOut(benchmark::State& state) {
  static const datasets::LoadedHand hand = datasets::LoadHand("allegro-v4");
  ManualClock clock(1'000'000'000);
  InProcessBus bus(InProcessBusOptions{4096, 1, &clock});
  auto host = bus.Open("can0");
  auto hand_node = bus.Open("can0");
  AllegroDriverConfig cfg;
  cfg.info_timeout_s = 0.001;
  cfg.status_poll_period_s = 0.0;
  AllegroDriver driver(host.get(), hand.hand, cfg, &clock);
  const AllegroCodec codec(0);
  auto send_positions = [&](int16_t offset) {
    for (int f = 0; f < kAllegroFingers; ++f) {
      CanFrame frame;
      const int16_t base = f == 3 ? 9000 : 4500;
      (void)codec.EncodePosition(
          f, {static_cast<int16_t>(offset), static_cast<int16_t>(base + offset),
              static_cast<int16_t>(base - offset), base},
          &frame);
      (void)hand_node->Send(frame);
    }
  };
  if (!driver.Configure().ok) {
    state.SkipWithError("configure failed");
    return;
  }
  send_positions(0);
  if (!driver.Activate().ok) {
    state.SkipWithError("activate failed");
    return;
  }
  HoldController hold(hand.hand);
  executor::HandState hs = executor::MakeHandState(16, model::TorqueSensing::kExternalEstimate);
  model::HandVector tau = model::HandVector::Zero(16);
  std::vector<double> us;
  us.reserve(20000);
  CanFrame drained;
  int16_t k = 0;
  for (auto _ : state) {
    clock.Advance(3'000'000);
    k = static_cast<int16_t>((k + 1) % 50);
    send_positions(k);
    const auto t0 = std::chrono::steady_clock::now();
    const executor::HandIoStatus rs = driver.Read(&hs);
    (void)hold.Update(hs, &tau);
    const executor::HandIoStatus ws = driver.Write(tau);
    const auto t1 = std::chrono::steady_clock::now();
    if (rs != executor::HandIoStatus::kOk || ws != executor::HandIoStatus::kOk) {
      state.SkipWithError("the driver left the active state");
      break;
    }
    const double dt = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(dt);
    us.push_back(dt * 1e6);
    while (hand_node->Receive(&drained, 0) == BusStatus::kOk) {
    }
  }
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[static_cast<size_t>(0.99 * static_cast<double>(us.size() - 1))];
  state.counters["max_us"] = us.back();
  state.counters["budget_p99_us"] = 100.0;
}
BENCHMARK(BM_HardwareCycle_FramesInTorqueOut)->Iterations(10000)->UseManualTime()->Unit(
    benchmark::kMicrosecond);
#endif

}  // namespace
}  // namespace vsg::hardware
