#include "planner/springs.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/chain_dynamics.h"
#include "model/validate.h"

namespace vsg::planner {
namespace {

}  // namespace

SensingChoice ResolveSensing(const SpringRequest& request, const model::Hand& hand) {
  const model::HandTraits& traits = hand.traits();
  SensingChoice c;
  c.kind = request.torque_sensing.value_or(traits.torque_sensing);
  if (c.kind == TorqueSensing::kNone) {
    throw std::invalid_argument("hand '" + hand.name() + "' (traits: " + traits.source +
                                "): torque sensing \"none\": the executor's contact detection "
                                "needs joint torque sensors or an external-torque estimate");
  }
  if (request.torque_noise_N_m) {
    c.noise_N_m = *request.torque_noise_N_m;
  } else if (c.kind == traits.torque_sensing) {
    c.noise_N_m = traits.torque_noise_N_m;
  } else {
    throw std::invalid_argument("SpringRequest: torque_sensing " + std::string(ToString(c.kind)) +
                                " differs from the traits of hand '" + hand.name() + "' (" +
                                std::string(ToString(traits.torque_sensing)) +
                                "): give torque_noise_N_m for it too");
  }
  return c;
}

void SpringRequest::Validate() const {
  model::RequirePositive("SpringRequest", "thumb_stiffness_N_per_m", thumb_stiffness_N_per_m);
  model::RequireNonNegative("SpringRequest", "thumb_damping_N_s_per_m", thumb_damping_N_s_per_m);
  if (thumb_damping_ratio)
    model::RequirePositive("SpringRequest", "thumb_damping_ratio", *thumb_damping_ratio);
  model::RequirePositive("SpringRequest", "collision_stiffness_N_per_m",
                         collision_stiffness_N_per_m);
  model::RequireNonNegative("SpringRequest", "collision_damping_N_s_per_m",
                            collision_damping_N_s_per_m);
  if (collision_damping_ratio)
    model::RequirePositive("SpringRequest", "collision_damping_ratio", *collision_damping_ratio);
  model::RequirePositive("SpringRequest", "collision_margin_m", collision_margin_m);
  model::RequirePositive("SpringRequest", "min_grip_force_N", min_grip_force_N);
  if (!std::isfinite(grip_safety_factor) || grip_safety_factor < 1.0) {
    std::ostringstream s;
    s << "SpringRequest: grip_safety_factor = " << grip_safety_factor
      << " must be finite and at least 1";
    throw std::invalid_argument(s.str());
  }
  if (torque_noise_N_m)
    model::RequirePositive("SpringRequest", "torque_noise_N_m", *torque_noise_N_m);
  model::RequirePositive("SpringRequest", "threshold_sigmas", threshold_sigmas);
  model::RequirePositive("SpringRequest", "impedance_stiffness_N_per_m",
                         impedance_stiffness_N_per_m);
  model::RequirePositive("SpringRequest", "impedance_damping_ratio", impedance_damping_ratio);
  model::RequirePositive("SpringRequest", "control_period_s", control_period_s);
  model::RequirePositive("SpringRequest", "max_margin_shift_m", max_margin_shift_m);
  if (margin_directions < 1 || margin_rings < 1) {
    throw std::invalid_argument("SpringRequest: margin_directions and margin_rings must be >= 1");
  }
  model::RequirePositive("SpringRequest", "contact_filter_cutoff_Hz", contact_filter_cutoff_Hz);
  if (!std::isfinite(max_squeeze_fraction) || !(max_squeeze_fraction > 0.0) ||
      !(max_squeeze_fraction < 1.0)) {
    std::ostringstream s;
    s << "SpringRequest: max_squeeze_fraction = " << max_squeeze_fraction
      << " must be in (0, 1)";
    throw std::invalid_argument(s.str());
  }
}

double CalcGripForce(const SpringRequest& request, int num_fingers, double friction,
                     double mass_kg) {
  if (num_fingers < 2) throw std::invalid_argument("CalcGripForce: at least 2 fingers");
  if (!std::isfinite(friction) || friction <= 0.0) {
    throw std::invalid_argument("CalcGripForce: friction must be finite and positive");
  }
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0) {
    throw std::invalid_argument("CalcGripForce: mass_kg must be finite and positive");
  }
  const double needed = request.grip_safety_factor * mass_kg * model::kStandardGravity_m_per_s2 /
                        (2.0 * friction * (num_fingers - 1));
  return std::max(request.min_grip_force_N, needed);
}

