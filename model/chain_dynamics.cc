#include "model/chain_dynamics.h"

#include <cmath>

namespace vsg::model {
namespace {

// Entries this close to 0 or ±1 make a fixed rotation a signed permutation (URDF rpy of
// multiples of π/2 give cos(π/2) ≈ 6e-17).
constexpr double kPermutationTolerance = 1e-12;

}  // namespace

ChainDynamics::ChainDynamics(const Hand& hand) {
  tau_g_.setZero(hand.num_coordinates());
  momentum_.setZero(hand.num_coordinates());
  velocity_product_.setZero(hand.num_coordinates());
  fingers_.resize(hand.fingers().size());
  for (std::size_t fi = 0; fi < hand.fingers().size(); ++fi) {
    const model::Finger& finger = hand.fingers()[fi];
    FingerWork& f = fingers_[fi];
    f.first_coordinate = finger.first_coordinate;
    f.num_coordinates = finger.num_coordinates;
    f.num_joints = static_cast<int>(finger.chain.size());
    f.p_TS = finger.p_TS;
    for (int c = 0; c < f.num_joints; ++c) {
      const model::Joint& joint = hand.joints()[finger.chain[c]];
      const model::Link& child = hand.links()[joint.child_link];
      ChainJoint& cj = f.joints[c];
      cj.type = joint.type;
      cj.R_PJ = joint.X_PJ.linear();
      cj.p_PJ = joint.X_PJ.translation();
      // Classify the fixed rotation.
      bool permutation = true;
      for (int col = 0; col < 3 && permutation; ++col) {
        int hits = 0;
        for (int row = 0; row < 3; ++row) {
          const double x = cj.R_PJ(row, col);
          if (std::abs(std::abs(x) - 1.0) < kPermutationTolerance) {
            cj.perm[col] = row;
            cj.perm_sign[col] = x > 0.0 ? 1.0 : -1.0;
            ++hits;
          } else if (std::abs(x) >= kPermutationTolerance) {
            permutation = false;
          }
        }
        permutation = permutation && hits == 1;
      }
      if (permutation) {
        const bool identity = cj.perm[0] == 0 && cj.perm[1] == 1 && cj.perm[2] == 2 &&
                              cj.perm_sign[0] > 0 && cj.perm_sign[1] > 0 && cj.perm_sign[2] > 0;
        cj.rotation_kind = identity ? RotationKind::kIdentity : RotationKind::kSignedPermutation;
      } else {
        cj.rotation_kind = RotationKind::kGeneral;
      }
      cj.axis = joint.axis;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(joint.axis[k]) == 1.0) {
          cj.axis_index = k;
          cj.axis_sign = joint.axis[k] > 0.0 ? 1.0 : -1.0;
        }
      }
      if (joint.type != JointType::kFixed) {
        cj.column = joint.coordinate - finger.first_coordinate;
        cj.multiplier = joint.mimic_multiplier;
        cj.offset = joint.mimic_offset;
      }
      cj.mass_kg = child.mass_kg;
      cj.p_LCm = child.p_LCm;
      cj.I_Cm_L = child.I_Cm_L;
    }
    f.J_S.setZero(3, f.num_coordinates);
    f.M.setZero(f.num_coordinates, f.num_coordinates);
  }
}

void ChainDynamics::Update(const Eigen::Ref<const HandVector>& q,
                           const Eigen::Ref<const HandVector>& qd,
                           const Eigen::Vector3d& g_H, bool momentum, bool mass_matrix) noexcept {
  for (FingerWork& f : fingers_) UpdateFinger(&f, q, qd, g_H, momentum, mass_matrix);
}

void ChainDynamics::CalcMassMatrix(HandMatrix* M) const {
  const int n = static_cast<int>(tau_g_.size());
  M->setZero(n, n);
  for (const FingerWork& f : fingers_) {
    M->block(f.first_coordinate, f.first_coordinate, f.num_coordinates, f.num_coordinates) = f.M;
  }
}

