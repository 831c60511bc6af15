#pragma once
// Shared helpers of the executor tests: the built-in hands, a grasp plan for them, an
// independent virtual-spring energy (the oracle of the gradient tests) and a scripted
// HandInterface test double.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "executor/config.h"
#include "executor/executor.h"
#include "executor/hand_interface.h"
#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/kinematics.h"
#include "tests/model/reference_dynamics.h"

namespace vsg::datasets::internal {
const std::vector<std::pair<std::string_view, std::string_view>>& BuiltinHandUrdfs();
}  // namespace vsg::datasets::internal

namespace vsg::executor::testing {

using model::HandVector;

inline constexpr const char* kDlr = "dlr-hit-ii";
inline constexpr const char* kAllegro = "allegro-v4";

/// A built-in hand, parsed once (the executor keeps a pointer, so it lives for the process).
inline const model::Hand& BuiltinHand(std::string_view name) {
  static std::map<std::string, std::unique_ptr<model::Hand>, std::less<>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  for (const auto& [n, urdf] : datasets::internal::BuiltinHandUrdfs()) {
    if (n == name) {
      auto hand = std::make_unique<model::Hand>(
          model::Hand::FromUrdf(urdf, "builtin:" + std::string(name)));
      return *cache.emplace(std::string(name), std::move(hand)).first->second;
    }
  }
  throw std::invalid_argument("no built-in hand '" + std::string(name) + "'");
}

/// A hand read from tests/executor/data (parsed once, lives for the process).
inline const model::Hand& DataHand(const std::string& file) {
  static std::map<std::string, std::unique_ptr<model::Hand>, std::less<>> cache;
  auto it = cache.find(file);
  if (it != cache.end()) return *it->second;
  const std::string path = std::string(VSG_TEST_DATA_DIR) + "/" + file;
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open test data '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  auto hand = std::make_unique<model::Hand>(model::Hand::FromUrdf(text.str(), path));
  return *cache.emplace(file, std::move(hand)).first->second;
}

/// Mid-range of every coordinate's limits.
inline HandVector MidRange(const model::Hand& hand) {
  return 0.5 * (hand.lower_limits() + hand.upper_limits());
}

/// Uniform random coordinates inside the limits (shrunk by `inset` of the range on each side).
inline HandVector RandomQ(const model::Hand& hand, std::mt19937& rng, double inset = 0.05) {
  HandVector q(hand.num_coordinates());
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    const double lo = hand.lower_limits()[k], hi = hand.upper_limits()[k];
    std::uniform_real_distribution<double> u(lo + inset * (hi - lo), hi - inset * (hi - lo));
    q[k] = u(rng);
  }
  return q;
}

inline HandVector RandomVector(int n, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  HandVector v(n);
  for (int k = 0; k < n; ++k) v[k] = u(rng);
  return v;
}

/// Fingertip sphere centres at q.
inline std::vector<Eigen::Vector3d> Tips(const model::Hand& hand, const HandVector& q) {
  model::HandKinematics kin(hand);
  kin.Update(q);
  std::vector<Eigen::Vector3d> x;
  for (int f = 0; f < hand.num_fingers(); ++f) x.push_back(kin.p_HS(f));
  return x;
}