double CalcHoldCapacity(const std::vector<Eigen::Vector3d>& sphere_centres,
                        const std::vector<Eigen::Vector3d>& normals_in, const Eigen::Vector3d& up,
                        double friction) {
  const std::size_t n = sphere_centres.size();
  if (n < 2 || normals_in.size() != n) {
    throw std::invalid_argument(
        "CalcHoldCapacity: at least 2 sphere centres and one inward normal per centre");
  }
  if (!std::isfinite(friction) || friction <= 0.0) {
    throw std::invalid_argument("CalcHoldCapacity: friction must be finite and positive");
  }
  auto unit = [](const Eigen::Vector3d& v) {
    return v.allFinite() && std::abs(v.norm() - 1.0) <= 1e-6;
  };
  if (!unit(up)) throw std::invalid_argument("CalcHoldCapacity: up must be a unit vector");
  for (std::size_t k = 0; k < n; ++k) {
    if (!sphere_centres[k].allFinite() || !unit(normals_in[k])) {
      throw std::invalid_argument("CalcHoldCapacity: contact " + std::to_string(k) +
                                  ": non-finite centre or non-unit normal");
    }
  }
  std::vector<Eigen::Vector3d> f(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector3d d = sphere_centres[0] - sphere_centres[i];
    if (d.norm() < 1e-9) {
      throw std::invalid_argument("CalcHoldCapacity: finger " + std::to_string(i) +
                                  " sphere centre coincides with the thumb's");
    }
    const Eigen::Vector3d u = d.normalized();
    // A tip whose spring line lies outside its friction cone (‖t‖ > μ a) slides along the
    // surface until its spring relaxes: it then pushes neither the object nor the thumb.
    const double a = u.dot(normals_in[i]);
    if (a <= 0.0 || (u - a * normals_in[i]).norm() > friction * a) continue;
    f[i] = u;
    f[0] -= u;
  }
  double capacity = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = f[k].dot(normals_in[k]);
    if (a <= 0.0) continue;  // pulled off the surface: no normal force, no friction
    const Eigen::Vector3d t = f[k] - a * normals_in[k];
    const double t_up = t.dot(up);
    const double t_across_sq = (t - t_up * up).squaredNorm();
    const double room = friction * friction * a * a - t_across_sq;
    if (room <= 0.0) continue;
    capacity += std::max(0.0, -t_up + std::sqrt(room));
  }
  return capacity;
}

double CalcHoldGripForce(const SpringRequest& request,
                         const std::vector<Eigen::Vector3d>& sphere_centres,
                         const std::vector<Eigen::Vector3d>& normals_in, const Eigen::Vector3d& up,
                         double friction, double mass_kg) {
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0) {
    throw std::invalid_argument("CalcHoldGripForce: mass_kg must be finite and positive");
  }
  const double capacity = CalcHoldCapacity(sphere_centres, normals_in, up, friction);
  if (!(capacity > 1e-9)) {
    throw std::invalid_argument(
        "CalcHoldGripForce: the thumb springs cannot hold the object by friction at these "
        "contacts (no contact can push it up)");
  }
  const double needed =
      request.grip_safety_factor * mass_kg * model::kStandardGravity_m_per_s2 / capacity;
  return std::max(request.min_grip_force_N, needed);
}

double CalcRestLength(double contact_distance_m, double grip_force_N, double stiffness_N_per_m) {
  for (double v : {contact_distance_m, grip_force_N, stiffness_N_per_m}) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(
          "CalcRestLength: the contact distance, grip force and stiffness must be finite and "
          "positive");
    }
  }
  const double rest = contact_distance_m - grip_force_N / stiffness_N_per_m;
  if (rest <= 0.0) {
    std::ostringstream s;
    s << "CalcRestLength: a squeeze of " << grip_force_N / stiffness_N_per_m
      << " m is not shorter than the contact distance " << contact_distance_m << " m";
    throw std::invalid_argument(s.str());
  }
  return rest;
}

