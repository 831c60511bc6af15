// The plant's own Runge–Kutta 3 integrator on Simbody's inverse dynamics (sim/plant_internal.h,
// PlantStepper). Compiled as C++17 without NDEBUG (see sim/CMakeLists.txt).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/validate.h"
#include "sim/plant_internal.h"

namespace vsg::sim::internal {

PlantStepper::PlantStepper(const SimTK::MultibodySystem& system,
                           const SimTK::SimbodyMatterSubsystem& matter, const HandGuts& hand,
                           const ArmTrajectory& arm, MobilizedBodyIndex palm,
                           MobilizedBodyIndex object, double accuracy)
    : system_(&system),
      matter_(&matter),
      hand_(&hand),
      arm_(&arm),
      palm_(palm),
      object_(object),
      accuracy_(accuracy) {
  model::RequirePositive("PlantConfig", "integrator_accuracy", accuracy,
                         model::CheckMessage::kRule);
}

void PlantStepper::Initialize(const State& s, double step_hint_s) {
  model::RequirePositive("PlantStepper", "step_hint_s", step_hint_s, model::CheckMessage::kRule);
  s_ = s;
  system_->realize(s_, Stage::Instance);
  nq_ = s_.getNQ();
  nu_ = s_.getNU();
  nz_ = s_.getNZ();
  ny_ = nq_ + nu_ + nz_;
  if (!s_.getY().hasContiguousData()) Bad("internal: the state's y is not contiguous");
  const MobilizedBody& palm = matter_->getMobilizedBody(palm_);
  const MobilizedBody& object = matter_->getMobilizedBody(object_);
  if (palm.getNumU(s_) != 3 || object.getNumU(s_) != 6 || object.getNumQ(s_) != 7) {
    Bad("internal: PlantStepper wants a 3-u translating palm and a quaternion free object");
  }
  palm_u_ = palm.getFirstUIndex(s_);
  object_u_ = object.getFirstUIndex(s_);
  object_q_ = object.getFirstQIndex(s_);
  const SimTK::MassProperties& mp = object.getBodyMassProperties(s_);
  mass_ = mp.getMass();
  com_B_ = ToEigen(mp.getMassCenter());
  const SimTK::Inertia I = mp.getInertia();  // about the body origin, in B
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) I_o_B_(i, j) = I.toMat33()(i, j);
  }
  for (std::vector<double>* v : {&y0_, &f0_, &f1_, &f2_, &y_, &err_}) v->assign(ny_, 0.0);
  u_scale_.assign(nu_, 1.0);
  z_scale_.assign(nz_, 1.0);
  known_udot_.resize(nu_);
  residual_.resize(nu_);
  residual0_.assign(nu_, 0.0);
  h_ = step_hint_s;
  f0_valid_ = false;
}

void PlantStepper::CalcDerivatives(const State& s, double* ydot) const {
  const SimTK::MultibodySystem& system = *system_;
  system.realize(s, Stage::Dynamics);
  const double* qdot = s.getQDot().getContiguousScalarData();
  std::copy(qdot, qdot + nq_, ydot);
  double* udot = ydot + nq_;
  std::fill(udot, udot + nu_, 0.0);  // the hand's mobilities outside every block stay locked
  // Inverse dynamics with the hand held (u̇ = 0), the palm on its prescribed acceleration and
  // the object at u̇ = 0: r = M u̇* + c − f.
  known_udot_ = 0.0;
  const Eigen::Vector3d a_palm = arm_->Evaluate(s.getTime()).a_WH_m_per_s2;
  for (int i = 0; i < 3; ++i) known_udot_[palm_u_ + i] = a_palm[i];
  matter_->calcResidualForceIgnoringConstraints(s, system.getMobilityForces(s, Stage::Dynamics),
                                                system.getRigidBodyForces(s, Stage::Dynamics),
                                                known_udot_, residual_);
  const double* r = residual_.getContiguousScalarData();
  // The object: M_oo u̇ = −r_o with M_oo = [[I_o, m [p]×], [−m [p]×, m 1]] in G (angular
  // first, as Simbody orders spatial vectors), p the mass centre from the body origin.
  const Transform& X_GB = matter_->getMobilizedBody(object_).getBodyTransform(s);
  const Eigen::Matrix3d R = ToEigen(X_GB.R());
  const Eigen::Vector3d p = R * com_B_;
  Eigen::Matrix3d px;
  px << 0.0, -p.z(), p.y(), p.z(), 0.0, -p.x(), -p.y(), p.x(), 0.0;
  Eigen::Matrix<double, 6, 6> M;
  M.topLeftCorner<3, 3>() = R * I_o_B_ * R.transpose();
  M.topRightCorner<3, 3>() = mass_ * px;
  M.bottomLeftCorner<3, 3>() = -mass_ * px;
  M.bottomRightCorner<3, 3>() = mass_ * Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 6, 1> rhs;
  for (int i = 0; i < 6; ++i) rhs[i] = -r[object_u_ + i];
  const Eigen::Matrix<double, 6, 1> a_object = M.llt().solve(rhs);
  for (int i = 0; i < 6; ++i) udot[object_u_ + i] = a_object[i];
  for (int i = 0; i < 3; ++i) udot[palm_u_ + i] = a_palm[i];
  // The hand: τ_p = −r over its mobilities, projected onto the actuated coordinates.
  hand_->Project(s, r, -1.0, udot, nullptr);
  double* zdot = ydot + nq_ + nu_;
  if (nz_ > 0) {
    if (hand_->has_contact_model()) {
      const ContactCache& c = hand_->Cache(s);
      std::copy(c.zdot.begin(), c.zdot.end(), zdot);
    } else {
      std::fill(zdot, zdot + nz_, 0.0);
    }
  }
}

