#pragma once
/// @file
/// Designing a grasp plan for tolerance with the simulator in the loop (issue 16, DESIGN.md
/// "Modules": the search is analysis's, `vsgrasp plan --optimize-tolerance` composes it).
///
/// A table of design parameters (DesignParameter: name, SI unit, bounds, initial step,
/// resolution, and how a value is applied) spans the search space. Only plan parameters are
/// in it — what the planner is asked for (planner::PlanRequest, the plan is made again) or what
/// the plan carries (model::GraspPlan) — never a physical or simulation parameter; both
/// controllers always run the same plan. The objective of a point is the adaptive controller's
/// covered area (paper Fig. 5) on a coarse error grid refined at the success boundary
/// (GridSpec::refine_levels, analysis/refine.h), run by RunCoverage with the same seeds at every
/// point (TrialSeed depends only on the grid), so two points differ only by their plans; the
/// non-adaptive area of the same plan and trials is recorded beside it. The search itself is
/// NLopt's (S. G. Johnson, "The NLopt nonlinear-optimization package",
/// https://github.com/stevengj/nlopt), a derivative-free local method with bound constraints,
/// stopped by an evaluation count and a wall-clock budget.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/metrics.h"
#include "analysis/sweep.h"
#include "model/enum_names.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/object.h"
#include "planner/plan.h"
#include "sim/trial.h"