void ChainDynamics::UpdateFinger(FingerWork* fw, const Eigen::Ref<const HandVector>& q,
                                 const Eigen::Ref<const HandVector>& qd,
                                 const Eigen::Vector3d& g_H, bool momentum,
                                 bool mass_matrix) noexcept {
  FingerWork& f = *fw;
  const int n = f.num_joints;
  // Forward pass: poses, unit twists about the reference point r, link mass properties.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  bool have_reference = false;
  double last_theta = 0.0, c = 1.0, s = 0.0;
  Eigen::Vector3d W = Eigen::Vector3d::Zero();  // the link's twist: angular velocity,
  Eigen::Vector3d U = Eigen::Vector3d::Zero();  // and the velocity of the point at r
  for (int j = 0; j < n; ++j) {
    const ChainJoint& cj = f.joints[j];
    p.noalias() += R * cj.p_PJ;
    switch (cj.rotation_kind) {
      case RotationKind::kIdentity:
        break;
      case RotationKind::kSignedPermutation: {
        const Eigen::Matrix3d P = R;
        for (int col = 0; col < 3; ++col) R.col(col) = cj.perm_sign[col] * P.col(cj.perm[col]);
        break;
      }
      case RotationKind::kGeneral:
        R = (R * cj.R_PJ).eval();
        break;
    }
    f.omega[j].setZero();
    f.v[j].setZero();
    if (cj.type != JointType::kFixed) {
      const double theta = cj.multiplier * q[f.first_coordinate + cj.column] + cj.offset;
      const Eigen::Vector3d a = cj.axis_index >= 0
                                    ? Eigen::Vector3d(cj.axis_sign * R.col(cj.axis_index))
                                    : Eigen::Vector3d(R * cj.axis);
      if (!have_reference) {
        r = p;
        have_reference = true;
      }
      const double qd_j = qd[f.first_coordinate + cj.column];
      if (cj.type == JointType::kPrismatic) {
        f.v[j] = cj.multiplier * a;
        U += qd_j * f.v[j];
        p += theta * a;
        f.W[j] = W;
        f.U[j] = U;
      } else {
        f.omega[j] = cj.multiplier * a;
        f.v[j] = (p - r).cross(f.omega[j]);
        W += qd_j * f.omega[j];
        U += qd_j * f.v[j];
        f.W[j] = W;
        f.U[j] = U;
        const double angle = cj.axis_index >= 0 ? cj.axis_sign * theta : theta;
        if (angle != last_theta) {  // coupled joints often repeat the angle (c, s start at 0)
          c = std::cos(angle);
          s = std::sin(angle);
          last_theta = angle;
        }
        switch (cj.axis_index) {
          case 0: {
            const Eigen::Vector3d c1 = R.col(1), c2 = R.col(2);
            R.col(1) = c * c1 + s * c2;
            R.col(2) = c * c2 - s * c1;
            break;
          }
          case 1: {
            const Eigen::Vector3d c0 = R.col(0), c2 = R.col(2);
            R.col(0) = c * c0 - s * c2;
            R.col(2) = s * c0 + c * c2;
            break;
          }
          case 2: {
            const Eigen::Vector3d c0 = R.col(0), c1 = R.col(1);
            R.col(0) = c * c0 + s * c1;
            R.col(1) = c * c1 - s * c0;
            break;
          }
          default:
            R = (R * Eigen::AngleAxisd(theta, cj.axis).toRotationMatrix()).eval();
        }
      }
    }
    // The child link's mass properties about r (links before the first movable joint are
    // moved by no coordinate and are left out).
    f.m[j] = 0.0;
    if (cj.mass_kg > 0.0 && have_reference) {
      const Eigen::Vector3d cm = p + R * cj.p_LCm - r;
      f.m[j] = cj.mass_kg;
      f.h[j] = cj.mass_kg * cm;
      if (momentum) {
        f.L[j] = cj.mass_kg * (U + W.cross(cm));
        f.A[j] = cm.cross(f.L[j]) + R * (cj.I_Cm_L * (R.transpose() * W));
      }
      if (mass_matrix) {
        const Eigen::Matrix3d RI = R * cj.I_Cm_L;
        Eigen::Matrix3d& I = f.I[j];
        I.noalias() = RI * R.transpose();
        const double c2 = cm.squaredNorm();
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) {
            I(a, b) += cj.mass_kg * ((a == b ? c2 : 0.0) - cm[a] * cm[b]);
          }
        }
      }
    }
  }
  // Sphere centre, its Jacobian and velocity.
  f.p_HS = p + R * f.p_TS;
  const Eigen::Vector3d d = f.p_HS - r;
  f.J_S.setZero(3, f.num_coordinates);
  for (int j = 0; j < n; ++j) {
    const ChainJoint& cj = f.joints[j];
    if (cj.column < 0) continue;
    // ω × (p_S − r) + v: the sphere centre's velocity for the unit twist (ω, v at r).
    f.J_S.col(cj.column) += f.omega[j].cross(d) + f.v[j];
  }
  f.v_HS.setZero();
  for (int k = 0; k < f.num_coordinates; ++k) {
    f.v_HS += f.J_S.col(k) * qd[f.first_coordinate + k];
  }
  // Backward pass over composite bodies (the links distal of joint k), gravity and the mass
  // matrix, folded onto the coordinates.
  double m_c = 0.0;
  Eigen::Vector3d h_c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_c = Eigen::Matrix3d::Zero();
  Eigen::Vector3d L_c = Eigen::Vector3d::Zero();
  Eigen::Vector3d A_c = Eigen::Vector3d::Zero();
  if (mass_matrix) f.M.setZero(f.num_coordinates, f.num_coordinates);
  for (int k = f.first_coordinate; k < f.first_coordinate + f.num_coordinates; ++k) {
    tau_g_[k] = 0.0;
    if (momentum) {
      momentum_[k] = 0.0;
      velocity_product_[k] = 0.0;
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    if (f.m[k] > 0.0) {
      m_c += f.m[k];
      h_c += f.h[k];
      if (mass_matrix) I_c += f.I[k];
      if (momentum) {
        L_c += f.L[k];
        A_c += f.A[k];
      }
    }
    const ChainJoint& ck = f.joints[k];
    if (ck.column < 0) continue;
    const int coord = f.first_coordinate + ck.column;
    tau_g_[coord] += f.omega[k].dot(h_c.cross(g_H)) + m_c * f.v[k].dot(g_H);
    if (momentum) {
      momentum_[coord] += f.omega[k].dot(A_c) + f.v[k].dot(L_c);
      // P^c_k · [V_k, ξ_k] (file comment).
      velocity_product_[coord] += A_c.dot(f.W[k].cross(f.omega[k])) +
                                  L_c.dot(f.W[k].cross(f.v[k]) - f.omega[k].cross(f.U[k]));
    }
    if (!mass_matrix) continue;
    // Momentum of the composite body moving with joint k's unit twist.
    const Eigen::Vector3d L = m_c * f.v[k] + f.omega[k].cross(h_c);
    const Eigen::Vector3d A = h_c.cross(f.v[k]) + I_c * f.omega[k];
    for (int j = 0; j <= k; ++j) {
      const ChainJoint& cj = f.joints[j];
      if (cj.column < 0) continue;
      const double Mjk = f.omega[j].dot(A) + f.v[j].dot(L);
      f.M(cj.column, ck.column) += Mjk;
      if (j != k) f.M(ck.column, cj.column) += Mjk;
    }
  }
}

}  // namespace vsg::model
