#include "analysis/coverage.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "analysis/metrics.h"
#include "analysis/refine.h"
#include "analysis/runner.h"

namespace vsg::analysis {
namespace internal {
namespace {

void RemoveStoreFiles(const std::filesystem::path& file) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(file.string() + suffix, ec);
  }
}

// Rank stores beside `store` ("<store>.rank<R>"), of any earlier cluster size.
std::vector<std::filesystem::path> FindRankStores(const std::filesystem::path& store) {
  std::vector<std::filesystem::path> out;
  const std::filesystem::path dir =
      store.has_parent_path() ? store.parent_path() : std::filesystem::path(".");
  const std::string prefix = store.filename().string() + ".rank";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    if (rest.empty() || rest.find_first_not_of("0123456789") != std::string::npos) continue;
    out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Merges every rank store into the main store and deletes it.
void MergeRankStores(const std::filesystem::path& store_file, std::int64_t sweep_id) {
  ResultsStore main(store_file);
  for (const std::filesystem::path& file : FindRankStores(store_file)) {
    {
      ResultsStore rank(file);
      for (const SweepInfo& s : rank.ListSweeps()) (void)MergeTrials(rank, s.id, main, sweep_id);
    }
    RemoveStoreFiles(file);
  }
}

}  // namespace
}  // namespace internal

std::filesystem::path RankStorePath(const std::filesystem::path& store, int rank) {
  return std::filesystem::path(store.string() + ".rank" + std::to_string(rank));
}

std::int64_t MergeTrials(const ResultsStore& from, std::int64_t from_sweep, ResultsStore& to,
                         std::int64_t to_sweep) {
  const std::int64_t added = to.InsertBatch(to_sweep, from.LoadTrials(from_sweep));
  to.PutTracks(to_sweep, from.GetTracks(from_sweep));
  return added;
}

CoverageRunSummary RunCoverage(const std::filesystem::path& store_file, std::int64_t sweep_id,
                               const TrialFunction& run_trial, int jobs, ProgressSink* progress,
                               Cluster* cluster) {
  return RunCoverage(store_file, sweep_id, run_trial, PairFunction{}, jobs, progress, cluster);
}

CoverageRunSummary RunCoverage(const std::filesystem::path& store_file, std::int64_t sweep_id,
                               const TrialFunction& run_trial, const PairFunction& run_pair,
                               int jobs, ProgressSink* progress, Cluster* cluster) {
  if (jobs < 1) {
    throw std::invalid_argument("coverage: jobs = " + std::to_string(jobs) + ", must be >= 1");
  }
  LocalCluster local;
  Cluster& world = cluster != nullptr ? *cluster : local;
  const int rank = world.rank();
  const int size = world.size();
  CoverageRunSummary summary;

  SweepInfo info;
  {
    if (rank == 0 && size > 1) internal::MergeRankStores(store_file, sweep_id);
    world.Barrier();
    ResultsStore store(store_file);
    info = store.LoadSweep(sweep_id);
    summary.skipped = store.CountTrials(sweep_id);
  }

  while (true) {
    std::vector<TrialSpec> next;
    {
      const ResultsStore store(store_file);
      next = NextTrials(info.plan_sha256, info.grid, store.LoadTrials(sweep_id));
    }
    if (next.empty()) break;
    ++summary.rounds;
    std::exception_ptr error;
    if (size == 1) {
      ResultsStore store(store_file);
      summary.run += RunSweep(store, sweep_id, next, run_trial, run_pair, jobs, progress).run;
    } else {
      // Every rank groups the same list the same way and takes the tasks k ≡ rank (mod size);
      // its RunSweep regroups its share into the same tasks (a pair is never split).
      std::vector<SweepTask> tasks;
      if (run_pair) {
        tasks = GroupByTrialKey(next);
      } else {
        for (const TrialSpec& s : next) tasks.push_back(SweepTask{{s}});
      }
      std::vector<TrialSpec> mine;
      for (std::size_t k = static_cast<std::size_t>(rank); k < tasks.size();
           k += static_cast<std::size_t>(size)) {
        for (const TrialSpec& s : tasks[k].specs) mine.push_back(s);
      }
      try {
        const std::filesystem::path file = RankStorePath(store_file, rank);
        internal::RemoveStoreFiles(file);
        ResultsStore rank_store(file);
        SweepInfo copy = info;
        copy.id = 0;
        const std::int64_t rank_sweep = rank_store.CreateSweep(copy);
        const RunSummary s = RunSweep(rank_store, rank_sweep, mine, run_trial, run_pair, jobs,
                                      rank == 0 ? progress : nullptr);
        if (rank != 0) summary.run += s.run;
      } catch (...) {
        error = std::current_exception();
      }
      const bool any_error = world.AnyTrue(error != nullptr);
      world.Barrier();
      if (rank == 0) {
        const std::int64_t before = ResultsStore(store_file).CountTrials(sweep_id);
        internal::MergeRankStores(store_file, sweep_id);
        const std::int64_t after = ResultsStore(store_file).CountTrials(sweep_id);
        summary.run += after - before;
      }
      world.Barrier();
      if (error) std::rethrow_exception(error);
      if (any_error) {
        throw std::runtime_error("coverage: another rank failed; the finished trials are stored");
      }
    }
  }
  summary.total_in_store = ResultsStore(store_file).CountTrials(sweep_id);
  return summary;
}

