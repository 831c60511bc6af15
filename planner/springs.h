#pragma once
/// @file
/// Virtual-spring parameters from the grasp geometry (DESIGN.md "Coverage"; Chen, Ott and Lii,
/// eq. 2–4 thumb springs, eq. 8–10 collision springs), the fingertip effective mass they damp,
/// and the contact-detection threshold from the torque-sensor noise.
///
/// - Thumb spring rest length: l₀ = d − F/K, d the thumb–finger sphere-centre distance at the
///   planned contacts; at the contacts the spring then pulls the two fingertips together with
///   F = K (d − l₀), the wanted grip force.
/// - Damping: either a fixed D (the paper: 100 N·s/m thumb springs, 80 N·s/m collision springs)
///   or D = 2 ζ √(K m_eff) from a damping ratio ζ and the effective mass along the spring,
///   m_eff = (1/m_a + 1/m_b)⁻¹ with m_x = 1 / (uᵀ J M⁻¹ Jᵀ u) the fingertip's operational-space
///   mass along u (O. Khatib, "A unified approach for motion and force control of robot
///   manipulators: the operational space formulation", IEEE J. Robot. Autom. 1987, eq. 51).
/// - Collision-spring safe distance: l_safe = 2 r + margin, r the fingertip-sphere radius.
/// - Contact threshold: k_σ · σ_f, σ_f the noise of the signal the executor thresholds: the
///   torque-sensor noise σ after its momentum observer's first-order filter (CalcFilteredNoise).
///   k_σ · σ of the raw noise (0.025 N·m for 5 × 0.005) was ≈ 14 σ_f and needed a fingertip
///   force of 0.32–0.37 N, twice what slides the 40 g glue stick.

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/hand.h"
#include "model/kinematics.h"
#include "model/types.h"