double CalcEffectiveMass(const model::HandKinematics& kinematics, int finger,
                         const Eigen::Vector3d& u_H) {
  const model::Hand& hand = kinematics.hand();
  if (finger < 0 || finger >= hand.num_fingers()) {
    throw std::invalid_argument("CalcEffectiveMass: finger index out of range");
  }
  if (!u_H.allFinite() || std::abs(u_H.norm() - 1.0) > 1e-6) {
    throw std::invalid_argument("CalcEffectiveMass: u_H must be a unit vector");
  }
  model::ChainDynamics dynamics(hand);
  dynamics.Update(kinematics.q(), model::HandVector::Zero(hand.num_coordinates()),
                  Eigen::Vector3d::Zero(), /*momentum=*/false, /*mass_matrix=*/true);
  const model::Finger& f = hand.fingers()[static_cast<std::size_t>(finger)];
  const Eigen::MatrixXd Mf = dynamics.M(finger);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Mf);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 1e-15) {
    throw std::runtime_error("CalcEffectiveMass: finger '" + f.name +
                             "' has a singular mass matrix");
  }
  const Eigen::VectorXd Jtu = kinematics.J_S(finger).transpose() * u_H;
  const double inv = Jtu.dot(ldlt.solve(Jtu));
  if (!(inv > 0.0)) {
    throw std::runtime_error("CalcEffectiveMass: finger '" + f.name +
                             "' cannot move its fingertip along u (singular Jacobian)");
  }
  return 1.0 / inv;
}

double CalcDamping(double damping_ratio, double stiffness_N_per_m, double mass_kg) {
  for (double v : {damping_ratio, stiffness_N_per_m, mass_kg}) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(
          "CalcDamping: ratio, stiffness and mass must be finite and "
          "positive");
    }
  }
  return 2.0 * damping_ratio * std::sqrt(stiffness_N_per_m * mass_kg);
}

double CalcFilteredNoise(double sensor_noise_N_m, double filter_cutoff_Hz,
                         double control_period_s, bool momentum_observer) {
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"sensor_noise_N_m", sensor_noise_N_m},
        {"filter_cutoff_Hz", filter_cutoff_Hz},
        {"control_period_s", control_period_s}}) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      std::ostringstream text;
      text << "filtered noise: " << name << " = " << v << " must be finite and > 0";
      throw std::invalid_argument(text.str());
    }
  }
  const double alpha =
      1.0 - std::exp(-2.0 * std::numbers::pi * filter_cutoff_Hz * control_period_s);
  return sensor_noise_N_m * std::sqrt(momentum_observer ? 0.5 * alpha : alpha / (2.0 - alpha));
}

double CalcDampingRatio(double damping_N_s_per_m, double stiffness_N_per_m, double mass_kg) {
  return damping_N_s_per_m / (2.0 * std::sqrt(stiffness_N_per_m * mass_kg));
}

}  // namespace vsg::planner

namespace vsg::planner {
namespace {

void CheckPaths(const char* who, const std::vector<std::vector<Eigen::Vector3d>>& paths,
                const std::vector<double>& radii, std::size_t min_paths) {
  if (paths.size() < min_paths || radii.size() != paths.size()) {
    throw std::invalid_argument(std::string(who) + ": at least " + std::to_string(min_paths) +
                                " approach paths and one sphere radius per path");
  }
  for (std::size_t k = 0; k < paths.size(); ++k) {
    if (paths[k].empty() || !std::isfinite(radii[k]) || !(radii[k] > 0.0)) {
      throw std::invalid_argument(std::string(who) + ": path " + std::to_string(k) +
                                  " is empty or its sphere radius is not positive");
    }
    for (const Eigen::Vector3d& p : paths[k]) {
      if (!p.allFinite()) {
        throw std::invalid_argument(std::string(who) + ": path " + std::to_string(k) +
                                    " has a non-finite point");
      }
    }
  }
}

// The first point of the polyline where the sphere of radius r touches the object shifted by e
// (distance(p − e) ≤ r), bisected on the first segment that enters; nullopt when none does.
std::optional<Eigen::Vector3d> FirstTouch(const std::vector<Eigen::Vector3d>& path, double r,
                                          const ObjectDistance& distance,
                                          const Eigen::Vector3d& e) {
  constexpr double kSample_m = 5e-4;  // sub-steps along each segment
  constexpr double kTolerance_m = 1e-5;
  // A path that ends at its touch point (the plan's) meets the object there within the IK
  // residual and the plan's 0.1 µm rounding.
  constexpr double kTouchGap_m = 1e-6;
  auto gap = [&](const Eigen::Vector3d& p) { return distance(p - e) - r - kTouchGap_m; };
  if (gap(path.front()) <= 0.0) return path.front();
  Eigen::Vector3d prev = path.front();
  for (std::size_t s = 1; s < path.size(); ++s) {
    const Eigen::Vector3d a = path[s - 1], b = path[s];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kSample_m)));
    for (int j = 1; j <= steps; ++j) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(j) / steps);
      if (gap(p) <= 0.0) {
        Eigen::Vector3d lo = prev, hi = p;  // gap(lo) > 0 ≥ gap(hi)
        while ((hi - lo).norm() > kTolerance_m) {
          const Eigen::Vector3d mid = 0.5 * (lo + hi);
          (gap(mid) > 0.0 ? lo : hi) = mid;
        }
        return hi;
      }
      prev = p;
    }
  }
  return std::nullopt;
}

}  // namespace