namespace vsg::analysis {

/// What a design parameter changes.
enum class DesignTarget {
  kRequest,  ///< a planner::PlanRequest field: the plan is made again (planner::PlanGrasp)
  kPlan,     ///< a field of the finished model::GraspPlan (no re-planning)
};
/// The names of DesignTarget in files and messages (model/enum_names.h).
inline constexpr auto kDesignTargetNames = model::MakeEnumTable<DesignTarget>({
    {DesignTarget::kRequest, "request"},
    {DesignTarget::kPlan, "plan"},
});

/// "request" or "plan".
[[nodiscard]] std::string_view ToString(DesignTarget target);

/// One row of the design table. Values are in the row's SI unit; Apply* clamp them into
/// [lower, upper] first. Exactly the pair of functions of the row's target is set.
struct DesignParameter {
  std::string name;          ///< e.g. "squeeze_m" (unique in a table)
  std::string unit;          ///< SI unit, e.g. "m", "N*m", "s", "m/s"
  std::string meaning;       ///< one line: what it sets and why the bounds are these
  double lower{0.0};         ///< smallest value (finite)
  double upper{0.0};         ///< largest value (finite, > lower)
  double initial_step{0.0};  ///< the optimizer's first step [unit] (> 0, ≤ upper − lower)
  double resolution{0.0};    ///< steps below this do not matter: the stopping tolerance (> 0)
  DesignTarget target{DesignTarget::kPlan};
  /// kRequest rows: set / read the value in a request.
  void (*apply_request)(planner::PlanRequest& request, double value){nullptr};
  double (*read_request)(const planner::PlanRequest& request){nullptr};
  /// kPlan rows: set / read the value in a plan. apply_plan may throw std::invalid_argument
  /// when the plan cannot take the value (the message names the parameter and the rule).
  void (*apply_plan)(model::GraspPlan& plan, double value){nullptr};
  double (*read_plan)(const model::GraspPlan& plan){nullptr};
};

/// What the bounds of the table depend on: the hand's torque sensing as the simulator models it
/// and the detector's filter.
struct DesignContext {
  /// σ of the white noise on the signal the detector differentiates or reads [N·m]: the joint
  /// torque sensor noise (sim::ActuatorConfig::torque_noise_N_m) with a momentum observer.
  double sensor_noise_N_m{0.005};
  /// True for model::TorqueSensing::kJointTorqueSensor (the detector's momentum observer),
  /// false for an external-torque estimate thresholded as it comes.
  bool momentum_observer{true};
  double filter_cutoff_Hz{50.0};    ///< the plan's contact-detection low-pass cutoff [Hz]
  double control_period_s{1.0e-3};  ///< the executor's period [s]
  /// The contact threshold's lower bound in σ of the filtered noise (issue 16: 5σ).
  double threshold_sigmas{5.0};
  /// The object's height on the table [m] (the contact height's bounds are fractions of it).
  double object_height_m{0.1};
  /// The planner's own standoff for the start plan [m] (PlanResult::placement.standoff_m): the
  /// standoff's bounds are ±30 mm about it.
  double start_standoff_m{0.17};
};

/// σ of the signal the contact detector thresholds (executor/contact_detector.h), from white
/// noise of σ per sample, after its first-order low-pass y ← y + α (r − y),
/// α = 1 − exp(−2π f_c Δt):
/// - momentum observer: r_k = (p_k − p_{k−1})/Δt − ½ (τ_k + τ_{k−1}), so the noise of r is
///   −½ (n_k + n_{k−1}) and y's variance is σ² α / 2: σ_f = σ √(α / 2);
/// - a thresholded estimate (r = its value): σ² α / (2 − α), σ_f = σ √(α / (2 − α)).
/// 50 Hz at 1 kHz: α = 0.2696, σ_f = 0.367 σ = 1.84e-3 N·m for σ = 0.005 N·m (the review
/// measured 1.7–2.0e-3 N·m on the filtered signal; tests/analysis checks it on the detector).
/// @throws std::invalid_argument for a non-positive or non-finite input.
[[nodiscard]] double CalcFilteredNoiseSigma(double sensor_noise_N_m, bool momentum_observer,
                                            double filter_cutoff_Hz, double control_period_s);

/// The design table, request rows first (the plan is made again), then plan rows:
///   contact_height_m       request  PlanRequest::placement.contact_height_m
///   pitch_rad              request  PlanRequest::placement.pitch_rad
///   standoff_m             request  PlanRequest::placement.standoff_m
///   preshape_clearance_m   request  PlanRequest::preshape_clearance_m
///   squeeze_m              plan     every thumb spring's rest length = its planned contact
///                                   chord − squeeze (the grip margin for shorter off-plan chords)
///   contact_threshold_N_m  plan     ContactDetection::threshold_N_m, from threshold_sigmas σ_f
///   closing_time_s         plan     the fingertip paths' duration (their times scaled)
///   engage_speed_m_per_s   plan     ThumbSpring::engage_speed_m_per_s of every thumb spring
/// Every bound and its reason is in the row's `meaning`.
/// @throws std::invalid_argument when CalcFilteredNoiseSigma does, or the threshold's lower
/// bound is not below its upper bound.
[[nodiscard]] std::vector<DesignParameter> MakeToleranceDesignTable(const DesignContext& context);

/// Checks a table: names unique and non-empty, bounds finite with lower < upper, steps and
/// resolutions positive and within the range, the target's two functions set and the other two
/// not. @throws std::invalid_argument naming the row and the rule.
void ValidateDesignTable(const std::vector<DesignParameter>& table);

/// Every value of `x` clamped into its row's bounds.
/// @throws std::invalid_argument if the sizes differ or a value is not finite.
[[nodiscard]] std::vector<double> ClampToBounds(const std::vector<DesignParameter>& table,
                                                const std::vector<double>& x);

/// `request` with every kRequest row of `x` applied (clamped). @throws as ClampToBounds.
[[nodiscard]] planner::PlanRequest ApplyToRequest(const std::vector<DesignParameter>& table,
                                                  const std::vector<double>& x,
                                                  planner::PlanRequest request);

/// `plan` with every kPlan row of `x` applied (clamped).
/// @throws as ClampToBounds, and what a row's apply_plan throws.
[[nodiscard]] model::GraspPlan ApplyToPlan(const std::vector<DesignParameter>& table,
                                           const std::vector<double>& x, model::GraspPlan plan);

/// The values a request and the plan made from it have, row by row, not clamped (so
/// ReadDesign(ApplyTo…(x)) = ClampToBounds(x) to rounding).
/// @throws std::invalid_argument when the plan has no thumb spring or no fingertip path, or a
/// placement field of a request row is unset (the search pins the planner's chosen placement,
/// PlanResult::placement, into the start request first).
[[nodiscard]] std::vector<double> ReadDesign(const std::vector<DesignParameter>& table,
                                             const planner::PlanRequest& request,
                                             const model::GraspPlan& plan);

/// NLopt's derivative-free local algorithms with bound constraints the search can use.
enum class SearchAlgorithm {
  kSbplx,       ///< NLOPT_LN_SBPLX: Rowan's Subplex (Nelder–Mead on subspaces)
  kNelderMead,  ///< NLOPT_LN_NELDERMEAD
  kBobyqa,      ///< NLOPT_LN_BOBYQA: Powell's quadratic trust-region model
  kCobyla,      ///< NLOPT_LN_COBYLA: Powell's linear approximations
};
/// The names of SearchAlgorithm in files, flags and messages (model/enum_names.h).
inline constexpr auto kSearchAlgorithmNames = model::MakeEnumTable<SearchAlgorithm>({
    {SearchAlgorithm::kSbplx, "LN_SBPLX"},
    {SearchAlgorithm::kNelderMead, "LN_NELDERMEAD"},
    {SearchAlgorithm::kBobyqa, "LN_BOBYQA"},
    {SearchAlgorithm::kCobyla, "LN_COBYLA"},
});

/// "LN_SBPLX", "LN_NELDERMEAD", "LN_BOBYQA", "LN_COBYLA" (NLopt's names without NLOPT_).
[[nodiscard]] std::string_view ToString(SearchAlgorithm algorithm);
/// Inverse of ToString. @throws std::invalid_argument naming the text and the accepted names.
[[nodiscard]] SearchAlgorithm SearchAlgorithmFromString(std::string_view text);

/// Settings of MaximizeDerivativeFree.
struct DriverSettings {
  SearchAlgorithm algorithm{SearchAlgorithm::kSbplx};
  int max_evaluations{40};  ///< objective calls that return a value (≥ 1)
  /// Per coordinate, same length as x0: bounds (lower < upper), the first step (> 0) and the
  /// absolute tolerance on x that ends the search (> 0).
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<double> initial_step;
  std::vector<double> xtol_abs;
};

/// The outcome of MaximizeDerivativeFree.
struct DriverResult {
  std::vector<double> best_x;  ///< the first point with the largest value (empty: none)
  double best_value{0.0};      ///< its value (valid when best_x is not empty)
  int evaluations{0};          ///< objective calls that returned a value
  /// NLopt's result code name ("NLOPT_MAXEVAL_REACHED", "NLOPT_XTOL_REACHED",
  /// "NLOPT_FORCED_STOP", …).
  std::string nlopt_result;
  bool stopped_by_objective{false};  ///< the objective returned std::nullopt
};

/// Returns the value to maximise at x, or std::nullopt to end the search (e.g. its budget is
/// spent; that call is not counted).
using DesignObjective = std::function<std::optional<double>(const std::vector<double>& x)>;

/// Maximises `objective` from `x0` (clamped into the bounds) with NLopt's `settings.algorithm`,
/// bounds, initial step and x tolerance, stopping after max_evaluations values or when the
/// objective returns std::nullopt. The best point is tracked here (strictly larger values
/// replace it, so the first of equal values is kept). An exception from the objective stops
/// NLopt (nlopt_force_stop; it never crosses NLopt's C frames) and is rethrown.
/// @throws std::invalid_argument for inconsistent settings (sizes, bounds, steps, tolerances,
/// max_evaluations < 1, a non-finite value returned); whatever the objective throws.
DriverResult MaximizeDerivativeFree(const DriverSettings& settings, const std::vector<double>& x0,
                                    const DesignObjective& objective);

/// NLopt's version as "2.7.1".
[[nodiscard]] std::string NloptVersion();

/// The simulator-in-the-loop search.
struct ToleranceSearchConfig {
  /// The coverage grid of every evaluation: ±40 mm in 10 mm cells, 1 seed per cell, one
  /// refinement level (a 20 mm coarse pass, then only the cells of the success boundary).
  GridSpec grid{0.04, 0.04, 0.01, {0.0}, 1, 1, 1};
  /// Subplex: it compares values only, so the area's steps of one cell (a piecewise-constant
  /// function of the plan) do not mislead it as they would a quadratic or linear model
  /// (BOBYQA, COBYLA), and it starts with n + 1 evaluations where BOBYQA needs 2n + 1.
  SearchAlgorithm algorithm{SearchAlgorithm::kSbplx};
  int max_evaluations{40};  ///< ≥ 1
  /// Wall-clock budget of the whole search [s] (> 0): no evaluation starts that the mean
  /// evaluation time says would end after it, and one still running at the budget is stopped
  /// after its trials in flight (recorded as "aborted", not counted).
  double budget_s{540.0};
  int jobs{1};             ///< threads for the trials of an evaluation (≥ 1)
  sim::TrialConfig trial;  ///< the simulation protocol (not searched)
  /// The results store of the evaluations (one sweep per evaluated plan); empty: a temporary
  /// file, removed at the end. An existing file is replaced.
  std::filesystem::path store_file;
  /// The search's starting values (table order, clamped); empty: the planner's own (ReadDesign
  /// of the base request and its plan).
  std::vector<double> start;