namespace vsg::planner {

/// How the hand senses torque: model::TorqueSensing, the one enum the executor uses too.
using model::TorqueSensing;

/// The torque sensing a plan is made for and the σ of its signal [N·m].
struct SensingChoice {
  TorqueSensing kind{TorqueSensing::kJointTorqueSensor};
  double noise_N_m{0.0};
};

/// What the spring choice is asked for. Stiffnesses and the safe distance are the paper's;
/// the dampings and the detection threshold are the values the simulated 1 kHz loop is stable
/// and timely with (the fields below say why; the built-in plans are this planner's output).
struct SpringRequest {
  /// Thumb-spring stiffness K₁ᵢ [N/m] (> 0); the paper: 220, chosen there for a 40 g glue stick.
  /// The planner takes it as the smallest it uses and stiffens the springs for a heavy object
  /// (ChooseThumbStiffness); CalcMarginRestLengths uses it as given.
  double thumb_stiffness_N_per_m{220.0};
  /// Fixed thumb-spring damping [N·s/m] (≥ 0) at thumb_stiffness_N_per_m, used when
  /// thumb_damping_ratio is unset (the planner scales it with √K for a stiffer spring). The
  /// paper's 100 is 10–20 × critical for a DLR/HIT II fingertip (effective mass 10–40 g along
  /// a spring) and makes the sampled 1 kHz loop unstable in simulation (measured: 10 stable,
  /// 20 not); 5 is a damping ratio of about 0.85 with the rotor inertia included.
  double thumb_damping_N_s_per_m{5.0};
  /// When set, D₁ᵢ = 2 ζ √(K₁ᵢ m_eff) instead of the fixed damping (ζ > 0, finite).
  std::optional<double> thumb_damping_ratio;
  /// Collision-spring stiffness K_ic [N/m] (> 0); the paper: 160.
  double collision_stiffness_N_per_m{160.0};
  /// Fixed collision-spring damping [N·s/m] (≥ 0); the paper's 80 scaled like the thumb
  /// springs' (80/100 of 5).
  double collision_damping_N_s_per_m{4.0};
  /// When set, D_ic = 2 ζ √(K_ic m_eff) (ζ > 0, finite).
  std::optional<double> collision_damping_ratio;
  /// l_safe = 2 r + this [m] (> 0). 0.0114 gives the paper's 0.03 m for the DLR/HIT II
  /// fingertip (r = 9.3 mm).
  double collision_margin_m{0.0114};
  /// Smallest grip force of a thumb spring at the contacts [N] (> 0).
  double min_grip_force_N{2.2};
  /// Grip safety factor s (≥ 1): the springs' friction must carry s × the weight.
  double grip_safety_factor{2.0};
  /// How the hand senses torque (the threshold's σ and the torque feedback depend on it);
  /// unset: the hand's traits (ResolveSensing).
  std::optional<TorqueSensing> torque_sensing;
  /// σ of the hand's torque signal [N·m] (> 0); unset: the hand's traits (ResolveSensing). For
  /// joint torque sensors the sensors' noise (DESIGN.md: 0.005), for an external-torque estimate
  /// the estimate's peak at rest (the Allegro's momentum observer: 0.002, its standard
  /// deviation being 2.2e-4 N·m, so 5 × 0.002 = 0.01 N·m clears it).
  std::optional<double> torque_noise_N_m;
  /// Contact threshold = this × σ_f (> 0), σ_f the filtered noise (CalcFilteredNoise) for a
  /// joint torque sensor, the estimate noise itself for an external-torque estimate. 5 σ_f is
  /// a one-sided exceedance probability of 3e-7 per independent filtered sample (≈ every
  /// 3.2 ms at 50 Hz), and the 5 ms minimum duration asks for it twice in a row.
  double threshold_sigmas{5.0};
  /// The tolerated errors the rest lengths are designed for (ToleratedErrors): directions and
  /// rings of the cage, at most max_margin_shift_m (the paper's ±60 mm grid). 8 × 2 keeps the
  /// mesh distance queries of a YCB scan within the planning budget (tools/make_example_plans.cc
  /// uses 16 × 4 on its analytic cylinders).
  /// Whether the planner designs the rest lengths with margin for the tolerated errors
  /// (CalcMarginChords, MarginRestLengthsAt) or at the planned chord alone (l₀ = d − F/K).
  /// Off by default: measured at zero error (pipeline-smoke, adaptive controller), the margin
  /// turned three lifts into drops — the Allegro banana (index 4.7 N at the plan instead of
  /// 2.2 N), the DLR/HIT II 50 mm box (8.4 N on the middle against 2.3 N on the index; with
  /// both raised to one 4.0 N, tried, dropped too) — each lifted with the same plan's rest
  /// lengths without margin. The margin's
  /// gain off the plan (issue 16: +67 % area with a 20 mm squeeze on the built-in glue stick)
  /// is not measured for planner plans yet.
  bool margin_rest_lengths{false};
  int margin_directions{8};
  int margin_rings{2};
  double max_margin_shift_m{0.06};
  /// Approach-impedance stiffness K_c [N/m] (> 0) and its damping ratio ζ_c (> 0).
  double impedance_stiffness_N_per_m{300.0};
  double impedance_damping_ratio{1.0};
  /// The executor's control period Δt [s] (> 0): DESIGN.md's 1 kHz loop. It sets the filtered
  /// noise (CalcFilteredNoise) and the sampled-loop bounds of ChooseThumbStiffness.
  double control_period_s{1e-3};
  /// Cut-off of the executor's contact filter [Hz] (> 0), written into the plan: 50 Hz.
  double contact_filter_cutoff_Hz{50.0};
  /// Largest squeeze of a thumb spring as a fraction of its planned chord (0 < β < 1), the
  /// squeeze d − l₀ the rest length with margin gives. A design choice, not a physical
  /// parameter: a spring whose object slips out closes its fingertips by the squeeze and
  /// releases ½ F s of energy, so at a given grip force F a stiffer spring with a short squeeze
  /// snaps less; 0.5 keeps the fingertips at least half the chord apart then.
  double max_squeeze_fraction{0.5};

