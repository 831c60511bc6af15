// The physical parameters a study may set by name (analysis/physics_params.h): each name reaches
// exactly its own field of sim::TrialConfig, bounds and bad text are refused naming the flag or
// file, the JSON of a configuration lists every parameter and reads back to it, and the results
// store keeps it with the sweep (schema version 5; a version-4 store is migrated, its sweeps
// read as "not recorded").
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <nlohmann/json.hpp>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "analysis/physics_params.h"
#include "analysis/results_store.h"
#include "analysis_test_util.h"
#include "tests/analysis/version1_store.h"
#include "tests/expect_throws.h"

namespace vsg::analysis {
namespace {

using vsg::testing::ThrownMessage;

// Every field the table reaches, read directly (the second, independent path to the fields).
std::vector<double> Fields(const sim::TrialConfig& c) {
  return {c.plant.contact.friction,
          c.plant.contact.finger_object_friction,
          c.plant.contact.object_table_friction,
          c.plant.contact.hand_table_friction,
          c.plant.contact.patch_torsion_scale,
          c.plant.contact.hand_modulus_Pa,
          c.plant.contact.object_modulus_Pa,
          c.plant.contact.dissipation_s_per_m,
          c.plant.actuator.rotor_inertia_kg_m2,
          c.plant.actuator.viscous_friction_N_m_s_per_rad,
          c.plant.actuator.coulomb_friction_N_m,
          c.plant.actuator.torque_noise_N_m,
          c.plant.actuator.observer_bandwidth_rad_per_s,
          c.friction_spread,
          c.mass_spread,
          c.sensor_noise_spread,
          c.pose_noise_m,
          c.yaw_noise_rad,
          c.grasp_timeout_s,
          c.slip_tolerance_m,
          c.drop_lag_m};
}

TEST(PhysicsParamsTest, EachNameSetsExactlyItsOwnField) {
  const auto params = PhysicsParameters();
  ASSERT_EQ(params.size(), Fields(sim::TrialConfig{}).size());
  std::set<std::string> names;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const PhysicsParameter& p = params[i];
    SCOPED_TRACE(std::string(p.name));
    EXPECT_TRUE(names.insert(std::string(p.name)).second) << "duplicate name";
    EXPECT_FALSE(p.reason.empty());
    EXPECT_FALSE(p.unit.empty());
    const sim::TrialConfig defaults;
    // The defaults lie within the bounds.
    EXPECT_GE(p.get(defaults), p.min);
    EXPECT_LE(p.get(defaults), p.max);
    // A value inside the bounds, different from the default, lands in field i and nowhere else.
    const double value = p.min + 0.37 * (p.max - p.min);
    ASSERT_NE(value, p.get(defaults));
    sim::TrialConfig c;
    SetPhysicsParameter(c, p.name, value, "test");
    const std::vector<double> before = Fields(defaults), after = Fields(c);
    for (std::size_t k = 0; k < after.size(); ++k) {
      if (k == i) {
        EXPECT_EQ(after[k], value);
      } else {
        EXPECT_EQ(after[k], before[k]) << "field " << k << " changed too";
      }
    }
    EXPECT_EQ(p.get(c), value);
    EXPECT_EQ(&FindPhysicsParameter(p.name, "test"), &p);
  }
}

TEST(PhysicsParamsTest, BadNamesValuesAndAssignmentsAreRefusedNamingTheSource) {
  sim::TrialConfig c;
  const sim::TrialConfig untouched = c;
  EXPECT_NE(ThrownMessage([&] { SetPhysicsParameter(c, "actuator.rotor_inertia", 1e-4, "f.json"); })
                .find("f.json: unknown physics parameter 'actuator.rotor_inertia' (known: "
                      "contact.friction, "),
            std::string::npos);
  EXPECT_EQ(ThrownMessage([&] {
              SetPhysicsParameter(c, "actuator.coulomb_friction_N_m", -0.01, "--set");
            }),
            "--set: actuator.coulomb_friction_N_m = -0.01 N m is outside [0, 10]");
  EXPECT_NE(ThrownMessage([&] {
              SetPhysicsParameter(c, "actuator.torque_noise_N_m",
                                  std::numeric_limits<double>::quiet_NaN(), "--set");
            }).find("a non-finite number"),
            std::string::npos);
  EXPECT_EQ(ThrownMessage([&] { ApplyPhysicsAssignment(c, "trial.mass_spread"); }),
            "--set trial.mass_spread: expected NAME=VALUE (e.g. "
            "actuator.coulomb_friction_N_m=0.02)");
  EXPECT_EQ(ThrownMessage([&] { ApplyPhysicsAssignment(c, "trial.mass_spread=0.1x"); }),
            "--set trial.mass_spread=0.1x: '0.1x' is not a number");
  EXPECT_EQ(ThrownMessage([&] { ApplyPhysicsAssignment(c, "=0.1"); }),
            "--set =0.1: expected NAME=VALUE (e.g. actuator.coulomb_friction_N_m=0.02)");
  // Nothing was changed by the refused calls.
  EXPECT_EQ(Fields(c), Fields(untouched));
  ApplyPhysicsAssignment(c, "actuator.coulomb_friction_N_m=0.02");
  EXPECT_EQ(c.plant.actuator.coulomb_friction_N_m, 0.02);
}

TEST(PhysicsParamsTest, JsonListsEveryParameterAndChangesOnlyTheChangedOnes) {
  sim::TrialConfig c;
  EXPECT_EQ(PhysicsChanges(c), "");
  SetPhysicsParameter(c, "actuator.rotor_inertia_kg_m2", 2e-4, "test");
  SetPhysicsParameter(c, "contact.friction", 0.8, "test");
  EXPECT_EQ(PhysicsChanges(c), "contact.friction=0.8, actuator.rotor_inertia_kg_m2=2e-04");
  const nlohmann::json j = nlohmann::json::parse(PhysicsJson(c));
  ASSERT_EQ(j.size(), PhysicsParameters().size());
  sim::TrialConfig back;
  for (const auto& [name, value] : j.items()) SetPhysicsParameter(back, name, value, "json");
  EXPECT_EQ(Fields(back), Fields(c));
  EXPECT_EQ(PhysicsJson(back), PhysicsJson(c));
}

TEST(PhysicsParamsTest, TheStoreKeepsTheSweepsPhysicsAndMigratesAVersion4File) {
  test::TempDir dir("physics_store");
  const auto file = dir.path() / "s.sqlite";
  sim::TrialConfig c;
  SetPhysicsParameter(c, "actuator.coulomb_friction_N_m", 0.015, "test");
  SweepInfo info;
  info.plan_sha256 = test::kPlanHash;
  info.grid.range_x_m = info.grid.range_y_m = 0.0;
  info.grid.step_m = 0.005;
  info.grid.yaw_rad = {0.0};
  info.grid.trials_per_cell = 1;
  info.software_version = "0.1.0-test";
  info.physics_json = PhysicsJson(c);
  std::int64_t id = 0;
  {
    ResultsStore store(file);
    id = store.CreateSweep(info);
    EXPECT_EQ(store.LoadSweep(id).physics_json, info.physics_json);
  }
  // The same file as version 4 wrote it: no physics column.
  ASSERT_NO_FATAL_FAILURE(vsg::testing::RawExec(
      file, "ALTER TABLE sweeps DROP COLUMN physics_json; ALTER TABLE trials DROP COLUMN "
      "first_touch_finger; ALTER TABLE trials DROP COLUMN first_touch_time_s; ALTER TABLE "
      "trials DROP COLUMN displacement_at_detection_m; UPDATE vsgrasp_schema SET version = 4"));
  {
    const ResultsStore reader(file, StoreAccess::kReadOnly);
    EXPECT_EQ(reader.schema_version(), 4);
    EXPECT_EQ(reader.LoadSweep(id).physics_json, "");
  }
  ResultsStore store(file);  // migrated
  EXPECT_EQ(store.schema_version(), ResultsStore::kSchemaVersion);
  EXPECT_EQ(store.LoadSweep(id).physics_json, "");
  const std::int64_t id2 = store.CreateSweep(info);
  EXPECT_EQ(store.LoadSweep(id2).physics_json, info.physics_json);
}

// FILE.json → configuration → the JSON stored with the sweep → the same configuration, with the
// per-pair friction coefficients among the values.
TEST(PhysicsParamsTest, AFileRoundTripsThroughTheStoreWithThePairFrictions) {
  test::TempDir dir("physics_roundtrip");
  const std::string file_text =
      R"({"contact.finger_object_friction": 0.8, "contact.object_table_friction": 0.3,
          "contact.hand_table_friction": 0.6, "actuator.rotor_inertia_kg_m2": 1.6e-3})";
  const sim::TrialConfig c = PhysicsFromJson(file_text, "physics 'f.json'");
  EXPECT_EQ(c.plant.contact.finger_object_friction, 0.8);
  EXPECT_EQ(c.plant.contact.object_table_friction, 0.3);
  EXPECT_EQ(c.plant.contact.hand_table_friction, 0.6);
  EXPECT_EQ(c.plant.contact.friction, 0.0);
  SweepInfo info;
  info.plan_sha256 = test::kPlanHash;
  info.grid.range_x_m = info.grid.range_y_m = 0.0;
  info.grid.step_m = 0.005;
  info.grid.yaw_rad = {0.0};
  info.grid.trials_per_cell = 1;
  info.software_version = "0.1.0-test";
  info.physics_json = PhysicsJson(c);
  ResultsStore store(dir.path() / "s.sqlite");
  const std::string stored = store.LoadSweep(store.CreateSweep(info)).physics_json;
  const sim::TrialConfig back = PhysicsFromJson(stored, "stored");
  EXPECT_EQ(Fields(back), Fields(c));
  EXPECT_EQ(PhysicsJson(back), PhysicsJson(c));
  EXPECT_TRUE(SameStoredPhysics(stored, c));
  sim::TrialConfig other = c;
  other.plant.contact.object_table_friction = 0.31;
  EXPECT_FALSE(SameStoredPhysics(stored, other));
  // Refused input names the source.
  EXPECT_EQ(ThrownMessage([] { (void)PhysicsFromJson("[1]", "physics 'f.json'"); }),
            "physics 'f.json': expected a JSON object {\"NAME\": number, ...}");
  EXPECT_EQ(ThrownMessage([] {
              (void)PhysicsFromJson(R"({"contact.object_table_friction": "high"})",
                                    "physics 'f.json'");
            }),
            "physics 'f.json': contact.object_table_friction: expected a number, got \"high\"");
  EXPECT_EQ(ThrownMessage([] {
              (void)PhysicsFromJson(R"({"contact.finger_object_friction": 2.5})",
                                    "physics 'f.json'");
            }),
            "physics 'f.json': contact.finger_object_friction = 2.5 1 is outside [0, 2]");
}