std::vector<Eigen::Vector3d> ToleratedErrors(
    const std::vector<std::vector<Eigen::Vector3d>>& sphere_paths_H,
    const std::vector<double>& sphere_radii_m, const ObjectDistance& distance,
    const Eigen::Vector3d& a_H, const Eigen::Vector3d& b_H, double max_shift_m, int directions,
    int rings) {
  CheckPaths("ToleratedErrors", sphere_paths_H, sphere_radii_m, 1);
  auto unit = [](const Eigen::Vector3d& v) {
    return v.allFinite() && std::abs(v.norm() - 1.0) <= 1e-6;
  };
  if (!unit(a_H) || !unit(b_H) || directions < 1 || rings < 1 || !std::isfinite(max_shift_m) ||
      !(max_shift_m > 0.0)) {
    throw std::invalid_argument(
        "ToleratedErrors: unit axes, at least one direction and ring, and a positive largest "
        "shift are required");
  }
  auto clear = [&](const Eigen::Vector3d& e) {
    for (std::size_t k = 0; k < sphere_paths_H.size(); ++k) {
      if (distance(sphere_paths_H[k].front() - e) <= sphere_radii_m[k]) return false;
    }
    return true;
  };
  std::vector<Eigen::Vector3d> errors;
  for (int j = 0; j < directions; ++j) {
    const double phi = 2.0 * std::numbers::pi * j / directions;
    const Eigen::Vector3d u = std::cos(phi) * a_H + std::sin(phi) * b_H;
    double t = max_shift_m;
    if (!clear(t * u)) {
      // The preshape is clear at 0 (else nothing is tolerated in this direction): bisect.
      double lo = 0.0, hi = max_shift_m;
      if (!clear(Eigen::Vector3d::Zero())) hi = 0.0;
      while (hi - lo > 1e-4) {
        const double mid = 0.5 * (lo + hi);
        (clear(mid * u) ? lo : hi) = mid;
      }
      t = lo;
    }
    for (int i = 1; i <= rings; ++i) errors.push_back((t * i / rings) * u);
  }
  return errors;
}

