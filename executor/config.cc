#include "executor/config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/format.h"
#include "model/validate.h"

namespace vsg::executor {
namespace {

constexpr std::string_view kWhere = "executor config";
constexpr model::CheckMessage kRule = model::CheckMessage::kRule;  // "f: must be … (got v)"

std::string Idx(std::string_view field, std::size_t i) {
  return std::string(field) + "[" + std::to_string(i) + "]";
}

[[noreturn]] void Fail(const std::string& field, const std::string& rule) {
  throw std::invalid_argument(std::string(kWhere) + ": " + field + ": " + rule);
}

std::string FingerList(const model::Hand& hand) {
  std::string s;
  for (const model::Finger& f : hand.fingers()) s += (s.empty() ? "" : ", ") + f.name;
  return s;
}

std::string FingerName(const model::Hand& hand, int f) {
  return "'" + hand.fingers()[f].name + "'";
}

void RequireFingerIndex(const std::string& field, int f, const model::Hand& hand) {
  if (f < 0 || f >= hand.num_fingers()) {
    Fail(field, std::to_string(f) + " is not a finger index of hand '" + hand.name() + "' (0.." +
                    std::to_string(hand.num_fingers() - 1) + ")");
  }
}

void RequireSize(const std::string& field, const model::HandVector& v, const model::Hand& hand) {
  if (v.size() != hand.num_coordinates()) {
    Fail(field, "must have one entry per actuated coordinate (" +
                    std::to_string(hand.num_coordinates()) + "), got " + std::to_string(v.size()));
  }
}

std::string CoordName(const model::Hand& hand, int k) {
  return " (joint '" + hand.coordinate_joint(k).name + "')";
}

void ValidateSpring(const std::string& field, const SpringConfig& s, std::string_view length_name) {
  model::RequirePositive(kWhere, field + ".length_m (" + std::string(length_name) + ")", s.length_m,
                         kRule);
  model::RequirePositive(kWhere, field + ".stiffness_N_per_m", s.stiffness_N_per_m, kRule);
  model::RequireNonNegative(kWhere, field + ".damping_N_s_per_m", s.damping_N_s_per_m, kRule);
  model::RequireNonNegative(kWhere, field + ".engage_speed_m_per_s", s.engage_speed_m_per_s, kRule);
  if (s.damping_ratio)
    model::RequireNonNegative(kWhere, field + ".damping_ratio", *s.damping_ratio, kRule);
}

}  // namespace

std::string_view ToString(Strategy strategy) { return kStrategyNames.Name(strategy); }

Strategy StrategyFromString(std::string_view text) {
  if (const std::optional<Strategy> s = kStrategyNames.Find(text)) return *s;
  throw std::invalid_argument("strategy '" + std::string(text) + "': expected one of " +
                              kStrategyNames.List());
}

void ValidateExecutorConfig(const ExecutorConfig& c, const model::Hand& hand) {
  if (c.torque_kind == TorqueSensing::kNone) {
    Fail("torque_kind",
         "\"none\": contact detection (paper phase 2) needs joint torque sensors or an "
         "external-torque estimate");
  }
  const int n = static_cast<int>(c.fingers.size());
  if (n < 2 || n > hand.num_fingers()) {
    Fail("fingers", "needs 2.." + std::to_string(hand.num_fingers()) +
                        " participating fingers of hand '" + hand.name() + "', got " +
                        std::to_string(n));
  }
  std::vector<bool> participating(hand.num_fingers(), false);
  for (int i = 0; i < n; ++i) {
    const FingerConfig& f = c.fingers[i];
    const std::string field = Idx("fingers", i);
    RequireFingerIndex(field + ".finger", f.finger, hand);
    const bool thumb = hand.fingers()[f.finger].is_thumb;
    if (i == 0 && !thumb) {
      Fail(field + ".finger",
           "the first participating finger must be the thumb, got " + FingerName(hand, f.finger));
    }
    if (i > 0 && thumb) Fail(field + ".finger", "the thumb must be listed first only");
    if (participating[f.finger]) {
      Fail(field + ".finger", "finger " + FingerName(hand, f.finger) + " is listed twice");
    }
    participating[f.finger] = true;
    if (f.approach_path.empty()) Fail(field + ".approach_path", "must have at least one point");
    for (std::size_t k = 0; k < f.approach_path.size(); ++k) {
      const model::PathPoint& p = f.approach_path[k];
      const std::string pf = field + Idx(".approach_path", k);
      if (!std::isfinite(p.t_s))
        Fail(pf + ".t_s", "must be finite (got " + model::FormatG(p.t_s) + ")");
      if (!p.p_H_m.allFinite()) Fail(pf + ".p_H_m", "must be finite");
      if (k == 0 && p.t_s != 0.0)
        Fail(pf + ".t_s", "the first point must be at t = 0 (got " + model::FormatG(p.t_s) + ")");
      if (k > 0 && !(p.t_s > f.approach_path[k - 1].t_s)) {
        Fail(pf + ".t_s", "times must increase strictly (got " + model::FormatG(p.t_s) + " after " +
                              model::FormatG(f.approach_path[k - 1].t_s) + ")");
      }
    }
    if (!f.contact_normal_H.allFinite() || std::abs(f.contact_normal_H.norm() - 1.0) > 1e-6) {
      Fail(field + ".contact_normal_H",
           "must be a finite unit vector (norm " + model::FormatG(f.contact_normal_H.norm()) + ")");
    }
  }
  const int thumb = c.fingers[0].finger;

  // Thumb springs: one per non-thumb participant.
  if (static_cast<int>(c.thumb_springs.size()) != n - 1) {
    Fail("thumb_springs", "needs n - 1 = " + std::to_string(n - 1) + " springs for " +
                              std::to_string(n) + " fingers, got " +
                              std::to_string(c.thumb_springs.size()));
  }
  std::vector<bool> has_spring(hand.num_fingers(), false);
  for (std::size_t i = 0; i < c.thumb_springs.size(); ++i) {
    const SpringConfig& s = c.thumb_springs[i];
    const std::string field = Idx("thumb_springs", i);
    RequireFingerIndex(field + ".finger_a", s.finger_a, hand);
    RequireFingerIndex(field + ".finger_b", s.finger_b, hand);
    if (s.finger_a != thumb) {
      Fail(field + ".finger_a", "must be the thumb, got " + FingerName(hand, s.finger_a));
    }
    if (s.finger_b == thumb || !participating[s.finger_b]) {
      Fail(field + ".finger_b",
           FingerName(hand, s.finger_b) + " must be a participating finger other than the thumb");
    }
    if (has_spring[s.finger_b]) {
      Fail(field + ".finger_b",
           "finger " + FingerName(hand, s.finger_b) + " has two thumb springs");
    }
    has_spring[s.finger_b] = true;
    ValidateSpring(field, s, "the rest length l_0");
  }

  // Collision springs: between non-thumb participants adjacent in the hand's finger order.
  std::vector<int> others;
  for (int f = 0; f < hand.num_fingers(); ++f) {
    if (participating[f] && f != thumb) others.push_back(f);
  }
  if (static_cast<int>(c.collision_springs.size()) != n - 2) {
    Fail("collision_springs", "needs n - 2 = " + std::to_string(n - 2) + " springs for " +
                                  std::to_string(n) + " fingers, got " +
                                  std::to_string(c.collision_springs.size()));
  }
  std::vector<bool> pair_used(others.size(), false);
  for (std::size_t i = 0; i < c.collision_springs.size(); ++i) {
    const SpringConfig& s = c.collision_springs[i];
    const std::string field = Idx("collision_springs", i);
    RequireFingerIndex(field + ".finger_a", s.finger_a, hand);
    RequireFingerIndex(field + ".finger_b", s.finger_b, hand);
    std::size_t pair = others.size();
    for (std::size_t k = 0; k + 1 < others.size(); ++k) {
      if ((s.finger_a == others[k] && s.finger_b == others[k + 1]) ||
          (s.finger_b == others[k] && s.finger_a == others[k + 1])) {
        pair = k;
      }
    }
    if (pair == others.size()) {
      Fail(field, "fingers " + FingerName(hand, s.finger_a) + " and " +
                      FingerName(hand, s.finger_b) +
                      " are not adjacent participating fingers other than the thumb (in the "
                      "hand's finger order: " +
                      FingerList(hand) + ")");
    }
    if (pair_used[pair]) {
      Fail(field, "fingers " + FingerName(hand, s.finger_a) + " and " +
                      FingerName(hand, s.finger_b) + " already have a collision spring");
    }
    pair_used[pair] = true;
    ValidateSpring(field, s, "the safe distance l_safe");
  }

  RequireSize("q_preshape", c.q_preshape, hand);
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    const double q = c.q_preshape[k];
    const std::string field = Idx("q_preshape", k) + CoordName(hand, k);
    if (!std::isfinite(q)) Fail(field, "must be finite (got " + model::FormatG(q) + ")");
    if (q < hand.lower_limits()[k] || q > hand.upper_limits()[k]) {
      Fail(field, model::FormatG(q) + " is outside the joint limits [" +
                      model::FormatG(hand.lower_limits()[k]) + ", " +
                      model::FormatG(hand.upper_limits()[k]) + "]");
    }
  }

