#include "model/kinematics.h"

#include <cassert>

namespace vsg::model {

HandKinematics::HandKinematics(const Hand& hand)
    : hand_(&hand),
      X_HL_(hand.links().size(), Eigen::Isometry3d::Identity()),
      axis_H_(hand.joints().size(), Eigen::Vector3d::UnitZ()),
      origin_H_(hand.joints().size(), Eigen::Vector3d::Zero()),
      p_HS_(hand.fingers().size(), Eigen::Vector3d::Zero()),
      link_finger_(hand.links().size(), -1) {
  q_.setZero(hand.num_coordinates());
  for (const Finger& f : hand.fingers()) {
    J_S_.emplace_back(FingerJacobian::Zero(3, f.num_coordinates));
    J_T_.emplace_back(FingerJacobian::Zero(3, f.num_coordinates));
  }
  // The finger whose joints move each link: that of the nearest movable joint towards the palm.
  for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
    for (int at = l; hand.links()[at].parent_joint >= 0;) {
      const Joint& joint = hand.joints()[hand.links()[at].parent_joint];
      if (joint.coordinate >= 0) {
        link_finger_[l] = hand.coordinate_finger(joint.coordinate);
        break;
      }
      at = joint.parent_link;
    }
  }
  // Parent-before-child order: repeatedly take joints whose parent link is placed.
  std::vector<bool> placed(hand.links().size(), false);
  for (int l = 0; l < static_cast<int>(hand.links().size()); ++l) {
    if (hand.links()[l].parent_joint < 0) placed[l] = true;
  }
  std::vector<bool> done(hand.joints().size(), false);
  for (bool progress = true; progress;) {
    progress = false;
    for (int j = 0; j < static_cast<int>(hand.joints().size()); ++j) {
      if (done[j] || !placed[hand.joints()[j].parent_link]) continue;
      topo_joints_.push_back(j);
      done[j] = true;
      placed[hand.joints()[j].child_link] = true;
      progress = true;
    }
  }
  Update(q_);
}

void HandKinematics::Update(const Eigen::Ref<const HandVector>& q) {
  assert(q.size() == hand_->num_coordinates());
  q_ = q;
  const auto& joints = hand_->joints();
  for (int j : topo_joints_) {
    const Joint& joint = joints[j];
    const Eigen::Isometry3d X_HJ0 = X_HL_[joint.parent_link] * joint.X_PJ;
    Eigen::Isometry3d X_HC = X_HJ0;
    if (joint.type != JointType::kFixed) {
      const double theta = joint.mimic_multiplier * q_[joint.coordinate] + joint.mimic_offset;
      if (joint.type == JointType::kPrismatic) {
        X_HC.translate(joint.axis * theta);
      } else {
        X_HC.rotate(Eigen::AngleAxisd(theta, joint.axis));
      }
    }
    X_HL_[joint.child_link] = X_HC;
    origin_H_[j] = X_HJ0.translation();
    axis_H_[j] = X_HJ0.linear() * joint.axis;
  }
  for (int fi = 0; fi < hand_->num_fingers(); ++fi) {
    const Finger& f = hand_->fingers()[fi];
    const Eigen::Isometry3d& X_HT = X_HL_[f.tip_link];
    p_HS_[fi] = X_HT * f.p_TS;
    J_S_[fi].setZero(3, f.num_coordinates);
    AccumulateColumns(fi, f.tip_link, p_HS_[fi], &J_S_[fi]);
    J_T_[fi].setZero(3, f.num_coordinates);
    AccumulateColumns(fi, f.tip_link, X_HT.translation(), &J_T_[fi]);
  }
}

void HandKinematics::AccumulateColumns(int finger, int link, const Eigen::Vector3d& p_H,
                                       FingerJacobian* J) const {
  const auto& joints = hand_->joints();
  const int first = hand_->fingers()[finger].first_coordinate;
  for (int l = link; hand_->links()[l].parent_joint >= 0;) {
    const int j = hand_->links()[l].parent_joint;
    const Joint& joint = joints[j];
    if (joint.type != JointType::kFixed) {
      const int col = joint.coordinate - first;
      if (joint.type == JointType::kPrismatic) {
        J->col(col) += joint.mimic_multiplier * axis_H_[j];
      } else {
        J->col(col) += joint.mimic_multiplier * axis_H_[j].cross(p_H - origin_H_[j]);
      }
    }
    l = joint.parent_link;
  }
}

void HandKinematics::AccumulateAngular(int finger, int link, FingerJacobian* Jw) const {
  const auto& joints = hand_->joints();
  const int first = hand_->fingers()[finger].first_coordinate;
  for (int l = link; hand_->links()[l].parent_joint >= 0;) {
    const int j = hand_->links()[l].parent_joint;
    const Joint& joint = joints[j];
    if (joint.type == JointType::kRevolute || joint.type == JointType::kContinuous) {
      Jw->col(joint.coordinate - first) += joint.mimic_multiplier * axis_H_[j];
    }
    l = joint.parent_link;
  }
}

void HandKinematics::CalcPointJacobian(int finger, int link, const Eigen::Vector3d& p_H,
                                       FingerJacobian* J) const {
  // A link of another finger would index columns outside this finger's block.
  assert(link_finger_[link] == finger || link_finger_[link] < 0);
  J->setZero(3, hand_->fingers()[finger].num_coordinates);
  AccumulateColumns(finger, link, p_H, J);
}

void HandKinematics::CalcAngularJacobian(int finger, int link, FingerJacobian* J) const {
  assert(link_finger_[link] == finger || link_finger_[link] < 0);
  J->setZero(3, hand_->fingers()[finger].num_coordinates);
  AccumulateAngular(finger, link, J);
}

}  // namespace vsg::model
