// The tolerance design search's parts: the NLopt driver on analytic objectives with known
// optima, the filtered-noise bound against the executor's own detector, and the design table
// (apply, clamp, read back) on the built-in 3-finger glue-stick plan.

#include "analysis/tolerance_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "executor/contact_detector.h"

// Runs `stmt` and expects an exception of `type` whose what() contains `text`.
#define EXPECT_THROWS_MESSAGE(stmt, type, text)                                   \
  do {                                                                            \
    try {                                                                         \
      stmt;                                                                       \
      ADD_FAILURE() << "no exception, expected one with: " << (text);             \
    } catch (const type& e) {                                                     \
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what(); \
    }                                                                             \
  } while (0)

namespace vsg::analysis {
namespace {

constexpr SearchAlgorithm kAll[] = {SearchAlgorithm::kSbplx, SearchAlgorithm::kNelderMead,
                                    SearchAlgorithm::kBobyqa, SearchAlgorithm::kCobyla};

DriverSettings Box3(SearchAlgorithm a, int max_evaluations) {
  DriverSettings s;
  s.algorithm = a;
  s.max_evaluations = max_evaluations;
  s.lower = {0.0, -1.0, 10.0};
  s.upper = {0.05, 1.0, 20.0};
  s.initial_step = {0.01, 0.3, 2.0};
  s.xtol_abs = {1e-6, 1e-5, 1e-4};
  return s;
}

// A concave quadratic with its maximum 3 at c (scaled per coordinate like the design table's
// mixed units).
double Quadratic(const std::vector<double>& x, const std::vector<double>& c) {
  const double scale[] = {0.01, 0.5, 3.0};
  double f = 3.0;
  for (std::size_t i = 0; i < 3; ++i) f -= std::pow((x[i] - c[i]) / scale[i], 2);
  return f;
}

TEST(ToleranceDriverTest, EveryAlgorithmFindsTheInteriorMaximumOfAQuadratic) {
  const std::vector<double> c = {0.031, -0.42, 16.5};
  for (SearchAlgorithm a : kAll) {
    int calls = 0;
    const DriverResult r =
        MaximizeDerivativeFree(Box3(a, 2000), {0.01, 0.5, 12.0}, [&](const std::vector<double>& x) {
          ++calls;
          return std::optional<double>(Quadratic(x, c));
        });
    SCOPED_TRACE(std::string(ToString(a)));
    ASSERT_EQ(r.best_x.size(), 3u);
    EXPECT_NEAR(r.best_x[0], 0.031, 1e-4);
    EXPECT_NEAR(r.best_x[1], -0.42, 5e-3);
    EXPECT_NEAR(r.best_x[2], 16.5, 3e-2);
    EXPECT_NEAR(r.best_value, 3.0, 1e-3);
    EXPECT_EQ(r.evaluations, calls);
    EXPECT_LT(r.evaluations, 2000);  // stopped by the x tolerance, not the count
    EXPECT_EQ(r.nlopt_result, "NLOPT_XTOL_REACHED");
  }
}

TEST(ToleranceDriverTest, AMaximumOutsideTheBoxEndsOnItsBound) {
  // c[0] = 0.09 lies beyond upper 0.05: the constrained maximum is at x0 = 0.05 exactly.
  const std::vector<double> c = {0.09, 0.2, 11.0};
  for (SearchAlgorithm a : kAll) {
    SCOPED_TRACE(std::string(ToString(a)));
    const DriverResult r =
        MaximizeDerivativeFree(Box3(a, 2000), {0.02, 0.0, 15.0}, [&](const std::vector<double>& x) {
          EXPECT_GE(x[0], 0.0);
          EXPECT_LE(x[0], 0.05);
          return std::optional<double>(Quadratic(x, c));
        });
    EXPECT_NEAR(r.best_x[0], 0.05, 1e-5);
    EXPECT_NEAR(r.best_x[1], 0.2, 5e-3);
    EXPECT_NEAR(r.best_x[2], 11.0, 3e-2);
  }
}

TEST(ToleranceDriverTest, SubplexReachesTheTopPlateauOfAPiecewiseConstantObjective) {
  // The coverage area is a sum of whole cells: model it as the quadratic floored to steps of
  // 0.5. The top step (value 3) holds exactly the points with Quadratic > 3 - 0.5... here the
  // floor of values in (2.5, 3] is 2.5, so the plateau is Quadratic >= 2.5: within 0.71 scale
  // units of c along one axis. Subplex, comparing values only, must end on it.
  const std::vector<double> c = {0.031, -0.42, 16.5};
  DriverSettings s = Box3(SearchAlgorithm::kSbplx, 300);
  const DriverResult r =
      MaximizeDerivativeFree(s, {0.01, 0.5, 12.0}, [&](const std::vector<double>& x) {
        return std::optional<double>(0.5 * std::floor(Quadratic(x, c) / 0.5));
      });
  EXPECT_EQ(r.best_value, 2.5);
  EXPECT_GE(Quadratic(r.best_x, c), 2.5);
}

TEST(ToleranceDriverTest, StopsAtTheEvaluationLimitAndKeepsTheFirstOfEqualValues) {
  int calls = 0;
  const DriverResult r = MaximizeDerivativeFree(Box3(SearchAlgorithm::kSbplx, 7), {0.02, 0.1, 14.0},
                                                [&](const std::vector<double>&) {
                                                  ++calls;
                                                  return std::optional<double>(1.0);
                                                });
  EXPECT_EQ(calls, 7);
  EXPECT_EQ(r.evaluations, 7);
  EXPECT_EQ(r.nlopt_result, "NLOPT_MAXEVAL_REACHED");
  // Every value equal: the start, the first point evaluated, stays the best.
  EXPECT_EQ(r.best_x, (std::vector<double>{0.02, 0.1, 14.0}));
}

TEST(ToleranceDriverTest, TheObjectiveEndsTheSearchWithNulloptAndItsExceptionsComeBack) {
  int calls = 0;
  const DriverResult r =
      MaximizeDerivativeFree(Box3(SearchAlgorithm::kSbplx, 50), {0.02, 0.1, 14.0},
                             [&](const std::vector<double>& x) -> std::optional<double> {
                               if (++calls == 4) return std::nullopt;
                               return -x[1] * x[1];
                             });
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(r.evaluations, 3);
  EXPECT_TRUE(r.stopped_by_objective);
  EXPECT_EQ(r.nlopt_result, "NLOPT_FORCED_STOP");

  calls = 0;
  EXPECT_THROWS_MESSAGE(
      (void)MaximizeDerivativeFree(Box3(SearchAlgorithm::kBobyqa, 50), {0.02, 0.1, 14.0},
                                   [&](const std::vector<double>&) -> std::optional<double> {
                                     if (++calls == 2) throw std::runtime_error("sim exploded");
                                     return 0.0;
                                   }),
      std::runtime_error, "sim exploded");
  EXPECT_EQ(calls, 2);
  EXPECT_THROWS_MESSAGE(
      (void)MaximizeDerivativeFree(
          Box3(SearchAlgorithm::kSbplx, 50), {0.02, 0.1, 14.0},
          [&](const std::vector<double>&) { return std::optional<double>(std::nan("")); }),
      std::invalid_argument, "non-finite");
}

TEST(ToleranceDriverTest, RejectsInconsistentSettings) {
  auto f = [](const std::vector<double>&) { return std::optional<double>(0.0); };
  DriverSettings s = Box3(SearchAlgorithm::kSbplx, 10);
  s.max_evaluations = 0;
  EXPECT_THROWS_MESSAGE((void)MaximizeDerivativeFree(s, {0.0, 0.0, 10.0}, f), std::invalid_argument,
                        "max_evaluations = 0");
  s = Box3(SearchAlgorithm::kSbplx, 10);
  s.upper.pop_back();
  EXPECT_THROWS_MESSAGE((void)MaximizeDerivativeFree(s, {0.0, 0.0, 10.0}, f), std::invalid_argument,
                        "upper has 2 values for 3 parameters");
  s = Box3(SearchAlgorithm::kSbplx, 10);
  s.lower[1] = 1.0;
  EXPECT_THROWS_MESSAGE((void)MaximizeDerivativeFree(s, {0.0, 0.0, 10.0}, f), std::invalid_argument,
                        "parameter 1: bounds");
  s = Box3(SearchAlgorithm::kSbplx, 10);
  s.xtol_abs[2] = 0.0;
  EXPECT_THROWS_MESSAGE((void)MaximizeDerivativeFree(s, {0.0, 0.0, 10.0}, f), std::invalid_argument,
                        "parameter 2: xtol_abs");
}

TEST(ToleranceDriverTest, AlgorithmNamesRoundTrip) {
  for (SearchAlgorithm a : kAll) EXPECT_EQ(SearchAlgorithmFromString(ToString(a)), a);
  EXPECT_THROWS_MESSAGE((void)SearchAlgorithmFromString("GN_DIRECT"), std::invalid_argument,
                        "'GN_DIRECT': expected LN_SBPLX, LN_NELDERMEAD, LN_BOBYQA or LN_COBYLA");
  EXPECT_EQ(NloptVersion().substr(0, 2), "2.");
}

// σ of the detector's filtered estimate with white noise on the measured torque and the finger
// at rest (momentum 0, no gravity), measured on one coordinate over 200 000 samples.
double MeasuredFilteredNoise(model::TorqueSensing kind, double sigma, double cutoff_Hz) {
  const datasets::LoadedHand loaded = datasets::LoadHand("dlr-hit-ii");
  const model::Hand& hand = loaded.hand;
  executor::ContactDetectionConfig c;
  c.threshold_N_m = model::HandVector::Constant(hand.num_coordinates(), 1e9);
  c.filter_cutoff_Hz = cutoff_Hz;
  c.min_duration_s = 0.0;
  executor::ContactDetector detector(hand, c, kind, {0});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  const int n = hand.num_coordinates();
  const model::HandVector zero = model::HandVector::Zero(n);
  const model::HandVector q = 0.5 * (hand.lower_limits() + hand.upper_limits());
  model::HandVector tau = zero;
  double sum = 0.0, sum2 = 0.0;
  int count = 0;
  for (int k = 0; k < 201000; ++k) {
    tau[0] = noise(rng);
    detector.Update(1e-3 * k, q, zero, zero, tau, zero);
    if (k < 1000) continue;  // the filter's start
    const double y = detector.tau_ext_N_m()[0];
    sum += y;
    sum2 += y * y;
    ++count;
  }
  const double mean = sum / count;
  return std::sqrt(sum2 / count - mean * mean);
}

TEST(FilteredNoiseTest, MatchesTheExecutorsDetectorForBothTorqueKinds) {
  // α = 1 − exp(−2π·50·0.001) = 0.2695973; σ√(α/2) = 0.3671494 σ; σ√(α/(2 − α)) = 0.3947155 σ.
  EXPECT_NEAR(CalcFilteredNoiseSigma(0.005, true, 50.0, 1e-3), 0.005 * 0.3671494, 1e-9);
  EXPECT_NEAR(CalcFilteredNoiseSigma(0.005, false, 50.0, 1e-3), 0.005 * 0.3947155, 1e-9);
  for (double cutoff : {20.0, 50.0, 100.0}) {
    SCOPED_TRACE(cutoff);
    EXPECT_NEAR(MeasuredFilteredNoise(model::TorqueSensing::kJointTorqueSensor, 0.005, cutoff) /
                    CalcFilteredNoiseSigma(0.005, true, cutoff, 1e-3),
                1.0, 0.02);
    EXPECT_NEAR(MeasuredFilteredNoise(model::TorqueSensing::kExternalEstimate, 0.005, cutoff) /
                    CalcFilteredNoiseSigma(0.005, false, cutoff, 1e-3),
                1.0, 0.02);
  }
  EXPECT_THROWS_MESSAGE((void)CalcFilteredNoiseSigma(0.0, true, 50.0, 1e-3), std::invalid_argument,
                        "sensor_noise_N_m = 0 must be finite and > 0");
}

// The built-in 3-finger glue-stick plan and a request.
struct Fixture {
  Fixture() {
    request.placement.contact_height_m = 0.06;
    request.placement.pitch_rad = -0.35;
    request.placement.standoff_m = 0.165;
  }
  model::GraspPlan plan = datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top").plan;
  planner::PlanRequest request;  // the placement pinned as the search pins it
  std::vector<DesignParameter> table = MakeToleranceDesignTable(DesignContext{});
};

int Row(const std::vector<DesignParameter>& table, const std::string& name) {
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no row " << name;
  return 0;
}

double Chord(const model::GraspPlan& plan, int finger) {
  return (plan.fingers[0].approach_path.back().p_H_m -
          plan.fingers[static_cast<std::size_t>(finger)].approach_path.back().p_H_m)
      .norm();
}

TEST(ToleranceDesignTableTest, RowsRequestFirstWithTheThresholdBoundFromTheFilteredNoise) {
  const Fixture f;
  ASSERT_EQ(f.table.size(), 8u);
  EXPECT_NO_THROW(ValidateDesignTable(f.table));
  const char* names[] = {"contact_height_m",     "pitch_rad",           "standoff_m",
                         "preshape_clearance_m", "squeeze_m",           "contact_threshold_N_m",
                         "closing_time_s",       "engage_speed_m_per_s"};
  for (std::size_t i = 0; i < f.table.size(); ++i) {
    EXPECT_EQ(f.table[i].name, names[i]);
    EXPECT_EQ(f.table[i].target, i < 4 ? DesignTarget::kRequest : DesignTarget::kPlan);
  }
  // The placement's bounds: 20-80 % of the object's height (DesignContext: 0.1 m) and ±30 mm
  // about the start standoff (0.17 m).
  EXPECT_DOUBLE_EQ(f.table[0].lower, 0.02);
  EXPECT_DOUBLE_EQ(f.table[0].upper, 0.08);
  EXPECT_DOUBLE_EQ(f.table[1].lower, -std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(f.table[2].lower, 0.14);
  EXPECT_DOUBLE_EQ(f.table[2].upper, 0.20);
  const DesignParameter& th =
      f.table[static_cast<std::size_t>(Row(f.table, "contact_threshold_N_m"))];
  // 5 × 0.005 × √(α/2), α = 1 − exp(−π/10).
  const double alpha = 1.0 - std::exp(-std::numbers::pi / 10.0);
  EXPECT_DOUBLE_EQ(th.lower, 5.0 * 0.005 * std::sqrt(alpha / 2.0));
  EXPECT_NEAR(th.lower, 0.00918, 1e-5);
  EXPECT_EQ(th.upper, 0.03);
  EXPECT_EQ(th.unit, "N*m");
  // A noise whose 5σ_f reaches the upper bound leaves no range.
  DesignContext loud;
  loud.sensor_noise_N_m = 0.02;
  EXPECT_THROWS_MESSAGE((void)MakeToleranceDesignTable(loud), std::invalid_argument,
                        "is not below its upper bound 0.03 N*m");
}

TEST(ToleranceDesignTableTest, AppliesEveryRowWithExactValues) {
  const Fixture f;
  const double t0 = f.plan.fingers[0].approach_path.back().t_s;
  std::vector<double> x(f.table.size());
  x[static_cast<std::size_t>(Row(f.table, "contact_height_m"))] = 0.047;
  x[static_cast<std::size_t>(Row(f.table, "pitch_rad"))] = 0.3;
  x[static_cast<std::size_t>(Row(f.table, "standoff_m"))] = 0.181;
  x[static_cast<std::size_t>(Row(f.table, "preshape_clearance_m"))] = 0.021;
  x[static_cast<std::size_t>(Row(f.table, "squeeze_m"))] = 0.017;
  x[static_cast<std::size_t>(Row(f.table, "contact_threshold_N_m"))] = 0.0123;
  x[static_cast<std::size_t>(Row(f.table, "closing_time_s"))] = 1.3;
  x[static_cast<std::size_t>(Row(f.table, "engage_speed_m_per_s"))] = 0.07;

  const planner::PlanRequest r = ApplyToRequest(f.table, x, f.request);
  EXPECT_EQ(r.preshape_clearance_m, 0.021);
  EXPECT_EQ(r.placement.contact_height_m, 0.047);
  EXPECT_EQ(r.placement.pitch_rad, 0.3);
  EXPECT_EQ(r.placement.standoff_m, 0.181);
  EXPECT_FALSE(r.placement.yaw_rad.has_value());  // not a row: left as it was
  EXPECT_EQ(r.min_back_off_m, 0.008);             // already below the clearance
  const model::GraspPlan p = ApplyToPlan(f.table, x, f.plan);
  ASSERT_EQ(p.thumb_springs.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(p.thumb_springs[i].rest_length_m, Chord(f.plan, static_cast<int>(i) + 1) - 0.017);
    EXPECT_EQ(p.thumb_springs[i].engage_speed_m_per_s, 0.07);
    EXPECT_EQ(p.thumb_springs[i].stiffness_N_per_m, f.plan.thumb_springs[i].stiffness_N_per_m);
  }
  EXPECT_EQ(p.contact_detection.threshold_N_m, 0.0123);
  EXPECT_EQ(p.contact_detection.filter_cutoff_Hz, f.plan.contact_detection.filter_cutoff_Hz);
  for (std::size_t fi = 0; fi < p.fingers.size(); ++fi) {
    const auto& a = f.plan.fingers[fi].approach_path;
    const auto& b = p.fingers[fi].approach_path;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_NEAR(b[k].t_s, a[k].t_s * 1.3 / t0, 1e-15);
      EXPECT_EQ(b[k].p_H_m, a[k].p_H_m);  // the path itself unchanged
    }
  }
  EXPECT_EQ(p.fingers[0].approach_path.back().t_s, 1.3);
  // Nothing but the design rows changed: undoing them by hand gives the plan back.
  model::GraspPlan back = p;
  back.contact_detection = f.plan.contact_detection;
  back.thumb_springs = f.plan.thumb_springs;
  for (std::size_t fi = 0; fi < p.fingers.size(); ++fi) {
    back.fingers[fi].approach_path = f.plan.fingers[fi].approach_path;
  }
  EXPECT_EQ(model::ToJson(back), model::ToJson(f.plan));
  // The plan stays valid for the simulator.
  EXPECT_NO_THROW((void)model::GraspPlanFromJson(model::ToJson(p), "applied"));
}

TEST(ToleranceDesignTableTest, ClampsIntoTheBoundsAndReadsBack) {
  const Fixture f;
  std::vector<double> below(f.table.size()), above(f.table.size());
  for (std::size_t i = 0; i < f.table.size(); ++i) {
    below[i] = f.table[i].lower - 1.0;
    above[i] = f.table[i].upper + 1.0;
  }
  for (const auto& [x, bound] : {std::pair{below, 0}, std::pair{above, 1}}) {
    const std::vector<double> c = ClampToBounds(f.table, x);
    for (std::size_t i = 0; i < f.table.size(); ++i) {
      EXPECT_EQ(c[i], bound == 0 ? f.table[i].lower : f.table[i].upper) << f.table[i].name;
    }
    const std::vector<double> read =
        ReadDesign(f.table, ApplyToRequest(f.table, x, f.request), ApplyToPlan(f.table, x, f.plan));
    for (std::size_t i = 0; i < f.table.size(); ++i) {
      EXPECT_NEAR(read[i], c[i], 1e-15) << f.table[i].name;
    }
  }
  // The built-in plan's own values read as they are written in it.
  const std::vector<double> own = ReadDesign(f.table, f.request, f.plan);
  EXPECT_EQ(own[static_cast<std::size_t>(Row(f.table, "preshape_clearance_m"))], 0.035);
  EXPECT_NEAR(own[static_cast<std::size_t>(Row(f.table, "squeeze_m"))],
              Chord(f.plan, 1) - f.plan.thumb_springs[0].rest_length_m, 0.0);
  EXPECT_EQ(own[static_cast<std::size_t>(Row(f.table, "contact_threshold_N_m"))],
            f.plan.contact_detection.threshold_N_m);
  EXPECT_EQ(own[static_cast<std::size_t>(Row(f.table, "engage_speed_m_per_s"))],
            f.plan.thumb_springs[0].engage_speed_m_per_s);
}

TEST(ToleranceDesignTableTest, RejectsWhatAPlanCannotTake) {
  const Fixture f;
  std::vector<double> x = ReadDesign(f.table, f.request, f.plan);
  x[static_cast<std::size_t>(Row(f.table, "contact_threshold_N_m"))] =
      std::numeric_limits<double>::infinity();
  EXPECT_THROWS_MESSAGE((void)ApplyToPlan(f.table, x, f.plan), std::invalid_argument,
                        "contact_threshold_N_m = inf is not finite");
  EXPECT_THROWS_MESSAGE((void)ClampToBounds(f.table, {0.1}), std::invalid_argument,
                        "1 values for 8 parameters");
  // A squeeze longer than the chord (outside the table's bounds, so through the row itself).
  model::GraspPlan p = f.plan;
  EXPECT_THROWS_MESSAGE(
      f.table[static_cast<std::size_t>(Row(f.table, "squeeze_m"))].apply_plan(p, 0.2),
      std::invalid_argument, "longer than the");
}

TEST(ToleranceDesignTableTest, AnUnpinnedPlacementCannotBeRead) {
  const Fixture f;
  planner::PlanRequest free;  // the planner's own search of the placement
  EXPECT_THROWS_MESSAGE((void)ReadDesign(f.table, free, f.plan), std::invalid_argument,
                        "contact_height_m: the request's placement does not set it");
}

TEST(ToleranceDesignTableTest, ValidateNamesTheRowAndTheRule) {
  const Fixture f;
  std::vector<DesignParameter> t = f.table;
  t[5].name = t[4].name;
  EXPECT_THROWS_MESSAGE(ValidateDesignTable(t), std::invalid_argument,
                        "row 5 'squeeze_m': name used twice");
  t = f.table;
  t[1].upper = t[1].lower;
  EXPECT_THROWS_MESSAGE(ValidateDesignTable(t), std::invalid_argument, "lower < upper");
  t = f.table;
  t[2].resolution = 1.0;
  EXPECT_THROWS_MESSAGE(ValidateDesignTable(t), std::invalid_argument,
                        "resolution 1 must be in (0, initial_step]");
  t = f.table;
  t[4].apply_request = t[0].apply_request;
  EXPECT_THROWS_MESSAGE(ValidateDesignTable(t), std::invalid_argument,
                        "a plan row needs exactly its apply and read functions");
}

TEST(ToleranceSearchConfigTest, ValidateNamesTheField) {
  ToleranceSearchConfig c;
  EXPECT_NO_THROW(c.Validate());
  c.budget_s = 0.0;
  EXPECT_THROWS_MESSAGE(c.Validate(), std::invalid_argument, "budget_s = 0 must be finite and > 0");
  c = {};
  c.jobs = 0;
  EXPECT_THROWS_MESSAGE(c.Validate(), std::invalid_argument, "jobs = 0 must be >= 1");
  c = {};
  c.max_evaluations = 0;
  EXPECT_THROWS_MESSAGE(c.Validate(), std::invalid_argument, "max_evaluations = 0");
}

TEST(SearchProgressTest, FormatsEvaluationsBestRateAndEta) {
  SearchProgress p;
  p.evaluations = 3;
  p.max_evaluations = 40;
  p.best_index = 2;
  p.best_adaptive_area_m2 = 14e-4;
  p.best_non_adaptive_area_m2 = 9e-4;
  p.start_adaptive_area_m2 = 12e-4;
  p.trials_done = 12;
  p.trials_total = 50;
  p.elapsed_s = 150.0;
  p.budget_s = 540.0;
  p.rate_per_min = 1.2;
  p.eta_s = 250.0;
  EXPECT_EQ(FormatSearchProgress(p),
            "eval 3/40  trials 12/50  best 14.0 cm2 (non-adaptive 9.0) at #2, start 12.0  "
            "1.20 eval/min  2m30s of 9m00s  ETA 4m10s");
}

}  // namespace
}  // namespace vsg::analysis

