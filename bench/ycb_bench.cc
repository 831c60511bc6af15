// A simulated grasp on a real object. BM_YcbTrial/<hand>/<mesh>: the planner's grasp
// (planner::PlanGrasp, auto finger form and approach) of each YCB mesh in $VSG_YCB_DIR, then
// sim::RunTrial with the adaptive controller at zero pose error, seed 1 — the pipeline-smoke
// path. Counter real_time_factor = simulated s / CPU s of the trial (DESIGN.md budget ≥ 5 for a
// YCB mesh), also derivative evaluations and rejected steps per 1 kHz tick; the label is the
// outcome. A mesh the planner finds no grasp for is skipped with the planner's status. Without
// VSG_YCB_DIR nothing is registered (the bench says so).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "planner/plan.h"
#include "sim/mesh_proximity.h"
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

// BM_MeshContacts/<subdivisions>: MeshProximity::FindContacts of an 8 mm fingertip sphere
// touching the YCB banana (16,384 triangles), and the same surface with every triangle split
// into 4 (65,536) and 16 (262,144): the cost of a large scan's contact query, to decide whether
// scans need simplifying for contact speed. Query points: 1,000 surface points, the sphere centre
// 7.5 mm out along the normal (0.5 mm deep).
namespace {

void BM_MeshContacts(benchmark::State& state) {
  const char* dir = std::getenv("VSG_YCB_DIR");
  const std::filesystem::path path =
      dir != nullptr ? std::filesystem::path(dir) / "011_banana.ply" : std::filesystem::path();
  if (dir == nullptr || !std::filesystem::exists(path)) {
    state.SkipWithError("VSG_YCB_DIR without 011_banana.ply");
    for (auto _ : state) {
    }
    return;
  }
  vsg::model::TriangleMesh mesh = vsg::datasets::LoadObject(path.string()).object.mesh;
  for (int i = 0; i < state.range(0); ++i) mesh = vsg::datasets::SubdivideMesh(mesh);
  const auto t0 = std::chrono::steady_clock::now();
  const vsg::sim::internal::MeshProximity mp(mesh);
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<Eigen::Vector3d> centres;
  for (int i = 0; i < 1000; ++i) {
    const auto& t = mesh.triangles[(static_cast<std::size_t>(i) * 7919) % mesh.triangles.size()];
    const Eigen::Vector3d c =
        (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                  .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    centres.push_back(c + 0.0075 * n.normalized());
  }
  std::array<vsg::sim::internal::MeshProximity::Contact, 4> out;
  double nearest = 0.0;
  int touches = 0;
  for (auto _ : state) {
    for (const Eigen::Vector3d& p : centres)
      touches += mp.FindContacts(p, 0.008, out.data(), &nearest);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(centres.size()));
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["build_ms"] = 1e3 * build_s;
  state.counters["touches_per_query"] =
      touches / static_cast<double>(state.iterations() * centres.size());
}
BENCHMARK(BM_MeshContacts)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
