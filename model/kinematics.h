#pragma once
/// @file
/// Forward kinematics, fingertip Jacobians, gravity forces and the joint-space mass matrix of a
/// Hand, in the hand base (palm) frame H and in actuated coordinates (coupling folded in).

#include <vector>

#include "model/hand.h"
#include "model/types.h"

namespace vsg::model {

/// Workspace for kinematic queries on one Hand. Construction sizes every buffer; Update() and
/// the Calc*() functions allocate nothing.
/// The Hand must outlive this object.
class HandKinematics {
 public:
  explicit HandKinematics(const Hand& hand);

  const Hand& hand() const { return *hand_; }

  /// Computes link poses, fingertip frames, sphere centres and their Jacobians at the actuated
  /// coordinates q (size hand.num_coordinates()). Precondition: q has that size.
  /// @note real-time safe
  void Update(const Eigen::Ref<const HandVector>& q);

  /// Pose of link l in H (valid after Update()).
  const Eigen::Isometry3d& X_HL(int link) const { return X_HL_[link]; }
  /// Fingertip frame of finger f in H.
  const Eigen::Isometry3d& X_HT(int finger) const {
    return X_HL_[hand_->fingers()[finger].tip_link];
  }
  /// Fingertip sphere centre of finger f in H [m].
  const Eigen::Vector3d& p_HS(int finger) const { return p_HS_[finger]; }
  /// 3×n_f Jacobian of the sphere centre of finger f w.r.t. that finger's coordinates.
  const FingerJacobian& J_S(int finger) const { return J_S_[finger]; }
  /// 3×n_f Jacobian of the fingertip frame origin of finger f.
  const FingerJacobian& J_T(int finger) const { return J_T_[finger]; }

  /// 3×n_f Jacobian of the point p_H (expressed in H, rigidly attached to link `link` of finger
  /// f) w.r.t. that finger's coordinates. Valid after Update(). Precondition: `link` is moved by
  /// finger f's joints only, or is rigid with the palm (then J = 0); checked in debug builds.
  /// @note real-time safe
  void CalcPointJacobian(int finger, int link, const Eigen::Vector3d& p_H, FingerJacobian* J) const;

  /// 3×n_f angular-velocity Jacobian of link `link` of finger f (its angular velocity in H per
  /// unit rate of each of the finger's coordinates). Valid after Update(); same precondition as
  /// CalcPointJacobian. The dynamics (gravity forces, mass matrix) are model::ChainDynamics's.
  /// @note real-time safe
  void CalcAngularJacobian(int finger, int link, FingerJacobian* J) const;

  /// The actuated coordinates of the last Update().
  const HandVector& q() const { return q_; }

 private:
  // Adds to J (3×n_f) the column contributions of every movable joint on finger f's chain up
  // to and including link `link`, for point p_H.
  void AccumulateColumns(int finger, int link, const Eigen::Vector3d& p_H, FingerJacobian* J) const;
  void AccumulateAngular(int finger, int link, FingerJacobian* Jw) const;

  const Hand* hand_;
  HandVector q_;
  std::vector<Eigen::Isometry3d> X_HL_;
  std::vector<Eigen::Vector3d> axis_H_;    // per joint: world axis
  std::vector<Eigen::Vector3d> origin_H_;  // per joint: joint origin in H
  std::vector<Eigen::Vector3d> p_HS_;
  std::vector<FingerJacobian> J_S_;
  std::vector<FingerJacobian> J_T_;
  std::vector<int> link_finger_;  // finger moving each link, -1 if rigid with palm
  std::vector<int> topo_joints_;  // joints in parent-before-child order
};

}  // namespace vsg::model
