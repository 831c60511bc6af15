// Pose tracks in the results store (schema version 6): the compact encoding reads back every
// value to its quantization step (checked against the rounding done here, value by value); a
// stored track reads back as stored, through InsertBatch and PutTracks; a version-5 file reads
// with no tracks (read-only) and migrates; the boundary cells of a hand-made outcome grid are
// those an independent neighbour check finds; `none` keeps nothing, `all` everything,
// `boundary` the boundary cells' trials and the chosen trial's pair.

#include "analysis/pose_track.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "analysis/coverage.h"
#include "analysis/results_store.h"
#include "analysis_test_util.h"
#include "tests/analysis/version1_store.h"

namespace vsg::analysis {
namespace {

using ::testing::HasSubstr;

// A track of `n` samples of a 3-finger hand with 7 coordinates and 2 thumb springs, values
// moving smoothly with a few jumps (contact on and off), none on a quantization step.
model::PoseTrack SomeTrack(int n) {
  model::PoseTrack t;
  t.phase_names = {"arm_approach", "approach", "close", "lift"};
  for (int i = 0; i < n; ++i) {
    model::PoseSample s;
    const double u = 0.001 + i * 0.01;  // [s]
    s.t_s = u;
    s.phase = std::min(3, i * 4 / n);
    s.X_WH = Eigen::Translation3d(0.01 * std::sin(u), -0.2 + 0.03 * u, 0.15 - 0.01 * u) *
             Eigen::AngleAxisd(2.0 + 0.1 * u, Eigen::Vector3d(0.3, -0.5, 0.8).normalized());
    s.q.resize(7);
    for (int k = 0; k < 7; ++k) s.q[k] = 0.123456 * k * std::sin(0.7 * u + k);
    s.X_WO = Eigen::Translation3d(0.0123456, -0.000987, 0.06 + (i > n / 2 ? 0.002 * u : 0.0)) *
             Eigen::AngleAxisd(0.01 * u, Eigen::Vector3d::UnitZ());
    for (int f = 0; f < 3; ++f) {
      const bool touching = i > n / 3 && f != 1;
      s.F_on_object_W_N.emplace_back(touching ? 1.23456 * (f + 1) : 0.0, touching ? -0.5 : 0.0,
                                     touching ? 0.1 * u : 0.0);
      s.p_contact_W_m.emplace_back(touching ? 0.011111 * f : 0.0, touching ? 0.0222 : 0.0,
                                   touching ? 0.0615 : 0.0);
      s.detected.push_back(touching && i > n / 3 + 2);
    }
    s.spring_length_m = {0.04 + 0.001 * u, i > n / 2 ? 0.0312345 : 0.0};
    s.spring_force_N = {-2.34567 * u, i > n / 2 ? 1.11111 : 0.0};
    t.samples.push_back(std::move(s));
  }
  return t;
}

double Quantized(double v, double step) { return std::round(v / step) * step; }

// Rotation as the encoding keeps it: the unit quaternion with w ≥ 0, each component rounded.
Eigen::Quaterniond QuantizedRotation(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  Eigen::Quaterniond r(Quantized(q.w(), kTrackAngleStep), Quantized(q.x(), kTrackAngleStep),
                       Quantized(q.y(), kTrackAngleStep), Quantized(q.z(), kTrackAngleStep));
  return r.normalized();
}

void ExpectDecodedEqualsQuantized(const model::PoseTrack& in, const model::PoseTrack& out) {
  ASSERT_EQ(out.phase_names, in.phase_names);
  ASSERT_EQ(out.samples.size(), in.samples.size());
  constexpr double kTol = 1e-12;  // the decoder multiplies integers by the step
  for (std::size_t i = 0; i < in.samples.size(); ++i) {
    const model::PoseSample& a = in.samples[i];
    const model::PoseSample& b = out.samples[i];
    SCOPED_TRACE("sample " + std::to_string(i));
    EXPECT_NEAR(b.t_s, Quantized(a.t_s, kTrackTimeStep_s), kTol);
    EXPECT_EQ(b.phase, a.phase);
    for (const auto& [X, Y] : {std::pair{&a.X_WH, &b.X_WH}, std::pair{&a.X_WO, &b.X_WO}}) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(Y->translation()[k], Quantized(X->translation()[k], kTrackPositionStep_m),
                    kTol);
        // Within half a step of the original too.
        EXPECT_LE(std::abs(Y->translation()[k] - X->translation()[k]),
                  0.5 * kTrackPositionStep_m + kTol);
      }
      EXPECT_TRUE(Y->linear().isApprox(QuantizedRotation(*X).toRotationMatrix(), 1e-12));
      EXPECT_LT(Eigen::AngleAxisd(Y->linear().transpose() * X->linear()).angle(), 3e-4);
    }
    ASSERT_EQ(b.q.size(), a.q.size());
    for (Eigen::Index k = 0; k < a.q.size(); ++k) {
      EXPECT_NEAR(b.q[k], Quantized(a.q[k], kTrackAngleStep), kTol);
    }
    ASSERT_EQ(b.detected, a.detected);
    for (std::size_t f = 0; f < a.detected.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(b.F_on_object_W_N[f][k], Quantized(a.F_on_object_W_N[f][k], kTrackForceStep_N),
                    kTol);
        EXPECT_NEAR(b.p_contact_W_m[f][k], Quantized(a.p_contact_W_m[f][k], kTrackPositionStep_m),
                    kTol);
      }
    }
    ASSERT_EQ(b.spring_length_m.size(), a.spring_length_m.size());
    for (std::size_t k = 0; k < a.spring_length_m.size(); ++k) {
      EXPECT_NEAR(b.spring_length_m[k], Quantized(a.spring_length_m[k], kTrackPositionStep_m),
                  kTol);
      EXPECT_NEAR(b.spring_force_N[k], Quantized(a.spring_force_N[k], kTrackForceStep_N), kTol);
    }
  }
}

