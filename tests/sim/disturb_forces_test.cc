// The disturbance protocol's bookkeeping (TrialConfig::disturb, DisturbanceForces): DexGraspBench's
// six forces of 10 × the object's weight along ±x, ±y, ±z of W, and the config rules.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/trial.h"

namespace vsg::sim {
namespace {

TEST(DisturbForcesTest, TenWeightsAlongEachWorldAxisBothWays) {
  const double m_kg = 0.0437;
  const double g = 9.80665;
  const auto f = DisturbanceForces(m_kg, g, 10.0);
  const double weight_N = m_kg * g;
  // The expected directions, written out: +x, −x, +y, −y, +z, −z.
  const Eigen::Vector3d expected[kNumDisturbances] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                                      {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  const char* names[kNumDisturbances] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < kNumDisturbances; ++k) {
    SCOPED_TRACE(names[k]);
    EXPECT_EQ(kDisturbanceNames[static_cast<std::size_t>(k)], names[k]);
    const Eigen::Vector3d& fk = f[static_cast<std::size_t>(k)];
    EXPECT_NEAR(fk.norm(), 10.0 * weight_N, 1e-12);
    EXPECT_NEAR((fk - 10.0 * weight_N * expected[k]).norm(), 0.0, 1e-12);
    sum += fk;
  }
  EXPECT_NEAR(sum.norm(), 0.0, 1e-12);
  // The magnitude scales with the weight count and the gravity given (not a fixed g).
  EXPECT_NEAR(DisturbanceForces(m_kg, 1.62, 3.0)[4].z(), 3.0 * m_kg * 1.62, 1e-12);
}

TEST(DisturbForcesTest, DefaultsAreDexGraspBenchsAndOff) {
  const TrialConfig c;
  EXPECT_FALSE(c.disturb);
  EXPECT_EQ(c.disturb_weights, 10.0);
  EXPECT_EQ(c.disturb_hold_s, 2.0);
  EXPECT_EQ(c.disturb_max_displacement_m, 0.10);
  EXPECT_NO_THROW(c.Validate());
}

TEST(DisturbForcesTest, ConfigRulesNameTheField) {
  auto expect_bad = [](auto set, const std::string& field) {
    TrialConfig c;
    set(c);
    try {
      c.Validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_bad([](TrialConfig& c) { c.disturb_weights = 0.0; }, "disturb_weights");
  expect_bad([](TrialConfig& c) { c.disturb_hold_s = -1.0; }, "disturb_hold_s");
  expect_bad([](TrialConfig& c) { c.disturb_max_displacement_m = NAN; },
             "disturb_max_displacement_m");
}

}  // namespace
}  // namespace vsg::sim
