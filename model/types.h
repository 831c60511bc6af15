#pragma once
/// @file
/// Common types, size bounds and units of vsgrasp. All quantities are SI (m, kg, s, rad, N,
/// N·m) unless a name says otherwise.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vsg::model {

/// Largest number of fingers a hand may have.
inline constexpr int kMaxFingers = 5;
/// Largest number of actuated coordinates on one finger.
inline constexpr int kMaxFingerDofs = 4;
/// Largest number of joints (actuated, coupled or fixed) on one palm → fingertip chain.
inline constexpr int kMaxChainJoints = 8;
/// Largest number of actuated coordinates of a whole hand.
inline constexpr int kMaxHandDofs = kMaxFingers * kMaxFingerDofs;

/// A vector over a hand's actuated coordinates (heap-free, at most kMaxHandDofs entries).
using HandVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxHandDofs, 1>;
/// A vector over one finger's actuated coordinates.
using FingerVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFingerDofs, 1>;
/// 3×n positional Jacobian of a point on one finger w.r.t. that finger's actuated coordinates.
using FingerJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxFingerDofs>;
/// 3×N positional Jacobian w.r.t. all actuated coordinates of a hand.
using HandJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxHandDofs>;
/// Joint-space matrix over a hand's actuated coordinates.
using HandMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxHandDofs, kMaxHandDofs>;

/// Standard gravity [m/s²].
inline constexpr double kStandardGravity_m_per_s2 = 9.80665;

}  // namespace vsg::model