/// A plan for `fingers` (names, thumb first, in hand order after the thumb): preshape at mid
/// range, each fingertip moving in 0.5 s a third of the way to the centroid of the tips, springs
/// with the paper's parameters.
inline model::GraspPlan MakePlan(const model::Hand& hand, const std::vector<std::string>& fingers) {
  model::GraspPlan plan;
  plan.hand.name = hand.name();
  const HandVector q0 = MidRange(hand);
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    plan.preshape.emplace_back(hand.coordinate_joint(k).name, q0[k]);
  }
  const std::vector<Eigen::Vector3d> x = Tips(hand, q0);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const std::string& name : fingers) c += x[*hand.FindFinger(name)];
  c /= static_cast<double>(fingers.size());
  for (const std::string& name : fingers) {
    const Eigen::Vector3d& x0 = x[*hand.FindFinger(name)];
    model::PlannedFinger pf;
    pf.name = name;
    pf.contact_normal_H = (c - x0).normalized();
    const Eigen::Vector3d end = x0 + (c - x0) / 3.0;
    pf.contact_point_H_m = end;
    pf.approach_path = {{0.0, x0}, {0.25, 0.5 * (x0 + end)}, {0.5, end}};
    plan.fingers.push_back(pf);
  }
  for (std::size_t i = 1; i < fingers.size(); ++i) {
    model::ThumbSpring s;
    s.finger = fingers[i];
    plan.thumb_springs.push_back(s);
  }
  for (std::size_t i = 1; i + 1 < fingers.size(); ++i) {
    model::CollisionSpring s;
    s.finger_a = fingers[i];
    s.finger_b = fingers[i + 1];
    plan.collision_springs.push_back(s);
  }
  return plan;
}

/// Every finger of the hand, thumb first.
inline std::vector<std::string> AllFingers(const model::Hand& hand) {
  std::vector<std::string> names;
  for (const model::Finger& f : hand.fingers()) names.push_back(f.name);
  return names;
}

/// The torque kind each built-in hand reports (the DLR/HIT II has joint torque sensors).
inline TorqueSensing KindOf(std::string_view hand) {
  return hand == kDlr ? TorqueSensing::kJointTorqueSensor : TorqueSensing::kExternalEstimate;
}

/// A config over all fingers of the hand with a contact threshold of 5 σ (σ = 0.005 N·m).
inline ExecutorConfig MakeConfig(std::string_view hand_name,
                                 Strategy strategy = Strategy::kAdaptive) {
  const model::Hand& hand = BuiltinHand(hand_name);
  model::GraspPlan plan = MakePlan(hand, AllFingers(hand));
  plan.contact_detection.threshold_N_m = 0.025;
  return BuildExecutorConfig(plan, hand, strategy, KindOf(hand_name), "test");
}

/// Independent energy of the spring frame (eq. 2, 6, 8) from the model's sphere centres.
inline double SpringEnergy(const model::Hand& hand, const std::vector<SpringConfig>& thumb,
                           const std::vector<SpringConfig>& collision, const HandVector& q) {
  const std::vector<Eigen::Vector3d> x = Tips(hand, q);
  double V = 0.0;
  for (const SpringConfig& s : thumb) {
    const double l = (x[s.finger_a] - x[s.finger_b]).norm();
    V += 0.5 * s.stiffness_N_per_m * (l - s.length_m) * (l - s.length_m);
  }
  for (const SpringConfig& s : collision) {
    const double l = (x[s.finger_a] - x[s.finger_b]).norm();
    if (l <= s.length_m) V += 0.5 * s.stiffness_N_per_m * (l - s.length_m) * (l - s.length_m);
  }
  return V;
}

