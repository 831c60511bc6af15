#include "analysis/tolerance_design.h"

#include <nlopt.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "analysis/coverage.h"
#include "analysis/results_store.h"
#include "analysis/runner.h"
#include "analysis/scene.h"
#include "analysis/sim_trial.h"
#include "model/format.h"
#include "model/sha256.h"
#include "planner/springs.h"

namespace vsg::analysis {
namespace internal {
namespace {

using Clock = std::chrono::steady_clock;

// The thumb spring's planned chord [m]: the distance of the thumb's and the finger's sphere
// centres where their approach paths end (at the planned contacts).
double ContactChord(const model::GraspPlan& plan, const model::ThumbSpring& spring) {
  if (plan.fingers.empty() || plan.fingers.front().approach_path.empty()) {
    throw std::invalid_argument("squeeze_m: the plan has no thumb approach path");
  }
  for (const model::PlannedFinger& f : plan.fingers) {
    if (f.name != spring.finger) continue;
    if (f.approach_path.empty()) {
      throw std::invalid_argument("squeeze_m: finger '" + f.name + "' has no approach path");
    }
    return (plan.fingers.front().approach_path.back().p_H_m - f.approach_path.back().p_H_m).norm();
  }
  throw std::invalid_argument("squeeze_m: thumb spring to '" + spring.finger +
                              "' names no finger of the plan");
}

void ApplySqueeze(model::GraspPlan& plan, double squeeze_m) {
  for (model::ThumbSpring& s : plan.thumb_springs) {
    const double chord = ContactChord(plan, s);
    const double rest = chord - squeeze_m;
    if (!(rest > 0.0)) {
      throw std::invalid_argument("squeeze_m = " + model::FormatG(squeeze_m) +
                                  " m: longer than the " + model::FormatG(chord) +
                                  " m contact chord of thumb-" + s.finger +
                                  " (the rest length must stay > 0)");
    }
    s.rest_length_m = rest;
  }
}

double ReadSqueeze(const model::GraspPlan& plan) {
  if (plan.thumb_springs.empty())
    throw std::invalid_argument("squeeze_m: the plan has no thumb spring");
  const model::ThumbSpring& s = plan.thumb_springs.front();
  return ContactChord(plan, s) - s.rest_length_m;
}

void ApplyThreshold(model::GraspPlan& plan, double v) { plan.contact_detection.threshold_N_m = v; }
double ReadThreshold(const model::GraspPlan& plan) { return plan.contact_detection.threshold_N_m; }

double ReadClosingTime(const model::GraspPlan& plan) {
  double t = 0.0;
  for (const model::PlannedFinger& f : plan.fingers) {
    if (f.approach_path.empty()) {
      throw std::invalid_argument("closing_time_s: finger '" + f.name + "' has no approach path");
    }
    t = std::max(t, f.approach_path.back().t_s);
  }
  return t;
}

void ApplyClosingTime(model::GraspPlan& plan, double closing_s) {
  const double now = ReadClosingTime(plan);
  if (!(now > 0.0)) {
    throw std::invalid_argument("closing_time_s: the plan's fingertip paths do not move in time");
  }
  const double scale = closing_s / now;
  for (model::PlannedFinger& f : plan.fingers) {
    const bool longest = f.approach_path.back().t_s == now;
    for (model::PathPoint& p : f.approach_path) p.t_s *= scale;
    // The longest path ends exactly at the asked time, whatever the rounding of the product.
    if (longest) f.approach_path.back().t_s = closing_s;
  }
}

void ApplyEngage(model::GraspPlan& plan, double v) {
  for (model::ThumbSpring& s : plan.thumb_springs) s.engage_speed_m_per_s = v;
}
double ReadEngage(const model::GraspPlan& plan) {
  if (plan.thumb_springs.empty()) {
    throw std::invalid_argument("engage_speed_m_per_s: the plan has no thumb spring");
  }
  return plan.thumb_springs.front().engage_speed_m_per_s;
}

double Pinned(const std::optional<double>& v, const char* name) {
  if (!v) {
    throw std::invalid_argument(std::string(name) +
                                ": the request's placement does not set it (pin the planner's "
                                "chosen placement first)");
  }
  return *v;
}
void ApplyContactHeight(planner::PlanRequest& r, double v) { r.placement.contact_height_m = v; }
double ReadContactHeight(const planner::PlanRequest& r) {
  return Pinned(r.placement.contact_height_m, "contact_height_m");
}
void ApplyPitch(planner::PlanRequest& r, double v) { r.placement.pitch_rad = v; }
double ReadPitch(const planner::PlanRequest& r) {
  return Pinned(r.placement.pitch_rad, "pitch_rad");
}
void ApplyStandoff(planner::PlanRequest& r, double v) { r.placement.standoff_m = v; }
double ReadStandoff(const planner::PlanRequest& r) {
  return Pinned(r.placement.standoff_m, "standoff_m");
}

void ApplyPreshapeClearance(planner::PlanRequest& r, double v) {
  r.preshape_clearance_m = v;
  r.min_back_off_m = std::min(r.min_back_off_m, v);
}
double ReadPreshapeClearance(const planner::PlanRequest& r) { return r.preshape_clearance_m; }

const char* NloptResultName(nlopt_result r) {
  switch (r) {
    case NLOPT_FAILURE:
      return "NLOPT_FAILURE";
    case NLOPT_INVALID_ARGS:
      return "NLOPT_INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY:
      return "NLOPT_OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED:
      return "NLOPT_ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP:
      return "NLOPT_FORCED_STOP";
    case NLOPT_SUCCESS:
      return "NLOPT_SUCCESS";
    case NLOPT_STOPVAL_REACHED:
      return "NLOPT_STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED:
      return "NLOPT_FTOL_REACHED";
    case NLOPT_XTOL_REACHED:
      return "NLOPT_XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED:
      return "NLOPT_MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED:
      return "NLOPT_MAXTIME_REACHED";
    default:
      return "NLOPT_UNKNOWN";
  }
}

nlopt_algorithm ToNlopt(SearchAlgorithm a) {
  switch (a) {
    case SearchAlgorithm::kSbplx:
      return NLOPT_LN_SBPLX;
    case SearchAlgorithm::kNelderMead:
      return NLOPT_LN_NELDERMEAD;
    case SearchAlgorithm::kBobyqa:
      return NLOPT_LN_BOBYQA;
    case SearchAlgorithm::kCobyla:
      return NLOPT_LN_COBYLA;
  }
  return NLOPT_LN_SBPLX;
}

// What the NLopt callback needs; exceptions are caught here and rethrown after nlopt_optimize.
struct DriverState {
  const DesignObjective* objective = nullptr;
  DriverResult* result = nullptr;
  int max_evaluations = 0;
  nlopt_opt opt = nullptr;
  std::exception_ptr error;
};

double NloptObjective(unsigned n, const double* x, double* grad, void* data) {
  auto* state = static_cast<DriverState*>(data);
  (void)grad;  // derivative-free algorithms only: NLopt passes no gradient
  try {
    if (state->result->evaluations >= state->max_evaluations) {
      nlopt_force_stop(state->opt);
      return -std::numeric_limits<double>::infinity();
    }
    const std::vector<double> point(x, x + n);
    const std::optional<double> value = (*state->objective)(point);
    if (!value) {
      state->result->stopped_by_objective = true;
      nlopt_force_stop(state->opt);
      return -std::numeric_limits<double>::infinity();
    }
    if (!std::isfinite(*value)) {
      throw std::invalid_argument("search: the objective returned a non-finite value " +
                                  model::FormatG(*value));
    }
    ++state->result->evaluations;
    if (state->result->best_x.empty() || *value > state->result->best_value) {
      state->result->best_x = point;
      state->result->best_value = *value;
    }
    return *value;
  } catch (...) {
    state->error = std::current_exception();
    nlopt_force_stop(state->opt);
    return -std::numeric_limits<double>::infinity();
  }
}

// Removes an SQLite file and its companions.
void RemoveStore(const std::filesystem::path& file) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(file.string() + suffix, ec);
  }
}

// Thrown by the trial functions once the budget is spent.
struct BudgetSpent : std::runtime_error {
  BudgetSpent() : std::runtime_error("search: the wall-clock budget is spent") {}
};

// Forwards RunCoverage's trial progress into the search progress.
class TrialProgressAdapter final : public ProgressSink {
 public:
  TrialProgressAdapter(SearchProgressSink* sink, SearchProgress* progress, Clock::time_point start)
      : sink_(sink), progress_(progress), start_(start) {}
  void OnProgress(const Progress& p) override {
    if (sink_ == nullptr) return;
    progress_->trials_done = p.done;
    progress_->trials_total = p.total;
    progress_->elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    sink_->OnProgress(*progress_);
  }
  void OnFinish(const Progress& p) override { OnProgress(p); }