TEST(PoseTrackTest, DecodesToEveryValueRoundedToItsStep) {
  const model::PoseTrack track = SomeTrack(700);
  const std::string bytes = EncodePoseTrack(track);
  ExpectDecodedEqualsQuantized(track, DecodePoseTrack(bytes, "test"));
  // Compact: 700 samples × 61 numbers; successive samples differ little, so well under two
  // bytes a number (the JSON of the same rounded numbers takes about seven).
  EXPECT_LT(bytes.size(), 700u * 61u * 2u) << bytes.size();
  // An empty track (no samples) round-trips too.
  model::PoseTrack empty;
  empty.phase_names = {"arm_approach"};
  const model::PoseTrack back = DecodePoseTrack(EncodePoseTrack(empty), "empty");
  EXPECT_EQ(back.phase_names, empty.phase_names);
  EXPECT_TRUE(back.samples.empty());
}

TEST(PoseTrackTest, BadBytesAndBadTracksAreRefusedNamingTheSource) {
  const std::string bytes = EncodePoseTrack(SomeTrack(20));
  auto error = [](std::string_view b) {
    try {
      (void)DecodePoseTrack(b, "store 'x.sqlite': track of cell 3");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<decoded>");
  };
  EXPECT_THAT(error("VSGX"), HasSubstr("store 'x.sqlite': track of cell 3: not a vsgrasp pose "
                                       "track: wrong magic"));
  EXPECT_THAT(error(bytes.substr(0, bytes.size() - 3)), HasSubstr("truncated"));
  EXPECT_THAT(error(bytes + "xx"), HasSubstr("2 trailing bytes"));
  std::string other = bytes;
  other[4] = 9;
  EXPECT_THAT(error(other), HasSubstr("format version 9"));

  model::PoseTrack bad = SomeTrack(5);
  bad.samples[3].q.conservativeResize(6);  // one coordinate fewer than the other samples
  EXPECT_THROW((void)EncodePoseTrack(bad), std::invalid_argument);
  bad = SomeTrack(5);
  bad.samples[2].phase = 4;
  EXPECT_THROW((void)EncodePoseTrack(bad), std::invalid_argument);
  bad = SomeTrack(5);
  bad.samples[2].t_s = bad.samples[1].t_s;
  EXPECT_THROW((void)EncodePoseTrack(bad), std::invalid_argument);
  bad = SomeTrack(5);
  bad.samples[1].F_on_object_W_N[0].x() = NAN;
  EXPECT_THROW((void)EncodePoseTrack(bad), std::invalid_argument);
}

SweepInfo Sweep(int trials = 1) {
  SweepInfo info;
  info.plan_sha256 = test::kPlanHash;
  info.grid.range_x_m = 0.02;
  info.grid.range_y_m = 0.02;
  info.grid.step_m = 0.01;
  info.grid.trials_per_cell = trials;
  info.software_version = "0.1.0-test";
  return info;
}

TEST(PoseTrackStoreTest, StoredTrackReadsBackAsTheTrackInMemory) {
  test::TempDir dir("pose_track_store");
  const auto file = dir.path() / "s.sqlite";
  const SweepInfo info = Sweep();
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  const model::PoseTrack track = SomeTrack(300);
  {
    ResultsStore store(file);
    EXPECT_EQ(store.schema_version(), 6);
    const std::int64_t id = store.CreateSweep(info);
    // Through InsertBatch: the record carries its track; the trial row does not.
    TrialRecord a = test::FakeTrial(specs[0]);
    a.pose_track = EncodePoseTrack(track);
    TrialRecord n = test::FakeTrial(specs[1]);  // no track
    EXPECT_EQ(store.InsertBatch(id, {a, n}), 2);
    // Through PutTracks: another trial's.
    store.PutTracks(id, {{specs[7], EncodePoseTrack(SomeTrack(40))}});
  }
  const ResultsStore store(file, StoreAccess::kReadOnly);
  const auto tracks = store.GetTracks(1);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].first, specs[0]);
  EXPECT_EQ(tracks[1].first, specs[7]);
  ExpectDecodedEqualsQuantized(track, DecodePoseTrack(tracks[0].second, "stored"));
  EXPECT_EQ(DecodePoseTrack(tracks[1].second, "stored").samples.size(), 40u);
  EXPECT_EQ(store.GetTracks(1, specs[7].cell_index).size(), 1u);
  EXPECT_TRUE(store.GetTracks(1, 5).empty());
  EXPECT_EQ(store.TrackSpecs(1), (std::vector<TrialSpec>{specs[0], specs[7]}));
  // The trial rows are as without tracks.
  const std::vector<TrialRecord> rows = store.LoadTrials(1);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], test::FakeTrial(specs[0]));
  EXPECT_EQ(rows[1], test::FakeTrial(specs[1]));
}