  model::RequirePositive(kWhere, "impedance.stiffness_N_per_m", c.impedance.stiffness_N_per_m,
                         kRule);
  model::RequireNonNegative(kWhere, "impedance.damping_N_s_per_m", c.impedance.damping_N_s_per_m,
                            kRule);

  RequireSize("k_tau", c.k_tau, hand);
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    const std::string field = Idx("k_tau", k) + CoordName(hand, k);
    if (!std::isfinite(c.k_tau[k]) || !(c.k_tau[k] >= 1.0)) {
      Fail(field, "must be finite and >= 1 (eq. 11), got " + model::FormatG(c.k_tau[k]));
    }
    if (c.torque_kind == TorqueSensing::kExternalEstimate && c.k_tau[k] != 1.0) {
      Fail(field,
           "must be 1 when the hand reports an external-torque estimate (eq. 11 needs the "
           "measured joint torque), got " +
               model::FormatG(c.k_tau[k]));
    }
  }

  RequireSize("contact_detection.threshold_N_m", c.contact_detection.threshold_N_m, hand);
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    model::RequirePositive(kWhere, Idx("contact_detection.threshold_N_m", k) + CoordName(hand, k),
                           c.contact_detection.threshold_N_m[k], kRule);
  }
  model::RequirePositive(kWhere, "contact_detection.filter_cutoff_Hz",
                         c.contact_detection.filter_cutoff_Hz, kRule);
  model::RequireNonNegative(kWhere, "contact_detection.min_duration_s",
                            c.contact_detection.min_duration_s, kRule);
  {
    const double r = c.contact_detection.release_fraction;
    if (!std::isfinite(r) || !(r > 0.0) || r > 1.0) {
      Fail("contact_detection.release_fraction", "must be in (0, 1], got " + model::FormatG(r));
    }
  }
  model::RequireNonNegative(kWhere, "contact_detection.release_duration_s",
                            c.contact_detection.release_duration_s, kRule);
  model::RequireNonNegative(kWhere, "contact_detection.stop_band_rad",
                            c.contact_detection.stop_band_rad, kRule);

  const DriveFrictionCompensation& df = c.drive_friction;
  for (const auto& [name, v] :
       {std::pair<const char*, const HandVector*>{"drive_friction.viscous_N_m_s_per_rad",
                                                  &df.viscous_N_m_s_per_rad},
        {"drive_friction.coulomb_N_m", &df.coulomb_N_m}}) {
    if (v->size() == 0) continue;
    RequireSize(name, *v, hand);
    for (int k = 0; k < hand.num_coordinates(); ++k) {
      model::RequireNonNegative(kWhere, Idx(name, k) + CoordName(hand, k), (*v)[k], kRule);
    }
  }
  model::RequirePositive(kWhere, "drive_friction.coulomb_velocity_rad_per_s",
                         df.coulomb_velocity_rad_per_s, kRule);

  model::RequirePositive(kWhere, "completion.rest_speed_m_per_s", c.completion.rest_speed_m_per_s,
                         kRule);
  model::RequireNonNegative(kWhere, "completion.hold_time_s", c.completion.hold_time_s, kRule);

  model::RequireNonNegative(kWhere, "joint_gains.damping_N_m_s_per_rad",
                            c.joint_gains.damping_N_m_s_per_rad, kRule);
  model::RequireNonNegative(kWhere, "joint_gains.idle_stiffness_N_m_per_rad",
                            c.joint_gains.idle_stiffness_N_m_per_rad, kRule);
  model::RequireNonNegative(kWhere, "joint_gains.null_space_stiffness_N_m_per_rad",
                            c.joint_gains.null_space_stiffness_N_m_per_rad, kRule);
  model::RequireNonNegative(kWhere, "joint_gains.idle_damping_N_m_s_per_rad",
                            c.joint_gains.idle_damping_N_m_s_per_rad, kRule);
  model::RequireNonNegative(kWhere, "joint_gains.reactive_damping_N_m_s_per_rad",
                            c.joint_gains.reactive_damping_N_m_s_per_rad, kRule);

  model::RequireNonNegative(kWhere, "safety.joint_limit_margin_rad",
                            c.safety.joint_limit_margin_rad, kRule);
  const double frac = c.safety.effort_limit_fraction;
  if (!std::isfinite(frac) || !(frac > 0.0) || frac > 1.0) {
    Fail("safety.effort_limit_fraction", "must be in (0, 1] (got " + model::FormatG(frac) + ")");
  }

  model::RequireNonNegative(kWhere, "overshoot_m", c.overshoot_m, kRule);
  model::RequirePositive(kWhere, "overshoot_duration_s", c.overshoot_duration_s, kRule);
  model::RequirePositive(kWhere, "first_finger_height_speed_m_per_s",
                         c.first_finger_height_speed_m_per_s, kRule);
}