 private:
  SearchProgressSink* sink_;
  SearchProgress* progress_;
  Clock::time_point start_;
};

std::string JsonOptional(const std::optional<double>& v) {
  return v ? JsonNumber(*v) : std::string("null");
}

std::string ToleratedJson(const ToleratedError& t) {
  return "{\"plus_x_m\": " + JsonOptional(t.plus_x_m) +
         ", \"minus_x_m\": " + JsonOptional(t.minus_x_m) +
         ", \"plus_y_m\": " + JsonOptional(t.plus_y_m) +
         ", \"minus_y_m\": " + JsonOptional(t.minus_y_m) + "}";
}

std::string ValuesJson(const std::vector<DesignParameter>& table, const std::vector<double>& x) {
  std::string out = "{";
  for (std::size_t i = 0; i < table.size() && i < x.size(); ++i) {
    out += (i ? ", " : "") + JsonString(table[i].name) + ": " + JsonNumber(x[i]);
  }
  return out + "}";
}

std::string EvaluationJson(const std::vector<DesignParameter>& table, const DesignEvaluation& e) {
  std::ostringstream o;
  o << "{\"index\": " << e.index << ", \"status\": " << JsonString(e.status)
    << ", \"parameters\": " << ValuesJson(table, e.x)
    << ", \"adaptive_area_m2\": " << JsonNumber(e.adaptive_area_m2)
    << ", \"non_adaptive_area_m2\": " << JsonNumber(e.non_adaptive_area_m2)
    << ", \"adaptive_tolerated\": " << ToleratedJson(e.adaptive_tolerated)
    << ", \"non_adaptive_tolerated\": " << ToleratedJson(e.non_adaptive_tolerated)
    << ", \"trials_run\": " << e.trials_run << ", \"simulated_cells\": " << e.simulated_cells
    << ", \"inferred_cells\": " << e.inferred_cells
    << ", \"wall_time_s\": " << JsonNumber(e.wall_time_s)
    << ", \"plan_sha256\": " << JsonString(e.plan_sha256) << ", \"sweep_id\": " << e.sweep_id
    << ", \"fingertip_clearance_m\": [";
  for (std::size_t i = 0; i < e.fingertip_clearance_m.size(); ++i) {
    o << (i ? ", " : "") << JsonNumber(e.fingertip_clearance_m[i]);
  }
  o << "], \"message\": " << JsonString(e.message) << "}";
  return o.str();
}

}  // namespace
}  // namespace internal

std::string_view ToString(DesignTarget target) { return kDesignTargetNames.Name(target); }

double CalcFilteredNoiseSigma(double sensor_noise_N_m, bool momentum_observer,
                              double filter_cutoff_Hz, double control_period_s) {
  return planner::CalcFilteredNoise(sensor_noise_N_m, filter_cutoff_Hz, control_period_s,
                                    momentum_observer);
}