TEST(PoseTrackStoreTest, ABadTrackIsRefusedAndNothingOfTheBatchIsStored) {
  test::TempDir dir("pose_track_bad");
  ResultsStore store(dir.path() / "s.sqlite");
  const SweepInfo info = Sweep();
  const std::int64_t id = store.CreateSweep(info);
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  TrialRecord a = test::FakeTrial(specs[0]);
  a.pose_track = "not a track";
  try {
    (void)store.InsertBatch(id, {test::FakeTrial(specs[1]), a});
    FAIL() << "stored";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("the track of cell 0, trial 0, adaptive"));
  }
  EXPECT_EQ(store.CountTrials(id), 0);
  EXPECT_TRUE(store.GetTracks(id).empty());
}

TEST(PoseTrackStoreTest, AVersion5StoreReadsWithNoTracksAndMigrates) {
  test::TempDir dir("pose_track_v5");
  const auto file = dir.path() / "v5.sqlite";
  const SweepInfo info = Sweep();
  const std::vector<TrialSpec> specs = EnumerateTrials(info.plan_sha256, info.grid);
  std::vector<TrialRecord> rows;
  {
    ResultsStore store(file);
    const std::int64_t id = store.CreateSweep(info);
    for (const TrialSpec& s : specs) rows.push_back(test::FakeTrial(s));
    ASSERT_EQ(store.InsertBatch(id, rows), static_cast<std::int64_t>(rows.size()));
  }
  // The file as version 5 wrote it: no tracks table.
  ASSERT_NO_FATAL_FAILURE(
      vsg::testing::RawExec(file, "DROP TABLE tracks; UPDATE vsgrasp_schema SET version = 5"));
  {
    const ResultsStore reader(file, StoreAccess::kReadOnly);
    EXPECT_EQ(reader.schema_version(), 5);
    EXPECT_TRUE(reader.GetTracks(1).empty());
    EXPECT_TRUE(reader.TrackSpecs(1).empty());
    EXPECT_EQ(reader.LoadTrials(1), rows);
  }
  ResultsStore store(file);  // migrated
  EXPECT_EQ(store.schema_version(), 6);
  EXPECT_EQ(store.LoadTrials(1), rows);
  EXPECT_TRUE(store.GetTracks(1).empty());
  store.PutTracks(1, {{specs[2], EncodePoseTrack(SomeTrack(10))}});
  EXPECT_EQ(store.GetTracks(1).size(), 1u);
  EXPECT_EQ(store.DeleteTracks(1, {specs[2], specs[3]}), 1);
  EXPECT_TRUE(store.GetTracks(1).empty());
}

// Success of each cell of a 5 × 5 grid (row y, column x), per controller.
using Pattern = std::array<std::array<int, 5>, 5>;

