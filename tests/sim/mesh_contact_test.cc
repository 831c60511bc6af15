// Mesh objects in the plant's own contact element (PairShape::kMesh, sim/contact_model.h): a
// box and a cylinder given as meshes behave as their analytic primitives, a scanned YCB object
// stands on the table, and a dropped mesh loses energy at each bounce.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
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