std::vector<DesignParameter> MakeToleranceDesignTable(const DesignContext& c) {
  if (!std::isfinite(c.threshold_sigmas) || !(c.threshold_sigmas > 0.0)) {
    throw std::invalid_argument("design table: threshold_sigmas = " +
                                model::FormatG(c.threshold_sigmas) + " must be finite and > 0");
  }
  const double sigma_f = CalcFilteredNoiseSigma(c.sensor_noise_N_m, c.momentum_observer,
                                                c.filter_cutoff_Hz, c.control_period_s);
  const double threshold_min = c.threshold_sigmas * sigma_f;
  constexpr double kThresholdMax = 0.03;
  if (!(threshold_min < kThresholdMax)) {
    throw std::invalid_argument("design table: the contact threshold's lower bound " +
                                model::FormatG(threshold_min) + " N*m (" +
                                model::FormatG(c.threshold_sigmas) +
                                " sigma_f of the filtered "
                                "noise) is not below its upper bound 0.03 N*m");
  }
  if (!std::isfinite(c.object_height_m) || !(c.object_height_m > 0.0) ||
      !std::isfinite(c.start_standoff_m)) {
    throw std::invalid_argument(
        "design table: object_height_m = " + model::FormatG(c.object_height_m) +
        " must be finite and > 0, "
        "start_standoff_m = " +
        model::FormatG(c.start_standoff_m) + " finite");
  }
  std::vector<DesignParameter> t;
  // Request rows (the plan is made again): the hand placement, then the preshape.
  {
    DesignParameter p;
    p.name = "contact_height_m";
    p.unit = "m";
    p.meaning =
        "PlanRequest::placement.contact_height_m, the grasp centre's height above the table; "
        "20 % to 80 % of the object's height (the fingertip spheres on its side, clear of the "
        "table and the top edge; the planner rejects what collides)";
    p.lower = 0.2 * c.object_height_m;
    p.upper = 0.8 * c.object_height_m;
    p.initial_step = 0.15 * c.object_height_m;
    p.resolution = 0.001;
    p.target = DesignTarget::kRequest;
    p.apply_request = &internal::ApplyContactHeight;
    p.read_request = &internal::ReadContactHeight;
    t.push_back(p);
  }
  {
    DesignParameter p;
    p.name = "pitch_rad";
    p.unit = "rad";
    p.meaning =
        "PlanRequest::placement.pitch_rad, the hand's pitch about the grasp frame's y; -45 to "
        "+45 deg, the planner's own range about the centroid axis";
    p.lower = -std::numbers::pi / 4;
    p.upper = std::numbers::pi / 4;
    p.initial_step = 0.2;
    p.resolution = 0.01;
    p.target = DesignTarget::kRequest;
    p.apply_request = &internal::ApplyPitch;
    p.read_request = &internal::ReadPitch;
    t.push_back(p);
  }
  {
    DesignParameter p;
    p.name = "standoff_m";
    p.unit = "m";
    p.meaning =
        "PlanRequest::placement.standoff_m, the hand frame's origin back from the grasp centre "
        "along the approach; +-30 mm about the planner's own choice (the fingertips' reach "
        "along the approach between stretched and curled fingers is of that order; the planner "
        "keeps placements within its 4 mm workspace voxel, so steps below 2 mm do not matter)";
    p.lower = c.start_standoff_m - 0.03;
    p.upper = c.start_standoff_m + 0.03;
    p.initial_step = 0.01;
    p.resolution = 0.002;
    p.target = DesignTarget::kRequest;
    p.apply_request = &internal::ApplyStandoff;
    p.read_request = &internal::ReadStandoff;
    t.push_back(p);
  }
  {
    DesignParameter p;
    p.name = "preshape_clearance_m";
    p.unit = "m";
    p.meaning =
        "PlanRequest::preshape_clearance_m, how far each fingertip starts from its contact "
        "(as far as joint limits and links allow); 10 mm (above the planner's 8 mm shortest "
        "back-off) to 60 mm (the paper's 120 mm opening is about 35 mm per side)";
    p.lower = 0.010;
    p.upper = 0.060;
    p.initial_step = 0.010;
    p.resolution = 0.001;
    p.target = DesignTarget::kRequest;
    p.apply_request = &internal::ApplyPreshapeClearance;
    p.read_request = &internal::ReadPreshapeClearance;
    t.push_back(p);
  }
  // Plan rows.
  {
    DesignParameter p;
    p.name = "squeeze_m";
    p.unit = "m";
    p.meaning =
        "every thumb spring's rest length = its planned contact chord - squeeze, so the grip "
        "K * squeeze holds when an off-plan object gives a shorter chord; 5 mm (1.1 N at "
        "220 N/m, half the planner's 2.2 N) to 30 mm (6.6 N, below the 11 N the planner "
        "estimates a fingertip can press)";
    p.lower = 0.005;
    p.upper = 0.030;
    p.initial_step = 0.008;
    p.resolution = 0.0005;
    p.apply_plan = &internal::ApplySqueeze;
    p.read_plan = &internal::ReadSqueeze;
    t.push_back(p);
  }
  {
    DesignParameter p;
    p.name = "contact_threshold_N_m";
    p.unit = "N*m";
    p.meaning = "ContactDetection::threshold_N_m; from " + model::FormatG(c.threshold_sigmas) +
                " sigma of the filtered noise (" + model::FormatG(sigma_f) +
                " N*m: no detection on noise alone) to 0.03 N*m (above the planner's 5 sigma "
                "of the raw noise, 0.025, whose detection lags the touch by 0.3-0.8 s)";
    p.lower = threshold_min;
    p.upper = kThresholdMax;
    p.initial_step = 0.008;
    p.resolution = 0.0005;
    p.apply_plan = &internal::ApplyThreshold;
    p.read_plan = &internal::ReadThreshold;
    t.push_back(p);
  }
  {
    DesignParameter p;
    p.name = "closing_time_s";
    p.unit = "s";
    p.meaning =
        "duration of the fingertip paths preshape -> contacts (their times scaled, the "
        "smooth profile kept); 0.4 s to 2.0 s, leaving 1 s of the trial's 3 s grasp timeout "
        "for the springs and the completion";
    p.lower = 0.4;
    p.upper = 2.0;
    p.initial_step = 0.4;
    p.resolution = 0.05;
    p.apply_plan = &internal::ApplyClosingTime;
    p.read_plan = &internal::ReadClosingTime;
    t.push_back(p);
  }
  {
    DesignParameter p;
    p.name = "engage_speed_m_per_s";
    p.unit = "m/s";
    p.meaning =
        "ThumbSpring::engage_speed_m_per_s of every thumb spring; 0 (the paper's law, the "
        "rest length l0 at once) to 0.15 m/s (3 x the planner's 0.05 m/s fingertip speed)";
    p.lower = 0.0;
    p.upper = 0.15;
    p.initial_step = 0.05;
    p.resolution = 0.005;
    p.apply_plan = &internal::ApplyEngage;
    p.read_plan = &internal::ReadEngage;
    t.push_back(p);
  }
  ValidateDesignTable(t);
  return t;
}

