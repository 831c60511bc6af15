// A simulated grasp on a real object. BM_YcbTrial/<hand>/<mesh>: the planner's grasp
// (planner::PlanGrasp, auto finger form and approach) of each YCB mesh in $VSG_YCB_DIR, then
// sim::RunTrial with the adaptive controller at zero pose error, seed 1 — the pipeline-smoke
// path. Counter real_time_factor = simulated s / CPU s of the trial (DESIGN.md budget ≥ 5 for a
// YCB mesh), also derivative evaluations and rejected steps per 1 kHz tick; the label is the
// outcome. A mesh the planner finds no grasp for is skipped with the planner's status. Without
// VSG_YCB_DIR nothing is registered (the bench says so).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "planner/plan.h"
#include "sim/trial.h"

namespace {

struct YcbCase {
  vsg::model::Hand hand;
  vsg::model::Object object;
  vsg::planner::PlanResult plan;
};

void BM_YcbTrial(benchmark::State& state, const std::string& hand_name, const std::string& mesh) {
  static std::vector<std::pair<std::string, std::shared_ptr<YcbCase>>> cache;
  const std::string key = hand_name + "|" + mesh;
  std::shared_ptr<YcbCase> c;
  for (const auto& [k, v] : cache) {
    if (k == key) c = v;
  }
  if (!c) {
    c = std::make_shared<YcbCase>(YcbCase{
        vsg::datasets::LoadHand(hand_name).hand, vsg::datasets::LoadObject(mesh).object, {}});
    c->plan = vsg::planner::PlanGrasp(c->hand, c->object);
    cache.emplace_back(key, c);
  }
  if (!c->plan.plan) {
    state.SkipWithError(("not planned: " + c->plan.message).c_str());
    for (auto _ : state) {
    }
    return;
  }
  const vsg::sim::TrialConfig config;
  double sim_s = 0.0, cpu_s = 0.0, realizations = 0.0, failures = 0.0;
  std::string outcome;
  for (auto _ : state) {
    const std::clock_t c0 = std::clock();
    const vsg::sim::TrialResult r =
        vsg::sim::RunTrial(c->hand, c->object, *c->plan.plan, vsg::executor::Strategy::kAdaptive,
                           vsg::sim::TrialSpec{}, config);
    cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    sim_s += r.sim_time_s;
    realizations += static_cast<double>(r.stats.realizations);
    failures += static_cast<double>(r.stats.error_test_failures);
    outcome = std::string(vsg::sim::ToString(r.outcome));
  }
  state.SetLabel(outcome);
  state.counters["real_time_factor"] = sim_s / cpu_s;
  state.counters["sim_s"] = sim_s / static_cast<double>(state.iterations());
  const double ticks = sim_s / config.plant.control_period_s;
  state.counters["evals_per_tick"] = realizations / ticks;
  state.counters["rejects_per_tick"] = failures / ticks;
}

const bool kYcbTrialsRegistered = [] {
  const char* dir = std::getenv("VSG_YCB_DIR");
  if (dir == nullptr || !std::filesystem::is_directory(dir)) {
    std::cerr << "vsgrasp_bench: VSG_YCB_DIR is not a folder: BM_YcbTrial not registered\n";
    return false;
  }
  std::vector<std::string> meshes;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".ply" || ext == ".obj" || ext == ".stl" || ext == ".off") {
      meshes.push_back(e.path().string());
    }
  }
  std::sort(meshes.begin(), meshes.end());
  for (const char* hand : {"dlr-hit-ii", "allegro-v4"}) {
    for (const std::string& mesh : meshes) {
      const std::string name =
          std::string("BM_YcbTrial/") + hand + "/" + std::filesystem::path(mesh).stem().string();
      benchmark::RegisterBenchmark(
          name.c_str(),
          [hand = std::string(hand), mesh](benchmark::State& st) { BM_YcbTrial(st, hand, mesh); })
          ->Iterations(1)
          ->Repetitions(3)
          ->ReportAggregatesOnly(true)
          ->Unit(benchmark::kSecond);
    }
  }
  return true;
}();

}  // namespace
