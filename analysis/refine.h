#pragma once
/// @file
/// Adaptive refinement of a coverage sweep (GridSpec::refine_levels = L > 0): a coarse pass on
/// every 2^L-th cell of the fine grid, then L levels, each halving the spacing. At level ℓ
/// (spacing s = 2^(L−ℓ) cells) every new cell has parents on the spacing-2s lattice: the two
/// ends of the coarser edge it halves, or the four corners of the coarser square it centres.
/// A cell whose parents are decided — for each controller every parent has success rate 0, or
/// every parent rate 1 — is inferred (it gets that rate without a trial); a cell with an
/// undecided neighbourhood (the success-region boundary) is simulated. So trials concentrate on
/// the boundary while the dense grid's area is reproduced where the region is smooth on the
/// coarse scale (a feature smaller than the coarse step can be missed: choose L accordingly).

#include <array>
#include <cstdint>
#include <vector>

#include "analysis/sweep.h"

namespace vsg::analysis {

/// What is known about one cell of a refined sweep.
enum class CellState : std::uint8_t {
  kSimulated,  ///< all its trials ran (both controllers)
  kInferred,   ///< decided by its parents, no trial needed
  kUnknown,    ///< not decided yet (its level has not been reached or its trials are missing)
};

/// The refinement of one yaw layer given the records so far.
struct RefinementState {
  std::vector<CellState> state;  ///< per cell of the layer, row-major (x fastest)
  /// Success rate per cell of the layer: [0] adaptive, [1] non-adaptive; measured for
  /// simulated cells, inferred for inferred ones, 0 for unknown ones.
  std::array<std::vector<double>, 2> rate;
  /// Global cell indices (Cell::index) whose trials are needed next, ascending; empty when
  /// the layer is complete.
  std::vector<int> to_run;
  /// The level to_run belongs to (0: coarse pass); refine_levels + 1 when complete.
  int level = 0;
  int simulated_cells = 0;  ///< cells in state kSimulated
  int inferred_cells = 0;   ///< cells in state kInferred
};

/// Computes the refinement state of yaw layer `yaw_index`: walks the levels from the coarse
/// pass down and stops at the first level with cells that need trials not in `records`. A cell
/// with all its trials present counts as simulated even where it could be inferred. With
/// refine_levels = 0 every cell is a level-0 cell (the dense grid).
/// @throws std::invalid_argument if the grid is invalid, yaw_index is out of range, or a
/// record's cell index is outside the grid.
[[nodiscard]] RefinementState AnalyseRefinement(const GridSpec& grid,
                                                const std::vector<TrialRecord>& records,
                                                int yaw_index);

/// The trials still needed next: for every yaw layer the trials of its to_run cells (both
/// controllers, every trial index, EnumerateTrials order) that have no record yet. Empty when
/// the sweep is complete. For refine_levels = 0 these are all missing trials of the grid.
/// RunCoverage runs a key listed with both controllers as one pair task (GroupByTrialKey).
/// @throws std::invalid_argument as AnalyseRefinement and EnumerateTrials.
[[nodiscard]] std::vector<TrialSpec> NextTrials(const std::string& plan_sha256,
                                                const GridSpec& grid,
                                                const std::vector<TrialRecord>& records);

}  // namespace vsg::analysis