void PlantStepper::Evaluate(double t, const double* y, double* ydot) {
  s_.updTime() = t;
  double* ys = s_.updY().updContiguousScalarData();
  std::copy(y, y + ny_, ys);
  const SimTK::MultibodySystem& system = *system_;
  system.realize(s_, Stage::Time);
  system.prescribeQ(s_);
  system.realize(s_, Stage::Position);
  system.prescribeU(s_);
  CalcDerivatives(s_, ydot);
  ++evaluations_;
}

void PlantStepper::SaveResidual() {
  const double* r = residual_.getContiguousScalarData();
  std::copy(r, r + nu_, residual0_.begin());
}

double PlantStepper::ErrorNorm() const {
  auto rms = [](const double* e, const double* w, int n) {
    if (n == 0) return 0.0;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double v = w != nullptr ? e[i] * w[i] : e[i];
      sum += v * v;
    }
    return std::sqrt(sum / n);
  };
  const double q = rms(err_.data(), nullptr, nq_);
  const double u = rms(err_.data() + nq_, u_scale_.data(), nu_);
  const double z = rms(err_.data() + nq_ + nu_, z_scale_.data(), nz_);
  return std::max({q, u, z});
}

void PlantStepper::StepTo(double t_end_s, long max_steps) {
  // Where the caller left the state: y re-read, the derivative re-evaluated when the forces are
  // stale, else only the hand's accelerations (a new command enters there).
  const double* ys = s_.getY().getContiguousScalarData();
  std::copy(ys, ys + ny_, y0_.begin());
  // (Setting the time, q, u or z, or a force input, invalidates Stage::Dynamics.)
  double t = s_.getTime();
  if (!f0_valid_ || s_.getSystemStage() < Stage::Dynamics) {
    Evaluate(t, y0_.data(), f0_.data());
    SaveResidual();
    f0_valid_ = true;
  } else {
    hand_->Project(s_, residual0_.data(), -1.0, f0_.data() + nq_, nullptr);
  }
  long taken = 0;
  while (t < t_end_s) {
    if (taken >= max_steps) throw StepLimitReached(t, max_steps);
    // Scales frozen for the step: the weight, or 1/|value| when that is smaller.
    const Vector& wu = s_.getUWeights();
    const Vector& wz = s_.getZWeights();
    for (int i = 0; i < nu_; ++i) {
      const double v = std::abs(y0_[nq_ + i]);
      u_scale_[i] = v * wu[i] > 1.0 ? 1.0 / v : wu[i];
    }
    for (int i = 0; i < nz_; ++i) {
      const double v = std::abs(y0_[nq_ + nu_ + i]);
      z_scale_[i] = v * wz[i] > 1.0 ? 1.0 / v : wz[i];
    }
    bool accepted = false;
    while (!accepted) {
      const double remaining = t_end_s - t;
      const bool last = 1.05 * h_ >= remaining;
      const double h = last ? remaining : h_;
      if (!(h > 1e-12)) {
        throw std::runtime_error(
            "PlantStepper: the step size fell below 1e-12 s at t = " + std::to_string(t) + " s");
      }
      for (int i = 0; i < ny_; ++i) y_[i] = y0_[i] + 0.5 * h * f0_[i];
      Evaluate(t + 0.5 * h, y_.data(), f1_.data());
      for (int i = 0; i < ny_; ++i) y_[i] = y0_[i] + h * (2.0 * f1_[i] - f0_[i]);
      const double t1 = last ? t_end_s : t + h;
      Evaluate(t1, y_.data(), f2_.data());
      // Third-order result; the embedded second-order one is the midpoint rule y0 + h f1.
      for (int i = 0; i < ny_; ++i) {
        y_[i] = y0_[i] + (h / 6.0) * (f0_[i] + 4.0 * f1_[i] + f2_[i]);
        err_[i] = y_[i] - (y0_[i] + h * f1_[i]);
      }
      const double err = ErrorNorm();
      const bool ok = std::isfinite(err) && err <= accuracy_;
      const double ratio =
          err > 0.0 ? 0.9 * std::cbrt(accuracy_ / err) : 5.0;  // proposed h_new / h
      if (!ok) {
        ++failures_;
        h_ = std::isfinite(err) ? h * std::clamp(ratio, 0.1, 0.9) : 0.1 * h;
        continue;
      }
      // Accepted: normalise the object's quaternion, evaluate at the end (the next first stage).
      double* quat = y_.data() + object_q_;
      const double norm =
          std::sqrt(quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]);
      if (!(norm > 0.0) || !std::isfinite(norm)) {
        throw std::runtime_error("PlantStepper: the object's orientation is not finite at t = " +
                                 std::to_string(t1) + " s");
      }
      for (int i = 0; i < 4; ++i) quat[i] /= norm;
      Evaluate(t1, y_.data(), f0_.data());
      SaveResidual();
      // The state after prescription (the arm's q and u exactly on its trajectory).
      ys = s_.getY().getContiguousScalarData();
      std::copy(ys, ys + ny_, y0_.begin());
      t = t1;
      ++steps_;
      ++taken;
      accepted = true;
      const bool limited = last && remaining < h_;
      if (!limited) h_ = ratio >= 1.2 ? std::min(ratio, 5.0) * h : h;
    }
  }
}

}  // namespace vsg::sim::internal
