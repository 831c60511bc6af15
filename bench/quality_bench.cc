// Grasp quality benchmarks.
//
// BM_Epsilon: the Ferrari–Canny ε of one 5-contact grasp with 8-edge friction pyramids (40
// wrenches in 6-D) by the expanding polytope, volume off (the planner's hot loop). Budget
// (DESIGN.md): ≥ 20,000 evaluations/s. BM_EpsilonQhull: the same grasps by the full qhull hull
// (the GraspIt way, ~145/s on the reference machine). BM_EpsilonAndVolume: the expanding
// polytope with the volume, which needs the whole hull. BM_CalcEpsilon: the same ε by the
// allocation-free CalcEpsilon (no convention string). BM_EpsilonNotForceClosure: ε of grasps
// that are not force closure (the polytope stops once it proves that).
//
// The grasps are 64 force-closure grasps (or 64 that are not, for BM_EpsilonNotForceClosure) with
// contacts at random points of a 5 cm sphere, μ 0.5, ρ the radius; each iteration evaluates the
// next one. Items/s = evaluations/s.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "planner/quality.h"

namespace {

using vsg::planner::ContactPoint;
using vsg::planner::QualityConfig;

constexpr double kRadius_m = 0.05;

QualityConfig BenchConfig(bool volume) {
  QualityConfig config;
  config.friction = 0.5;
  config.cone_edges = 8;
  config.torque_scale_m = kRadius_m;
  config.compute_volume = volume;
  return config;
}

std::vector<std::vector<ContactPoint>> MakeGrasps(bool force_closure) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> gauss;
  std::vector<std::vector<ContactPoint>> out;
  while (out.size() < 64) {
    std::vector<ContactPoint> contacts;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3d u = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
      const Eigen::Vector3d t =
          Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).cross(u).normalized();
      contacts.push_back(ContactPoint{kRadius_m * u, -u, t});
    }
    if (vsg::planner::CalcGraspQualityQhull(contacts, BenchConfig(false)).force_closure ==
        force_closure) {
      out.push_back(contacts);
    }
  }
  return out;
}

const std::vector<std::vector<ContactPoint>>& Grasps(bool force_closure = true) {
  static const std::vector<std::vector<ContactPoint>> closure = MakeGrasps(true);
  static const std::vector<std::vector<ContactPoint>> not_closure = MakeGrasps(false);
  return force_closure ? closure : not_closure;
}

template <typename Evaluate>
void RunOverGrasps(benchmark::State& state, const QualityConfig& config, Evaluate evaluate,
                   bool force_closure = true) {
  const auto& grasps = Grasps(force_closure);
  size_t next = 0;
  for (auto _ : state) {
    const auto q = evaluate(grasps[next], config);
    benchmark::DoNotOptimize(q.epsilon);
    next = (next + 1) % grasps.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Epsilon(benchmark::State& state) {
  RunOverGrasps(state, BenchConfig(false), [](const auto& c, const QualityConfig& config) {
    return vsg::planner::CalcGraspQuality(c, config);
  });
}
BENCHMARK(BM_Epsilon);

void BM_CalcEpsilon(benchmark::State& state) {
  RunOverGrasps(state, BenchConfig(false), [](const auto& c, const QualityConfig& config) {
    return vsg::planner::CalcEpsilon(c, config);
  });
}
BENCHMARK(BM_CalcEpsilon);

void BM_EpsilonNotForceClosure(benchmark::State& state) {
  RunOverGrasps(
      state, BenchConfig(false),
      [](const auto& c, const QualityConfig& config) {
        return vsg::planner::CalcGraspQuality(c, config);
      },
      false);
}
BENCHMARK(BM_EpsilonNotForceClosure);

void BM_EpsilonAndVolume(benchmark::State& state) {
  RunOverGrasps(state, BenchConfig(true), [](const auto& c, const QualityConfig& config) {
    return vsg::planner::CalcGraspQuality(c, config);
  });
}
BENCHMARK(BM_EpsilonAndVolume);

void BM_EpsilonQhull(benchmark::State& state) {
  RunOverGrasps(state, BenchConfig(true), [](const auto& c, const QualityConfig& config) {
    return vsg::planner::CalcGraspQualityQhull(c, config);
  });
}
BENCHMARK(BM_EpsilonQhull);

}  // namespace
