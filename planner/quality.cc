#include "planner/quality.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/format.h"
#include "planner/quality_internal.h"

namespace vsg::planner {
namespace {

constexpr double kUnitTolerance = 1e-6;
constexpr int kMaxConeEdges = 1024;

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

int SelectedDims(const QualityConfig& config) {
  int d = 0;
  for (const bool on : config.wrench_dims) d += on ? 1 : 0;
  return d;
}

/// Writes the edge wrenches column-major (d values per wrench) into `out`.
void FillWrenches(std::span<const ContactPoint> contacts, const QualityConfig& config,
                  std::vector<double>* out) {
  const int m = config.cone_edges;
  const int d = SelectedDims(config);
  out->resize(contacts.size() * static_cast<size_t>(m) * static_cast<size_t>(d));
  const double inv_rho = 1.0 / config.torque_scale_m;
  // cos θ_k, sin θ_k for the last m used on this thread.
  thread_local std::vector<double> cos_k;
  thread_local std::vector<double> sin_k;
  if (static_cast<int>(cos_k.size()) != m) {
    cos_k.resize(static_cast<size_t>(m));
    sin_k.resize(static_cast<size_t>(m));
    for (int k = 0; k < m; ++k) {
      const double theta = 2.0 * std::numbers::pi * k / m;
      cos_k[k] = std::cos(theta);
      sin_k[k] = std::sin(theta);
    }
  }
  double* w = out->data();
  for (const ContactPoint& c : contacts) {
    const Eigen::Vector3d t2 = c.normal.cross(c.tangent);
    const Eigen::Vector3d r = (c.p_m - config.center_of_mass_m) * inv_rho;
    for (int k = 0; k < m; ++k) {
      const Eigen::Vector3d f = c.normal + config.friction * (cos_k[k] * c.tangent + sin_k[k] * t2);
      const Eigen::Vector3d tau = r.cross(f);
      const double full[6] = {f.x(), f.y(), f.z(), tau.x(), tau.y(), tau.z()};
      for (int i = 0; i < 6; ++i) {
        if (config.wrench_dims[i]) *w++ = full[i];
      }
    }
  }
}

void CheckGraspInput(std::span<const ContactPoint> contacts, const QualityConfig& config) {
  ValidateQualityConfig(config);
  ValidateContacts(contacts);
}

/// The convention string, cached per thread for the last configuration (the hot path calls
/// this once per evaluation).
const std::string& CachedConvention(const QualityConfig& config) {
  thread_local bool valid = false;
  thread_local QualityConfig last;
  thread_local std::string text;
  if (!valid || last.friction != config.friction || last.cone_edges != config.cone_edges ||
      last.torque_scale_m != config.torque_scale_m || last.wrench_dims != config.wrench_dims ||
      last.force_closure_threshold != config.force_closure_threshold) {
    text = DescribeQualityConvention(config);
    last = config;
    valid = true;
  }
  return text;
}

bool ForceClosure(const HullQuality& hull, const QualityConfig& config) {
  return hull.origin_inside && hull.epsilon >= config.force_closure_threshold;
}

GraspQuality ToGraspQuality(const HullQuality& hull, const QualityConfig& config) {
  GraspQuality q;
  q.force_closure = ForceClosure(hull, config);
  q.epsilon = q.force_closure ? hull.epsilon : 0.0;
  q.volume = config.compute_volume ? hull.volume : std::numeric_limits<double>::quiet_NaN();
  q.convention = CachedConvention(config);
  return q;
}

void CheckPoints(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  if (points.rows() < 1 || points.rows() > 6) {
    throw std::invalid_argument("hull points: dimension " + std::to_string(points.rows()) +
                                ", it must be 1 to 6 (one point per column)");
  }
  if (points.cols() < 1) throw std::invalid_argument("hull points: no points");
  if (points.cols() > std::numeric_limits<int>::max() / 8) {
    throw std::invalid_argument("hull points: too many points (" + std::to_string(points.cols()) +
                                ")");
  }
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    if (!points.col(j).allFinite()) {
      throw std::invalid_argument("hull points: column " + std::to_string(j) +
                                  " has a non-finite coordinate");
    }
  }
}

HullQuality HullByQhull(const double* points, int d, int n) {
  return d == 1 ? internal::HullQuality1D(points, n) : internal::RunQhull(points, d, n);
}

/// The expanding polytope on the grasp's edge wrenches (input already checked), with the qhull
/// fallback; records the counters. ε below the force-closure threshold is reported as 0, so
/// without the volume the polytope may stop as soon as it proves that.
HullQuality FastHull(std::span<const ContactPoint> contacts, const QualityConfig& config,
                     bool volume) {
  thread_local std::vector<double> wrenches;
  FillWrenches(contacts, config, &wrenches);
  const int d = SelectedDims(config);
  const int n = static_cast<int>(wrenches.size()) / d;
  HullQuality hull;
  internal::HullStats stats;
  if (internal::RunExpandingHull(wrenches.data(), d, n, volume, config.force_closure_threshold,
                                 &hull, &stats) != internal::HullStatus::kOk) {
    hull = HullByQhull(wrenches.data(), d, n);
    stats.used_fallback = true;
  }
  internal::SetLastHullStats(stats);
  return hull;
}

}  // namespace

