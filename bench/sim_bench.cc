// Simulation speed (the history: docs/sim-performance.md). BM_SimTrial: sim::RunTrial with the
// built-in plans (adaptive controller, zero pose error, seed 1), counter real_time_factor =
// simulated s / CPU s of the trial (DESIGN.md budget ≥ 10), argument the reference
// IntegratorKind (sim/plant_reference.h; at PlantConfig's default accuracy; 5 is the
// default, the plant's own Runge–Kutta 3, 2 Simbody's Runge–Kutta 3), counters also
// derivative evaluations (Simbody realizations), accepted steps and rejected steps (error-test
// failures) per 1 kHz tick, and the bristle friction states in the Simbody state (the lazy pool,
// sim/plant.h). BM_FiveFingerHold/<CouplingModel>/<IntegratorKind> (the reference options):
// the five-finger DLR/HIT II hold of a φ50 × 200 mm cylinder with analytic
// contact (close 0.4 s, lift 50 mm in 0.5 s, hold 1 s; 1.9 s simulated, executor-rate torques
// from a joint-PD stand-in controller). Counters: simulated seconds per wall second and per
// CPU second of this process (the DESIGN.md budget is ≥ 10 per CPU second), derivative
// evaluations (Simbody realizations) per 1 kHz tick.
#include <benchmark/benchmark.h>

#include <ctime>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "sim/plant_reference.h"
#include "sim/trial.h"
#include "tests/sim/sim_test_util.h"

namespace {

void BM_SimTrial(benchmark::State& state, const std::string& plan_name) {
  const vsg::datasets::LoadedPlan loaded = vsg::datasets::LoadPlan(plan_name);
  const vsg::model::Hand hand = vsg::datasets::LoadHand(loaded.plan.hand.name).hand;
  const vsg::model::Object object = vsg::datasets::LoadObject(loaded.plan.object.name).object;
  vsg::sim::internal::ReferenceOptions reference;
  reference.integrator = static_cast<vsg::sim::internal::IntegratorKind>(state.range(0));
  vsg::sim::TrialConfig config;
  config.plant = vsg::sim::internal::WithReference(config.plant, reference);
  double sim_s = 0.0, cpu_s = 0.0, realizations = 0.0, steps = 0.0, failures = 0.0;
  int bristle_states = 0;
  std::string outcome;
  for (auto _ : state) {
    const std::clock_t c0 = std::clock();
    const vsg::sim::TrialResult r =
        vsg::sim::RunTrial(hand, object, loaded.plan, vsg::executor::Strategy::kAdaptive,
                           vsg::sim::TrialSpec{}, config);
    cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    sim_s += r.sim_time_s;
    realizations += static_cast<double>(r.stats.realizations);
    steps += static_cast<double>(r.stats.steps);
    failures += static_cast<double>(r.stats.error_test_failures);
    bristle_states = r.stats.bristle_states;
    outcome = std::string(vsg::sim::ToString(r.outcome));
  }
  state.SetLabel(outcome);
  state.counters["real_time_factor"] = sim_s / cpu_s;
  state.counters["sim_s"] = sim_s / static_cast<double>(state.iterations());
  const double ticks = sim_s / config.plant.control_period_s;
  state.counters["evals_per_tick"] = realizations / ticks;
  state.counters["steps_per_tick"] = steps / ticks;
  state.counters["rejects_per_tick"] = failures / ticks;
  state.counters["bristle_states"] = bristle_states;
}

// Registers one benchmark per built-in DLR/HIT II plan that exists (the 5-finger spray-bottle
// plan is included once datasets provides it).
const bool kSimTrialsRegistered = [] {
  for (const char* name : {"builtin:dlr-hit-ii/glue-stick/2-finger-top",
                           "builtin:dlr-hit-ii/glue-stick/3-finger-top",
                           "builtin:dlr-hit-ii/spray-bottle/5-finger-top"}) {
    bool known = false;
    for (const std::string& n : vsg::datasets::BuiltinPlanNames()) known = known || n == name;
    if (!known) continue;
    benchmark::RegisterBenchmark(("BM_SimTrial/" + std::string(name).substr(8)).c_str(),
                                 [name](benchmark::State& st) { BM_SimTrial(st, name); })
        ->ArgName("integrator")
        ->Arg(static_cast<int>(vsg::sim::internal::IntegratorKind::kPlantRungeKutta3))
        ->Arg(static_cast<int>(vsg::sim::internal::IntegratorKind::kRungeKutta3))
        ->Arg(static_cast<int>(vsg::sim::internal::IntegratorKind::kRungeKuttaMerson))
        ->Iterations(1)
        ->Repetitions(3)
        ->ReportAggregatesOnly(true)
        ->Unit(benchmark::kSecond);
  }
  return true;
}();

void BM_FiveFingerHold(benchmark::State& state) {
  const vsg::model::Hand hand = vsg::model::Hand::FromUrdf(
      vsg::datasets::BuiltinHandUrdf("dlr-hit-ii"), "builtin:dlr-hit-ii");
  vsg::sim::internal::ReferenceOptions reference;
  reference.coupling = static_cast<vsg::sim::internal::CouplingModel>(state.range(0));
  reference.integrator = static_cast<vsg::sim::internal::IntegratorKind>(state.range(1));
  const vsg::sim::PlantConfig cfg =
      vsg::sim::internal::WithReference(vsg::sim::PlantConfig{}, reference);
  double sim_s = 0.0, wall_s = 0.0, cpu_s = 0.0, realizations = 0.0, steps = 0.0, ticks = 0.0;
  double rise = 0.0;
  for (auto _ : state) {
    const std::clock_t c0 = std::clock();
    const vsg::sim::testing::HoldResult r = vsg::sim::testing::RunFiveFingerHold(hand, cfg);
    cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    sim_s += r.sim_s;
    wall_s += r.wall_s;
    realizations += static_cast<double>(r.stats.realizations);
    steps += static_cast<double>(r.stats.steps);
    ticks += r.sim_s / cfg.control_period_s;
    rise = r.rise_m;
    if (!r.ok) state.SkipWithError("the plant diverged");
  }
  state.SetLabel(std::string(vsg::sim::internal::ToString(reference.coupling)));
  state.counters["sim_per_wall"] = sim_s / wall_s;
  state.counters["sim_per_cpu"] = sim_s / cpu_s;
  state.counters["evals_per_tick"] = realizations / ticks;
  state.counters["steps_per_tick"] = steps / ticks;
  state.counters["rise_mm"] = 1e3 * rise;
}
BENCHMARK(BM_FiveFingerHold)
    ->Args({static_cast<int>(vsg::sim::internal::CouplingModel::kProjected), 1})
    ->Args({static_cast<int>(vsg::sim::internal::CouplingModel::kProjected), 2})
    ->Args({static_cast<int>(vsg::sim::internal::CouplingModel::kProjected), 3})
    ->Args({static_cast<int>(vsg::sim::internal::CouplingModel::kProjected), 4})
    ->Args({static_cast<int>(vsg::sim::internal::CouplingModel::kProjected), 5})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