// Inputs from before the split: a physics file or a stored sweep with the single
// contact.friction (and none of the per-pair names) still loads, means the same trials (every
// pair takes it: sim::PairFriction), and a stored sweep of that version is resumable with it.
TEST(PhysicsParamsTest, TheSingleFrictionOfOlderFilesAndStoresStillSetsEveryPair) {
  const sim::TrialConfig c = PhysicsFromJson(R"({"contact.friction": 0.7})", "old.json");
  const sim::PairFrictions p = sim::PairFriction(c.plant.contact, 0.5);
  EXPECT_EQ(p.finger_object, 0.7);
  EXPECT_EQ(p.object_table, 0.7);
  EXPECT_EQ(p.hand_table, 0.7);
  // The JSON a session-8 sweep stored: the fifteen parameters of then, no pair names.
  std::string old_json = PhysicsJson(c);
  for (const char* name : {"contact.finger_object_friction", "contact.object_table_friction",
                           "contact.hand_table_friction"}) {
    const std::string key = std::string(", \"") + name + "\": 0";
    const std::size_t at = old_json.find(key);
    ASSERT_NE(at, std::string::npos) << name;
    old_json.erase(at, key.size());
  }
  ASSERT_EQ(nlohmann::json::parse(old_json).size(), PhysicsParameters().size() - 3);
  EXPECT_NE(old_json, PhysicsJson(c));          // different text ...
  EXPECT_TRUE(SameStoredPhysics(old_json, c));  // ... the same physics: --resume finds it
  sim::TrialConfig split = c;
  split.plant.contact.finger_object_friction = 0.3;
  EXPECT_FALSE(SameStoredPhysics(old_json, split));
  // A store from before the physics were recorded: the defaults only.
  EXPECT_TRUE(SameStoredPhysics("", sim::TrialConfig{}));
  EXPECT_FALSE(SameStoredPhysics("", c));
}

}  // namespace
}  // namespace vsg::analysis
