#include "analysis/metrics.h"

#include <array>
#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "analysis/refine.h"

namespace vsg::analysis {
namespace internal {
namespace {

void CheckField(const std::vector<double>& rate, int nx, int ny, const char* who) {
  if (nx < 1 || ny < 1 || rate.size() != static_cast<std::size_t>(nx) * ny) {
    throw std::invalid_argument(std::string(who) + ": a field of " + std::to_string(rate.size()) +
                                " values does not match " + std::to_string(nx) + " x " +
                                std::to_string(ny) + " samples");
  }
}

// Marching squares on a padded field. Grid nodes (i, j), i in [0, W), j in [0, H); node (i, j)
// lies at (x0 + (i − 1)·step, y0 + (j − 1)·step). Edge ids: horizontal (i,j)-(i+1,j) → 2·n,
// vertical (i,j)-(i,j+1) → 2·n + 1, with n = j·W + i.
class Marcher {
 public:
  Marcher(const std::vector<double>& rate, int nx, int ny, double x0, double y0, double step,
          double level)
      : w_(nx + 2),
        h_(ny + 2),
        x0_(x0),
        y0_(y0),
        step_(step),
        level_(level),
        f_(static_cast<std::size_t>(w_) * h_, level > 0.0 ? 0.0 : level - 1.0) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i)
        f_[Node(i + 1, j + 1)] = rate[static_cast<std::size_t>(j) * nx + i];
    }
  }

  std::vector<Polyline> Run() {
    for (int j = 0; j + 1 < h_; ++j) {
      for (int i = 0; i + 1 < w_; ++i) Square(i, j);
    }
    std::vector<Polyline> out;
    std::set<long> used;
    for (const auto& [start, next] : next_) {
      if (used.count(start) != 0) continue;
      Polyline line;
      long e = start;
      do {
        used.insert(e);
        const auto [x, y] = EdgePoint(e);
        if (line.x_m.empty() || x != line.x_m.back() || y != line.y_m.back()) {
          line.x_m.push_back(x);
          line.y_m.push_back(y);
        }
        e = next_.at(e);
      } while (e != start);
      if (line.x_m.size() > 1 && line.x_m.back() == line.x_m.front() &&
          line.y_m.back() == line.y_m.front()) {
        line.x_m.pop_back();
        line.y_m.pop_back();
      }
      line.x_m.push_back(line.x_m.front());
      line.y_m.push_back(line.y_m.front());
      out.push_back(std::move(line));
    }
    return out;
  }

 private:
  std::size_t Node(int i, int j) const { return static_cast<std::size_t>(j) * w_ + i; }
  bool Inside(int i, int j) const { return f_[Node(i, j)] >= level_; }
  long HEdge(int i, int j) const { return 2L * static_cast<long>(Node(i, j)); }
  long VEdge(int i, int j) const { return 2L * static_cast<long>(Node(i, j)) + 1; }

  std::pair<double, double> EdgePoint(long e) const {
    const long n = e / 2;
    const int i = static_cast<int>(n % w_);
    const int j = static_cast<int>(n / w_);
    const int i2 = (e % 2 == 0) ? i + 1 : i;
    const int j2 = (e % 2 == 0) ? j : j + 1;
    const double fa = f_[Node(i, j)];
    const double fb = f_[Node(i2, j2)];
    const double t = (level_ - fa) / (fb - fa);
    return {x0_ + (i - 1 + t * (i2 - i)) * step_, y0_ + (j - 1 + t * (j2 - j)) * step_};
  }

  // Walking the square's boundary counter-clockwise, an "exit" edge k goes from an inside corner
  // k to an outside corner k+1 and an "entry" edge the other way. A contour segment that keeps
  // the inside on its left runs from an exit edge to an entry edge; the rule is combinatorial,
  // so it also holds for degenerate segments whose ends coincide with a corner at the level.
  void Square(int i, int j) {
    // Corners counter-clockwise: a (i,j), b (i+1,j), c (i+1,j+1), d (i,j+1).
    const std::array<std::pair<int, int>, 4> corner{
        {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}}};
    // Edge k joins corner k and corner k+1: bottom, right, top, left.
    const std::array<long, 4> edge{HEdge(i, j), VEdge(i + 1, j), HEdge(i, j + 1), VEdge(i, j)};
    std::array<bool, 4> in{};
    for (int k = 0; k < 4; ++k) in[k] = Inside(corner[k].first, corner[k].second);
    int exits = 0;
    int exit_edge = 0;
    int entry_edge = 0;
    for (int k = 0; k < 4; ++k) {
      if (in[k] && !in[(k + 1) % 4]) {
        ++exits;
        exit_edge = k;
      } else if (!in[k] && in[(k + 1) % 4]) {
        entry_edge = k;
      }
    }
    if (exits == 0) return;
    if (exits == 1) {
      next_[edge[exit_edge]] = edge[entry_edge];
      return;
    }
    // Saddle: a and c on one side, b and d on the other. The mean decides whether the centre is
    // inside; each segment cuts off one corner of the class the centre does not belong to.
    // Corner k is touched by edges k−1 and k.
    double mean = 0.0;
    for (const auto& [ci, cj] : corner) mean += f_[Node(ci, cj)] / 4.0;
    const bool centre_in = mean >= level_;
    const int first_cut = (centre_in == in[0]) ? 1 : 0;  // cut off b and d, or a and c
    for (int k = first_cut; k < 4; k += 2) {
      const long before = edge[(k + 3) % 4];
      const long after = edge[k];
      if (in[k]) {
        next_[after] = before;
      } else {
        next_[before] = after;
      }
    }
  }

  int w_, h_;
  double x0_, y0_, step_, level_;
  std::vector<double> f_;
  std::unordered_map<long, long> next_;
};

}  // namespace
}  // namespace internal

