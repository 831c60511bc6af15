#include "executor/contact_detector.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vsg::executor {

ContactDetector::ContactDetector(const model::Hand& hand, const ContactDetectionConfig& config,
                                 TorqueSensing kind, const std::vector<int>& fingers)
    : hand_(&hand),
      config_(config),
      kind_(kind),
      monitored_(hand.fingers().size(), false),
      in_contact_(hand.fingers().size(), false),
      touching_(hand.fingers().size(), false),
      below_(hand.fingers().size(), false),
      below_since_s_(hand.fingers().size(), 0.0),
      new_contact_(hand.fingers().size(), false),
      above_(hand.fingers().size(), false),
      above_since_s_(hand.fingers().size(), 0.0),
      contact_time_s_(hand.fingers().size(), 0.0),
      ratio_(hand.fingers().size(), 0.0) {
  for (int f : fingers) monitored_[f] = true;
  const int n = hand.num_coordinates();
  p_prev_.setZero(n);
  drive_prev_.setZero(n);
  raw_.setZero(n);
  tau_ext_.setZero(n);
}

void ContactDetector::Reset() noexcept {
  initialised_ = false;
  t_prev_s_ = 0.0;
  p_prev_.setZero();
  drive_prev_.setZero();
  tau_ext_.setZero();
  std::fill(in_contact_.begin(), in_contact_.end(), false);
  std::fill(touching_.begin(), touching_.end(), false);
  std::fill(below_.begin(), below_.end(), false);
  std::fill(below_since_s_.begin(), below_since_s_.end(), 0.0);
  std::fill(new_contact_.begin(), new_contact_.end(), false);
  std::fill(above_.begin(), above_.end(), false);
  std::fill(above_since_s_.begin(), above_since_s_.end(), 0.0);
  std::fill(contact_time_s_.begin(), contact_time_s_.end(), 0.0);
  std::fill(ratio_.begin(), ratio_.end(), 0.0);
}

void ContactDetector::Update(double t_s, const Eigen::Ref<const model::HandVector>& q,
                             const Eigen::Ref<const model::HandVector>& momentum,
                             const Eigen::Ref<const model::HandVector>& velocity_product,
                             const Eigen::Ref<const model::HandVector>& tau_measured,
                             const Eigen::Ref<const model::HandVector>& tau_g) noexcept {
  std::fill(new_contact_.begin(), new_contact_.end(), false);
  const bool sensor = kind_ == TorqueSensing::kJointTorqueSensor;
  if (!initialised_) {
    initialised_ = true;
    t_prev_s_ = t_s;
    if (sensor) {
      p_prev_ = momentum;
      drive_prev_ = tau_measured + tau_g + velocity_product;
    }
    return;
  }
  const double dt = t_s - t_prev_s_;
  t_prev_s_ = t_s;
  if (sensor) {
    raw_ =
        (momentum - p_prev_) / dt - 0.5 * (tau_measured + tau_g + velocity_product + drive_prev_);
    p_prev_ = momentum;
    drive_prev_ = tau_measured + tau_g + velocity_product;
  } else {
    raw_ = tau_measured;
  }
  const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.filter_cutoff_Hz * dt);
  tau_ext_ += alpha * (raw_ - tau_ext_);

  for (int fi = 0; fi < hand_->num_fingers(); ++fi) {
    if (!monitored_[fi]) continue;
    const model::Finger& f = hand_->fingers()[fi];
    double ratio = 0.0;
    const double band = config_.stop_band_rad;
    for (int k = f.first_coordinate; k < f.first_coordinate + f.num_coordinates; ++k) {
      const bool lower_stop = q[k] <= hand_->lower_limits()[k] + band && tau_ext_[k] > 0.0;
      const bool upper_stop = q[k] >= hand_->upper_limits()[k] - band && tau_ext_[k] < 0.0;
      if (lower_stop || upper_stop) continue;  // the stop's torque, not a contact
      ratio = std::max(ratio, std::abs(tau_ext_[k]) / config_.threshold_N_m[k]);
    }
    ratio_[fi] = ratio;
    // The current state: released after release_duration_s under the release level.
    if (touching_[fi]) {
      if (ratio < config_.release_fraction) {
        if (!below_[fi]) {
          below_[fi] = true;
          below_since_s_[fi] = t_s;
        }
        if (t_s - below_since_s_[fi] >= config_.release_duration_s - 1e-9) {
          touching_[fi] = false;
          below_[fi] = false;
          above_[fi] = false;
        }
      } else {
        below_[fi] = false;
      }
      continue;
    }
    // Onset: above the threshold for min_duration_s (a first contact, or a renewed one).
    if (ratio > 1.0) {
      if (!above_[fi]) {
        above_[fi] = true;
        above_since_s_[fi] = t_s;
      }
      // The small tolerance keeps a duration of exactly k periods from missing by rounding.
      if (t_s - above_since_s_[fi] >= config_.min_duration_s - 1e-9) {
        touching_[fi] = true;
        if (!in_contact_[fi]) {
          in_contact_[fi] = true;
          new_contact_[fi] = true;
          contact_time_s_[fi] = t_s;
        }
      }
    } else {
      above_[fi] = false;
    }
  }
}

}  // namespace vsg::executor
