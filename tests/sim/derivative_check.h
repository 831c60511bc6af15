#pragma once
// The two state derivatives of a plant (Plant::CalcStateDerivative) compared, for the tests of
// the plant's own integrator.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sim/plant.h"

namespace vsg::sim::testing {

// Expects the inverse-dynamics derivative of the plant's state to equal Simbody's forward
// dynamics entry by entry within 1e-10 · (1 + |ẏ|): round-off of two O(n) recursions
// (articulated-body forward dynamics against Newton–Euler inverse dynamics and a 6×6 solve)
// over ~20 bodies. Returns the worst relative difference.
inline double CompareStateDerivatives(const Plant& plant, const std::string& where) {
  const Eigen::VectorXd fd = plant.CalcStateDerivative(Plant::Derivative::kSimbodyForwardDynamics);
  const Eigen::VectorXd id = plant.CalcStateDerivative(Plant::Derivative::kInverseDynamics);
  if (fd.size() != id.size()) {
    ADD_FAILURE() << where << ": " << id.size() << " vs " << fd.size() << " state derivatives";
    return std::numeric_limits<double>::infinity();
  }
  double worst = 0.0;
  Eigen::Index worst_at = 0;
  for (Eigen::Index j = 0; j < fd.size(); ++j) {
    const double rel = std::abs(id[j] - fd[j]) / (1.0 + std::abs(fd[j]));
    if (!(rel <= worst)) {
      worst = rel;
      worst_at = j;
    }
  }
  EXPECT_LE(worst, 1e-10) << where << ": y " << worst_at << " is " << id[worst_at]
                          << " by inverse dynamics, " << fd[worst_at] << " by Simbody's";
  return worst;
}

}  // namespace vsg::sim::testing
