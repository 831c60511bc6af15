#include "planner/spring_load.h"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vsg::planner {
namespace {

bool Unit(const Eigen::Vector3d& v) { return v.allFinite() && std::abs(v.norm() - 1.0) <= 1e-6; }

void Require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("CalcSpringLoadFriction: ") + what);
}

// |tangential| / (μ normal) of force f at a contact with inward normal n; +inf when f does not
// press the contact.
double FrictionUse(const Eigen::Vector3d& f, const Eigen::Vector3d& n, double mu, double* fn) {
  *fn = f.dot(n);
  if (!(*fn > 0.0)) return std::numeric_limits<double>::infinity();
  return (f - *fn * n).norm() / (mu * *fn);
}

}  // namespace

SpringLoadResult CalcSpringLoadFriction(const SpringLoadQuery& q) {
  const std::size_t n = q.touch_m.size();
  Require(n >= 2, "at least 2 fingertips");
  Require(q.points_m.size() == n && q.normals_in.size() == n,
          "one contact point and one normal per fingertip");
  Require(q.spring_force_N.size() == n - 1, "one spring force per non-thumb fingertip");
  Require(Unit(q.up), "up must be a unit vector");
  Require(q.center_of_mass_m.allFinite(), "center_of_mass_m must be finite");
  Require(std::isfinite(q.weight_N) && q.weight_N > 0.0, "weight_N must be > 0");
  Require(std::isfinite(q.friction) && q.friction > 0.0, "friction must be > 0");
  for (std::size_t i = 0; i < n; ++i) {
    Require(q.touch_m[i].allFinite() && q.points_m[i].allFinite(), "points must be finite");
    Require(Unit(q.normals_in[i]), "normals_in must be unit vectors");
  }
  // The springs' forces on the object at the contacts.
  std::vector<Eigen::Vector3d> s(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 1; i < n; ++i) {
    const double F = q.spring_force_N[i - 1];
    Require(std::isfinite(F) && F >= 0.0, "spring_force_N must be finite and >= 0");
    const Eigen::Vector3d d = q.touch_m[0] - q.touch_m[i];
    Require(d.norm() > 1e-9, "a fingertip's sphere centre coincides with the thumb's");
    const Eigen::Vector3d u = d.normalized();
    s[i] += F * u;
    s[0] -= F * u;
  }
  // The vertical shares: the least-norm v with Σ v_i = W and Σ v_i (r_i × up) = −Σ r_i × s_i
  // along the two horizontal axes e1, e2 (the moment about up is not the heights' business).
  const Eigen::Vector3d e1 = q.up.unitOrthogonal(), e2 = q.up.cross(e1);
  Eigen::Vector3d M_s = Eigen::Vector3d::Zero();
  // Three fixed rows, not Eigen::MatrixXd: the decomposition of a MatrixXd instantiates
  // ColPivHouseholderQR<MatrixXd>, which OMPL's JacobiSVD also uses; exported from this
  // library it interposed OMPL's copy, and in the AddressSanitizer build (where Eigen allocates
  // with its own aligned malloc) OMPL freed our allocation with free() (CI, session 16).
  Eigen::Matrix<double, 3, Eigen::Dynamic> A(3, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d r = q.points_m[i] - q.center_of_mass_m;
    M_s += r.cross(s[i]);
    const Eigen::Vector3d m = r.cross(q.up);
    const auto c = static_cast<Eigen::Index>(i);
    A(0, c) = 1.0;
    A(1, c) = m.dot(e1);
    A(2, c) = m.dot(e2);
  }
  const Eigen::Vector3d b(q.weight_N, -M_s.dot(e1), -M_s.dot(e2));
  // Least-norm (least-squares when the contacts lie on one line and the moment about it cannot
  // be balanced: the object turns about that line, which the pinch rules judge).
  const Eigen::VectorXd v = A.completeOrthogonalDecomposition().solve(b);
  SpringLoadResult out;
  for (std::size_t i = 0; i < n; ++i) {
    const double vi = v[static_cast<Eigen::Index>(i)];
    double fn = 0.0, sn = 0.0;
    const double use = FrictionUse(s[i] + vi * q.up, q.normals_in[i], q.friction, &fn);
    out.vertical_N.push_back(vi);
    out.normal_N.push_back(fn);
    out.friction_use.push_back(use);
    out.squeeze_friction_use.push_back(FrictionUse(s[i], q.normals_in[i], q.friction, &sn));
    if (out.worst < 0 || use > out.max_use) {
      out.max_use = use;
      out.worst = static_cast<int>(i);
    }
  }
  return out;
}

}  // namespace vsg::planner
