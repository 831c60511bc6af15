// Planner geometry and collision benchmarks.
//  BM_ObjectGeometryBuild: ObjectGeometry from the largest YCB mesh (most triangles; all are
//    16,384): validation, mass properties, oriented bounding box, primitive fits, AABB tree.
//  BM_RayCast: one ray on that mesh, from a sphere around it towards its centroid.
//  BM_CollisionCheck / BM_MinimumDistance: the DLR/HIT II over the glue stick standing on the
//    table, fingers half closed, fingertips 10 mm above the stick: every shape against the
//    table and the object.
//  BM_PlanYcb/i: planner::PlanGrasp (auto finger form, auto approach) of the DLR/HIT II for the
//    i-th YCB mesh (file order by name; all have 16,384 triangles), everything included: mesh
//    validation and geometry, fingertip workspaces, finger-form choice, contact synthesis, IK,
//    FCL checks, fingertip paths, springs. Counters: solved (1/0), fingers, checked candidates.
//  BM_PlanYcbMedian/h: every YCB mesh planned once per iteration by hand h (0 dlr-hit-ii,
//    1 allegro-v4); counters: median_cpu_s and max_cpu_s over the meshes (the planner's own
//    thread CPU time, PlanResult::cpu_s; the DESIGN budget is the median ≤ 1 s), solved.
//  BM_PlanGlueStick: the same for the built-in glue stick, 3 fingers from above.
// Budget (DESIGN.md): a preshape from a 16k-triangle mesh in ≤ 1 s; the geometry build is the
// part of it that does not depend on the hand.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "datasets/catalogue.h"
#include "model/kinematics.h"
#include "planner/collision.h"
#include "planner/geometry.h"
#include "planner/plan.h"

namespace {

using Eigen::Vector3d;

// The YCB mesh with the most triangles (then vertices), or nullopt without VSG_YCB_DIR.
const std::optional<vsg::model::TriangleMesh>& LargestYcbMesh() {
  static const std::optional<vsg::model::TriangleMesh> mesh = [] {
    std::optional<vsg::model::TriangleMesh> best;
    const char* dir = std::getenv("VSG_YCB_DIR");
    if (dir == nullptr || !std::filesystem::is_directory(dir)) return best;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".ply") continue;
      vsg::model::TriangleMesh m = vsg::datasets::LoadObject(entry.path().string()).object.mesh;
      if (!best || m.triangles.size() > best->triangles.size() ||
          (m.triangles.size() == best->triangles.size() &&
           m.vertices.size() > best->vertices.size())) {
        best = std::move(m);
      }
    }
    return best;
  }();
  return mesh;
}

void BM_ObjectGeometryBuild(benchmark::State& state) {
  const auto& mesh = LargestYcbMesh();
  if (!mesh) {
    state.SkipWithError("VSG_YCB_DIR is unset or missing: no YCB meshes");
    return;
  }
  for (auto _ : state) {
    vsg::planner::ObjectGeometry geometry(*mesh);
    benchmark::DoNotOptimize(geometry.torque_scale_m());
  }
  state.counters["triangles"] = static_cast<double>(mesh->triangles.size());
}
BENCHMARK(BM_ObjectGeometryBuild)->Unit(benchmark::kMillisecond);

void BM_RayCast(benchmark::State& state) {
  const auto& mesh = LargestYcbMesh();
  if (!mesh) {
    state.SkipWithError("VSG_YCB_DIR is unset or missing: no YCB meshes");
    return;
  }
  const vsg::planner::ObjectGeometry geometry(*mesh);
  const Vector3d c = geometry.principal_axes().p_OCm_m;
  const double R = (geometry.max_corner_m() - geometry.min_corner_m()).norm();
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::pair<Vector3d, Vector3d>> rays;
  for (int i = 0; i < 1024; ++i) {
    const Vector3d o = c + R * Vector3d(u(rng), u(rng), u(rng)).normalized();
    rays.emplace_back(o, (c + 0.2 * R * Vector3d(u(rng), u(rng), u(rng)) - o).normalized());
  }
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto& [o, d] = rays[i++ & 1023];
    const auto hit = geometry.CastRay(o, d);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RayCast);

struct GlueStickScene {
  vsg::model::Hand hand = vsg::datasets::LoadHand("dlr-hit-ii").hand;
  vsg::planner::ObjectGeometry object{vsg::datasets::LoadObject("glue-stick").object.mesh};
  vsg::model::HandVector q;
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};
  GlueStickScene() {
    q = 0.5 * (hand.lower_limits() + hand.upper_limits());
    vsg::model::HandKinematics k(hand);
    k.Update(q);
    double reach = 0.0;  // farthest fingertip sphere point along the palm normal H z
    for (int f = 0; f < hand.num_fingers(); ++f) {
      reach = std::max(reach,
                       k.p_HS(f).z() + hand.fingers()[static_cast<std::size_t>(f)].sphere_radius_m);
    }
    X_WO.translation() = Vector3d(0, 0, 0.05);  // 100 mm stick standing on the table
    X_WH.linear() = Eigen::AngleAxisd(std::numbers::pi, Vector3d::UnitX()).toRotationMatrix();
    X_WH.translation() = Vector3d(0, 0, 0.1 + 0.01 + reach);
  }
};