void ValidateQualityConfig(const QualityConfig& config) {
  if (!std::isfinite(config.friction) || config.friction <= 0.0) {
    throw std::invalid_argument("QualityConfig.friction = " + model::FormatG(config.friction, 9) +
                                ": the friction coefficient must be finite and > 0");
  }
  if (config.cone_edges < 3 || config.cone_edges > kMaxConeEdges) {
    throw std::invalid_argument("QualityConfig.cone_edges = " + std::to_string(config.cone_edges) +
                                ": the friction pyramid needs 3 to 1024 edges");
  }
  if (!std::isfinite(config.torque_scale_m) || config.torque_scale_m <= 0.0) {
    throw std::invalid_argument(
        "QualityConfig.torque_scale_m = " + model::FormatG(config.torque_scale_m, 9) +
        ": the torque scale must be finite and > 0 (e.g. the largest distance from the centre "
        "of mass to the object surface)");
  }
  if (!AllFinite(config.center_of_mass_m)) {
    throw std::invalid_argument("QualityConfig.center_of_mass_m has a non-finite coordinate");
  }
  if (SelectedDims(config) == 0) {
    throw std::invalid_argument(
        "QualityConfig.wrench_dims: no wrench coordinate selected, at least one is required");
  }
  if (!std::isfinite(config.force_closure_threshold) || config.force_closure_threshold < 0.0) {
    throw std::invalid_argument("QualityConfig.force_closure_threshold = " +
                                model::FormatG(config.force_closure_threshold, 9) +
                                ": it must be finite and >= 0");
  }
}

void ValidateContacts(std::span<const ContactPoint> contacts) {
  if (contacts.empty()) {
    throw std::invalid_argument("contacts: none given, at least one contact is required");
  }
  for (size_t i = 0; i < contacts.size(); ++i) {
    const ContactPoint& c = contacts[i];
    auto fail = [i](const std::string& what) {
      throw std::invalid_argument("contact " + std::to_string(i) + ": " + what);
    };
    if (!AllFinite(c.p_m)) fail("p_m has a non-finite coordinate");
    if (!AllFinite(c.normal)) fail("normal has a non-finite coordinate");
    if (!AllFinite(c.tangent)) fail("tangent has a non-finite coordinate");
    const double n_norm = c.normal.norm();
    if (std::abs(n_norm - 1.0) > kUnitTolerance) {
      fail("normal has norm " + model::FormatG(n_norm, 9) +
           ", it must be a unit vector (within 1e-6)");
    }
    const double t_norm = c.tangent.norm();
    if (std::abs(t_norm - 1.0) > kUnitTolerance) {
      fail("tangent has norm " + model::FormatG(t_norm, 9) +
           ", it must be a unit vector (within 1e-6)");
    }
    const double dot = c.normal.dot(c.tangent);
    if (std::abs(dot) > kUnitTolerance) {
      fail("tangent is not perpendicular to the normal (n.t1 = " + model::FormatG(dot, 9) +
           ", |n.t1| must be <= 1e-6)");
    }
  }
}