MarginChords CalcMarginChords(const SpringRequest& request,
                              const std::vector<std::vector<Eigen::Vector3d>>& sphere_paths_H,
                              const std::vector<double>& sphere_radii_m,
                              const ObjectDistance& distance,
                              const std::vector<Eigen::Vector3d>& errors_H,
                              const Eigen::Vector3d& up_H, double friction, double mass_kg,
                              double max_force_N) {
  request.Validate();
  CheckPaths("CalcMarginRestLengths", sphere_paths_H, sphere_radii_m, 2);
  for (double v : {friction, mass_kg, max_force_N}) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      throw std::invalid_argument(
          "CalcMarginRestLengths: friction, mass and max force must be finite and positive");
    }
  }
  const std::size_t n = sphere_paths_H.size();
  const double weight_N = request.grip_safety_factor * mass_kg * model::kStandardGravity_m_per_s2;
  constexpr double kReach_m = 0.12;  // the paper's thumb–finger opening: no farther
  std::vector<std::optional<Eigen::Vector3d>> touch(n);
  // Where every fingertip touches the object shifted by e (header comment); false when one
  // does not.
  auto touches = [&](const Eigen::Vector3d& e) {
    for (std::size_t k = 0; k < n; ++k) {
      touch[k] = FirstTouch(sphere_paths_H[k], sphere_radii_m[k], distance, e);
    }
    auto at = [&](std::size_t k) { return touch[k] ? *touch[k] : sphere_paths_H[k].back(); };
    auto along = [&](std::size_t k, const Eigen::Vector3d& to) -> std::optional<Eigen::Vector3d> {
      const Eigen::Vector3d from = sphere_paths_H[k].back();
      const Eigen::Vector3d d = to - from;
      if (d.norm() < 1e-9) return std::nullopt;
      return FirstTouch({from, from + kReach_m * d.normalized()}, sphere_radii_m[k], distance, e);
    };
    if (!touch[0]) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t i = 1; i < n; ++i) mean += at(i);
      touch[0] = along(0, mean / static_cast<double>(n - 1));
    }
    if (!touch[0]) return false;
    for (std::size_t i = 1; i < n; ++i) {
      if (!touch[i]) touch[i] = along(i, *touch[0]);
      if (!touch[i]) return false;
      if ((*touch[0] - *touch[i]).norm() < sphere_radii_m[0] + sphere_radii_m[i]) return false;
    }
    return true;
  };
  // The hold rule's force at the touches of e [N]; +inf when they cannot hold the object.
  auto needed_force = [&](const Eigen::Vector3d& e) {
    constexpr double h = 1e-6;
    std::vector<Eigen::Vector3d> centres, normals_in;
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d p = *touch[k] - e;
      Eigen::Vector3d grad;
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(a);
        grad[a] = (distance(p + d) - distance(p - d)) / (2 * h);
      }
      if (!(grad.norm() > 1e-9)) return std::numeric_limits<double>::infinity();
      centres.push_back(*touch[k]);
      normals_in.push_back(-grad.normalized());
    }
    const double capacity = CalcHoldCapacity(centres, normals_in, up_H, friction);
    return capacity > 1e-9 ? weight_N / capacity : std::numeric_limits<double>::infinity();
  };
  auto chords = [&] {
    std::vector<double> L;
    for (std::size_t i = 1; i < n; ++i) L.push_back((*touch[0] - *touch[i]).norm());
    return L;
  };
  MarginChords out;
  out.errors_given = static_cast<int>(errors_H.size());
  for (std::size_t i = 1; i < n; ++i) {
    out.contact_radius_sum_m.push_back(sphere_radii_m[0] + sphere_radii_m[i]);
  }
  if (!touches(Eigen::Vector3d::Zero())) {
    throw std::invalid_argument(
        "CalcMarginRestLengths: the fingertips do not all touch the object at zero error");
  }
  out.planned_force_N = needed_force(Eigen::Vector3d::Zero());
  if (!(out.planned_force_N <= max_force_N)) {
    throw std::invalid_argument(
        "CalcMarginRestLengths: the planned contacts cannot hold the object within the force "
        "limit");
  }
  out.planned_chord_m = chords();
  for (const Eigen::Vector3d& e : errors_H) {
    if (!touches(e)) continue;
    const double F = needed_force(e);
    if (!(F <= max_force_N)) continue;
    out.chord_m.push_back(chords());
    out.force_N.push_back(F);
  }
  return out;
}

