// Mesh objects in the plant's own contact element (PairShape::kMesh, sim/contact_model.h): a
// box and a cylinder given as meshes behave as their analytic primitives, a scanned YCB object
// stands on the table, and a dropped mesh loses energy at each bounce.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "datasets/catalogue.h"
#include "datasets/primitives.h"
#include "sim/plant.h"
#include "tests/sim/sim_test_util.h"

namespace vsg::sim {
namespace {

constexpr double kG = 9.80665;

model::Hand Mixed() {
  return testing::LoadHandFile(std::string(VSG_TEST_DATA_DIR) + "/mixed_joints_hand.urdf");
}

PlantInitialState FarAway(double object_z) {
  PlantInitialState init;
  init.X_WH.translation() = Eigen::Vector3d(0.0, 0.0, 2.0);
  init.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, object_z);
  return init;
}

double Tilt(const Eigen::Isometry3d& X) {
  return std::acos(std::clamp(X.linear()(2, 2), -1.0, 1.0));
}

// The same object without its primitive: the plant takes the mesh path.
model::Object AsMesh(model::Object o) {
  o.primitive.reset();
  o.name += "-as-mesh";
  return o;
}

struct Rest {
  Eigen::Vector3d p;
  double tilt, table_force_N;
  double drift_m;
};

Rest SettleOnTable(const model::Object& obj, double half_height_m) {
  Plant plant(Mixed(), obj, PlantConfig{}, FarAway(half_height_m));
  EXPECT_EQ(plant.AdvanceBy(0.2), StepStatus::kOk) << plant.last_error();
  const Eigen::Vector3d settled = plant.X_WO().translation();
  EXPECT_EQ(plant.AdvanceBy(1.0), StepStatus::kOk) << plant.last_error();
  return {plant.X_WO().translation(), Tilt(plant.X_WO()), plant.contacts().object_table_force_N,
          (plant.X_WO().translation() - settled).norm()};
}

TEST(MeshContactTest, AMeshBoxRestsWhereTheAnalyticBoxRests) {
  const Eigen::Vector3d size(0.05, 0.07, 0.12);
  model::Object box = datasets::MakeBoxObject("box", size, 0.3, 0.5);
  const Rest a = SettleOnTable(box, 0.5 * size.z());
  const Rest m = SettleOnTable(AsMesh(box), 0.5 * size.z());
  // Both stand on rounding spheres of the edge radius at the same eight corners.
  EXPECT_NEAR(m.p.z(), a.p.z(), 2e-6);
  EXPECT_LT((m.p - a.p).norm(), 5e-6);
  EXPECT_LT(m.drift_m, 1e-5);
  EXPECT_LT(m.tilt, 1e-4);
  EXPECT_NEAR(m.table_force_N, 0.3 * kG, 0.01 * 0.3 * kG);
}

TEST(MeshContactTest, AMeshCylinderStandsAndCarriesItsWeight) {
  const model::Object stick = datasets::LoadObject("glue-stick").object;
  const double half = 0.5 * stick.primitive->height_m;
  const Rest a = SettleOnTable(stick, half);
  const Rest m = SettleOnTable(AsMesh(stick), half);
  // The mesh stands on its hull vertices (rim points of the polygonal prism), the analytic
  // cylinder on 16 rim spheres per end: the same height within the sinking of the supports.
  EXPECT_NEAR(m.p.z(), a.p.z(), 2e-5);
  EXPECT_LT(m.drift_m, 1e-5);
  EXPECT_LT(m.tilt, 1e-3);
  EXPECT_NEAR(m.table_force_N, stick.mass.mass_kg * kG, 0.02 * stick.mass.mass_kg * kG);
}

TEST(MeshContactTest, AScannedObjectStandsOnTheTable) {
  const char* dir = std::getenv("VSG_YCB_DIR");
  const std::filesystem::path path =
      dir != nullptr ? std::filesystem::path(dir) / "010_potted_meat_can.ply" : "";
  if (dir == nullptr || !std::filesystem::exists(path)) {
    GTEST_SKIP() << "VSG_YCB_DIR not set or without 010_potted_meat_can.ply";
  }
  const model::Object can = datasets::LoadObject(path.string()).object;
  double z_min = 1e9;
  for (const Eigen::Vector3d& v : can.mesh.vertices) z_min = std::min(z_min, v.z());
  const Rest m = SettleOnTable(can, -z_min);
  EXPECT_LT(m.drift_m, 1e-4);
  EXPECT_LT(m.tilt, 0.05);  // the scan's base is not exactly flat
  EXPECT_NEAR(m.table_force_N, can.mass.mass_kg * kG, 0.02 * can.mass.mass_kg * kG);
}

TEST(MeshContactTest, AForceOnTheObjectSticksBelowFrictionAndSlidesAboveIt) {
  // A flat 0.3 kg box (μ 0.5, too wide to tip: half-width / half-height 2.5 > μ) on the table,
  // pushed at its mass centre (Plant::SetObjectForce): below μ m g it sticks, above it slides
  // with a = (F − μ m g) / m.
  const Eigen::Vector3d size(0.1, 0.1, 0.04);
  const double m = 0.3, mu = 0.5;
  const model::Object box = AsMesh(datasets::MakeBoxObject("box", size, m, mu));
  {
    Plant plant(Mixed(), box, PlantConfig{}, FarAway(0.5 * size.z()));
    ASSERT_EQ(plant.AdvanceBy(0.1), StepStatus::kOk) << plant.last_error();
    const Eigen::Vector3d p0 = plant.X_WO().translation();
    plant.SetObjectForce(Eigen::Vector3d(0.8 * mu * m * kG, 0, 0));
    ASSERT_EQ(plant.AdvanceBy(0.5), StepStatus::kOk) << plant.last_error();
    EXPECT_LT((plant.X_WO().translation() - p0).norm(), 1e-4);
  }
  {
    Plant plant(Mixed(), box, PlantConfig{}, FarAway(0.5 * size.z()));
    ASSERT_EQ(plant.AdvanceBy(0.1), StepStatus::kOk) << plant.last_error();
    const double F = 2.0 * mu * m * kG;
    plant.SetObjectForce(Eigen::Vector3d(F, 0, 0));
    ASSERT_EQ(plant.AdvanceBy(0.05), StepStatus::kOk);  // past the stick-to-slip transient
    const double x0 = plant.X_WO().translation().x(), v0 = plant.v_WO().x();
    const double T = 0.2;
    ASSERT_EQ(plant.AdvanceBy(T), StepStatus::kOk) << plant.last_error();
    const double a = (F - mu * m * kG) / m;
    EXPECT_NEAR(plant.X_WO().translation().x() - x0, v0 * T + 0.5 * a * T * T,
                0.03 * 0.5 * a * T * T);
    EXPECT_LT(Tilt(plant.X_WO()), 1e-2);
    plant.SetObjectForce(Eigen::Vector3d::Zero());  // removed: it decelerates at μ g
    const double v1 = plant.v_WO().x();
    ASSERT_EQ(plant.AdvanceBy(0.05), StepStatus::kOk);
    EXPECT_NEAR(plant.v_WO().x(), v1 - mu * kG * 0.05, 0.05 * mu * kG * 0.05);
  }
}

TEST(MeshContactTest, AFreshForkTakesAnObjectForceAndGrowsItsPoolUnderIt) {
  // Plant::Fork and the bristle pool's growth carry external forces over (AdoptRunState): a
  // fresh fork answers pose queries and takes an object force before its first step, and a
  // plant whose pool must grow while the force acts keeps running.
  const Eigen::Vector3d size(0.1, 0.1, 0.04);
  const model::Object box = AsMesh(datasets::MakeBoxObject("box", size, 0.3, 0.5));
  PlantConfig cfg;
  cfg.bristle_pool_pairs = 1;  // dropped from 30 mm onto four corners: the pool must grow
  Plant plant(Mixed(), box, cfg, FarAway(0.5 * size.z() + 0.03));
  plant.SetObjectForce(Eigen::Vector3d(0, 0, 0.1));
  ASSERT_EQ(plant.AdvanceBy(0.3), StepStatus::kOk) << plant.last_error();
  EXPECT_GE(plant.stats().bristle_pool_growths, 1);
  const std::unique_ptr<Plant> fork = plant.Fork();
  EXPECT_EQ(fork->X_WO().translation(), plant.X_WO().translation());
  fork->SetObjectForce(Eigen::Vector3d(0, 0, 2.0 * 0.3 * kG));  // lifts it off the table
  ASSERT_EQ(fork->AdvanceBy(0.1), StepStatus::kOk) << fork->last_error();
  EXPECT_GT(fork->X_WO().translation().z(), plant.X_WO().translation().z() + 0.01);
}

TEST(MeshContactTest, ADroppedMeshLosesEnergyAtEveryBounce) {
  // A mesh box dropped flat from 20 mm: the height of each apex in flight is below the previous
  // one (the contact is dissipative and the integrator must not add energy). Once it no longer
  // leaves the table (apex under 0.2 mm) only the settling is left.
  const Eigen::Vector3d size(0.05, 0.05, 0.05);
  const model::Object box = AsMesh(datasets::MakeBoxObject("box", size, 0.2, 0.5));
  Plant plant(Mixed(), box, PlantConfig{}, FarAway(0.5 * size.z() + 0.02));
  double apex = 0.02, z_prev = plant.X_WO().translation().z(), v_prev = 0.0;
  int apexes = 0;
  for (int i = 0; i < 800; ++i) {
    ASSERT_EQ(plant.Step(), StepStatus::kOk) << plant.last_error();
    const double z = plant.X_WO().translation().z();
    const double v = (z - z_prev) / plant.config().control_period_s;
    if (v_prev > 0.0 && v <= 0.0) {
      const double h = z_prev - 0.5 * size.z();
      if (h < 2e-4) break;
      EXPECT_LT(h, apex) << "apex " << apexes;
      apex = h;
      ++apexes;
    }
    z_prev = z;
    v_prev = v;
  }
  EXPECT_GE(apexes, 1);
  EXPECT_LT(Tilt(plant.X_WO()), 1e-3);  // it fell flat and stays flat
}

}  // namespace
}  // namespace vsg::sim