  /// @throws std::invalid_argument naming the field and the rule.
  void Validate() const;
};

/// One evaluated point.
struct DesignEvaluation {
  int index{0};           ///< 0 … (the start point is 0)
  std::vector<double> x;  ///< the applied (clamped) values, table order
  /// "ok" (simulated), "cached" (a plan evaluated before: its results reused), "no_plan" (the
  /// planner found none: both areas 0, `message` says why), "aborted" (stopped at the budget).
  std::string status{"ok"};
  std::string message;
  std::string plan_sha256;       ///< SHA-256 of the evaluated plan's JSON (empty: no plan)
  std::int64_t sweep_id{-1};     ///< its sweep in the store (−1: none)
  double adaptive_area_m2{0.0};  ///< the objective
  double non_adaptive_area_m2{0.0};
  ToleratedError adaptive_tolerated;
  ToleratedError non_adaptive_tolerated;
  int trials_run{0};        ///< trials simulated for this evaluation (0 when cached)
  int simulated_cells{0};   ///< cells with trials
  int inferred_cells{0};    ///< cells decided by the refinement without trials
  double wall_time_s{0.0};  ///< planning + simulation [s]
  /// Per plan finger, the achieved preshape clearance [m] (PlanResult::fingertip_clearance_m).
  std::vector<double> fingertip_clearance_m;
};

/// The search's progress (after every trial and every evaluation).
struct SearchProgress {
  int evaluations{0};  ///< finished evaluations (counted ones)
  int max_evaluations{0};
  int best_index{-1};  ///< −1: none yet
  double best_adaptive_area_m2{0.0};
  double best_non_adaptive_area_m2{0.0};
  double start_adaptive_area_m2{0.0};
  std::int64_t trials_done{0};  ///< trials of the running evaluation's current round
  std::int64_t trials_total{0};
  double elapsed_s{0.0};
  double budget_s{0.0};
  double rate_per_min{0.0};  ///< evaluations per minute
  double eta_s{0.0};         ///< to the end (max evaluations or budget, whichever first)
};

/// Receives search progress from one thread at a time.
class SearchProgressSink {
 public:
  virtual ~SearchProgressSink() = default;
  virtual void OnProgress(const SearchProgress& progress) = 0;
  /// After each finished evaluation (also cached, no_plan and aborted ones).
  virtual void OnEvaluation(const DesignEvaluation& evaluation, const SearchProgress& progress);
  virtual void OnFinish(const SearchProgress& progress) { OnProgress(progress); }
};

/// "eval 3/40  trials 12/25  best 14.0 cm² (non-adaptive 9.0) at #2, start 12.0  1.2 eval/min
/// ETA 4m10s".
[[nodiscard]] std::string FormatSearchProgress(const SearchProgress& progress);

/// What SearchToleranceDesign found.
struct ToleranceSearchResult {
  std::vector<DesignParameter> table;
  DesignContext context;
  std::vector<double> start_x;  ///< the start (clamped), = evaluations[0].x
  std::vector<DesignEvaluation> evaluations;
  int best_index{-1};  ///< the evaluation with the largest adaptive area (first of ties); −1: none
  /// The plan of best_index (the start plan when there is no measured evaluation).
  model::GraspPlan best_plan;
  planner::PlanResult start_result;  ///< the planner's result for the base request
  /// The base request with the start placement pinned (every evaluation's request starts here).
  planner::PlanRequest start_request;
  DriverResult driver;
  std::string stop_reason;  ///< why the search ended, in words
  double wall_time_s{0.0};
  std::filesystem::path store_file;  ///< empty when the store was temporary
};

/// Plans `object` with `hand` for `base_request`, pins the hand placement the planner chose
/// (PlanResult::placement: contact height, pitch, standoff, yaw) into the request, then
/// maximises the adaptive area over the design table (MakeToleranceDesignTable with the trial
/// config's noise and period, the start plan's filter, the object's height and the start
/// standoff) from the start point with MaximizeDerivativeFree (on [0, 1]-scaled coordinates). Every
/// evaluation plans again when a request row changed (a plan per request is kept), applies the plan
/// rows, and runs the refined coverage grid of `config.grid` with both controllers (RunCoverage,
/// pair tasks, config.jobs threads) into a sweep of the store; an identical plan (same SHA-256) is
/// not simulated twice. Progress goes to `progress`.
/// @throws std::invalid_argument for an invalid config or request, or when the base request
/// gives no plan (the message has the planner's status and reason); whatever the simulator
/// throws for a plan it rejects.
/// @note not real-time safe
[[nodiscard]] ToleranceSearchResult SearchToleranceDesign(const model::Hand& hand,
                                                          const model::Object& object,
                                                          const planner::PlanRequest& base_request,
                                                          const ToleranceSearchConfig& config,
                                                          SearchProgressSink* progress = nullptr);

/// The record of a search as JSON (schema "vsgrasp-tolerance-search/1"): software and NLopt
/// versions, hand and object, the algorithm and its settings, the grid and the seed rule, the
/// table (bounds, steps, resolutions, targets, start values), every evaluation (values in SI by
/// name, both areas, tolerated errors, trials, wall time, plan SHA-256, sweep id), the start and
/// the best evaluation, the stop reason, the wall time, the store, and `plan_file` /
/// `plan_file_sha256` when given (the written best plan).
[[nodiscard]] std::string SearchRecordJson(const ToleranceSearchResult& result,
                                           const ToleranceSearchConfig& config,
                                           const std::string& plan_file = {},
                                           const std::string& plan_file_sha256 = {});

}  // namespace vsg::analysis