void ValidateDesignTable(const std::vector<DesignParameter>& table) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const DesignParameter& p = table[i];
    const std::string row = "design table row " + std::to_string(i) + " '" + p.name + "': ";
    if (p.name.empty()) throw std::invalid_argument(row + "empty name");
    if (!names.insert(p.name).second) throw std::invalid_argument(row + "name used twice");
    if (p.unit.empty()) throw std::invalid_argument(row + "no unit");
    if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !(p.lower < p.upper)) {
      throw std::invalid_argument(row + "bounds [" + model::FormatG(p.lower) + ", " +
                                  model::FormatG(p.upper) + "] must be finite with lower < upper");
    }
    const double range = p.upper - p.lower;
    if (!(p.initial_step > 0.0) || !(p.initial_step <= range)) {
      throw std::invalid_argument(row + "initial_step " + model::FormatG(p.initial_step) +
                                  " must be in (0, upper - lower]");
    }
    if (!(p.resolution > 0.0) || !(p.resolution <= p.initial_step)) {
      throw std::invalid_argument(row + "resolution " + model::FormatG(p.resolution) +
                                  " must be in (0, initial_step]");
    }
    const bool request = p.target == DesignTarget::kRequest;
    const bool request_fns = p.apply_request != nullptr && p.read_request != nullptr;
    const bool plan_fns = p.apply_plan != nullptr && p.read_plan != nullptr;
    const bool any_request = p.apply_request != nullptr || p.read_request != nullptr;
    const bool any_plan = p.apply_plan != nullptr || p.read_plan != nullptr;
    if (request ? !(request_fns && !any_plan) : !(plan_fns && !any_request)) {
      throw std::invalid_argument(row + "a " + std::string(ToString(p.target)) +
                                  " row needs exactly its apply and read functions");
    }
  }
}

std::vector<double> ClampToBounds(const std::vector<DesignParameter>& table,
                                  const std::vector<double>& x) {
  if (x.size() != table.size()) {
    throw std::invalid_argument("design point: " + std::to_string(x.size()) + " values for " +
                                std::to_string(table.size()) + " parameters");
  }
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument("design point: " + table[i].name + " = " + model::FormatG(x[i]) +
                                  " is not finite");
    }
    out[i] = std::clamp(x[i], table[i].lower, table[i].upper);
  }
  return out;
}

planner::PlanRequest ApplyToRequest(const std::vector<DesignParameter>& table,
                                    const std::vector<double>& x, planner::PlanRequest request) {
  const std::vector<double> v = ClampToBounds(table, x);
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].target == DesignTarget::kRequest) table[i].apply_request(request, v[i]);
  }
  return request;
}

model::GraspPlan ApplyToPlan(const std::vector<DesignParameter>& table,
                             const std::vector<double>& x, model::GraspPlan plan) {
  const std::vector<double> v = ClampToBounds(table, x);
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (table[i].target == DesignTarget::kPlan) table[i].apply_plan(plan, v[i]);
  }
  return plan;
}

std::vector<double> ReadDesign(const std::vector<DesignParameter>& table,
                               const planner::PlanRequest& request, const model::GraspPlan& plan) {
  std::vector<double> x;
  x.reserve(table.size());
  for (const DesignParameter& p : table) {
    x.push_back(p.target == DesignTarget::kRequest ? p.read_request(request) : p.read_plan(plan));
  }
  return x;
}

std::string_view ToString(SearchAlgorithm a) { return kSearchAlgorithmNames.Name(a); }

SearchAlgorithm SearchAlgorithmFromString(std::string_view text) {
  if (const std::optional<SearchAlgorithm> a = kSearchAlgorithmNames.Find(text)) return *a;
  throw std::invalid_argument("search algorithm '" + std::string(text) +
                              "': expected LN_SBPLX, LN_NELDERMEAD, LN_BOBYQA or LN_COBYLA");
}

std::string NloptVersion() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
}