std::vector<TrialRecord> RecordsOf(const SweepInfo& info, const Pattern& adaptive,
                                   const Pattern& non_adaptive) {
  std::vector<TrialRecord> out;
  for (const TrialSpec& s : EnumerateTrials(info.plan_sha256, info.grid)) {
    TrialRecord r = test::FakeTrial(s);
    const int ix = s.cell_index % 5, iy = s.cell_index / 5;
    const Pattern& p = s.controller == Controller::kAdaptive ? adaptive : non_adaptive;
    r.success = p[iy][ix] != 0;
    r.outcome = r.success ? "success" : "pushed_away";
    out.push_back(r);
  }
  return out;
}

// The independent check: a cell whose success differs from a 4-neighbour's, by patterns.
std::vector<int> NeighbourCheck(const Pattern& a, const Pattern& n) {
  std::vector<int> out;
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 5; ++x) {
      bool differs = false;
      for (const Pattern* p : {&a, &n}) {
        if (x > 0 && (*p)[y][x - 1] != (*p)[y][x]) differs = true;
        if (x < 4 && (*p)[y][x + 1] != (*p)[y][x]) differs = true;
        if (y > 0 && (*p)[y - 1][x] != (*p)[y][x]) differs = true;
        if (y < 4 && (*p)[y + 1][x] != (*p)[y][x]) differs = true;
      }
      if (differs) out.push_back(y * 5 + x);
    }
  }
  return out;
}

TEST(PoseTrackKeepTest, BoundaryCellsAreThoseANeighbourCheckFinds) {
  const SweepInfo info = Sweep();
  // Adaptive: a plus around the centre and a lone success in a corner; non-adaptive: the
  // centre only.
  const Pattern a{
      {{0, 0, 0, 0, 1}, {0, 0, 1, 0, 0}, {0, 1, 1, 1, 0}, {0, 0, 1, 0, 0}, {0, 0, 0, 0, 0}}};
  const Pattern n{
      {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 1, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}}};
  const std::vector<TrialRecord> records = RecordsOf(info, a, n);
  const std::vector<int> boundary = BoundaryCells(info.grid, records);
  EXPECT_EQ(boundary, NeighbourCheck(a, n));
  // Worked by hand from the two patterns (the cells none of whose 4-neighbours differ drop out).
  EXPECT_EQ(boundary, (std::vector<int>{2, 3, 4, 6, 7, 8, 9, 10, 11, 12, 13, 14, 16, 17, 18, 22}));

  // All the same: no boundary.
  const Pattern none{};
  EXPECT_TRUE(BoundaryCells(info.grid, RecordsOf(info, none, none)).empty());
}

TEST(PoseTrackKeepTest, NoneKeepsNothingAllEverythingBoundaryItsCellsAndTheChosenPair) {
  SweepInfo info = Sweep();
  info.id = 1;
  const Pattern a{
      {{0, 0, 0, 0, 0}, {0, 1, 1, 1, 0}, {0, 1, 1, 1, 0}, {0, 1, 1, 1, 0}, {0, 0, 0, 0, 0}}};
  const Pattern n{
      {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 1, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}}};
  const std::vector<TrialRecord> records = RecordsOf(info, a, n);
  EXPECT_TRUE(TracksToKeep(RecordTracks::kNone, info, records).empty());
  EXPECT_EQ(TracksToKeep(RecordTracks::kAll, info, records).size(), records.size());
  const std::vector<TrialSpec> kept = TracksToKeep(RecordTracks::kBoundary, info, records);
  const std::vector<int> boundary = NeighbourCheck(a, n);
  const TrialSpec chosen = ChooseTimeSeriesTrial(info, records);
  std::set<int> cells;
  for (const TrialSpec& s : kept) {
    const bool in_boundary = std::count(boundary.begin(), boundary.end(), s.cell_index) > 0;
    EXPECT_TRUE(in_boundary || s.cell_index == chosen.cell_index) << s.cell_index;
    cells.insert(s.cell_index);
  }
  // Both controllers of every kept cell (one trial per cell), the chosen cell among them.
  EXPECT_EQ(kept.size(), 2 * cells.size());
  EXPECT_EQ(cells.count(chosen.cell_index), 1u);
  for (int c : boundary) EXPECT_EQ(cells.count(c), 1u) << c;
  // The chosen trial of this map: an adaptive success whose twin failed, farthest out.
  EXPECT_EQ(chosen.controller, Controller::kAdaptive);
  EXPECT_NE(chosen.cell_index, 12);

  EXPECT_EQ(RecordTracksFromString("boundary"), RecordTracks::kBoundary);
  EXPECT_THAT(
      [] {
        try {
          (void)RecordTracksFromString("some");
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("'some' is unknown, expected 'all', 'boundary' or 'none'"));
}

}  // namespace
}  // namespace vsg::analysis