MarginRestLengths MarginRestLengthsAt(const MarginChords& chords, double stiffness_N_per_m,
                                      double min_force_N,
                                      const std::vector<double>& max_planned_force_N,
                                      const std::vector<Eigen::Vector3d>& spring_unit_H,
                                      double max_thumb_push_N) {
  const double K = stiffness_N_per_m;
  const std::size_t m = chords.planned_chord_m.size();
  MarginRestLengths out;
  out.planned_grip_force_N = std::max(chords.planned_force_N, min_force_N);
  out.planned_chord_m = chords.planned_chord_m;
  out.min_chord_m = chords.planned_chord_m;
  for (std::size_t i = 0; i < m; ++i) {
    out.rest_length_m.push_back(chords.planned_chord_m[i] - out.planned_grip_force_N / K);
  }
  auto push = [&](const std::vector<double>& rest) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < m && i < spring_unit_H.size(); ++i) {
      sum += K * (chords.planned_chord_m[i] - rest[i]) * spring_unit_H[i];
    }
    return sum.norm();
  };
  // The thumb's push may not grow past its limit, nor past what the plan itself needs when
  // that is already more (the errors then add none).
  const double thumb_cap = spring_unit_H.size() == m
                               ? std::max(max_thumb_push_N, push(out.rest_length_m))
                               : std::numeric_limits<double>::infinity();
  auto within = [&](const std::vector<double>& rest) {
    for (std::size_t i = 0; i < m && i < max_planned_force_N.size(); ++i) {
      if (K * (chords.planned_chord_m[i] - rest[i]) > max_planned_force_N[i]) return false;
    }
    return !(push(rest) > thumb_cap * (1 + 1e-12));
  };
  for (std::size_t j = 0; j < chords.chord_m.size(); ++j) {
    const std::vector<double>& L = chords.chord_m[j];
    const double F = std::max(chords.force_N[j], min_force_N);
    // A rest length under r_1 + r_i would press the fingertips onto each other once the object
    // slips out: such an error is beyond what these springs (K) can hold.
    bool reachable = true;
    for (std::size_t i = 0; i < m; ++i) {
      reachable = reachable && L[i] - F / K >= chords.contact_radius_sum_m[i];
    }
    if (!reachable) continue;
    std::vector<double> rest = out.rest_length_m;
    for (std::size_t i = 0; i < m; ++i) rest[i] = std::min(rest[i], L[i] - F / K);
    if (!within(rest)) continue;
    out.rest_length_m = std::move(rest);
    ++out.errors_counted;
    for (std::size_t i = 0; i < m; ++i) out.min_chord_m[i] = std::min(out.min_chord_m[i], L[i]);
  }
  for (std::size_t i = 0; i < m; ++i) {
    if (!(out.rest_length_m[i] > 0.0)) {
      out.rest_length_m.clear();
      out.planned_force_N.clear();
      return out;
    }
    out.planned_force_N.push_back(K * (out.planned_chord_m[i] - out.rest_length_m[i]));
  }
  return out;
}

MarginRestLengths CalcMarginRestLengths(
    const SpringRequest& request, const std::vector<std::vector<Eigen::Vector3d>>& sphere_paths_H,
    const std::vector<double>& sphere_radii_m, const ObjectDistance& distance,
    const std::vector<Eigen::Vector3d>& errors_H, const Eigen::Vector3d& up_H, double friction,
    double mass_kg, double max_force_N) {
  const MarginChords chords = CalcMarginChords(request, sphere_paths_H, sphere_radii_m, distance,
                                               errors_H, up_H, friction, mass_kg, max_force_N);
  MarginRestLengths out = MarginRestLengthsAt(chords, request.thumb_stiffness_N_per_m, 0.0);
  if (out.rest_length_m.empty()) {
    for (std::size_t i = 0; i < chords.planned_chord_m.size(); ++i) {
      throw std::invalid_argument("CalcMarginRestLengths: spring " + std::to_string(i) +
                                  " would need a rest length <= 0");
    }
  }
  return out;
}

double CalcFingertipForceLimit(const model::HandKinematics& kinematics, int finger,
                               const Eigen::Vector3d& u_H) {
  const model::Hand& hand = kinematics.hand();
  if (finger < 0 || finger >= hand.num_fingers()) {
    throw std::invalid_argument("CalcFingertipForceLimit: finger index out of range");
  }
  if (!u_H.allFinite() || std::abs(u_H.norm() - 1.0) > 1e-6) {
    throw std::invalid_argument("CalcFingertipForceLimit: u_H must be a unit vector");
  }
  const model::Finger& f = hand.fingers()[static_cast<std::size_t>(finger)];
  const Eigen::VectorXd Jtu = kinematics.J_S(finger).transpose() * u_H;
  double limit = std::numeric_limits<double>::infinity();
  for (int k = 0; k < f.num_coordinates; ++k) {
    const double lever = std::abs(Jtu[k]);
    if (lever > 1e-9) {
      limit = std::min(limit, hand.effort_limits()[f.first_coordinate + k] / lever);
    }
  }
  return limit;
}