DriverResult MaximizeDerivativeFree(const DriverSettings& s, const std::vector<double>& x0,
                                    const DesignObjective& objective) {
  const std::size_t n = x0.size();
  if (n == 0) throw std::invalid_argument("search: no parameters");
  if (s.max_evaluations < 1) {
    throw std::invalid_argument("search: max_evaluations = " + std::to_string(s.max_evaluations) +
                                " must be >= 1");
  }
  for (const auto& [name, v] :
       {std::pair<const char*, const std::vector<double>*>{"lower", &s.lower},
        {"upper", &s.upper},
        {"initial_step", &s.initial_step},
        {"xtol_abs", &s.xtol_abs}}) {
    if (v->size() != n) {
      throw std::invalid_argument(std::string("search: ") + name + " has " +
                                  std::to_string(v->size()) + " values for " + std::to_string(n) +
                                  " parameters");
    }
  }
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = "search: parameter " + std::to_string(i) + ": ";
    if (!std::isfinite(s.lower[i]) || !std::isfinite(s.upper[i]) || !(s.lower[i] < s.upper[i])) {
      throw std::invalid_argument(at + "bounds must be finite with lower < upper");
    }
    if (!std::isfinite(s.initial_step[i]) || !(s.initial_step[i] > 0.0)) {
      throw std::invalid_argument(at + "initial_step must be finite and > 0");
    }
    if (!std::isfinite(s.xtol_abs[i]) || !(s.xtol_abs[i] > 0.0)) {
      throw std::invalid_argument(at + "xtol_abs must be finite and > 0");
    }
    if (!std::isfinite(x0[i])) throw std::invalid_argument(at + "the start is not finite");
    x[i] = std::clamp(x0[i], s.lower[i], s.upper[i]);
  }

  DriverResult result;
  nlopt_opt opt = nlopt_create(internal::ToNlopt(s.algorithm), static_cast<unsigned>(n));
  if (opt == nullptr) throw std::runtime_error("search: nlopt_create failed");
  internal::DriverState state;
  state.objective = &objective;
  state.result = &result;
  state.max_evaluations = s.max_evaluations;
  state.opt = opt;
  nlopt_result code = NLOPT_SUCCESS;
  bool ok = nlopt_set_lower_bounds(opt, s.lower.data()) == NLOPT_SUCCESS &&
            nlopt_set_upper_bounds(opt, s.upper.data()) == NLOPT_SUCCESS &&
            nlopt_set_max_objective(opt, &internal::NloptObjective, &state) == NLOPT_SUCCESS &&
            nlopt_set_maxeval(opt, s.max_evaluations) == NLOPT_SUCCESS &&
            nlopt_set_xtol_abs(opt, s.xtol_abs.data()) == NLOPT_SUCCESS &&
            nlopt_set_initial_step(opt, s.initial_step.data()) == NLOPT_SUCCESS;
  if (ok) {
    double f = 0.0;
    code = nlopt_optimize(opt, x.data(), &f);
  }
  nlopt_destroy(opt);
  if (!ok) throw std::invalid_argument("search: NLopt rejected the settings");
  if (state.error) std::rethrow_exception(state.error);
  result.nlopt_result = internal::NloptResultName(code);
  return result;
}

void ToleranceSearchConfig::Validate() const {
  grid.Validate();
  if (max_evaluations < 1) {
    throw std::invalid_argument(
        "tolerance search: max_evaluations = " + std::to_string(max_evaluations) + " must be >= 1");
  }
  if (!std::isfinite(budget_s) || !(budget_s > 0.0)) {
    throw std::invalid_argument("tolerance search: budget_s = " + model::FormatG(budget_s) +
                                " must be finite and > 0");
  }
  if (jobs < 1) {
    throw std::invalid_argument("tolerance search: jobs = " + std::to_string(jobs) +
                                " must be >= 1");
  }
  trial.Validate();
}

void SearchProgressSink::OnEvaluation(const DesignEvaluation& evaluation,
                                      const SearchProgress& progress) {
  (void)evaluation;
  OnProgress(progress);
}

std::string FormatSearchProgress(const SearchProgress& p) {
  char b[256];
  std::ostringstream o;
  std::snprintf(b, sizeof b, "eval %d/%d", p.evaluations, p.max_evaluations);
  o << b;
  if (p.trials_total > 0 && p.trials_done < p.trials_total) {
    o << "  trials " << p.trials_done << "/" << p.trials_total;
  }
  if (p.best_index >= 0) {
    std::snprintf(b, sizeof b, "  best %.1f cm2 (non-adaptive %.1f) at #%d, start %.1f",
                  1e4 * p.best_adaptive_area_m2, 1e4 * p.best_non_adaptive_area_m2, p.best_index,
                  1e4 * p.start_adaptive_area_m2);
    o << b;
  }
  std::snprintf(b, sizeof b, "  %.2f eval/min", p.rate_per_min);
  o << b << "  " << FormatDuration(p.elapsed_s) << " of " << FormatDuration(p.budget_s);
  if (p.eta_s > 0.0) o << "  ETA " << FormatDuration(p.eta_s);
  return o.str();
}