/// Independent energy of the null-space posture (JointGains::null_space_stiffness_N_m_per_rad)
/// of the fingers `ex` holds one for: ½ k Σ_i (n_iᵀ (q_f − q_c))² over an orthonormal basis n_i
/// of the null space of the fingertip centre's Jacobian at q_c, that Jacobian by central
/// differences of the sphere centres and the basis from its SVD (not the executor's J⁺J).
inline double PostureEnergy(const model::Hand& hand, const GraspExecutor& ex, double k,
                            const HandVector& q) {
  double V = 0.0;
  for (int f = 0; f < hand.num_fingers(); ++f) {
    const model::Finger& fi = hand.fingers()[f];
    const int m = fi.num_coordinates;
    if (!ex.null_space_held(f) || m <= 3) continue;
    HandVector q_c = q;
    q_c.segment(fi.first_coordinate, m) = ex.null_space_q(f);
    Eigen::MatrixXd J(3, m);
    for (int j = 0; j < m; ++j) {
      const double h = 1e-6;
      HandVector qp = q_c, qm = q_c;
      qp[fi.first_coordinate + j] += h;
      qm[fi.first_coordinate + j] -= h;
      J.col(j) = (Tips(hand, qp)[f] - Tips(hand, qm)[f]) / (2.0 * h);
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    const Eigen::VectorXd dq = q.segment(fi.first_coordinate, m) - ex.null_space_q(f);
    for (int i = svd.rank(); i < m; ++i) {
      const double c = svd.matrixV().col(i).dot(dq);
      V += 0.5 * k * c * c;
    }
  }
  return V;
}

/// Central finite-difference gradient of f over q.
inline HandVector FdGradient(const std::function<double(const HandVector&)>& f, const HandVector& q,
                             double h = 1e-6) {
  HandVector g(q.size());
  for (int k = 0; k < q.size(); ++k) {
    HandVector qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    g[k] = (f(qp) - f(qm)) / (2.0 * h);
  }
  return g;
}

/// Central finite-difference directional derivative of f at q along v.
inline double FdDirectional(const std::function<double(const HandVector&)>& f, const HandVector& q,
                            const HandVector& v, double h = 1e-6) {
  return (f(q + h * v) - f(q - h * v)) / (2.0 * h);
}

/// Distance between two fingertip sphere centres at q.
inline double TipDistance(const model::Hand& hand, int a, int b, const HandVector& q) {
  const std::vector<Eigen::Vector3d> x = Tips(hand, q);
  return (x[a] - x[b]).norm();
}

/// Joint torque the hand's sensor reads when held still at q against gravity g_H while the
/// contacts apply tau_ext: τ_s = −τ_g − τ_ext (the link's momentum does not change).
inline HandVector StaticSensorTorque(const model::Hand& hand, const HandVector& q,
                                     const Eigen::Vector3d& g_H, const HandVector& tau_ext) {
  model::HandKinematics kin(hand);
  kin.Update(q);
  HandVector tau_g;
  tau_g = model::testing::ReferenceGravityForces(kin, g_H);
  return -tau_g - tau_ext;
}

/// A HandInterface test double whose samples come from a script.
class ScriptedHand final : public HandInterface {
 public:
  using Script = std::function<void(int cycle, HandState* state)>;

  ScriptedHand(const model::Hand& hand, TorqueSensing kind, Script script)
      : n_(hand.num_coordinates()), kind_(kind), script_(std::move(script)) {
    limits_.lower_rad = hand.lower_limits();
    limits_.upper_rad = hand.upper_limits();
    limits_.effort_N_m = hand.effort_limits();
    limits_.velocity_rad_per_s.setZero(n_);
  }

  int num_coordinates() const noexcept override { return n_; }
  TorqueSensing torque_kind() const noexcept override { return kind_; }
  const HandLimits& limits() const noexcept override { return limits_; }
  HandFault fault() const noexcept override { return HandFault::kNone; }

  HandIoStatus Read(HandState* state) noexcept override {
    *state = MakeHandState(n_, kind_);
    script_(cycle_++, state);
    state->valid = true;
    return HandIoStatus::kOk;
  }

  HandIoStatus Write(const Eigen::Ref<const HandVector>& tau) noexcept override {
    if (tau.size() != n_ || !tau.allFinite()) return HandIoStatus::kRejected;
    last_command_ = tau.cwiseMax(-limits_.effort_N_m).cwiseMin(limits_.effort_N_m);
    ++writes_;
    return HandIoStatus::kOk;
  }

  const HandVector& last_command() const { return last_command_; }
  int writes() const { return writes_; }

 private:
  int n_;
  TorqueSensing kind_;
  Script script_;
  HandLimits limits_;
  HandVector last_command_;
  int cycle_{0};
  int writes_{0};
};

}  // namespace vsg::executor::testing