Eigen::MatrixXd CalcContactWrenches(std::span<const ContactPoint> contacts,
                                    const QualityConfig& config) {
  CheckGraspInput(contacts, config);
  std::vector<double> buffer;
  FillWrenches(contacts, config, &buffer);
  const int d = SelectedDims(config);
  return Eigen::Map<const Eigen::MatrixXd>(buffer.data(), d,
                                           static_cast<Eigen::Index>(buffer.size()) / d);
}

std::string DescribeQualityConvention(const QualityConfig& config) {
  ValidateQualityConfig(config);
  std::string dims;
  for (int i = 0; i < 6; ++i) {
    if (!config.wrench_dims[i]) continue;
    if (!dims.empty()) dims += ",";
    dims += kWrenchDimNames[i];
  }
  return "Ferrari-Canny epsilon on the L1 grasp wrench space (convex hull of all contact "
         "wrenches), unit ball in (" +
         dims + "); point contact with friction, m=" + std::to_string(config.cone_edges) +
         " pyramid edges f_k = n + mu (cos th_k t1 + sin th_k t2), th_k = 2 pi k/m, mu=" +
         model::FormatG(config.friction, 9) +
         "; torque = (p - c) x f / rho, rho=" + model::FormatG(config.torque_scale_m, 9) +
         " m; epsilon = distance from the origin to the nearest hull facet, 0 when not force "
         "closure (epsilon < " +
         model::FormatG(config.force_closure_threshold, 9) + ")";
}

GraspQuality CalcGraspQuality(std::span<const ContactPoint> contacts, const QualityConfig& config) {
  CheckGraspInput(contacts, config);
  return ToGraspQuality(FastHull(contacts, config, config.compute_volume), config);
}

EpsilonResult CalcEpsilon(std::span<const ContactPoint> contacts, const QualityConfig& config) {
  CheckGraspInput(contacts, config);
  const HullQuality hull = FastHull(contacts, config, false);
  EpsilonResult result;
  result.force_closure = ForceClosure(hull, config);
  result.epsilon = result.force_closure ? hull.epsilon : 0.0;
  return result;
}

GraspQuality CalcGraspQualityQhull(std::span<const ContactPoint> contacts,
                                   const QualityConfig& config) {
  CheckGraspInput(contacts, config);
  std::vector<double> wrenches;
  FillWrenches(contacts, config, &wrenches);
  const int d = SelectedDims(config);
  const int n = static_cast<int>(wrenches.size()) / d;
  QualityConfig with_volume = config;
  with_volume.compute_volume = true;
  return ToGraspQuality(HullByQhull(wrenches.data(), d, n), with_volume);
}

HullQuality CalcHullQuality(const Eigen::Ref<const Eigen::MatrixXd>& points, bool full_hull) {
  CheckPoints(points);
  const Eigen::MatrixXd copy = points;
  const int d = static_cast<int>(copy.rows());
  const int n = static_cast<int>(copy.cols());
  HullQuality hull;
  internal::HullStats stats;
  if (internal::RunExpandingHull(copy.data(), d, n, full_hull, 0.0, &hull, &stats) !=
      internal::HullStatus::kOk) {
    hull = HullByQhull(copy.data(), d, n);
    stats.used_fallback = true;
    if (!full_hull) {
      hull.volume = std::numeric_limits<double>::quiet_NaN();
      hull.num_facets = 0;
    }
  }
  internal::SetLastHullStats(stats);
  return hull;
}

HullQuality CalcHullQualityQhull(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  CheckPoints(points);
  const Eigen::MatrixXd copy = points;
  return HullByQhull(copy.data(), static_cast<int>(copy.rows()), static_cast<int>(copy.cols()));
}

}  // namespace vsg::planner