ToleranceSearchResult SearchToleranceDesign(const model::Hand& hand, const model::Object& object,
                                            const planner::PlanRequest& base_request,
                                            const ToleranceSearchConfig& config,
                                            SearchProgressSink* sink) {
  using internal::Clock;
  config.Validate();
  base_request.Validate();
  const Clock::time_point start = Clock::now();
  const Clock::time_point deadline = start + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(config.budget_s));
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };

  ToleranceSearchResult result;
  result.start_result = planner::PlanGrasp(hand, object, base_request);
  if (result.start_result.status != planner::PlanStatus::kSolved || !result.start_result.plan) {
    throw std::invalid_argument("tolerance search: the planner found no start plan (" +
                                std::string(planner::ToString(result.start_result.status)) +
                                "): " + result.start_result.message);
  }
  const model::GraspPlan& start_plan = *result.start_result.plan;
  result.best_plan = start_plan;
  // Pin the planner's chosen placement: the start request then plans the start plan again.
  planner::PlanRequest& pinned = result.start_request;
  pinned = base_request;
  pinned.placement.contact_height_m = result.start_result.placement.contact_height_m;
  pinned.placement.pitch_rad = result.start_result.placement.pitch_rad;
  pinned.placement.standoff_m = result.start_result.placement.standoff_m;
  pinned.placement.yaw_rad = result.start_result.placement.yaw_rad;
  {
    double z_min = std::numeric_limits<double>::infinity();
    double z_max = -z_min;
    for (const Eigen::Vector3d& v : object.mesh.vertices) {
      z_min = std::min(z_min, v.z());
      z_max = std::max(z_max, v.z());
    }
    result.context.object_height_m = z_max - z_min;
  }
  result.context.start_standoff_m = result.start_result.placement.standoff_m;
  // The noise the threshold must clear: the simulated sensors' σ, or for a hand that estimates
  // its external torque the estimate's measured peak at rest its traits give (taken as a σ:
  // conservative).
  result.context.momentum_observer =
      config.trial.torque_kind.value_or(hand.traits().torque_sensing) ==
      model::TorqueSensing::kJointTorqueSensor;
  result.context.sensor_noise_N_m = result.context.momentum_observer
                                        ? config.trial.plant.actuator.torque_noise_N_m
                                        : hand.traits().torque_noise_N_m;
  result.context.filter_cutoff_Hz = start_plan.contact_detection.filter_cutoff_Hz;
  result.context.control_period_s = config.trial.plant.control_period_s;
  result.table = MakeToleranceDesignTable(result.context);
  const std::vector<DesignParameter>& table = result.table;
  result.start_x = ClampToBounds(
      table, config.start.empty() ? ReadDesign(table, pinned, start_plan) : config.start);

  // The store: one sweep per evaluated plan.
  const bool temporary = config.store_file.empty();
  const std::filesystem::path store_file =
      temporary ? std::filesystem::temp_directory_path() /
                      ("vsgrasp-tolerance-" + std::to_string(::getpid()) + "-" +
                       std::to_string(start.time_since_epoch().count()) + ".sqlite")
                : config.store_file;
  internal::RemoveStore(store_file);
  if (!temporary) result.store_file = store_file;

  // Plans per request values (re-planning only when a request row changed).
  std::map<std::vector<double>, planner::PlanResult> plans;
  plans.emplace(
      [&] {
        std::vector<double> key;
        for (std::size_t i = 0; i < table.size(); ++i) {
          if (table[i].target == DesignTarget::kRequest) {
            key.push_back(table[i].read_request(pinned));
          }
        }
        return key;
      }(),
      result.start_result);
  // SHA-256 of a plan without its rationale → the evaluation that simulated it.
  std::map<std::string, std::size_t> by_sha;
  std::vector<model::GraspPlan> evaluated_plans;

  SearchProgress progress;
  progress.max_evaluations = config.max_evaluations;
  progress.budget_s = config.budget_s;
  double simulated_wall_s = 0.0;
  int simulated_evaluations = 0;
  auto update_rates = [&] {
    progress.elapsed_s = elapsed();
    progress.rate_per_min =
        progress.elapsed_s > 0.0 ? 60.0 * progress.evaluations / progress.elapsed_s : 0.0;
    const double left_budget = std::max(0.0, config.budget_s - progress.elapsed_s);
    const double mean = simulated_evaluations > 0 ? simulated_wall_s / simulated_evaluations : 0.0;
    const double left_evals =
        mean > 0.0 ? (config.max_evaluations - progress.evaluations) * mean : left_budget;
    progress.eta_s = std::min(left_budget, left_evals);
  };
  internal::TrialProgressAdapter trial_progress(sink, &progress, start);

  auto evaluate = [&](const std::vector<double>& x_in) -> std::optional<double> {
    const double mean = simulated_evaluations > 0 ? simulated_wall_s / simulated_evaluations : 0.0;
    if (!result.evaluations.empty() && elapsed() + mean > config.budget_s) {
      result.stop_reason = "wall-clock budget: the next evaluation (about " + FormatDuration(mean) +
                           ") would end after the " + FormatDuration(config.budget_s) + " budget";
      return std::nullopt;
    }
    const Clock::time_point t0 = Clock::now();
    DesignEvaluation e;
    e.index = static_cast<int>(result.evaluations.size());
    e.x = ClampToBounds(table, x_in);
    const planner::PlanRequest request = ApplyToRequest(table, e.x, pinned);
    std::vector<double> key;
    for (std::size_t i = 0; i < table.size(); ++i) {
      if (table[i].target == DesignTarget::kRequest) key.push_back(e.x[i]);
    }
    auto it = plans.find(key);
    if (it == plans.end()) it = plans.emplace(key, planner::PlanGrasp(hand, object, request)).first;
    const planner::PlanResult& planned = it->second;
    std::optional<double> value;
    if (planned.status != planner::PlanStatus::kSolved || !planned.plan) {
      e.status = "no_plan";
      e.message =
          "planner: " + std::string(planner::ToString(planned.status)) + ": " + planned.message;
      evaluated_plans.push_back(start_plan);
      value = 0.0;
    } else {
      e.fingertip_clearance_m = planned.fingertip_clearance_m;
      model::GraspPlan plan;
      std::string json;
      try {
        plan = ApplyToPlan(table, e.x, *planned.plan);
        json = model::ToJson(plan);
      } catch (const std::invalid_argument& err) {
        e.status = "no_plan";
        e.message = std::string("the plan cannot take these values: ") + err.what();
      }
      evaluated_plans.push_back(plan);
      if (e.status == "no_plan") {
        value = 0.0;
      } else {
        e.plan_sha256 = model::Sha256Hex(json);
        // Plans that differ only in their explanation behave alike: one simulation.
        model::GraspPlan silent = plan;
        silent.rationale.clear();
        const std::string behaviour = model::Sha256Hex(model::ToJson(silent));
        const auto seen = by_sha.find(behaviour);
        if (seen != by_sha.end()) {
          const DesignEvaluation& before = result.evaluations[seen->second];
          e.status = "cached";
          e.message = "behaves as the plan of evaluation #" + std::to_string(before.index) +
                      " (equal but for the rationale text): its results";
          e.sweep_id = before.sweep_id;
          e.adaptive_area_m2 = before.adaptive_area_m2;
          e.non_adaptive_area_m2 = before.non_adaptive_area_m2;
          e.adaptive_tolerated = before.adaptive_tolerated;
          e.non_adaptive_tolerated = before.non_adaptive_tolerated;
          e.simulated_cells = before.simulated_cells;
          e.inferred_cells = before.inferred_cells;
          value = e.adaptive_area_m2;
        } else {
          SweepInfo info;
          info.plan_sha256 = e.plan_sha256;
          info.grid = config.grid;
          info.software_version = std::string(SoftwareVersion());
          info.plan_json = json;
          info.scene_json = MakeSceneJson(plan, object, config.grid);
          {
            ResultsStore store(store_file);
            e.sweep_id = store.CreateSweep(info);
          }
          const SimTrialRunner runner(hand, object, plan, e.plan_sha256, config.trial);
          auto check = [&] {
            if (Clock::now() > deadline) throw internal::BudgetSpent();
          };
          try {
            const CoverageRunSummary run = RunCoverage(
                store_file, e.sweep_id,
                [&](const TrialSpec& s) {
                  check();
                  return runner.Run(s);
                },
                [&](const TrialSpec& s) {
                  check();
                  return runner.RunPair(s);
                },
                config.jobs, &trial_progress);
            (void)run;
          } catch (const internal::BudgetSpent&) {
            e.status = "aborted";
            e.message = "stopped at the wall-clock budget; its finished trials are in the store";
          }
          const std::vector<TrialRecord> records = ResultsStore(store_file).LoadTrials(e.sweep_id);
          e.trials_run = static_cast<int>(records.size());
          if (e.status == "ok") {
            const CoverageReport report = CalcCoverage(config.grid, records, 0);
            e.adaptive_area_m2 = report.adaptive.area_m2;
            e.non_adaptive_area_m2 = report.non_adaptive.area_m2;
            e.adaptive_tolerated = report.adaptive.tolerated;
            e.non_adaptive_tolerated = report.non_adaptive.tolerated;
            e.inferred_cells = report.adaptive.inferred_cells;
            const YawLayer layer = MakeYawLayer(config.grid, 0, "tolerance search");
            e.simulated_cells = layer.cells - e.inferred_cells;
            by_sha.emplace(behaviour, result.evaluations.size());
            value = e.adaptive_area_m2;
          }
        }
      }
    }
    e.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (e.status == "ok") {
      simulated_wall_s += e.wall_time_s;
      ++simulated_evaluations;
    }
    if (value) {
      ++progress.evaluations;
      const bool better =
          result.best_index < 0 ||
          e.adaptive_area_m2 >
              result.evaluations[static_cast<std::size_t>(result.best_index)].adaptive_area_m2;
      if (e.status != "no_plan" && better) {
        result.best_index = e.index;
        result.best_plan = evaluated_plans.back();
        progress.best_index = e.index;
        progress.best_adaptive_area_m2 = e.adaptive_area_m2;
        progress.best_non_adaptive_area_m2 = e.non_adaptive_area_m2;
      }
      if (e.index == 0) progress.start_adaptive_area_m2 = e.adaptive_area_m2;
    } else {
      result.stop_reason = "wall-clock budget: evaluation #" + std::to_string(e.index) +
                           " was stopped at " + FormatDuration(config.budget_s);
    }
    progress.trials_done = 0;
    progress.trials_total = 0;
    update_rates();
    result.evaluations.push_back(e);
    if (sink != nullptr) sink->OnEvaluation(result.evaluations.back(), progress);
    return value;
  };

  // NLopt works on u in [0, 1]^n, x = lower + u (upper − lower): the rows' units differ by
  // orders of magnitude (N·m against s), and Subplex orders its subspaces by step magnitudes.
  DriverSettings settings;
  settings.algorithm = config.algorithm;
  settings.max_evaluations = config.max_evaluations;
  std::vector<double> u0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const DesignParameter& p = table[i];
    const double range = p.upper - p.lower;
    settings.lower.push_back(0.0);
    settings.upper.push_back(1.0);
    settings.initial_step.push_back(p.initial_step / range);
    settings.xtol_abs.push_back(p.resolution / range);
    u0.push_back((result.start_x[i] - p.lower) / range);
  }
  auto evaluate_u = [&](const std::vector<double>& u) {
    std::vector<double> x(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) {
      // The ends exactly at the bounds (no rounding of lower + 1 · range).
      x[i] = u[i] >= 1.0   ? table[i].upper
             : u[i] <= 0.0 ? table[i].lower
                           : table[i].lower + u[i] * (table[i].upper - table[i].lower);
    }
    // The start exactly as read (no round trip through u).
    if (result.evaluations.empty()) x = result.start_x;
    return evaluate(x);
  };
  try {
    result.driver = MaximizeDerivativeFree(settings, u0, evaluate_u);
  } catch (...) {
    if (temporary) internal::RemoveStore(store_file);
    throw;
  }
  if (result.stop_reason.empty()) {
    const std::string& r = result.driver.nlopt_result;
    if (r == "NLOPT_MAXEVAL_REACHED" || result.driver.evaluations >= config.max_evaluations) {
      result.stop_reason =
          "evaluation limit: " + std::to_string(config.max_evaluations) + " evaluations";
    } else if (r == "NLOPT_XTOL_REACHED") {
      result.stop_reason =
          "converged: the steps fell below every parameter's resolution (NLopt xtol_abs)";
    } else {
      result.stop_reason = "NLopt ended with " + r;
    }
  }
  if (temporary) internal::RemoveStore(store_file);
  result.wall_time_s = elapsed();
  update_rates();
  progress.eta_s = 0.0;
  if (sink != nullptr) sink->OnFinish(progress);
  return result;
}