StiffnessChoice ChooseThumbStiffness(const SpringRequest& request, const MarginChords& chords,
                                     const SpringBodies& bodies) {
  request.Validate();
  const std::size_t m = chords.planned_chord_m.size();
  if (m == 0 || bodies.thumb_mass_kg.size() != m || bodies.finger_mass_kg.size() != m ||
      bodies.reduced_mass_kg.size() != m || bodies.finger_force_limit_N.size() != m ||
      bodies.spring_unit_H.size() != m) {
    throw std::invalid_argument("ChooseThumbStiffness: one mass, limit and unit per spring");
  }
  const double dt = request.control_period_s;
  const double K_req = request.thumb_stiffness_N_per_m;
  const double springs_on_thumb = static_cast<double>(m);
  std::ostringstream why;
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
  };
  StiffnessChoice out;
  out.min_stiffness_N_per_m = K_req;
  // Damping of spring i at stiffness K (header comment) and its cap.
  std::vector<double> cap(m);
  for (std::size_t i = 0; i < m; ++i) {
    cap[i] = std::min(bodies.thumb_mass_kg[i] / (springs_on_thumb * dt),
                      bodies.finger_mass_kg[i] / dt);
  }
  auto damping = [&](std::size_t i, double K) {
    const double base = request.thumb_damping_ratio
                            ? CalcDamping(*request.thumb_damping_ratio, K_req,
                                          bodies.reduced_mass_kg[i])
                            : request.thumb_damping_N_s_per_m;
    return std::max(base, std::min(base * std::sqrt(K / K_req), cap[i]));
  };
  auto stable = [&](double K) {
    for (std::size_t i = 0; i < m; ++i) {
      if (K > damping(i, K) / dt) return false;
    }
    return true;
  };
  // The force per spring at e = 0 against the fingertip force limits: the named rule first.
  // Above the smallest limit the grip is capped there, and the hold rule's margin falls in
  // proportion, s × limit / F; refused only when that is below 1 (no grip these springs can
  // make holds the weight by the hold rule).
  double F0 = std::max(chords.planned_force_N, request.min_grip_force_N);
  Eigen::Vector3d pull = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < m; ++i) pull += bodies.spring_unit_H[i];
  out.grip_safety_factor = request.grip_safety_factor;
  std::size_t weakest = 0;
  for (std::size_t i = 1; i < m; ++i) {
    if (bodies.finger_force_limit_N[i] < bodies.finger_force_limit_N[weakest]) weakest = i;
  }
  const double F_limit = bodies.finger_force_limit_N[weakest];
  MarginChords capped = chords;
  std::string cap_note;
  if (F0 > F_limit) {
    const double s = request.grip_safety_factor * F_limit / chords.planned_force_N;
    const std::string rule =
        "grip force " + num(F0) + " N per spring exceeds the fingertip force limit " +
        num(F_limit) + " N of " +
        (weakest < bodies.finger_names.size() ? "the " + bodies.finger_names[weakest]
                                              : "finger " + std::to_string(weakest + 1)) +
        " along its spring at the contact configuration (joint effort limits)";
    if (s < 1.0) {
      out.why = rule + ": at the limit the springs hold " + num(s) + " x the weight";
      return out;
    }
    out.grip_safety_factor = s;
    cap_note = "; " + rule + ": capped there, the springs hold " + num(s) + " x the weight (of " +
               num(request.grip_safety_factor) + ")";
    const double scale = F_limit / F0;
    capped.planned_force_N = F_limit;
    for (double& f : capped.force_N) f *= scale;
    F0 = F_limit;
  }
  // The thumb pushes with the sum of the spring pulls: above its limit its drives saturate and
  // the grip falls short of the plan in proportion (reported, not refused: see the header).
  out.thumb_push_N = F0 * pull.norm();
  out.thumb_force_limit_N = bodies.thumb_force_limit_N;
  // The largest stable K on the grid (the bound grows with the capped damping).
  double K_max = K_req;
  while (stable(K_max * 1.05) && K_max < 1e6) K_max *= 1.05;
  out.max_stiffness_N_per_m = K_max;
  // Per spring the planned-force limit: finger i's own.
  const std::vector<double>& limit = bodies.finger_force_limit_N;
  std::string last;
  for (double K = K_req; K <= K_max * (1 + 1e-12); K *= 1.05) {
    MarginRestLengths rest = MarginRestLengthsAt(capped, K, request.min_grip_force_N, limit,
                                                 bodies.spring_unit_H,
                                                 bodies.thumb_force_limit_N);
    if (rest.rest_length_m.empty()) {
      last = "a rest length <= 0 at K " + num(K) + " N/m";
      continue;
    }
    bool fits = true;
    for (std::size_t i = 0; i < m && fits; ++i) {
      // The squeeze that makes the grip force at the planned chord, F / K (the margin's
      // d − L_min on top is the chords' spread, which no K changes).
      const double squeeze = rest.planned_grip_force_N / K;
      if (squeeze > request.max_squeeze_fraction * rest.planned_chord_m[i] + 1e-12) {
        fits = false;
        last = "spring " + std::to_string(i + 1) + " squeezes " + num(1000 * squeeze) +
               " mm at K " + num(K) + " N/m, more than " + num(request.max_squeeze_fraction) +
               " x its " + num(1000 * rest.planned_chord_m[i]) + " mm chord";
      } else if (rest.rest_length_m[i] < chords.contact_radius_sum_m[i]) {
        fits = false;
        last = "spring " + std::to_string(i + 1) + " rest length " +
               num(1000 * rest.rest_length_m[i]) + " mm at K " + num(K) +
               " N/m is below the two fingertip radii " +
               num(1000 * chords.contact_radius_sum_m[i]) + " mm";
      } else if (rest.planned_force_N[i] > limit[i] * (1 + 1e-9)) {
        fits = false;
        last = "spring " + std::to_string(i + 1) + " pulls " + num(rest.planned_force_N[i]) +
               " N at its planned chord, above the fingertip limit " + num(limit[i]) + " N";
      }
    }
    if (!fits) continue;
    out.ok = true;
    out.stiffness_N_per_m = K;
    for (std::size_t i = 0; i < m; ++i) out.damping_N_s_per_m.push_back(damping(i, K));
    out.thumb_push_N = 0.0;
    {
      Eigen::Vector3d push = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < m; ++i) push += rest.planned_force_N[i] * bodies.spring_unit_H[i];
      out.thumb_push_N = push.norm();
    }
    out.rest = std::move(rest);
    why << "K " << num(K) << " N/m: the smallest from the paper's " << num(K_req)
        << " N/m up (5 % steps) whose squeeze F/K stays within "
        << num(request.max_squeeze_fraction)
        << " of each planned chord, every rest length at least the two fingertip radii and the planned "
           "forces within the fingertip force limits; at most "
        << num(K_max)
        << " N/m, where the sampled 1 kHz loop needs K dt <= D (half the zero-order-hold "
           "limit 2 D/dt) with D capped at half of 2 m/dt (the thumb's links-only mass shared "
           "by its "
        << m << " springs); D follows K as sqrt(K/" << num(K_req) << ")" << cap_note;
    out.why = why.str();
    return out;
  }
  out.why = "no thumb-spring stiffness from " + num(K_req) + " to " + num(K_max) +
            " N/m (the sampled-loop bound) meets the squeeze, rest-length and force rules (at " +
            num(K_max) + " N/m: " + last + ")";
  return out;
}

