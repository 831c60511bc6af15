// What a coverage map costs. BM_MapSample/<plan>/<pairs>: the trials of a 9 × 9 sample of the
// full map's grid (±60 mm in 15 mm steps, one seed per cell, both controllers) — the full map of
// DESIGN.md is ±60 mm in 5 mm steps, 25 × 25 cells × 10 seeds × 2 controllers = 12,500 trials.
// Argument pairs: 1 runs both controllers of a cell in one shared simulation
// (sim::RunTrialPair, what a sweep does), 0 runs them as two sim::RunTrial calls. Counters:
// CPU seconds per trial, simulated seconds per trial, and the full map's projected wall time on
// this 2-core machine [min] = 12,500 × CPU s per trial / 2 cores / 60 (the budget is 30 min).
#include <benchmark/benchmark.h>

#include <ctime>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "sim/trial.h"

namespace {

void BM_MapSample(benchmark::State& state, const std::string& plan_name) {
  const vsg::datasets::LoadedPlan loaded = vsg::datasets::LoadPlan(plan_name);
  const vsg::model::Hand hand = vsg::datasets::LoadHand(loaded.plan.hand.name).hand;
  const vsg::model::Object object = vsg::datasets::LoadObject(loaded.plan.object.name).object;
  const bool pairs = state.range(0) != 0;
  const vsg::sim::TrialConfig config;
  double cpu_s = 0.0, sim_s = 0.0;
  long trials = 0;
  for (auto _ : state) {
    for (int ix = -4; ix <= 4; ++ix) {
      for (int iy = -4; iy <= 4; ++iy) {
        vsg::sim::TrialSpec spec;
        spec.error_x_m = 0.015 * ix;
        spec.error_y_m = 0.015 * iy;
        spec.seed = static_cast<std::uint64_t>(100 + 9 * (ix + 4) + (iy + 4));
        const std::clock_t c0 = std::clock();
        if (pairs) {
          const vsg::sim::TrialPair p =
              vsg::sim::RunTrialPair(hand, object, loaded.plan, spec, config);
          sim_s += p.adaptive.sim_time_s + p.non_adaptive.sim_time_s;
        } else {
          for (const vsg::executor::Strategy s :
               {vsg::executor::Strategy::kAdaptive, vsg::executor::Strategy::kNonAdaptive}) {
            sim_s += vsg::sim::RunTrial(hand, object, loaded.plan, s, spec, config).sim_time_s;
          }
        }
        cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        trials += 2;
      }
    }
  }
  const double per_trial = cpu_s / static_cast<double>(trials);
  state.counters["cpu_s_per_trial"] = per_trial;
  state.counters["sim_s_per_trial"] = sim_s / static_cast<double>(trials);
  state.counters["full_map_min_2_cores"] = 12500.0 * per_trial / 2.0 / 60.0;
}

const bool kMapSamplesRegistered = [] {
  for (const char* name : {"builtin:dlr-hit-ii/glue-stick/3-finger-top"}) {
    benchmark::RegisterBenchmark(("BM_MapSample/" + std::string(name).substr(8)).c_str(),
                                 [name](benchmark::State& st) { BM_MapSample(st, name); })
        ->ArgName("pairs")
        ->Arg(1)
        ->Arg(0)
        ->Iterations(1)
        ->Unit(benchmark::kSecond);
  }
  return true;
}();

}  // namespace