TrialSpec ChooseTimeSeriesTrial(const SweepInfo& sweep, const std::vector<TrialRecord>& records) {
  using Key = std::tuple<int, int, std::uint64_t>;
  std::map<Key, bool> non_adaptive;
  for (const TrialRecord& r : records) {
    if (r.spec.controller == Controller::kNonAdaptive) {
      non_adaptive[{r.spec.cell_index, r.spec.trial_index, r.spec.trial.seed}] = r.success;
    }
  }
  const TrialRecord* best = nullptr;
  double best_error = -1.0;
  for (const TrialRecord& r : records) {
    if (r.spec.controller != Controller::kAdaptive || !r.success) continue;
    const auto twin = non_adaptive.find({r.spec.cell_index, r.spec.trial_index, r.spec.trial.seed});
    if (twin == non_adaptive.end() || twin->second) continue;
    const double e = std::hypot(r.spec.trial.error_x_m, r.spec.trial.error_y_m);
    const bool better =
        best == nullptr || e > best_error ||
        (e == best_error &&
         std::tie(r.spec.cell_index, r.spec.trial_index) <
             std::tie(best->spec.cell_index, best->spec.trial_index));
    if (better) {
      best = &r;
      best_error = e;
    }
  }
  if (best != nullptr) return best->spec;
  const std::vector<TrialSpec> all = EnumerateTrials(sweep.plan_sha256, sweep.grid);
  const int centre = (sweep.grid.cells_y() / 2) * sweep.grid.cells_x() + sweep.grid.cells_x() / 2;
  for (const TrialSpec& s : all) {
    if (s.cell_index == centre && s.trial_index == 0 && s.controller == Controller::kAdaptive) {
      return s;
    }
  }
  throw std::logic_error("coverage: the zero-error cell has no adaptive trial 0");
}

std::string_view ToString(RecordTracks mode) { return kRecordTracksNames.Name(mode); }

RecordTracks RecordTracksFromString(std::string_view text) {
  if (const std::optional<RecordTracks> m = kRecordTracksNames.Find(text)) return *m;
  throw std::invalid_argument("record tracks '" + std::string(text) +
                              "' is unknown, expected 'all', 'boundary' or 'none'");
}

std::vector<int> BoundaryCells(const GridSpec& grid, const std::vector<TrialRecord>& records) {
  std::vector<int> out;
  for (int yaw = 0; yaw < static_cast<int>(grid.yaw_rad.size()); ++yaw) {
    const CoverageReport layer = CalcCoverage(grid, records, yaw);
    const int nx = grid.cells_x();
    const int ny = grid.cells_y();
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        bool boundary = false;
        for (const ControllerCoverage* c : {&layer.adaptive, &layer.non_adaptive}) {
          const double rate = c->cells[static_cast<std::size_t>(iy * nx + ix)].rate();
          for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
            const int jx = ix + dx;
            const int jy = iy + dy;
            if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
            boundary = boundary || c->cells[static_cast<std::size_t>(jy * nx + jx)].rate() != rate;
          }
        }
        if (boundary) out.push_back((yaw * ny + iy) * nx + ix);
      }
    }
  }
  return out;
}

std::vector<TrialSpec> TracksToKeep(RecordTracks mode, const SweepInfo& sweep,
                                    const std::vector<TrialRecord>& records) {
  std::vector<TrialSpec> out;
  if (mode == RecordTracks::kNone || records.empty()) return out;
  if (mode == RecordTracks::kAll) {
    for (const TrialRecord& r : records) out.push_back(r.spec);
    return out;
  }
  const std::vector<int> cells = BoundaryCells(sweep.grid, records);
  const TrialSpec chosen = ChooseTimeSeriesTrial(sweep, records);
  for (const TrialRecord& r : records) {
    if (std::binary_search(cells.begin(), cells.end(), r.spec.cell_index) ||
        SameTrialKey(r.spec, chosen)) {
      out.push_back(r.spec);
    }
  }
  return out;
}

}  // namespace vsg::analysis
