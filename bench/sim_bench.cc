// Simulation speed: the five-finger DLR/HIT II hold of a φ50 × 200 mm cylinder with analytic
// contact (close 0.4 s, lift 50 mm in 0.5 s, hold 1 s; 1.9 s simulated, executor-rate torques
// from a joint-PD stand-in controller). Counters: simulated seconds per wall second and per
// CPU second of this process (the DESIGN.md budget is ≥ 10 per CPU second), derivative
// evaluations (Simbody realizations) per 1 kHz tick.
#include <benchmark/benchmark.h>

#include <ctime>

#include "datasets/catalogue.h"
#include "tests/sim/sim_test_util.h"

namespace {

void BM_FiveFingerHold(benchmark::State& state) {
  const vsg::model::Hand hand = vsg::model::Hand::FromUrdf(
      vsg::datasets::BuiltinHandUrdf("dlr-hit-ii"), "builtin:dlr-hit-ii");
  vsg::sim::PlantConfig cfg;
  cfg.coupling = static_cast<vsg::sim::CouplingModel>(state.range(0));
  double sim_s = 0.0, wall_s = 0.0, cpu_s = 0.0, realizations = 0.0, ticks = 0.0, rise = 0.0;
  for (auto _ : state) {
    const std::clock_t c0 = std::clock();
    const vsg::sim::testing::HoldResult r = vsg::sim::testing::RunFiveFingerHold(hand, cfg);
    cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    sim_s += r.sim_s;
    wall_s += r.wall_s;
    realizations += static_cast<double>(r.stats.realizations);
    ticks += r.sim_s / cfg.control_period_s;
    rise = r.rise_m;
    if (!r.ok) state.SkipWithError("the plant diverged");
  }
  state.SetLabel(std::string(vsg::sim::ToString(cfg.coupling)));
  state.counters["sim_per_wall"] = sim_s / wall_s;
  state.counters["sim_per_cpu"] = sim_s / cpu_s;
  state.counters["evals_per_tick"] = realizations / ticks;
  state.counters["rise_mm"] = 1e3 * rise;
}
BENCHMARK(BM_FiveFingerHold)
    ->Arg(static_cast<int>(vsg::sim::CouplingModel::kElasticWire))
    ->Arg(static_cast<int>(vsg::sim::CouplingModel::kLinearConstraint))
    ->Arg(static_cast<int>(vsg::sim::CouplingModel::kCoordinateCoupler))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
