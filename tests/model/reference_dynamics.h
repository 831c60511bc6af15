#pragma once
// The hand's gravity forces and mass matrix summed link by link from model::HandKinematics's
// point and angular Jacobians: τ_g = Σ_l J_v,lᵀ m_l g and M = Σ_l (m_l J_v,lᵀ J_v,l + J_ω,lᵀ I_l
// J_ω,l) over the links of every finger chain. A second, independent implementation of what
// model::ChainDynamics computes by its one-pass recursion; the tests compare the two. Slow
// (O(chain²) per link) and allocation-free only by luck: tests only.

#include "model/hand.h"
#include "model/kinematics.h"
#include "model/types.h"

namespace vsg::model::testing {

/// τ_g at the kinematics' last Update() for gravity g_H [m/s²] in H [N·m].
inline HandVector ReferenceGravityForces(const HandKinematics& kin, const Eigen::Vector3d& g_H) {
  const Hand& hand = kin.hand();
  HandVector tau_g = HandVector::Zero(hand.num_coordinates());
  FingerJacobian J;
  for (int fi = 0; fi < hand.num_fingers(); ++fi) {
    const Finger& f = hand.fingers()[fi];
    for (int j : f.chain) {
      const int l = hand.joints()[j].child_link;
      const Link& link = hand.links()[l];
      if (link.mass_kg <= 0.0) continue;
      kin.CalcPointJacobian(fi, l, kin.X_HL(l) * link.p_LCm, &J);
      tau_g.segment(f.first_coordinate, f.num_coordinates) += J.transpose() * (link.mass_kg * g_H);
    }
  }
  return tau_g;
}

/// M(q) at the kinematics' last Update() [kg·m²], block-diagonal by finger.
inline HandMatrix ReferenceMassMatrix(const HandKinematics& kin) {
  const Hand& hand = kin.hand();
  const int n = hand.num_coordinates();
  HandMatrix M = HandMatrix::Zero(n, n);
  FingerJacobian Jv, Jw;
  for (int fi = 0; fi < hand.num_fingers(); ++fi) {
    const Finger& f = hand.fingers()[fi];
    auto block = M.block(f.first_coordinate, f.first_coordinate, f.num_coordinates,
                         f.num_coordinates);
    for (int j : f.chain) {
      const int l = hand.joints()[j].child_link;
      const Link& link = hand.links()[l];
      if (link.mass_kg <= 0.0) continue;
      kin.CalcPointJacobian(fi, l, kin.X_HL(l) * link.p_LCm, &Jv);
      kin.CalcAngularJacobian(fi, l, &Jw);
      const Eigen::Matrix3d R = kin.X_HL(l).linear();
      const Eigen::Matrix3d I_H = R * link.I_Cm_L * R.transpose();
      block += link.mass_kg * Jv.transpose() * Jv;
      block += Jw.transpose() * I_H * Jw;
    }
  }
  return M;
}

}  // namespace vsg::model::testing
