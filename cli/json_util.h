#pragma once
/// @file
/// Eigen ↔ nlohmann::json helpers for the command's machine-readable output.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace vsg::cli {

/// A vector as a JSON array of numbers.
template <typename Derived>
nlohmann::json ToJson(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json j = nlohmann::json::array();
  if (m.cols() == 1) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) j.push_back(m(i, 0));
    return j;
  }
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(row);
  }
  return j;
}

}  // namespace vsg::cli