  /// @throws std::invalid_argument "SpringRequest: FIELD = VALUE must be …" at the first bad
  ///         field.
  void Validate() const;
};

/// The request's torque_sensing and torque_noise_N_m where set, else the hand's traits
/// (model::Hand::traits(): the built-in DLR/HIT II has joint torque sensors with σ 0.005 N·m,
/// the Allegro V4 an external-torque estimate with σ 0.002 N·m, datasets/hands/*.traits.json).
/// @throws std::invalid_argument for kNone (contact detection needs a torque signal), and when
///         the request overrides the kind but not the noise (the traits' σ is of another
///         signal).
SensingChoice ResolveSensing(const SpringRequest& request, const model::Hand& hand);

/// Grip force per thumb spring [N] that lets friction carry the weight: the n − 1 springs press
/// the thumb with Σ F and each finger with F, so the friction available is μ · 2 (n − 1) F;
/// F = max(min_grip_force_N, s m g / (2 μ (n − 1))).
/// @throws std::invalid_argument for n < 2 or a non-positive / non-finite μ or mass.
double CalcGripForce(const SpringRequest& request, int num_fingers, double friction,
                     double mass_kg);

/// Grip force per thumb spring [N] that lets friction at the planned contacts carry s × the
/// weight (s = grip_safety_factor), from the spring geometry instead of CalcGripForce's
/// "every spring force is normal" count. Thumb first. The springs pull finger i towards the
/// thumb along u_i = (x_1 − x_i)/‖x_1 − x_i‖ with F each and the thumb with −F Σ u_i; per unit
/// F the object gets f_1 = −Σ u_i at the thumb and f_i = u_i at finger i. At contact k
/// (inward normal n_k) that is a normal force a_k = f_k · n_k (≤ 0: the spring pulls the tip
/// off, nothing) and a tangential t_k = f_k − a_k n_k; friction φ_k must keep t_k + φ_k in the
/// cone ‖t_k + φ_k‖ ≤ μ a_k, so the most it can push up along z (−g) is
///   c_k = −t_k·z + √((μ a_k)² − ‖t_k − (t_k·z) z‖²)   (0 when the root is imaginary).
/// A finger whose spring line is outside its own friction cone (‖t_i‖ > μ a_i, i.e. the line
/// is more than atan μ off its normal) slides round the surface until its spring relaxes: it
/// is left out, f_i = 0, and out of the thumb's sum.
/// Hold condition Σ_k c_k F ≥ s m g (force balance; the moment about the centre of mass is
/// left to the contact placement, e.g. all contacts at one height around an upright
/// cylinder's axis): F = max(min_grip_force_N, s m g / Σ c_k).
/// @throws std::invalid_argument for fewer than 2 contacts, mismatched sizes, non-finite or
///         non-unit vectors, coincident sphere centres, a non-positive μ or mass, or when
///         Σ c_k ≤ 0 (the springs cannot hold the object by friction at these contacts).
double CalcHoldGripForce(const SpringRequest& request,
                         const std::vector<Eigen::Vector3d>& sphere_centres,
                         const std::vector<Eigen::Vector3d>& normals_in, const Eigen::Vector3d& up,
                         double friction, double mass_kg);

/// Σ_k c_k of CalcHoldGripForce: the vertical friction force [N] the contacts can give per
/// newton of thumb-spring force (same preconditions; 0 allowed).
double CalcHoldCapacity(const std::vector<Eigen::Vector3d>& sphere_centres,
                        const std::vector<Eigen::Vector3d>& normals_in, const Eigen::Vector3d& up,
                        double friction);

/// Standard deviation [N·m] of the executor's filtered external-torque estimate
/// (executor/contact_detector.h) for white joint-torque-sensor noise of σ [N·m], computed from
/// the filter (not measured): the momentum observer takes the mean of two successive readings,
/// −½ (n_k + n_{k−1}), and its first-order low-pass τ̂_k = τ̂_{k−1} + α (raw_k − τ̂_{k−1}),
/// α = 1 − exp(−2π f_c Δt), passes a variance of σ² α / 2 of that (lag-0 gain α/(2−α), lag-1
/// gain (1−α) α/(2−α)):  σ_f = σ √(α / 2). 50 Hz at 1 kHz: α = 0.2696, σ_f = 0.367 σ
/// (1.84e-3 N·m for σ = 0.005 N·m). tests/executor/contact_detector_test.cc measures the
/// executor's filtered noise against this. Without the momentum observer (`momentum_observer`
/// false: the low-pass filters the reading itself, hands with an external-torque estimate) the
/// variance is σ² α / (2 − α).
/// @throws std::invalid_argument for a non-positive or non-finite input.
double CalcFilteredNoise(double sensor_noise_N_m, double filter_cutoff_Hz, double control_period_s,
                         bool momentum_observer = true);

/// Thumb-spring rest lengths with margin for the object position errors the plan tolerates.
/// Why: l₀ = d − F/K gives the grip F only at the planned chord d (the thumb–finger
/// sphere-centre distance). An object that stands off its expected place is touched elsewhere,
/// and on a convex object the touch points then lie closer together: measured on the built-in
/// 3-finger glue-stick plan at −10 mm, the springs ended at 36.8/37.7 mm against a 35.7 mm rest
/// length (0.25/0.45 N instead of 2.2 N) and the stick dropped in the lift.
/// The model, from the plan's geometry alone, for the object shifted by e (in H):
///  - touches: fingertip k's sphere centre moves along its planned approach path (the
///    polyline the executor follows) and touches where it first comes within r_k of the
///    shifted surface, distance(p − e) ≤ r_k (bisected to 1e-5 m); a fingertip that reaches
///    its path's end untouched goes on along its spring's pull — a finger straight towards the
///    thumb's touch point, the thumb towards the mean of the fingers' points — up to 0.12 m
///    (the paper's opening). The adaptive grasp does that: after the first contact the springs
///    draw the others to the object where it is.
///  - an error counts when every fingertip touches, no two thumb–finger spheres overlap, and
///    the friction-cone hold rule at those touches (CalcHoldCapacity, inward normals from the
///    distance's gradient) gives an upward capacity C(e) > 0 whose force F(e) = s m g / C(e)
///    stays within max_force_N (the fingertips' force limit) and leaves every rest length
///    L_i(e) − F(e)/K at least r_1 + r_i (shorter, the spring would press the fingertips onto
///    each other once the object slips out); elsewhere no squeeze of these springs holds the
///    object and the error is not one the grasp tolerates.
///  - rest length of spring i: l₀,ᵢ = min over the counted errors of L_i(e) − F(e)/K_i, so at
///    every counted error the spring pulls with at least the force the hold rule needs there
///    (at e = 0: F = CalcHoldGripForce's force without its floor). At the planned chord the
///    spring then pulls with K (d − l₀), the squeeze the baseline is given as well
///    (executor::BuildExecutorConfig: K_c × overshoot = the springs' mean planned force).
struct MarginRestLengths {
  std::vector<double> rest_length_m;    ///< per thumb spring (finger i at element i − 1)
  std::vector<double> planned_chord_m;  ///< d at e = 0
  std::vector<double> min_chord_m;      ///< shortest over the counted errors
  std::vector<double> planned_force_N;  ///< K (d − l₀)
  double planned_grip_force_N{0.0};     ///< F(0) = s m g / C(0)
  int errors_counted{0};                ///< of errors_H (e = 0 always counts)
};

/// Signed distance [m] from a point in H (the planned object pose) to the object's surface,
/// negative inside.
using ObjectDistance = std::function<double(const Eigen::Vector3d& p_H)>;

/// The tolerated horizontal errors of a plan (its cage): in each of `directions` directions φ_j
/// in the plane of the unit vectors a_H, b_H, the largest shift t_j ≤ max_shift_m (bisected to
/// 1e-4 m) for which every preshaped fingertip sphere (the first point of every approach path)
/// stays clear of the object shifted by t_j (cos φ_j a + sin φ_j b), distance > r; then
/// `rings` shifts i/rings · t_j per direction, i = 1..rings (e = 0 is not in the list).
/// @throws std::invalid_argument for empty or mismatched paths, non-unit axes, directions < 1,
///         rings < 1, or a non-positive max_shift_m.
std::vector<Eigen::Vector3d> ToleratedErrors(
    const std::vector<std::vector<Eigen::Vector3d>>& sphere_paths_H,
    const std::vector<double>& sphere_radii_m, const ObjectDistance& distance,
    const Eigen::Vector3d& a_H, const Eigen::Vector3d& b_H, double max_shift_m, int directions,
    int rings);

/// The rest lengths of the model above; paths thumb first, up_H against gravity, K_i =
/// request.thumb_stiffness_N_per_m, s = request.grip_safety_factor.
/// @throws std::invalid_argument for fewer than 2 paths, an empty path, mismatched radii, a
///         non-unit up, non-positive μ, mass or max force; when the plan itself (e = 0) does not
///         touch, hold or stay within max_force_N; or when a rest length would be ≤ 0.
MarginRestLengths CalcMarginRestLengths(
    const SpringRequest& request, const std::vector<std::vector<Eigen::Vector3d>>& sphere_paths_H,
    const std::vector<double>& sphere_radii_m, const ObjectDistance& distance,
    const std::vector<Eigen::Vector3d>& errors_H, const Eigen::Vector3d& up_H, double friction,
    double mass_kg, double max_force_N);

/// l₀ = d − F / K. @throws std::invalid_argument when d, F or K is not finite and positive, or
///         when l₀ ≤ 0 (the squeeze is longer than the contact distance).
double CalcRestLength(double contact_distance_m, double grip_force_N, double stiffness_N_per_m);

/// Operational-space mass [kg] of finger f's sphere centre along unit u_H at the configuration
/// the kinematics were last updated with: 1 / (uᵀ J M_f⁻¹ Jᵀ u), M_f the finger's block of the
/// mass matrix (links only).
/// @throws std::invalid_argument for a bad finger index or a non-unit u; std::runtime_error
///         when the finger's mass matrix is singular.
double CalcEffectiveMass(const model::HandKinematics& kinematics, int finger,
                         const Eigen::Vector3d& u_H);

/// Largest force [N] fingertip sphere centre f can exert along unit u_H at the configuration the
/// kinematics were last updated with, from the joint effort limits alone: τ = Jᵀ u F on each
/// coordinate k of the finger, |τ_k| ≤ effort_k, so F ≤ min_k effort_k / |J_kᵀ u| (a coordinate
/// whose column is orthogonal to u carries none of it; +inf when none does).
/// @throws std::invalid_argument for a bad finger index or a non-unit u.
double CalcFingertipForceLimit(const model::HandKinematics& kinematics, int finger,
                               const Eigen::Vector3d& u_H);

/// The geometry of the thumb springs with margin, computed once (the expensive part of
/// CalcMarginRestLengths: every fingertip's touch on the shifted object) so that the rest
/// lengths for many stiffnesses cost nothing (MarginRestLengthsAt).
struct MarginChords {
  std::vector<double> planned_chord_m;  ///< d_i at e = 0, per thumb spring
  double planned_force_N{0.0};          ///< s m g / C(0), the hold rule at e = 0 (no floor)
  /// Per error where every fingertip touches and the hold rule holds within max_force_N: the
  /// chords L_i(e) and the force F(e) = s m g / C(e), in the order of errors_H.
  std::vector<std::vector<double>> chord_m;
  std::vector<double> force_N;
  std::vector<double> contact_radius_sum_m;  ///< r_1 + r_i per spring
  int errors_given{0};
};

/// The touches of CalcMarginRestLengths' model (same arguments, same throws except the rest
/// length ones).
MarginChords CalcMarginChords(const SpringRequest& request,
                              const std::vector<std::vector<Eigen::Vector3d>>& sphere_paths_H,
                              const std::vector<double>& sphere_radii_m,
                              const ObjectDistance& distance,
                              const std::vector<Eigen::Vector3d>& errors_H,
                              const Eigen::Vector3d& up_H, double friction, double mass_kg,
                              double max_force_N);

/// CalcMarginRestLengths' rest lengths for stiffness K [N/m] from the chords, with the force at
/// every error at least min_force_N (0: the hold rule's force alone; the planner passes the
/// request's min_grip_force_N, the paper's 2.2 N). An error counts when every rest length
/// L_i(e) − F/K stays at least r_1 + r_i and, when max_planned_force_N is given (per spring),
/// the planned force K (d_i − l₀,ᵢ) it implies stays within it: the errors are taken in their
/// order (ToleratedErrors lists the inner rings first per direction), so the force limit cuts
/// the outer ones. l₀,ᵢ ≤ 0 leaves an empty rest_length_m.
/// With spring_unit_H (u_i per spring) the thumb's push ‖Σ_i K (d_i − l₀,ᵢ) u_i‖ at the planned
/// chords is held within max_thumb_push_N the same way (or within the push at e = 0 when that
/// is already more): a thumb past its limit saturates while the fingers keep pulling, and the
/// grip shoves the object towards the thumb (measured on the Allegro potted-meat can: 22 N
/// against 8.2 N, pushed away).
MarginRestLengths MarginRestLengthsAt(const MarginChords& chords, double stiffness_N_per_m,
                                      double min_force_N,
                                      const std::vector<double>& max_planned_force_N = {},
                                      const std::vector<Eigen::Vector3d>& spring_unit_H = {},
                                      double max_thumb_push_N =
                                          std::numeric_limits<double>::infinity());

/// The thumb-spring stiffness and damping the planner chooses (ChooseThumbStiffness).
struct StiffnessChoice {
  bool ok{false};
  double stiffness_N_per_m{0.0};
  std::vector<double> damping_N_s_per_m;  ///< per spring
  MarginRestLengths rest;                 ///< at the chosen K
  double min_stiffness_N_per_m{0.0};      ///< the request's K (the paper's 220 N/m)
  double max_stiffness_N_per_m{0.0};      ///< the sampled-loop bound
  /// The thumb's push at the planned chords, ‖Σ_i K (d_i − l₀,ᵢ) u_i‖ [N], and its fingertip force
  /// limit along it: above the limit the thumb's drives saturate and the grip is that much
  /// short of the plan (the hold's safety factor s × limit / push instead of s).
  double thumb_push_N{0.0};
  double thumb_force_limit_N{std::numeric_limits<double>::infinity()};
  /// The hold rule's margin the chosen grip keeps: the request's grip_safety_factor, or less
  /// when the grip is capped at a fingertip force limit (ChooseThumbStiffness).
  double grip_safety_factor{0.0};
  std::string why;                        ///< how K was chosen, or the rule that failed
};

/// What ChooseThumbStiffness needs beyond the chords: per thumb spring i (finger i + 1), the
/// links-only operational-space masses of the thumb and the finger along the spring
/// (CalcEffectiveMass), the fingertip force limits along it (CalcFingertipForceLimit), and the
/// thumb's limit along the sum of the spring pulls per newton |Σ u_i| (its direction).
struct SpringBodies {
  std::vector<double> thumb_mass_kg, finger_mass_kg, reduced_mass_kg;
  std::vector<double> finger_force_limit_N;
  double thumb_force_limit_N{std::numeric_limits<double>::infinity()};
  std::vector<Eigen::Vector3d> spring_unit_H;  ///< u_i = (x_1 − x_i)/‖x_1 − x_i‖
  std::vector<std::string> finger_names;       ///< for the messages (else "finger i")
};

/// The spring bodies of the thumb `thumb` against each finger of `fingers`, the springs along
/// the unit vectors u_H (one per finger, from its fingertip to the thumb's, in H) at the
/// configuration the kinematics were last updated with: the effective masses and their reduced
/// mass, each finger's force limit along its spring, the thumb's along the springs' sum
/// (infinite when they cancel), the finger names.
/// @throws std::invalid_argument as CalcEffectiveMass, or when the sizes differ.
SpringBodies CalcSpringBodies(const model::HandKinematics& kinematics, int thumb,
                              const std::vector<int>& fingers,
                              const std::vector<Eigen::Vector3d>& u_H);

/// The thumb-spring design: K the smallest stiffness on a 5 % geometric grid from the request's
/// K (the paper's 220 N/m, chosen there for a 40 g glue stick: never less) for which the squeeze
/// F/K that makes the grip force F at the planned chords is at most max_squeeze_fraction × d_i,
/// and, with the rest lengths with margin (MarginRestLengthsAt, force floor
/// min_grip_force_N; their d_i − L_min on top of F/K is the chords' spread over the tolerated
/// errors, which no K changes), every rest length at least r_1 + r_i (the
/// fingertips do not press onto each other once the object is gone), and its planned forces
/// within the fingertip force limits: each finger K (d_i − l₀,ᵢ) ≤ its limit. The thumb's push
/// ‖Σ_i K (d_i − l₀,ᵢ) u_i‖ is reported against its limit (thumb_push_N), not refused: with the
/// n − 1 springs all reacted by the thumb, the hold rule's friction is bounded by about
/// 2 μ × the thumb's limit whatever n, and refusing above it would refuse the paper's own
/// 5-finger spray-bottle grasp (0.35 kg) at s = 2 on the DLR/HIT II (13.8 N against 10.6 N).
/// Damping follows K: D_i(K) = max(D, min(D √(K/K_req), D_cap,i)), D the request's fixed damping
/// (or 2 ζ √(K m_i,red) when thumb_damping_ratio is set, ζ kept as K grows), so the damping
/// ratio a fixed D gives at K_req is kept up to the cap. Bounds of the sampled loop (zero-order
/// hold of K x_k + D v_k on a mass m, period Δt: stable iff K Δt / 2 < D < 2 m / Δt), each with a
/// factor 2 margin and the links-only masses (the conservative side: the reflected rotor
/// inertia makes the masses larger; the measured limit on the 3-finger glue stick, 10 N·s/m
/// stable and 20 not with m ≈ 16 g, lies within a factor 1.6 of 2 m / ((n − 1) Δt)):
///  - D_cap,i = min(m_1,i / ((n − 1) Δt), m_i / Δt): the thumb carries the damping of all n − 1
///    springs;
///  - K ≤ min_i D_i(K) / Δt: the spring must not outrun its sampled damping.
/// A hold rule's force at e = 0 above the smallest fingertip force limit along a spring is
/// capped at that limit, and the margin falls to s × limit / F (grip_safety_factor, stated in
/// why): the grip the fingers can make, with the margin there is, the simulation to judge it
/// (s is a design choice, no source gives 2). ok false (why names the rule) when that margin is
/// below 1, or no K up to the bound meets the squeeze, rest-length and force rules.
StiffnessChoice ChooseThumbStiffness(const SpringRequest& request, const MarginChords& chords,
                                     const SpringBodies& bodies);

/// D = 2 ζ √(K m). @throws std::invalid_argument for non-finite or non-positive inputs.
double CalcDamping(double damping_ratio, double stiffness_N_per_m, double mass_kg);

/// ζ = D / (2 √(K m)), the ratio a fixed damping amounts to.
double CalcDampingRatio(double damping_N_s_per_m, double stiffness_N_per_m, double mass_kg);

}  // namespace vsg::planner