ToleratedError CalcToleratedError(const std::vector<double>& rate, int nx, int ny, double step_m) {
  internal::CheckField(rate, nx, ny, "tolerated error");
  if (nx % 2 == 0 || ny % 2 == 0) {
    throw std::invalid_argument(
        "tolerated error: the field needs odd sizes so that zero error is "
        "a sample, got " +
        std::to_string(nx) + " x " + std::to_string(ny));
  }
  const int cx = (nx - 1) / 2;
  const int cy = (ny - 1) / 2;
  auto at = [&](int ix, int iy) { return rate[static_cast<std::size_t>(iy) * nx + ix]; };
  ToleratedError out;
  if (at(cx, cy) < kSuccessRateThreshold) return out;
  auto walk = [&](int dx, int dy) {
    int k = 0;
    while (true) {
      const int ix = cx + (k + 1) * dx;
      const int iy = cy + (k + 1) * dy;
      if (ix < 0 || ix >= nx || iy < 0 || iy >= ny) break;
      if (at(ix, iy) < kSuccessRateThreshold) break;
      ++k;
    }
    return k * step_m;
  };
  out.plus_x_m = walk(1, 0);
  out.minus_x_m = walk(-1, 0);
  out.plus_y_m = walk(0, 1);
  out.minus_y_m = walk(0, -1);
  return out;
}

std::vector<Polyline> CalcOutline(const std::vector<double>& rate, int nx, int ny, double x0_m,
                                  double y0_m, double step_m, double level) {
  internal::CheckField(rate, nx, ny, "outline");
  return internal::Marcher(rate, nx, ny, x0_m, y0_m, step_m, level).Run();
}

double PolylineArea(const Polyline& p) {
  double twice = 0.0;
  for (std::size_t k = 0; k + 1 < p.x_m.size(); ++k) {
    twice += p.x_m[k] * p.y_m[k + 1] - p.x_m[k + 1] * p.y_m[k];
  }
  return 0.5 * twice;
}

YawLayer MakeYawLayer(const GridSpec& grid, int yaw_index, std::string_view who) {
  if (yaw_index < 0 || yaw_index >= static_cast<int>(grid.yaw_rad.size())) {
    throw std::invalid_argument(std::string(who) + ": yaw_index " + std::to_string(yaw_index) +
                                " is outside the grid's " + std::to_string(grid.yaw_rad.size()) +
                                " yaw values");
  }
  YawLayer layer;
  layer.cells_x = grid.cells_x();
  layer.cells_y = grid.cells_y();
  layer.cells = layer.cells_x * layer.cells_y;
  layer.first_cell = yaw_index * layer.cells;
  return layer;
}

