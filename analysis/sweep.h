#pragma once
/// @file
/// A coverage sweep (DESIGN.md "Coverage", paper Fig. 5): one grasp plan × both controllers ×
/// a grid of object position errors × N seeded trials per cell, and the record of one trial.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "executor/config.h"
#include "sim/trial.h"

namespace vsg::analysis {

/// The controller a trial runs: the executor's strategy (one enumeration, one name table:
/// executor::kStrategyNames, "adaptive" / "non_adaptive"). Coverage always compares both on
/// identical seeded trials.
using Controller = executor::Strategy;

/// Both controllers in the fixed order in which trials are enumerated.
inline constexpr Controller kBothControllers[] = {Controller::kAdaptive, Controller::kNonAdaptive};

/// The controller named `text`. @throws std::invalid_argument naming the text and the accepted
/// values.
[[nodiscard]] Controller ControllerFromString(std::string_view text);

/// The error grid of a sweep. Cell centres run from −range to +range in steps of step_m along x
/// and y (range_x_m and range_y_m must be whole multiples of step_m, so the zero-error cell is a
/// cell centre), once per yaw value; every cell is a square of area step_m².
struct GridSpec {
  double range_x_m = 0.06;           ///< largest |error| along x of a cell centre [m], ≥ 0
  double range_y_m = 0.06;           ///< largest |error| along y of a cell centre [m], ≥ 0
  double step_m = 0.005;             ///< distance between cell centres [m], > 0
  std::vector<double> yaw_rad{0.0};  ///< yaw errors [rad], at least one, distinct, finite
  int trials_per_cell = 10;          ///< seeded trials per cell and controller, ≥ 1
  std::uint64_t base_seed = 1;       ///< root of every trial seed
  /// Adaptive refinement (analysis/refine.h): 0 runs every cell (dense grid); L > 0 runs a
  /// coarse pass on every 2^L-th cell, then L levels that run only cells whose neighbourhood
  /// is undecided and infer the others. range/step must then be a multiple of 2^L. In 0 … 8.
  int refine_levels = 0;

  /// Checks every field. @throws std::invalid_argument naming the field and the rule.
  void Validate() const;
  /// Cells along x (2·range_x/step + 1). Precondition: Validate() passes.
  [[nodiscard]] int cells_x() const;
  /// Cells along y (2·range_y/step + 1). Precondition: Validate() passes.
  [[nodiscard]] int cells_y() const;
  /// cells_x() · cells_y() · yaw_rad.size().
  [[nodiscard]] int cell_count() const;

  friend bool operator==(const GridSpec&, const GridSpec&) = default;
};

/// Largest number of cells a grid may have (all yaw layers together).
inline constexpr int kMaxGridCells = 1'000'000;

/// One cell of the error grid.
struct Cell {
  int index = 0;  ///< position in MakeCells(): (iyaw · cells_y + iy) · cells_x + ix
  int ix = 0;     ///< column, 0 … cells_x − 1 (error_x = (ix − (cells_x−1)/2)·step)
  int iy = 0;     ///< row, 0 … cells_y − 1
  int iyaw = 0;   ///< index into GridSpec::yaw_rad
  double error_x_m = 0.0;  ///< object position error of the cell centre along x [m]
  double error_y_m = 0.0;  ///< … along y [m]
  double yaw_rad = 0.0;    ///< object yaw error [rad]
  double area_m2 = 0.0;    ///< step_m² [m²]
};

/// The cells of a grid in index order (x fastest, then y, then yaw).
/// @throws std::invalid_argument if grid.Validate() does.
[[nodiscard]] std::vector<Cell> MakeCells(const GridSpec& grid);

/// The inputs of one trial: the sim trial it runs (pose error and seed) and where it belongs
/// in the sweep.
struct TrialSpec {
  std::string plan_sha256;  ///< SHA-256 (hex) of the grasp plan
  Controller controller = Controller::kAdaptive;
  /// What the simulator is asked to run, passed to sim::RunTrial as it is: the object position
  /// error along x and y [m] (trial.error_x_m, trial.error_y_m), its yaw error [rad]
  /// (trial.error_yaw_rad) and the seed of every perturbation of the trial (trial.seed). The
  /// seed defaults to 0 here (sim's own default is 1), as before the two types were one.
  sim::TrialSpec trial{.seed = 0};
  int cell_index = 0;   ///< Cell::index of the cell the trial belongs to
  int trial_index = 0;  ///< 0 … trials_per_cell − 1 within the cell

