#pragma once
// Version-1 results stores (the schema before plan/scene JSON and time series, schema text
// copied from the build that wrote them) for the migration and read-only tests of analysis,
// reports and the CLI, written with plain SQLite so no vsgrasp code touches them. Users link
// SQLite::SQLite3.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>

namespace vsg::testing {

/// Runs `sql` (one or more statements) on `file`, creating it if missing; a failure is a test
/// failure (call through ASSERT_NO_FATAL_FAILURE to stop the test on it).
inline void RawExec(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK) << file;
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err != nullptr ? err : "") << " in " << file;
  sqlite3_free(err);
  sqlite3_close(db);
}

/// The version-1 schema, with its version row.
inline constexpr const char* kVersion1Schema = R"sql(
CREATE TABLE vsgrasp_schema (version INTEGER NOT NULL);
INSERT INTO vsgrasp_schema VALUES (1);
CREATE TABLE sweeps (id INTEGER PRIMARY KEY, plan_sha256 TEXT NOT NULL, range_x_m REAL NOT NULL,
  range_y_m REAL NOT NULL, step_m REAL NOT NULL, yaw_rad TEXT NOT NULL,
  trials_per_cell INTEGER NOT NULL, base_seed INTEGER NOT NULL, created_utc TEXT NOT NULL,
  software_version TEXT NOT NULL);
CREATE TABLE trials (id INTEGER PRIMARY KEY, sweep_id INTEGER NOT NULL REFERENCES sweeps(id),
  plan_sha256 TEXT NOT NULL,
  controller TEXT NOT NULL CHECK (controller IN ('adaptive', 'non_adaptive')),
  error_x_m REAL NOT NULL, error_y_m REAL NOT NULL, yaw_rad REAL NOT NULL, seed INTEGER NOT NULL,
  cell_index INTEGER NOT NULL, trial_index INTEGER NOT NULL, outcome TEXT NOT NULL,
  success INTEGER NOT NULL, first_contact_finger INTEGER NOT NULL,
  first_contact_time_s REAL NOT NULL, displacement_before_lift_m REAL NOT NULL,
  peak_force_N TEXT NOT NULL, sim_time_s REAL NOT NULL, wall_time_s REAL NOT NULL,
  friction REAL NOT NULL, mass_kg REAL NOT NULL, sensor_noise_N_m REAL NOT NULL,
  pose_noise_m REAL NOT NULL, software_version TEXT NOT NULL,
  UNIQUE (sweep_id, controller, error_x_m, error_y_m, yaw_rad, seed));
)sql";

/// A small version-1 store at `file`: sweep 1 (3 × 3 cells, one yaw, seed 9, no refinement)
/// with two trials of cell 0, the non-adaptive one with the version-1 outcome "diverged".
inline void WriteVersion1Store(const std::filesystem::path& file) {
  RawExec(file, std::string(kVersion1Schema) + R"sql(
INSERT INTO sweeps VALUES (1, 'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa',
  0.005, 0.005, 0.005, '0', 1, 9, '2026-12-14T10:00:00Z', '0.1.0-old');
INSERT INTO trials VALUES (1, 1, 'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa',
  'adaptive', -0.005, -0.005, 0, 77, 0, 0, 'success', 1, 2, 0.5, 0.001, '1,2,3', 4, 0.2, 0.5,
  0.12, 0.005, 0.0004, '0.1.0-old');
INSERT INTO trials VALUES (2, 1, 'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa',
  'non_adaptive', -0.005, -0.005, 0, 77, 0, 0, 'diverged', 0, -1, 0, 0, '', 1, 0.2, 0.5,
  0.12, 0.005, 0.0004, '0.1.0-old');
)sql");
}

/// Writes at `v1_file` (which must not exist) a version-1 store holding every sweep and trial
/// row of the version-2 store `v2_file`, outcome "simulation_diverged" written back as
/// version 1's "diverged". What version 1 cannot hold (plan and scene JSON, refine_levels,
/// time series) is left out. `wal` puts the copy in WAL mode, as vsgrasp left its files.
inline void WriteVersion1Copy(const std::filesystem::path& v2_file,
                              const std::filesystem::path& v1_file, bool wal = true) {
  std::string sql = wal ? "PRAGMA journal_mode = WAL;" : "";
  sql += std::string(kVersion1Schema) + "ATTACH DATABASE '" + v2_file.string() + R"sql(' AS v2;
INSERT INTO sweeps SELECT id, plan_sha256, range_x_m, range_y_m, step_m, yaw_rad,
  trials_per_cell, base_seed, created_utc, software_version FROM v2.sweeps;
INSERT INTO trials SELECT id, sweep_id, plan_sha256, controller, error_x_m, error_y_m, yaw_rad,
  seed, cell_index, trial_index,
  CASE outcome WHEN 'simulation_diverged' THEN 'diverged' ELSE outcome END, success,
  first_contact_finger, first_contact_time_s, displacement_before_lift_m, peak_force_N,
  sim_time_s, wall_time_s, friction, mass_kg, sensor_noise_N_m, pose_noise_m, software_version
  FROM v2.trials;
DETACH DATABASE v2;
)sql";
  RawExec(v1_file, sql);
}

}  // namespace vsg::testing
