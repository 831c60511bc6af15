// The friction coefficient of each pair of materials, measured from motion (not read back from
// the configuration): a block pushed along the table or along the palm by a constant
// horizontal force F at its mass centre sticks below F = μ m g and slides above it with
// a = F/m − μ g, so μ = (F/m − a)/g from the measured acceleration; a fingertip resting on the
// table under its joint axis holds a joint torque below μ N L (N the measured table normal
// force, L the lever from the axis to the table) and slips above it. Each pair is given a
// different coefficient in the same configuration, so a pair that took another pair's value
// (or the object's) fails. Both contact engines (the plant's bristle friction and Simbody's
// CompliantContactSubsystem with per-surface materials, sim::SimbodySurfaceFrictions); and the
// inputs from before the split: contact.friction alone, and the object's own friction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/plant.h"
#include "sim/plant_reference.h"
#include "tests/expect_throws.h"
#include "tests/sim/sim_test_util.h"

namespace vsg::sim {
namespace {

using internal::ContactEngine;
using testing::LoadHandFile;
using testing::MakeTestBox;

const std::string kData = VSG_TEST_DATA_DIR;
constexpr double kG = model::kStandardGravity_m_per_s2;

model::Hand Rig() { return LoadHandFile(kData + "/friction_rig_hand.urdf"); }

// Three different coefficients, none equal to the object's own (0.45 in the tests below).
PlantConfig ThreePairs(ContactEngine engine) {
  PlantConfig cfg =
      internal::WithReference(PlantConfig{}, internal::ReferenceOptions{.engine = engine});
  cfg.contact.finger_object_friction = 0.9;
  cfg.contact.object_table_friction = 0.3;
  cfg.contact.hand_table_friction = 0.6;
  cfg.actuator.torque_noise_N_m = 0.0;
  return cfg;
}

const Eigen::Vector3d kBlock(0.06, 0.06, 0.02);  // flat: a push at the mass centre cannot tip it
constexpr double kBlockMass = 0.1;

// Pushes the block resting in `init` with F = factor·μ_expected·m·g along +x after a 0.2 s
// settle. Returns the measured μ = (F/m − a)/g, a from the velocity change over
// [0.07, 0.17] s after the push started (the force is constant from 0.05 s on; on the palm's
// bed of spheres the block's edges must not reach the next sphere top, 10 mm on, within it,
// where the rounded edge meets the sphere with a tilted normal); *moved: the displacement over
// the push [m].
double MeasureSlidingFriction(const model::Hand& hand, const model::Object& block,
                              const PlantConfig& cfg, const PlantInitialState& init,
                              double mu_expected, double factor, double* moved) {
  Plant plant(hand, block, cfg, init);
  EXPECT_EQ(plant.AdvanceBy(0.2), StepStatus::kOk) << plant.last_error();
  const double m = block.mass.mass_kg;
  const double F = factor * mu_expected * m * kG;
  const Eigen::Vector3d p0 = plant.X_WO().translation();
  // The force ramps up over 50 ms: a step would excite the lightly damped bristle spring and
  // overshoot the cone for a moment (a slip that is no part of the static threshold).
  for (int k = 1; k <= 50; ++k) {
    plant.SetObjectForce(Eigen::Vector3d(F * k / 50.0, 0.0, 0.0));
    EXPECT_EQ(plant.Step(), StepStatus::kOk) << plant.last_error();
  }
  EXPECT_EQ(plant.AdvanceBy(0.02), StepStatus::kOk) << plant.last_error();
  const double v1 = plant.v_WO().x(), t1 = plant.time_s();
  EXPECT_EQ(plant.AdvanceBy(0.1), StepStatus::kOk) << plant.last_error();
  const double v2 = plant.v_WO().x(), t2 = plant.time_s();
  if (std::getenv("VSG_FRICTION_VERBOSE")) {
    std::printf("factor %.3g: v %.6g -> %.6g m/s, moved %.3g m\n", factor, v1, v2,
                (plant.X_WO().translation() - p0).norm());
  }
  *moved = (plant.X_WO().translation() - p0).norm();
  const double a = (v2 - v1) / (t2 - t1);
  return (F / m - a) / kG;
}

// The block on the table, the hand far above it.
PlantInitialState OnTable() {
  PlantInitialState init;
  init.X_WH.translation() = Eigen::Vector3d(0.0, 0.0, 2.0);
  init.X_WO.translation() = Eigen::Vector3d(0.0, 0.0, 0.5 * kBlock.z());
  return init;
}

// The block on the palm's bed of spheres (tops 10 mm above the palm origin), 0.3 m over the
// table; the fingers hang below the palm, clear of it.
PlantInitialState OnPalm() {
  PlantInitialState init;
  init.X_WH.translation() = Eigen::Vector3d(0.0, 0.0, 0.3);
  // Bed spheres at odd multiples of 10 mm: the block's edges (x −60 and 0 mm, y −20 and
  // 40 mm) fall between them, not on their tops.
  init.X_WO.translation() = Eigen::Vector3d(-0.03, 0.01, 0.3 + 0.01 + 0.5 * kBlock.z());
  return init;
}

struct Case {
  const char* name;
  ContactEngine engine;
};
const Case kEngines[] = {{"plant contact", ContactEngine::kPlant},
                         {"Simbody contact", ContactEngine::kSimbody}};

TEST(PlantFrictionPairTest, ObjectTableFrictionIsTheObjectTableCoefficient) {
  const model::Hand hand = Rig();
  const model::Object block = MakeTestBox(kBlock, kBlockMass, 0.45);
  for (const Case& c : kEngines) {
    SCOPED_TRACE(c.name);
    const PlantConfig cfg = ThreePairs(c.engine);
    double moved = 0.0;
    // Below the cone it sticks: the plant's bristle gives only its elastic displacement
    // (tens of µm). Simbody's regularised friction has no stiction (it creeps at about the
    // transition velocity, measured 1-5 mm/s here), so only its sliding force is checked.
    (void)MeasureSlidingFriction(hand, block, cfg, OnTable(), 0.3, 0.9, &moved);
    if (c.engine == ContactEngine::kPlant) {
      EXPECT_LT(moved, 1e-4);
    }
    // Above it, it slides with the Coulomb force of this pair.
    const double mu = MeasureSlidingFriction(hand, block, cfg, OnTable(), 0.3, 1.25, &moved);
    EXPECT_GT(moved, 5e-3);
    EXPECT_NEAR(mu, 0.3, 0.003);
  }
}

TEST(PlantFrictionPairTest, FingerObjectFrictionIsTheFingerObjectCoefficient) {
  // The block lies on the palm, a hand part: the finger–object pair (fingertips, links and palm
  // against the object).
  const model::Hand hand = Rig();
  const model::Object block = MakeTestBox(kBlock, kBlockMass, 0.45);
  for (const Case& c : kEngines) {
    SCOPED_TRACE(c.name);
    const PlantConfig cfg = ThreePairs(c.engine);
    double moved = 0.0;
    (void)MeasureSlidingFriction(hand, block, cfg, OnPalm(), 0.9, 0.9, &moved);
    if (c.engine == ContactEngine::kPlant) {
      EXPECT_LT(moved, 1e-4);
    }
    const double mu = MeasureSlidingFriction(hand, block, cfg, OnPalm(), 0.9, 1.1, &moved);
    EXPECT_GT(moved, 5e-3);
    EXPECT_NEAR(mu, 0.9, 0.009);
  }
}

// The fingertips rest on the table straight under their joint axes, pressed 0.1 mm in by the
// palm's height; the thumb's joint is driven by a torque τ (drive friction off). The table's
// friction on the tip holds it while τ < μ N L and lets it slip (the finger swings up to its
// limit) above.
double ThumbAngleUnderTorque(const PlantConfig& base, double torque_fraction, double mu_expected) {
  const model::Hand hand = Rig();
  PlantConfig cfg = base;
  cfg.actuator.coulomb_friction_N_m = 0.0;
  cfg.actuator.viscous_friction_N_m_s_per_rad = 0.0;
  const double r = 0.008, d = 1e-4;
  PlantInitialState init;
  // Axis 30 mm under the palm, tip centre 60 mm under the axis, table at z = 0.
  const double z_palm = 0.03 + 0.06 + r - d;
  init.X_WH.translation() = Eigen::Vector3d(0.0, 0.0, z_palm);
  init.X_WO.translation() = Eigen::Vector3d(0.5, 0.0, 0.5 * kBlock.z());  // far away
  init.q = model::HandVector::Zero(hand.num_coordinates());
  Plant plant(hand, MakeTestBox(kBlock, kBlockMass, 0.45), cfg, init);
  EXPECT_EQ(plant.AdvanceBy(0.1), StepStatus::kOk) << plant.last_error();
  const double N_thumb = 0.5 * plant.contacts().hand_table_force_N;  // two equal tips
  EXPECT_GT(N_thumb, 0.5);
  // The friction acts at the contact, d/2 inside the table: the lever from the axis.
  const double lever = z_palm - 0.03 - 0.5 * d;
  model::HandVector tau = model::HandVector::Zero(hand.num_coordinates());
  const double target = torque_fraction * mu_expected * N_thumb * lever;
  for (int k = 1; k <= 100; ++k) {  // ramped over 0.1 s, as the push above
    tau[0] = target * k / 100.0;
    EXPECT_TRUE(plant.SetTorqueCommand(tau));
    EXPECT_EQ(plant.Step(), StepStatus::kOk) << plant.last_error();
  }
  EXPECT_EQ(plant.AdvanceBy(0.2), StepStatus::kOk) << plant.last_error();
  return plant.sample().q[0];
}

TEST(PlantFrictionPairTest, HandTableFrictionIsTheHandTableCoefficient) {
  const PlantConfig cfg = ThreePairs(ContactEngine::kPlant);
  // Held: only the bristle's elastic give (μ N / k_t ≈ 50 µm at the tip, < 1 mrad).
  EXPECT_LT(std::abs(ThumbAngleUnderTorque(cfg, 0.9, 0.6)), 2e-3);
  // Slipped: the tip leaves the table and the finger swings towards its 0.5 rad limit.
  EXPECT_GT(std::abs(ThumbAngleUnderTorque(cfg, 1.1, 0.6)), 0.2);
}

TEST(PlantFrictionPairTest, SingleContactFrictionAloneSetsEveryPairAsBefore) {
  // contact.friction alone (a physics file of sessions 1-8): every pair takes it.
  const model::Hand hand = Rig();
  const model::Object block = MakeTestBox(kBlock, kBlockMass, 0.45);
  PlantConfig cfg;
  cfg.contact.friction = 0.4;
  cfg.actuator.torque_noise_N_m = 0.0;
  double moved = 0.0;
  EXPECT_NEAR(MeasureSlidingFriction(hand, block, cfg, OnTable(), 0.4, 1.25, &moved), 0.4, 0.004);
  EXPECT_NEAR(MeasureSlidingFriction(hand, block, cfg, OnPalm(), 0.4, 1.25, &moved), 0.4, 0.004);
  EXPECT_LT(std::abs(ThumbAngleUnderTorque(cfg, 0.9, 0.4)), 2e-3);
  EXPECT_GT(std::abs(ThumbAngleUnderTorque(cfg, 1.1, 0.4)), 0.2);
  // A pair's own value wins over it.
  cfg.contact.object_table_friction = 0.2;
  EXPECT_NEAR(MeasureSlidingFriction(hand, block, cfg, OnTable(), 0.2, 1.25, &moved), 0.2, 0.002);
  EXPECT_NEAR(MeasureSlidingFriction(hand, block, cfg, OnPalm(), 0.4, 1.25, &moved), 0.4, 0.004);
}

TEST(PlantFrictionPairTest, NothingSetTakesTheObjectsOwnFrictionForEveryPair) {
  // The defaults: the object's friction (a plan's object.friction) on every pair, as before.
  const model::Hand hand = Rig();
  const model::Object block = MakeTestBox(kBlock, kBlockMass, 0.45);
  PlantConfig cfg;
  cfg.actuator.torque_noise_N_m = 0.0;
  double moved = 0.0;
  EXPECT_NEAR(MeasureSlidingFriction(hand, block, cfg, OnTable(), 0.45, 1.25, &moved), 0.45,
              0.0045);
  EXPECT_NEAR(MeasureSlidingFriction(hand, block, cfg, OnPalm(), 0.45, 1.25, &moved), 0.45, 0.0045);
  EXPECT_LT(std::abs(ThumbAngleUnderTorque(cfg, 0.9, 0.45)), 2e-3);
  EXPECT_GT(std::abs(ThumbAngleUnderTorque(cfg, 1.1, 0.45)), 0.2);
}

TEST(PlantFrictionPairTest, PairResolutionAndSimbodySurfaceCoefficients) {
  ContactConfig c;
  // Nothing set: the object's own; contact.friction next; a pair's own first.
  PairFrictions p = PairFriction(c, 0.45);
  EXPECT_EQ(p.finger_object, 0.45);
  EXPECT_EQ(p.object_table, 0.45);
  EXPECT_EQ(p.hand_table, 0.45);
  c.friction = 0.7;
  c.object_table_friction = 0.2;
  p = PairFriction(c, 0.45);
  EXPECT_EQ(p.finger_object, 0.7);
  EXPECT_EQ(p.object_table, 0.2);
  EXPECT_EQ(p.hand_table, 0.7);
  // Simbody combines 2 μ1 μ2 / (μ1 + μ2): the per-surface values reproduce each pair.
  auto combine = [](double a, double b) { return 2.0 * a * b / (a + b); };
  // (A sphere or mesh object touches the hand and the table with one surface: 0.3 on the
  // table would need a negative hand coefficient with 0.9 and 0.6, so it gets 0.5.)
  for (bool supports : {true, false}) {
    SCOPED_TRACE(supports ? "cylinder or box (support spheres)" : "sphere or mesh");
    const PairFrictions want{0.9, supports ? 0.3 : 0.5, 0.6};
    const SurfaceFrictions s = SimbodySurfaceFrictions(want, supports);
    EXPECT_NEAR(combine(s.hand, s.object), want.finger_object, 1e-12);
    EXPECT_NEAR(combine(s.support, s.table), want.object_table, 1e-12);
    EXPECT_NEAR(combine(s.hand, s.table), want.hand_table, 1e-12);
    if (!supports) {
      EXPECT_EQ(s.support, s.object);
    }
  }
  // Equal pairs give equal surfaces (the coefficient of sessions 1-8, unchanged).
  const SurfaceFrictions same = SimbodySurfaceFrictions({0.5, 0.5, 0.5}, true);
  EXPECT_EQ(same.hand, 0.5);
  EXPECT_EQ(same.object, 0.5);
  EXPECT_EQ(same.support, 0.5);
  EXPECT_EQ(same.table, 0.5);
  // No positive solution: refused with the three values named.
  const std::string m = vsg::testing::ThrownMessage([] {
    (void)SimbodySurfaceFrictions({1.0, 0.2, 1.0}, false);
  });
  EXPECT_NE(m.find("no positive per-surface coefficients give finger-object 1, object-table 0.2, "
                   "hand-table 1"),
            std::string::npos)
      << m;
}

}  // namespace
}  // namespace vsg::sim