void BM_CollisionCheck(benchmark::State& state) {
  GlueStickScene scene;
  vsg::planner::HandCollisionChecker checker(scene.hand, scene.object);
  for (auto _ : state) {
    const auto report = checker.CheckCollision(scene.q, scene.X_WH, scene.X_WO);
    benchmark::DoNotOptimize(report.pairs.data());
  }
  state.counters["shapes"] = checker.num_shapes();
  state.counters["colliding"] =
      static_cast<double>(checker.CheckCollision(scene.q, scene.X_WH, scene.X_WO).pairs.size());
}
BENCHMARK(BM_CollisionCheck)->Unit(benchmark::kMicrosecond);

void BM_MinimumDistance(benchmark::State& state) {
  GlueStickScene scene;
  vsg::planner::HandCollisionChecker checker(scene.hand, scene.object);
  for (auto _ : state) {
    const auto d = checker.CalcMinimumDistance(scene.q, scene.X_WH, scene.X_WO);
    benchmark::DoNotOptimize(d.distance_m);
  }
  state.counters["distance_mm"] =
      1e3 * checker.CalcMinimumDistance(scene.q, scene.X_WH, scene.X_WO).distance_m;
}
BENCHMARK(BM_MinimumDistance)->Unit(benchmark::kMicrosecond);

// The YCB meshes in file-name order (empty without VSG_YCB_DIR).
const std::vector<std::filesystem::path>& YcbFiles() {
  static const std::vector<std::filesystem::path> files = [] {
    std::vector<std::filesystem::path> f;
    const char* dir = std::getenv("VSG_YCB_DIR");
    if (dir == nullptr || !std::filesystem::is_directory(dir)) return f;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".ply") f.push_back(entry.path());
    }
    std::sort(f.begin(), f.end());
    return f;
  }();
  return files;
}

void RunPlan(benchmark::State& state, const vsg::model::Hand& hand,
             const vsg::model::Object& object, const vsg::planner::PlanRequest& request) {
  vsg::planner::PlanResult result;
  for (auto _ : state) {
    result = vsg::planner::PlanGrasp(hand, object, request);
    benchmark::DoNotOptimize(result.epsilon);
  }
  state.counters["solved"] = result.status == vsg::planner::PlanStatus::kSolved ? 1.0 : 0.0;
  state.counters["fingers"] = result.plan ? static_cast<double>(result.plan->fingers.size()) : 0.0;
  state.counters["checked"] = result.candidates_checked;
  state.SetLabel(std::string(vsg::planner::ToString(result.status)));
}

void BM_PlanYcb(benchmark::State& state) {
  const auto& files = YcbFiles();
  const auto i = static_cast<std::size_t>(state.range(0));
  if (i >= files.size()) {
    state.SkipWithError("VSG_YCB_DIR is unset or missing, or has fewer YCB meshes");
    return;
  }
  static const vsg::model::Hand hand = vsg::datasets::LoadHand("dlr-hit-ii").hand;
  const vsg::model::Object object = vsg::datasets::LoadObject(files[i].string()).object;
  state.counters["triangles"] = static_cast<double>(object.mesh.triangles.size());
  RunPlan(state, hand, object, vsg::planner::PlanRequest{});
}
BENCHMARK(BM_PlanYcb)->DenseRange(0, 11)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_PlanYcbMedian(benchmark::State& state) {
  const auto& files = YcbFiles();
  if (files.empty()) {
    state.SkipWithError("VSG_YCB_DIR is unset or missing: no YCB meshes");
    return;
  }
  const char* name = state.range(0) == 0 ? "dlr-hit-ii" : "allegro-v4";
  const vsg::model::Hand hand = vsg::datasets::LoadHand(name).hand;
  std::vector<vsg::model::Object> objects;
  for (const auto& f : files) objects.push_back(vsg::datasets::LoadObject(f.string()).object);
  std::vector<double> cpu;
  int solved = 0;
  for (auto _ : state) {
    cpu.clear();
    solved = 0;
    for (const vsg::model::Object& object : objects) {
      const vsg::planner::PlanResult r = vsg::planner::PlanGrasp(hand, object, {});
      cpu.push_back(r.cpu_s);
      solved += r.status == vsg::planner::PlanStatus::kSolved;
    }
  }
  std::sort(cpu.begin(), cpu.end());
  const std::size_t n = cpu.size();
  state.counters["median_cpu_s"] = n % 2 == 1 ? cpu[n / 2] : 0.5 * (cpu[n / 2 - 1] + cpu[n / 2]);
  state.counters["max_cpu_s"] = cpu.back();
  state.counters["solved"] = solved;
  state.counters["meshes"] = static_cast<double>(n);
  state.SetLabel(name);
}
BENCHMARK(BM_PlanYcbMedian)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_PlanGlueStick(benchmark::State& state) {
  static const vsg::model::Hand hand = vsg::datasets::LoadHand("dlr-hit-ii").hand;
  const vsg::model::Object object = vsg::datasets::LoadObject("glue-stick").object;
  vsg::planner::PlanRequest request;
  request.fingers = vsg::planner::FingerForm::kThree;
  request.approach = vsg::model::Approach::kTop;
  RunPlan(state, hand, object, request);
}
BENCHMARK(BM_PlanGlueStick)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