ExecutorConfig BuildExecutorConfig(const model::GraspPlan& plan, const model::Hand& hand,
                                   Strategy strategy, TorqueSensing torque_kind,
                                   std::string_view source) {
  const std::string prefix = "plan '" + std::string(source) + "': ";
  auto fail = [&](const std::string& field, const std::string& rule) {
    throw std::invalid_argument(prefix + field + ": " + rule);
  };
  auto finger_index = [&](const std::string& field, const std::string& name) {
    const std::optional<int> f = hand.FindFinger(name);
    if (!f) {
      fail(field, "'" + name + "' is not a finger of hand '" + hand.name() +
                      "' (fingers: " + FingerList(hand) + ")");
    }
    return *f;
  };

  ExecutorConfig c;
  c.strategy = strategy;
  c.torque_kind = torque_kind;
  for (std::size_t i = 0; i < plan.fingers.size(); ++i) {
    const model::PlannedFinger& pf = plan.fingers[i];
    FingerConfig f;
    f.finger = finger_index(Idx("fingers", i) + ".name", pf.name);
    f.approach_path = pf.approach_path;
    f.contact_normal_H = pf.contact_normal_H;
    c.fingers.push_back(std::move(f));
  }
  const int thumb = hand.fingers().empty() ? -1 : 0;  // Hand lists the thumb first.
  for (std::size_t i = 0; i < plan.thumb_springs.size(); ++i) {
    const model::ThumbSpring& ps = plan.thumb_springs[i];
    SpringConfig s;
    s.finger_a = thumb;
    s.finger_b = finger_index(Idx("thumb_springs", i) + ".finger", ps.finger);
    s.length_m = ps.rest_length_m;
    s.stiffness_N_per_m = ps.stiffness_N_per_m;
    s.damping_N_s_per_m = ps.damping_N_s_per_m;
    s.engage_speed_m_per_s = ps.engage_speed_m_per_s;
    c.thumb_springs.push_back(s);
  }
  for (std::size_t i = 0; i < plan.collision_springs.size(); ++i) {
    const model::CollisionSpring& ps = plan.collision_springs[i];
    SpringConfig s;
    s.finger_a = finger_index(Idx("collision_springs", i) + ".finger_a", ps.finger_a);
    s.finger_b = finger_index(Idx("collision_springs", i) + ".finger_b", ps.finger_b);
    s.length_m = ps.safe_distance_m;
    s.stiffness_N_per_m = ps.stiffness_N_per_m;
    s.damping_N_s_per_m = ps.damping_N_s_per_m;
    c.collision_springs.push_back(s);
  }

  const int nq = hand.num_coordinates();
  c.q_preshape.setZero(nq);
  std::vector<bool> given(nq, false);
  for (std::size_t i = 0; i < plan.preshape.size(); ++i) {
    const auto& [name, value] = plan.preshape[i];
    const std::string field = Idx("preshape", i);
    const std::optional<int> k = hand.FindCoordinate(name);
    if (!k) {
      const std::optional<int> j = hand.FindJoint(name);
      if (j && hand.joints()[*j].is_mimic) {
        fail(field, "joint '" + name + "' is coupled (mimic); give the joint it follows");
      }
      fail(field, "'" + name + "' is not an actuated joint of hand '" + hand.name() + "'");
    }
    if (given[*k]) fail(field, "joint '" + name + "' is given twice");
    if (!std::isfinite(value)) fail(field, "joint '" + name + "': value must be finite");
    given[*k] = true;
    c.q_preshape[*k] = value;
  }
  for (int k = 0; k < nq; ++k) {
    if (!given[k]) {
      fail("preshape", "actuated joint '" + hand.coordinate_joint(k).name +
                           "' is missing (every actuated joint needs a value)");
    }
  }

  c.contact_detection.threshold_N_m =
      model::HandVector::Constant(nq, plan.contact_detection.threshold_N_m);
  c.contact_detection.filter_cutoff_Hz = plan.contact_detection.filter_cutoff_Hz;
  c.contact_detection.min_duration_s = plan.contact_detection.min_duration_s;
  // The drive friction of each coordinate is that of the joint it drives (the URDF's
  // <dynamics damping friction>; the coupled joints of a coordinate share its drive).
  c.drive_friction.viscous_N_m_s_per_rad.setZero(nq);
  c.drive_friction.coulomb_N_m.setZero(nq);
  for (int k = 0; k < nq; ++k) {
    c.drive_friction.viscous_N_m_s_per_rad[k] = hand.coordinate_joint(k).damping;
    c.drive_friction.coulomb_N_m[k] = hand.coordinate_joint(k).friction;
  }
  c.impedance = plan.impedance;
  // The baseline's grip: past the planned contact it presses with K_c × overshoot, so the
  // overshoot is the thumb springs' mean force at the planned contacts over K_c — both
  // controllers squeeze with the same force (DESIGN.md: the same grip). The springs' force is
  // K (d − l₀), d the thumb–finger sphere-centre distance at the planned contacts (each centre
  // one sphere radius out along the inward normal from its contact point).
  if (!plan.thumb_springs.empty() && !plan.fingers.empty() &&
      plan.impedance.stiffness_N_per_m > 0.0) {
    auto centre = [&](const model::PlannedFinger& pf) {
      const double r = hand.fingers()[static_cast<std::size_t>(*hand.FindFinger(pf.name))]
                           .sphere_radius_m;
      return Eigen::Vector3d(pf.contact_point_H_m - r * pf.contact_normal_H);
    };
    const Eigen::Vector3d x_thumb = centre(plan.fingers.front());
    double sum_N = 0.0;
    for (const model::ThumbSpring& ps : plan.thumb_springs) {
      for (const model::PlannedFinger& pf : plan.fingers) {
        if (pf.name != ps.finger) continue;
        const double d = (x_thumb - centre(pf)).norm();
        sum_N += ps.stiffness_N_per_m * std::max(0.0, d - ps.rest_length_m);
      }
    }
    c.overshoot_m =
        sum_N / static_cast<double>(plan.thumb_springs.size()) / plan.impedance.stiffness_N_per_m;
  }
  c.k_tau = model::HandVector::Constant(nq, plan.torque_feedback.k_tau);
  c.completion = plan.completion;

  try {
    ValidateExecutorConfig(c, hand);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + e.what());
  }
  return c;
}

}  // namespace vsg::executor
