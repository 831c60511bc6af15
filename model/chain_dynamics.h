#pragma once
/// @file
/// The hand's dynamics, computed in one pass per finger chain: fingertip sphere centres, their
/// velocities and Jacobians, the generalised gravity forces, the finger blocks of the
/// joint-space mass matrix, the generalised momentum and the velocity-product torques. The one
/// implementation of them: the executor's cycle (it keeps GraspExecutor::Update inside its 2 µs
/// budget), the planner's effective masses, the momentum observer, the simulator's and the
/// hardware loop's gravity compensation and the emulator all use it. model::HandKinematics
/// keeps the geometry (every link's pose, point and angular Jacobians); the tests compare the
/// two (tests/executor/chain_dynamics_test.cc) and both with a per-link Jacobian reference of
/// the dynamics (tests/model/reference_dynamics.h). The composite-rigid-body recursion visits
/// every link once, where per-link Jacobians cost O(chain²) per query.
///
/// Method, per finger with chain joints j = 1..J (palm → tip), all in H about a reference point
/// r (the first movable joint of the finger, for conditioning):
///  - forward pass: link poses; joint unit twists ξ_j = m_j (a_j, (o_j − r) × a_j) for a revolute
///    joint (axis a_j through o_j, mimic multiplier m_j), m_j (0, a_j) for a prismatic one;
///  - backward pass: composite mass, first moment h and rotational inertia about r of the links
///    distal of each joint;
///  - M_jk = ξ_jᵀ I^c_max(j,k) ξ_k, folded onto the actuated coordinates (a coordinate driving
///    several coupled joints sums their rows and columns);
///  - gravity: τ_g,j = ξ_jᵀ (h^c_j × g, m^c_j g), the wrench of the distal links' weight;
///  - momentum: p_j = ξ_jᵀ Σ_{l distal of j} (spatial momentum of link l), the link twists
///    accumulated in the forward pass (M q̇ without M, what the contact observer needs);
///  - velocity-product torque ∂T/∂q_j = ½ q̇ᵀ (∂M/∂q_j) q̇ = (C(q, q̇)ᵀ q̇)_j, T the kinetic
///    energy: turning joint j by ε (q̇ held) moves every distal link rigidly by exp(ε ξ_j), so
///    its twist V_l becomes V_j + Ad(V_l − V_j) with V_j = Σ_{i ≤ j} q̇_i ξ_i the twist of joint
///    j's child; the energy of the moved body is that of the unmoved one with the twist
///    Ad⁻¹ V_l', and d/dε of it is the link momentum P_l paired with [V_j, ξ_j]:
///      ∂T/∂q_j = P^c_j · [V_j, ξ_j],  [(ω₁, v₁), (ω₂, v₂)] = (ω₁ × ω₂, ω₁ × v₂ − ω₂ × v₁),
///    P^c_j the composite momentum distal of j (the one the momentum recursion sums). It is
///    what ṗ = τ + τ_g + τ_ext + C(q, q̇)ᵀ q̇ needs beyond p (contact_detector.h); checked against
///    finite differences of ½ q̇ᵀ M(q) q̇ in tests/executor/chain_dynamics_test.cc.
/// Only links on the palm → fingertip chain carry mass here (links off the chains are rigid with
/// the palm and carry none).

#include <vector>

#include "model/hand.h"
#include "model/types.h"

namespace vsg::model {

/// One finger's block of the mass matrix.
using FingerMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFingerDofs,
                                   kMaxFingerDofs>;

/// Workspace over one Hand; the Hand must outlive it. Construction sizes every buffer.
class ChainDynamics {
 public:
  /// @note not real-time safe
  explicit ChainDynamics(const Hand& hand);

  /// Evaluates everything at the actuated coordinates q and velocities qd
  /// (hand.num_coordinates() entries each) with gravity g_H [m/s²] in H. `momentum`: also the
  /// generalised momentum M q̇ (by a recursion over the links' spatial momenta, without forming
  /// M); `mass_matrix`: also the finger blocks of M.
  /// @note real-time safe
  void Update(const Eigen::Ref<const HandVector>& q,
              const Eigen::Ref<const HandVector>& qd, const Eigen::Vector3d& g_H,
              bool momentum, bool mass_matrix) noexcept;