  friend bool operator==(const TrialSpec&, const TrialSpec&) = default;
};

/// splitmix64 finaliser (Steele, Lea, Flood 2014): a bijection on 64-bit integers.
[[nodiscard]] std::uint64_t SplitMix64(std::uint64_t x);

/// The seed of trial `trial_index` in cell `cell_index`:
/// SplitMix64(base_seed + (cell_index << 32 | trial_index)). Because addition modulo 2⁶⁴ and
/// SplitMix64 are bijections, distinct (cell, trial) pairs of one sweep always get distinct
/// seeds. The controller is deliberately not an input: both controllers see identical trials.
/// Preconditions: 0 ≤ cell_index, 0 ≤ trial_index < 2³².
[[nodiscard]] std::uint64_t TrialSeed(std::uint64_t base_seed, int cell_index, int trial_index);

/// Every trial of a sweep in a fixed order: cells in index order, then trial index, then the
/// adaptive and the non-adaptive controller with the same seed.
/// @throws std::invalid_argument if the grid is invalid or plan_sha256 is not 64 hex digits.
[[nodiscard]] std::vector<TrialSpec> EnumerateTrials(const std::string& plan_sha256,
                                                     const GridSpec& grid);

/// Inputs and outcome of one finished trial, one row of the results store.
struct TrialRecord {
  TrialSpec spec;
  std::string outcome = "no_grasp";         ///< a name of sim::kTrialOutcomeNames
  bool success = false;                     ///< outcome == "success"
  int first_contact_finger = -1;            ///< finger touching first, −1: no contact
  double first_contact_time_s = 0.0;        ///< time of first contact [s] (0 without contact)
  /// The first physical touch (a finger pushed by the object above the trial's contact force)
  /// and when [s]; the detection latency is first_contact_time_s − first_touch_time_s. −1 / 0
  /// without a touch, and in stores before schema version 5 (not recorded).
  int first_touch_finger = -1;
  double first_touch_time_s = 0.0;
  /// Horizontal displacement of the object at the first detection [m] (0 without one).
  double displacement_at_detection_m = 0.0;
  double displacement_before_lift_m = 0.0;  ///< object displacement before the lift [m]
  std::vector<double> peak_force_N;         ///< peak contact force per finger [N]
  double sim_time_s = 0.0;                  ///< simulated time [s]
  double wall_time_s = 0.0;                 ///< wall-clock time of the trial [s]
  double friction = 0.0;                    ///< perturbed finger-object Coulomb coefficient
  double mass_kg = 0.0;                     ///< perturbed object mass [kg]
  double sensor_noise_N_m = 0.0;            ///< joint torque sensor noise σ [N·m]
  double pose_noise_m = 0.0;                ///< object pose noise drawn for the trial [m]
  std::string software_version;             ///< vsgrasp version that ran the trial
  /// The stricter success test after the lift (sim::TrialConfig::disturb, DexGraspBench's six
  /// forces of 10 × the object's weight along ±x, ±y, ±z of W, 2 s each): whether it ran (only
  /// after a success, and only when asked for), whether the object was held under all six,
  /// which directions held (bit k for direction k in the order +x, −x, +y, −y, +z, −z), the
  /// largest distance from the held pose per direction [m] (6 entries when tested, −1 for a
  /// direction not applied after an earlier one lost the object; empty when not tested) and
  /// the first failure. Stores before schema version 4 read as not tested.
  bool disturb_tested = false;
  bool disturb_passed = false;
  int disturb_held_mask = 0;
  std::vector<double> disturb_displacement_m;
  std::string disturb_detail;
  /// The trial's pose track (analysis/pose_track.h, EncodePoseTrack bytes) when it was
  /// recorded, carried from the trial function to the store: ResultsStore::InsertBatch puts it
  /// in the tracks table, not in the trial row, and LoadTrials leaves it empty (GetTracks
  /// reads it). Empty: not recorded.
  std::string pose_track;

  friend bool operator==(const TrialRecord&, const TrialRecord&) = default;
};

/// Checks a record before it is stored: known outcome, success ⇔ outcome "success", every
/// number finite, the disturbance fields consistent (tested only after a success; when tested 6
/// displacements each ≥ 0 or −1, the mask within 6 bits, passed ⇔ all six held; when not
/// tested all empty), first_contact_finger ≥ −1, times, forces, friction, mass and noises ≥ 0.
/// @throws std::invalid_argument naming the field, the value and the trial (cell, trial index,
/// controller).
void ValidateRecord(const TrialRecord& record);

}  // namespace vsg::analysis