CoverageReport CalcCoverage(const GridSpec& grid, const std::vector<TrialRecord>& records,
                            int yaw_index) {
  const std::vector<Cell> cells = MakeCells(grid);
  const auto [nx, ny, layer, first] = MakeYawLayer(grid, yaw_index, "coverage");

  CoverageReport report;
  report.yaw_index = yaw_index;
  report.yaw_rad = grid.yaw_rad[static_cast<std::size_t>(yaw_index)];
  report.adaptive.controller = Controller::kAdaptive;
  report.non_adaptive.controller = Controller::kNonAdaptive;
  for (ControllerCoverage* c : {&report.adaptive, &report.non_adaptive}) {
    c->cells.resize(static_cast<std::size_t>(layer));
    for (int k = 0; k < layer; ++k) c->cells[k].cell = cells[static_cast<std::size_t>(first + k)];
  }

  std::set<std::tuple<int, int, Controller>> seen;
  const double tol = 1e-9 * grid.step_m;
  for (std::size_t n = 0; n < records.size(); ++n) {
    const TrialSpec& s = records[n].spec;
    const std::string who = "coverage: record " + std::to_string(n) + " (cell " +
                            std::to_string(s.cell_index) + ", trial " +
                            std::to_string(s.trial_index) + ", " +
                            std::string(ToString(s.controller)) + ")";
    if (s.cell_index < 0 || s.cell_index >= static_cast<int>(cells.size())) {
      throw std::invalid_argument(who + ": the cell index is outside the grid's " +
                                  std::to_string(cells.size()) + " cells");
    }
    const Cell& cell = cells[static_cast<std::size_t>(s.cell_index)];
    if (std::abs(s.trial.error_x_m - cell.error_x_m) > tol ||
        std::abs(s.trial.error_y_m - cell.error_y_m) > tol ||
        s.trial.error_yaw_rad != cell.yaw_rad) {
      throw std::invalid_argument(who + ": its error does not match the cell centre");
    }
    if (s.trial_index < 0 || s.trial_index >= grid.trials_per_cell) {
      throw std::invalid_argument(who + ": the trial index exceeds trials_per_cell = " +
                                  std::to_string(grid.trials_per_cell));
    }
    if (!seen.emplace(s.cell_index, s.trial_index, s.controller).second) {
      throw std::invalid_argument(who + ": the trial appears twice");
    }
    if (cell.iyaw != yaw_index) continue;
    ControllerCoverage& c =
        s.controller == Controller::kAdaptive ? report.adaptive : report.non_adaptive;
    CellRate& rate = c.cells[static_cast<std::size_t>(s.cell_index - first)];
    ++rate.trials;
    ++c.trials;
    if (records[n].success) {
      ++rate.successes;
      ++c.successes;
    }
  }

  if (grid.refine_levels > 0) {
    const RefinementState refined = AnalyseRefinement(grid, records, yaw_index);
    for (int k = 0; k < layer; ++k) {
      if (refined.state[static_cast<std::size_t>(k)] != CellState::kInferred) continue;
      int c = 0;
      for (ControllerCoverage* cov : {&report.adaptive, &report.non_adaptive}) {
        CellRate& r = cov->cells[static_cast<std::size_t>(k)];
        r.inferred = true;
        r.inferred_rate = refined.rate[static_cast<std::size_t>(c++)][static_cast<std::size_t>(k)];
        ++cov->inferred_cells;
      }
    }
  }

  const double x0 = -((nx - 1) / 2) * grid.step_m;
  const double y0 = -((ny - 1) / 2) * grid.step_m;
  for (ControllerCoverage* c : {&report.adaptive, &report.non_adaptive}) {
    std::vector<double> rate(static_cast<std::size_t>(layer));
    for (int k = 0; k < layer; ++k) {
      const CellRate& r = c->cells[static_cast<std::size_t>(k)];
      rate[static_cast<std::size_t>(k)] = r.rate();
      c->area_m2 += r.rate() * r.cell.area_m2;
      if (!r.inferred) c->missing_trials += grid.trials_per_cell - r.trials;
    }
    c->tolerated = CalcToleratedError(rate, nx, ny, grid.step_m);
    c->outline = CalcOutline(rate, nx, ny, x0, y0, grid.step_m);
  }
  if (report.non_adaptive.area_m2 > 0.0) {
    report.area_ratio = report.adaptive.area_m2 / report.non_adaptive.area_m2;
    report.area_increase_percent = (report.adaptive.area_m2 - report.non_adaptive.area_m2) /
                                   report.non_adaptive.area_m2 * 100.0;
  }
  return report;
}

ObjectSetCounts CountByPlan(const std::vector<TrialRecord>& records) {
  ObjectSetCounts out;
  for (const TrialRecord& r : records) {
    PlanCount& p = out.per_plan[r.spec.plan_sha256];
    const int s = r.success ? 1 : 0;
    const int tested = r.disturb_tested ? 1 : 0;
    const int held = r.disturb_tested && r.disturb_passed ? 1 : 0;
    for (PlanCount* c : {&p, &out.total}) {
      if (r.spec.controller == Controller::kAdaptive) {
        c->adaptive_successes += s;
        ++c->adaptive_trials;
        c->adaptive_disturbed += tested;
        c->adaptive_held += held;
      } else {
        c->non_adaptive_successes += s;
        ++c->non_adaptive_trials;
        c->non_adaptive_disturbed += tested;
        c->non_adaptive_held += held;
      }
    }
  }
  return out;
}

}  // namespace vsg::analysis
