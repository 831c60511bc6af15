#include "analysis/refine.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <tuple>

#include "analysis/metrics.h"

namespace vsg::analysis {

RefinementState AnalyseRefinement(const GridSpec& grid, const std::vector<TrialRecord>& records,
                                  int yaw_index) {
  grid.Validate();
  const auto [nx, ny, layer, first] = MakeYawLayer(grid, yaw_index, "refinement");
  const int total = grid.cell_count();

  std::array<std::vector<int>, 2> trials{std::vector<int>(layer, 0), std::vector<int>(layer, 0)};
  std::array<std::vector<int>, 2> successes = trials;
  std::set<std::tuple<int, int, int>> seen;  // a repeated record counts once
  for (const TrialRecord& r : records) {
    const int cell = r.spec.cell_index;
    if (cell < 0 || cell >= total) {
      throw std::invalid_argument("refinement: record of cell " + std::to_string(cell) +
                                  " is outside the grid's " + std::to_string(total) + " cells");
    }
    if (cell < first || cell >= first + layer) continue;
    const int c = r.spec.controller == Controller::kAdaptive ? 0 : 1;
    if (!seen.emplace(cell, r.spec.trial_index, c).second) continue;
    ++trials[c][cell - first];
    if (r.success) ++successes[c][cell - first];
  }

  RefinementState out;
  out.state.assign(static_cast<std::size_t>(layer), CellState::kUnknown);
  out.rate = {std::vector<double>(layer, 0.0), std::vector<double>(layer, 0.0)};
  auto complete = [&](int k) {
    return trials[0][k] >= grid.trials_per_cell && trials[1][k] >= grid.trials_per_cell;
  };
  auto mark_simulated = [&](int k) {
    out.state[k] = CellState::kSimulated;
    for (int c = 0; c < 2; ++c) {
      out.rate[c][k] = static_cast<double>(successes[c][k]) / trials[c][k];
    }
    ++out.simulated_cells;
  };

  const int levels = grid.refine_levels;
  const int coarse = 1 << levels;
  // Level 0: the coarse lattice (every cell for a dense grid).
  for (int iy = 0; iy < ny; iy += coarse) {
    for (int ix = 0; ix < nx; ix += coarse) {
      const int k = iy * nx + ix;
      if (complete(k)) {
        mark_simulated(k);
      } else {
        out.to_run.push_back(first + k);
      }
    }
  }
  if (!out.to_run.empty()) {
    out.level = 0;
    return out;
  }
  for (int level = 1; level <= levels; ++level) {
    const int s = coarse >> level;
    for (int iy = 0; iy < ny; iy += s) {
      for (int ix = 0; ix < nx; ix += s) {
        const bool x_on = ix % (2 * s) == 0;
        const bool y_on = iy % (2 * s) == 0;
        if (x_on && y_on) continue;  // a coarser level's cell
        const int k = iy * nx + ix;
        if (complete(k)) {
          mark_simulated(k);
          continue;
        }
        int parents[4];
        int n = 0;
        if (x_on) {
          parents[n++] = (iy - s) * nx + ix;
          parents[n++] = (iy + s) * nx + ix;
        } else if (y_on) {
          parents[n++] = iy * nx + ix - s;
          parents[n++] = iy * nx + ix + s;
        } else {
          parents[n++] = (iy - s) * nx + ix - s;
          parents[n++] = (iy - s) * nx + ix + s;
          parents[n++] = (iy + s) * nx + ix - s;
          parents[n++] = (iy + s) * nx + ix + s;
        }
        bool decided = true;
        for (int c = 0; c < 2 && decided; ++c) {
          const double v = out.rate[c][parents[0]];
          decided = v == 0.0 || v == 1.0;
          for (int p = 1; p < n && decided; ++p) decided = out.rate[c][parents[p]] == v;
        }
        if (decided) {
          out.state[k] = CellState::kInferred;
          for (int c = 0; c < 2; ++c) out.rate[c][k] = out.rate[c][parents[0]];
          ++out.inferred_cells;
        } else {
          out.to_run.push_back(first + k);
        }
      }
    }
    if (!out.to_run.empty()) {
      std::sort(out.to_run.begin(), out.to_run.end());
      out.level = level;
      return out;
    }
  }
  out.level = levels + 1;
  return out;
}

std::vector<TrialSpec> NextTrials(const std::string& plan_sha256, const GridSpec& grid,
                                  const std::vector<TrialRecord>& records) {
  const std::vector<TrialSpec> all = EnumerateTrials(plan_sha256, grid);
  std::vector<char> wanted(static_cast<std::size_t>(grid.cell_count()), 0);
  for (int yaw = 0; yaw < static_cast<int>(grid.yaw_rad.size()); ++yaw) {
    for (int cell : AnalyseRefinement(grid, records, yaw).to_run) wanted[cell] = 1;
  }
  std::set<std::tuple<int, int, int>> done;
  for (const TrialRecord& r : records) {
    done.emplace(r.spec.cell_index, r.spec.trial_index,
                 r.spec.controller == Controller::kAdaptive ? 0 : 1);
  }
  std::vector<TrialSpec> out;
  for (const TrialSpec& s : all) {
    if (wanted[s.cell_index] == 0) continue;
    if (done.count({s.cell_index, s.trial_index, s.controller == Controller::kAdaptive ? 0 : 1}))
      continue;
    out.push_back(s);
  }
  return out;
}

}  // namespace vsg::analysis