  /// Fingertip sphere centre of finger f in H [m], its velocity J_S q̇ [m/s] and its 3×n_f
  /// Jacobian w.r.t. finger f's coordinates.
  const Eigen::Vector3d& p_HS(int finger) const { return fingers_[finger].p_HS; }
  const Eigen::Vector3d& v_HS(int finger) const { return fingers_[finger].v_HS; }
  const FingerJacobian& J_S(int finger) const { return fingers_[finger].J_S; }
  /// Generalised forces gravity exerts, τ_g (compensate with −τ_g) [N·m].
  const HandVector& tau_g() const { return tau_g_; }
  /// n_f × n_f block of finger f of the mass matrix [kg·m²], and the generalised momentum
  /// M q̇ of every coordinate [kg·m²/s] (each valid when Update computed it).
  const FingerMatrix& M(int finger) const { return fingers_[finger].M; }
  /// The whole joint-space mass matrix over the actuated coordinates [kg·m²], block-diagonal
  /// by finger (valid when Update computed the mass matrix).
  /// @note real-time safe when M already has the hand's size
  void CalcMassMatrix(HandMatrix* M) const;
  const HandVector& momentum() const { return momentum_; }
  /// The velocity-product torque ∂T/∂q = C(q, q̇)ᵀ q̇ of every coordinate [N·m] (valid when
  /// Update computed the momentum).
  const HandVector& velocity_product() const { return velocity_product_; }

 private:
  // How a fixed rotation R_PJ is applied: not at all, as a signed column permutation, or as a
  // general product.
  enum class RotationKind : std::uint8_t { kIdentity, kSignedPermutation, kGeneral };
  struct ChainJoint {
    JointType type{JointType::kFixed};
    RotationKind rotation_kind{RotationKind::kGeneral};
    Eigen::Matrix3d R_PJ{Eigen::Matrix3d::Identity()};
    int perm[3]{0, 1, 2};          // signed permutation: column c of R·R_PJ is
    double perm_sign[3]{1, 1, 1};  // perm_sign[c] · column perm[c] of R
    Eigen::Vector3d p_PJ{Eigen::Vector3d::Zero()};
    Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};
    int axis_index{-1};  // 0, 1, 2 for ±x, ±y, ±z; -1 for a general axis
    double axis_sign{1.0};
    int column{-1};  // coordinate − finger.first_coordinate, -1 for fixed
    double multiplier{1.0};
    double offset{0.0};
    // The child link's mass properties.
    double mass_kg{0.0};
    Eigen::Vector3d p_LCm{Eigen::Vector3d::Zero()};
    Eigen::Matrix3d I_Cm_L{Eigen::Matrix3d::Zero()};
  };
  struct FingerWork {
    int first_coordinate{0};
    int num_coordinates{0};
    int num_joints{0};
    Eigen::Vector3d p_TS{Eigen::Vector3d::Zero()};
    ChainJoint joints[kMaxChainJoints];
    // Per cycle, per chain joint j: its unit twist about the reference point and the mass
    // properties of its child link about the reference point.
    Eigen::Vector3d omega[kMaxChainJoints];
    Eigen::Vector3d v[kMaxChainJoints];
    double m[kMaxChainJoints];
    Eigen::Vector3d h[kMaxChainJoints];
    Eigen::Matrix3d I[kMaxChainJoints];
    Eigen::Vector3d L[kMaxChainJoints];  // the child link's linear momentum
    Eigen::Vector3d A[kMaxChainJoints];  // and angular momentum about r
    Eigen::Vector3d W[kMaxChainJoints];  // twist of joint j's child: angular velocity
    Eigen::Vector3d U[kMaxChainJoints];  // and velocity of the point at r
    Eigen::Vector3d p_HS{Eigen::Vector3d::Zero()};
    Eigen::Vector3d v_HS{Eigen::Vector3d::Zero()};
    FingerJacobian J_S;
    FingerMatrix M;
  };

  void UpdateFinger(FingerWork* f, const Eigen::Ref<const HandVector>& q,
                    const Eigen::Ref<const HandVector>& qd, const Eigen::Vector3d& g_H,
                    bool momentum, bool mass_matrix) noexcept;

  std::vector<FingerWork> fingers_;
  HandVector tau_g_;
  HandVector momentum_;
  HandVector velocity_product_;
};

}  // namespace vsg::model