namespace vsg::analysis {
namespace {

// The search pins the placement the planner chose into the start request. Planning that
// request again gives a solved grasp at exactly that placement (pitch and standoff exact, height
// and yaw within the request's tolerances). It need not be the start grasp itself: the free
// search re-checks a feasible grasp at the pitch of the longest predicted fingertip travel, and
// at a pinned pitch other contacts can rank first; so the search evaluates the planner's own
// start plan at its start point (analysis/tolerance_design.cc seeds its plan cache with it) and
// re-plans only when a request row moves.
TEST(ToleranceDesignPinTest, ThePinnedPlacementPlansAGraspAtThatPlacement) {
  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject object = datasets::LoadObject("glue-stick");
  planner::PlanRequest r;
  r.fingers = planner::FingerForm::kThree;
  r.approach = model::Approach::kTop;
  r.timeout_s = 60.0;
  const planner::PlanResult free = planner::PlanGrasp(hand.hand, object.object, r);
  ASSERT_EQ(free.status, planner::PlanStatus::kSolved) << free.message;
  r.placement.contact_height_m = free.placement.contact_height_m;
  r.placement.pitch_rad = free.placement.pitch_rad;
  r.placement.standoff_m = free.placement.standoff_m;
  r.placement.yaw_rad = free.placement.yaw_rad;
  const planner::PlanResult pinned = planner::PlanGrasp(hand.hand, object.object, r);
  ASSERT_EQ(pinned.status, planner::PlanStatus::kSolved) << pinned.message;
  EXPECT_NEAR(pinned.placement.pitch_rad, free.placement.pitch_rad, 1e-9);
  EXPECT_NEAR(pinned.placement.standoff_m, free.placement.standoff_m, 1e-9);
  EXPECT_NEAR(pinned.placement.contact_height_m, free.placement.contact_height_m,
              r.placement.height_tolerance_m + 1e-9);
  EXPECT_NEAR(std::remainder(pinned.placement.yaw_rad - free.placement.yaw_rad, 2 * std::numbers::pi), 0.0,
              r.placement.angle_tolerance_rad + 1e-9);
}

}  // namespace
}  // namespace vsg::analysis