SpringBodies CalcSpringBodies(const model::HandKinematics& kinematics, int thumb,
                              const std::vector<int>& fingers,
                              const std::vector<Eigen::Vector3d>& u_H) {
  using Eigen::Vector3d;
  if (u_H.size() != fingers.size()) {
    throw std::invalid_argument("CalcSpringBodies: u_H: one per finger (" +
                                std::to_string(fingers.size()) + "), got " +
                                std::to_string(u_H.size()));
  }
  SpringBodies bodies;
  Vector3d pull = Vector3d::Zero();
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    const int f = fingers[i];
    const Vector3d& u = u_H[i];
    const double m1 = CalcEffectiveMass(kinematics, thumb, u);
    const double mi = CalcEffectiveMass(kinematics, f, u);
    bodies.thumb_mass_kg.push_back(m1);
    bodies.finger_mass_kg.push_back(mi);
    bodies.reduced_mass_kg.push_back(1.0 / (1.0 / m1 + 1.0 / mi));
    bodies.finger_force_limit_N.push_back(CalcFingertipForceLimit(kinematics, f, u));
    bodies.spring_unit_H.push_back(u);
    bodies.finger_names.push_back(kinematics.hand().fingers()[static_cast<std::size_t>(f)].name);
    pull += u;
  }
  bodies.thumb_force_limit_N = pull.norm() > 1e-9
                                   ? CalcFingertipForceLimit(kinematics, thumb, pull.normalized())
                                   : std::numeric_limits<double>::infinity();
  return bodies;
}

}  // namespace vsg::planner