std::string SearchRecordJson(const ToleranceSearchResult& r, const ToleranceSearchConfig& c,
                             const std::string& plan_file, const std::string& plan_file_sha256) {
  using internal::EvaluationJson;
  std::ostringstream o;
  const model::GraspPlan& start_plan = *r.start_result.plan;
  o << "{\n  \"schema\": \"vsgrasp-tolerance-search/1\",\n";
  o << "  \"software_version\": " << JsonString(std::string(SoftwareVersion())) << ",\n";
  o << "  \"hand\": " << JsonString(start_plan.hand.name) << ",\n";
  o << "  \"object\": " << JsonString(start_plan.object.name) << ",\n";
  o << "  \"approach\": " << JsonString(std::string(ToString(start_plan.approach))) << ",\n";
  o << "  \"fingers\": " << start_plan.fingers.size() << ",\n";
  o << "  \"objective\": \"maximise the adaptive controller's covered area [m^2] on the refined "
       "coverage grid; the non-adaptive area of the same plan and trials is recorded\",\n";
  o << "  \"algorithm\": {\"library\": \"NLopt\", \"nlopt_version\": " << JsonString(NloptVersion())
    << ", \"name\": " << JsonString(std::string(ToString(c.algorithm)))
    << ", \"max_evaluations\": " << c.max_evaluations
    << ", \"budget_s\": " << JsonNumber(c.budget_s) << ", \"jobs\": " << c.jobs
    << ", \"coordinates\": \"u in [0, 1] per parameter, x = lower + u (upper - lower); "
       "NLopt's initial step and xtol_abs are the ones below divided by (upper - lower)\""
    << ", \"initial_step\": {";
  for (std::size_t i = 0; i < r.table.size(); ++i) {
    o << (i ? ", " : "") << JsonString(r.table[i].name) << ": "
      << JsonNumber(r.table[i].initial_step);
  }
  o << "}, \"xtol_abs\": {";
  for (std::size_t i = 0; i < r.table.size(); ++i) {
    o << (i ? ", " : "") << JsonString(r.table[i].name) << ": "
      << JsonNumber(r.table[i].resolution);
  }
  o << "}, \"nlopt_result\": " << JsonString(r.driver.nlopt_result) << "},\n";
  o << "  \"grid\": " << GridJson(c.grid) << ",\n";
  o << "  \"seeds\": {\"base_seed\": " << c.grid.base_seed
    << ", \"rule\": \"trial seed = SplitMix64(base_seed + (cell_index << 32 | trial_index)), the "
       "same for every evaluation and both controllers\"},\n";
  o << "  \"context\": {\"sensor_noise_N_m\": " << JsonNumber(r.context.sensor_noise_N_m)
    << ", \"momentum_observer\": " << (r.context.momentum_observer ? "true" : "false")
    << ", \"filter_cutoff_Hz\": " << JsonNumber(r.context.filter_cutoff_Hz)
    << ", \"control_period_s\": " << JsonNumber(r.context.control_period_s)
    << ", \"threshold_sigmas\": " << JsonNumber(r.context.threshold_sigmas)
    << ", \"object_height_m\": " << JsonNumber(r.context.object_height_m)
    << ", \"start_standoff_m\": " << JsonNumber(r.context.start_standoff_m)
    << ", \"start_yaw_rad\": " << JsonNumber(r.start_result.placement.yaw_rad)
    << ", \"filtered_noise_N_m\": "
    << JsonNumber(CalcFilteredNoiseSigma(r.context.sensor_noise_N_m, r.context.momentum_observer,
                                         r.context.filter_cutoff_Hz, r.context.control_period_s))
    << "},\n";
  o << "  \"parameters\": [\n";
  for (std::size_t i = 0; i < r.table.size(); ++i) {
    const DesignParameter& p = r.table[i];
    o << "    {\"name\": " << JsonString(p.name) << ", \"unit\": " << JsonString(p.unit)
      << ", \"target\": " << JsonString(std::string(ToString(p.target)))
      << ", \"lower\": " << JsonNumber(p.lower) << ", \"upper\": " << JsonNumber(p.upper)
      << ", \"initial_step\": " << JsonNumber(p.initial_step)
      << ", \"resolution\": " << JsonNumber(p.resolution)
      << ", \"start\": " << JsonNumber(r.start_x[i]) << ", \"meaning\": " << JsonString(p.meaning)
      << "}" << (i + 1 < r.table.size() ? "," : "") << "\n";
  }
  o << "  ],\n  \"evaluations\": [\n";
  for (std::size_t i = 0; i < r.evaluations.size(); ++i) {
    o << "    " << EvaluationJson(r.table, r.evaluations[i])
      << (i + 1 < r.evaluations.size() ? "," : "") << "\n";
  }
  o << "  ],\n";
  o << "  \"start\": "
    << (r.evaluations.empty() ? "null" : EvaluationJson(r.table, r.evaluations[0])) << ",\n";
  o << "  \"best_index\": " << r.best_index << ",\n";
  o << "  \"best\": "
    << (r.best_index >= 0
            ? EvaluationJson(r.table, r.evaluations[static_cast<std::size_t>(r.best_index)])
            : std::string("null"))
    << ",\n";
  o << "  \"stop_reason\": " << JsonString(r.stop_reason) << ",\n";
  o << "  \"wall_time_s\": " << JsonNumber(r.wall_time_s) << ",\n";
  o << "  \"store\": " << (r.store_file.empty() ? "null" : JsonString(r.store_file.string()));
  if (!plan_file.empty()) o << ",\n  \"plan_file\": " << JsonString(plan_file);
  if (!plan_file_sha256.empty()) o << ",\n  \"plan_file_sha256\": " << JsonString(plan_file_sha256);
  o << "\n}\n";
  return o.str();
}

}  // namespace vsg::analysis
