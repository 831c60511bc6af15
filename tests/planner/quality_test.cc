#include "planner/quality.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/malloc_counter.h"

namespace vsg::planner {
namespace {

using Eigen::Vector3d;

constexpr std::array<bool, 6> kForces = {true, true, true, false, false, false};
constexpr std::array<bool, 6> kPlanar = {true, true, false, false, false, true};

QualityConfig Config(double mu, int m, double rho,
                     std::array<bool, 6> dims = {true, true, true, true, true, true}) {
  QualityConfig c;
  c.friction = mu;
  c.cone_edges = m;
  c.torque_scale_m = rho;
  c.wrench_dims = dims;
  return c;
}

ContactPoint Contact(const Vector3d& p, const Vector3d& n, const Vector3d& t) {
  return ContactPoint{p, n, t};
}

/// Message of the std::invalid_argument `f` throws ("" if none).
template <typename F>
std::string InvalidArgumentMessage(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// Both implementations, with the fast one checked not to have fallen back on qhull.
struct Both {
  GraspQuality fast;
  GraspQuality qhull;
};

Both Evaluate(const std::vector<ContactPoint>& contacts, const QualityConfig& config) {
  Both b{CalcGraspQuality(contacts, config), CalcGraspQualityQhull(contacts, config)};
  EXPECT_FALSE(internal::LastHullStats().used_fallback);
  return b;
}

// Oracle row 1: forces only, two antipodal contacts with aligned pyramids:
// ε = min(1, μ cos(π/m)).
TEST(GraspQualityOracle, AntipodalForcesOnly) {
  const std::vector<ContactPoint> contacts = {
      Contact({0.03, 0, 0}, -Vector3d::UnitX(), Vector3d::UnitY()),
      Contact({-0.03, 0, 0}, Vector3d::UnitX(), Vector3d::UnitY())};
  const std::array<std::pair<int, double>, 3> rows = {
      {{4, 0.353553}, {8, 0.461940}, {16, 0.490393}}};
  for (const auto& [m, expected] : rows) {
    SCOPED_TRACE("m = " + std::to_string(m));
    const Both q = Evaluate(contacts, Config(0.5, m, 0.03, kForces));
    EXPECT_NEAR(q.fast.epsilon, expected, 1e-6);
    EXPECT_NEAR(q.fast.epsilon, 0.5 * std::cos(std::numbers::pi / m), 1e-12);
    EXPECT_NEAR(q.qhull.epsilon, q.fast.epsilon, 1e-9);
    EXPECT_TRUE(q.fast.force_closure);
    EXPECT_TRUE(q.qhull.force_closure);
    // The hull is a prism: two regular m-gons of circumradius μ, 2 apart.
    const double polygon_area = 0.5 * m * 0.25 * std::sin(2 * std::numbers::pi / m);
    EXPECT_NEAR(q.fast.volume, 2.0 * polygon_area, 1e-12);
    EXPECT_NEAR(q.qhull.volume, q.fast.volume, 1e-9);
  }
  // Friction large enough that the normal direction limits: ε = 1.
  const Both big = Evaluate(contacts, Config(3.0, 8, 0.03, kForces));
  EXPECT_NEAR(big.fast.epsilon, 1.0, 1e-12);
  EXPECT_NEAR(big.qhull.epsilon, 1.0, 1e-9);
}

// Oracle row 2: planar (fx, fy, τz), antipodal contacts on a disk of radius r, ρ = r,
// tangents along ±y: ε = μ / √(μ² + 2).
TEST(GraspQualityOracle, PlanarDisk) {
  const double r = 0.04;
  const std::vector<ContactPoint> contacts = {
      Contact({r, 0, 0}, -Vector3d::UnitX(), Vector3d::UnitY()),
      Contact({-r, 0, 0}, Vector3d::UnitX(), -Vector3d::UnitY())};
  const std::array<std::pair<double, double>, 3> rows = {
      {{0.5, 0.333333}, {1.0, 0.577350}, {0.2, 0.140028}}};
  for (const auto& [mu, expected] : rows) {
    for (const int m : {4, 8}) {
      SCOPED_TRACE("mu = " + std::to_string(mu) + ", m = " + std::to_string(m));
      const Both q = Evaluate(contacts, Config(mu, m, r, kPlanar));
      EXPECT_NEAR(q.fast.epsilon, expected, 1e-6);
      EXPECT_NEAR(q.fast.epsilon, mu / std::sqrt(mu * mu + 2), 1e-12);
      EXPECT_NEAR(q.qhull.epsilon, q.fast.epsilon, 1e-9);
      EXPECT_TRUE(q.fast.force_closure);
      // Tetrahedron (−1, ±μ, ±μ), (1, ±μ, ∓μ): volume 8μ²/3.
      EXPECT_NEAR(q.fast.volume, 8 * mu * mu / 3, 1e-12);
      EXPECT_NEAR(q.qhull.volume, q.fast.volume, 1e-9);
    }
  }
}

Eigen::MatrixXd CrossPolytope(int d) {
  Eigen::MatrixXd p(d, 2 * d);
  p << Eigen::MatrixXd::Identity(d, d), -Eigen::MatrixXd::Identity(d, d);
  return p;
}

Eigen::MatrixXd Hypercube(int d) {
  Eigen::MatrixXd p(d, 1 << d);
  for (int j = 0; j < (1 << d); ++j) {
    for (int i = 0; i < d; ++i) p(i, j) = (j >> i) & 1 ? 1.0 : -1.0;
  }
  return p;
}

// Oracle row 3: the 12 points ±e_i in R⁶ and the hypercube (±1)⁶.
TEST(HullQualityOracle, CrossPolytopeAndHypercube6D) {
  const HullQuality cross = CalcHullQuality(CrossPolytope(6));
  EXPECT_FALSE(internal::LastHullStats().used_fallback);
  EXPECT_TRUE(cross.origin_inside);
  EXPECT_NEAR(cross.epsilon, 1 / std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(cross.epsilon, 0.408248, 1e-6);
  EXPECT_EQ(cross.num_facets, 64);
  EXPECT_NEAR(cross.volume, 64.0 / 720.0, 1e-12);
  EXPECT_NEAR(cross.volume, 0.088889, 1e-6);
  const HullQuality cross_qhull = CalcHullQualityQhull(CrossPolytope(6));
  EXPECT_NEAR(cross_qhull.epsilon, 1 / std::sqrt(6.0), 1e-9);
  EXPECT_EQ(cross_qhull.num_facets, 64);
  EXPECT_NEAR(cross_qhull.volume, 64.0 / 720.0, 1e-9);

  const HullQuality cube = CalcHullQuality(Hypercube(6));
  EXPECT_FALSE(internal::LastHullStats().used_fallback);
  EXPECT_TRUE(cube.origin_inside);
  EXPECT_NEAR(cube.epsilon, 1.0, 1e-12);
  EXPECT_NEAR(cube.volume, 64.0, 1e-9);
  EXPECT_EQ(cube.num_facets, 12);
  const HullQuality cube_qhull = CalcHullQualityQhull(Hypercube(6));
  EXPECT_NEAR(cube_qhull.epsilon, 1.0, 1e-9);
  EXPECT_NEAR(cube_qhull.volume, 64.0, 1e-9);
  EXPECT_EQ(cube_qhull.num_facets, 12);
}

TEST(HullQualityOracle, CrossPolytopeAndHypercubeAllDimensions) {
  double factorial = 1;
  for (int d = 1; d <= 6; ++d) {
    SCOPED_TRACE("d = " + std::to_string(d));
    factorial *= d;
    const HullQuality cross = CalcHullQuality(CrossPolytope(d));
    EXPECT_NEAR(cross.epsilon, 1 / std::sqrt(static_cast<double>(d)), 1e-12);
    EXPECT_NEAR(cross.volume, std::pow(2.0, d) / factorial, 1e-12);
    EXPECT_EQ(cross.num_facets, 1 << d);
    const HullQuality cube = CalcHullQuality(Hypercube(d));
    EXPECT_NEAR(cube.epsilon, 1.0, 1e-12);
    EXPECT_NEAR(cube.volume, std::pow(2.0, d), 1e-9);
    EXPECT_EQ(cube.num_facets, 2 * d);
    const HullQuality cube_qhull = CalcHullQualityQhull(Hypercube(d));
    EXPECT_NEAR(cube_qhull.volume, std::pow(2.0, d), 1e-9);
    EXPECT_EQ(cube_qhull.num_facets, 2 * d);
  }
}

// Oracle row 4: two hard-finger contacts never resist torque about the line through them.
TEST(GraspQualityOracle, TwoContactsIn6DAreNotForceClosure) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<ContactPoint> contacts;
    for (int i = 0; i < 2; ++i) {
      const Vector3d u = Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      const Vector3d t = u.unitOrthogonal();
      contacts.push_back(Contact(0.05 * u, -u, t));
    }
    if (trial == 0) {  // the antipodal pair, the best two-finger grasp there is
      contacts[1] = Contact(-contacts[0].p_m, -contacts[0].normal, contacts[0].tangent);
    }
    const Both q = Evaluate(contacts, Config(1.0, 8, 0.05));
    EXPECT_EQ(q.fast.epsilon, 0.0);
    EXPECT_FALSE(q.fast.force_closure);
    EXPECT_EQ(q.qhull.epsilon, 0.0);
    EXPECT_FALSE(q.qhull.force_closure);
    EXPECT_NEAR(q.fast.volume, 0.0, 1e-12);
    EXPECT_NEAR(q.qhull.volume, 0.0, 1e-9);
  }
}

std::vector<ContactPoint> SphereSixContacts(double r) {
  std::vector<ContactPoint> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      const Vector3d e = sign * Vector3d::Unit(axis);
      contacts.push_back(Contact(r * e, -e, Vector3d::Unit((axis + 1) % 3)));
    }
  }
  return contacts;
}

// Oracle row 5: six contacts on a sphere at ±x, ±y, ±z.
TEST(GraspQualityOracle, SphereSixContacts) {
  const double r = 0.05;
  const std::vector<ContactPoint> contacts = SphereSixContacts(r);
  struct Row {
    int m;
    double rho;
    double expected;
    double formula;
  };
  const std::array<Row, 3> rows = {{{4, r, 0.288675, 0.5 / std::sqrt(3.0)},
                                    {8, r, 0.408248, 0.5 * std::sqrt(2.0 / 3.0)},
                                    {4, 2 * r, 0.144338, 0.25 / std::sqrt(3.0)}}};
  for (const Row& row : rows) {
    SCOPED_TRACE("m = " + std::to_string(row.m) + ", rho = " + std::to_string(row.rho));
    const Both q = Evaluate(contacts, Config(0.5, row.m, row.rho));
    EXPECT_NEAR(q.fast.epsilon, row.expected, 1e-6);
    EXPECT_NEAR(q.fast.epsilon, row.formula, 1e-12);
    EXPECT_NEAR(q.qhull.epsilon, q.fast.epsilon, 1e-9);
    EXPECT_TRUE(q.fast.force_closure);
    EXPECT_TRUE(q.qhull.force_closure);
    EXPECT_NEAR(q.qhull.volume, q.fast.volume, 1e-9 * q.qhull.volume);
  }
}

// The ε-only run stops as soon as a support value, an upper bound on ε, is below the
// force-closure threshold. Oracle row 5 with m = 4, ρ = r gives ε = μ/√3 exactly: with μ = 1e-5
// (ε = 5.77e-6) a threshold of 1e-4 must give not force closure and ε = 0 (by the early stop,
// as qhull does by the full hull), the default threshold 1e-6 the exact ε.
TEST(GraspQualityOracle, EarlyStopBelowTheForceClosureThreshold) {
  const double r = 0.05;
  const double mu = 1e-5;
  const std::vector<ContactPoint> contacts = SphereSixContacts(r);
  QualityConfig config = Config(mu, 4, r);
  config.compute_volume = false;
  const GraspQuality exact = CalcGraspQuality(contacts, config);
  EXPECT_FALSE(internal::LastHullStats().stopped_below_floor);
  EXPECT_FALSE(internal::LastHullStats().used_fallback);
  EXPECT_TRUE(exact.force_closure);
  EXPECT_NEAR(exact.epsilon, mu / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(CalcGraspQualityQhull(contacts, config).force_closure);

  config.force_closure_threshold = 1e-4;
  const GraspQuality cut = CalcGraspQuality(contacts, config);
  const internal::HullStats stats = internal::LastHullStats();
  EXPECT_TRUE(stats.stopped_below_floor);
  EXPECT_FALSE(stats.used_fallback);
  EXPECT_FALSE(cut.force_closure);
  EXPECT_EQ(cut.epsilon, 0.0);
  const GraspQuality ref = CalcGraspQualityQhull(contacts, config);
  EXPECT_FALSE(ref.force_closure);
  EXPECT_EQ(ref.epsilon, 0.0);
  // The full hull (volume on) takes no shortcut and agrees.
  config.compute_volume = true;
  const GraspQuality full = CalcGraspQuality(contacts, config);
  EXPECT_FALSE(internal::LastHullStats().stopped_below_floor);
  EXPECT_FALSE(full.force_closure);
  EXPECT_EQ(full.epsilon, 0.0);
  EXPECT_NEAR(full.volume, ref.volume, 1e-9 * ref.volume);
}

// --- Random grasps on random convex shapes: fast against qhull --------------------------------

struct RandomGrasp {
  std::vector<ContactPoint> contacts;
  QualityConfig config;
};

/// A surface point with its outward normal on a random ellipsoid, box or cylinder centred at
/// the origin; `rho` receives the largest centre-to-surface distance.
class RandomShape {
 public:
  explicit RandomShape(std::mt19937_64* rng) : rng_(rng) {
    std::uniform_real_distribution<double> size(0.02, 0.1);
    kind_ = std::uniform_int_distribution<int>(0, 2)(*rng_);
    a_ = Vector3d(size(*rng_), size(*rng_), size(*rng_));
    if (kind_ == 0) rho_ = a_.maxCoeff();
    if (kind_ == 1) rho_ = a_.norm();
    if (kind_ == 2) rho_ = std::hypot(a_.x(), a_.z());
  }
  double rho() const { return rho_; }

  /// Returns {point, outward normal}.
  std::pair<Vector3d, Vector3d> Sample() {
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    if (kind_ == 0) {  // ellipsoid with semi-axes a
      const Vector3d u = Vector3d(gauss(*rng_), gauss(*rng_), gauss(*rng_)).normalized();
      const Vector3d p = a_.cwiseProduct(u);
      return {p, p.cwiseQuotient(a_.cwiseProduct(a_)).normalized()};
    }
    if (kind_ == 1) {  // box with half sizes a
      const int axis = std::uniform_int_distribution<int>(0, 2)(*rng_);
      const double sign = unit(*rng_) < 0 ? -1.0 : 1.0;
      Vector3d p(unit(*rng_) * a_.x(), unit(*rng_) * a_.y(), unit(*rng_) * a_.z());
      p[axis] = sign * a_[axis];
      return {p, sign * Vector3d::Unit(axis)};
    }
    // cylinder: radius a.x, half height a.z, axis z
    if (unit(*rng_) < 0.5) {
      const double phi = std::numbers::pi * unit(*rng_);
      const Vector3d n(std::cos(phi), std::sin(phi), 0.0);
      return {Vector3d(a_.x() * n.x(), a_.x() * n.y(), a_.z() * unit(*rng_)), n};
    }
    const double sign = unit(*rng_) < 0 ? -1.0 : 1.0;
    const double radius = a_.x() * std::sqrt(std::abs(unit(*rng_)));
    const double phi = std::numbers::pi * unit(*rng_);
    return {Vector3d(radius * std::cos(phi), radius * std::sin(phi), sign * a_.z()),
            sign * Vector3d::UnitZ()};
  }

 private:
  std::mt19937_64* rng_;
  int kind_{0};
  Vector3d a_;
  double rho_{1.0};
};

Eigen::Isometry3d RandomPose(std::mt19937_64* rng) {
  std::normal_distribution<double> gauss;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(gauss(*rng), gauss(*rng), gauss(*rng), gauss(*rng))
                   .normalized()
                   .toRotationMatrix();
  X.translation() = 0.3 * Vector3d(gauss(*rng), gauss(*rng), gauss(*rng));
  return X;
}

RandomGrasp MakeRandomGrasp(std::mt19937_64* rng) {
  RandomShape shape(rng);
  std::normal_distribution<double> gauss;
  RandomGrasp g;
  const int count = std::uniform_int_distribution<int>(3, 5)(*rng);
  const Eigen::Isometry3d X = RandomPose(rng);
  for (int i = 0; i < count; ++i) {
    const auto [p, n_out] = shape.Sample();
    const Vector3d n = -n_out;
    const Vector3d t = (Vector3d(gauss(*rng), gauss(*rng), gauss(*rng)).cross(n)).normalized();
    g.contacts.push_back(Contact(X * p, X.linear() * n, X.linear() * t));
  }
  // m = 16 with 5 contacts gives 80 wrenches: more than 64 takes the other ridge-matching path.
  const std::array<int, 5> edges = {4, 6, 8, 8, 16};
  g.config = Config(std::uniform_real_distribution<double>(0.2, 1.0)(*rng),
                    edges[std::uniform_int_distribution<int>(0, 4)(*rng)], shape.rho());
  g.config.center_of_mass_m = X.translation();
  return g;
}

TEST(GraspQualityRandom, FastMatchesQhull) {
  std::mt19937_64 rng(20240611);
  int force_closure = 0;
  const int kGrasps = 300;
  for (int trial = 0; trial < kGrasps; ++trial) {
    SCOPED_TRACE("grasp " + std::to_string(trial));
    const RandomGrasp g = MakeRandomGrasp(&rng);
    const Both q = Evaluate(g.contacts, g.config);
    EXPECT_NEAR(q.fast.epsilon, q.qhull.epsilon, 1e-9);
    EXPECT_NEAR(q.fast.volume, q.qhull.volume, 1e-9 * q.qhull.volume);
    EXPECT_EQ(q.fast.force_closure, q.qhull.force_closure);
    EXPECT_EQ(q.fast.convention, q.qhull.convention);
    force_closure += q.fast.force_closure ? 1 : 0;
    // ε alone gives the same ε.
    QualityConfig eps_only = g.config;
    eps_only.compute_volume = false;
    const GraspQuality e = CalcGraspQuality(g.contacts, eps_only);
    EXPECT_FALSE(internal::LastHullStats().used_fallback);
    EXPECT_EQ(e.epsilon, q.fast.epsilon);
    EXPECT_TRUE(std::isnan(e.volume));
  }
  // The comparison is only worth something if many grasps are force closure.
  EXPECT_GT(force_closure, kGrasps / 3);
  EXPECT_LT(force_closure, kGrasps);
}

// Grasps that are not force closure (a third or more of the random ones): the ε-only run stops
// early (a support value at or below the tolerance proves the origin outside, one below the
// threshold proves ε < threshold) and must agree with the full qhull hull on force_closure =
// false and ε = 0; the early stop must actually be taken.
TEST(GraspQualityRandom, EarlyStopAgreesWithQhullOnNotForceClosure) {
  std::mt19937_64 rng(8675309);
  int not_force_closure = 0;
  int stopped = 0;
  const int kGrasps = 200;
  for (int trial = 0; trial < kGrasps; ++trial) {
    SCOPED_TRACE("grasp " + std::to_string(trial));
    RandomGrasp g = MakeRandomGrasp(&rng);
    g.config.compute_volume = false;
    g.config.cone_edges = std::min(g.config.cone_edges, 8);  // qhull time (FastMatchesQhull has 16)
    const GraspQuality fast = CalcGraspQuality(g.contacts, g.config);
    const internal::HullStats stats = internal::LastHullStats();
    const GraspQuality ref = CalcGraspQualityQhull(g.contacts, g.config);
    EXPECT_FALSE(stats.used_fallback);
    EXPECT_EQ(fast.force_closure, ref.force_closure);
    EXPECT_NEAR(fast.epsilon, ref.epsilon, 1e-9);
    if (!ref.force_closure) {
      EXPECT_EQ(fast.epsilon, 0.0);
      ++not_force_closure;
    }
    if (stats.stopped_below_floor) {
      EXPECT_FALSE(fast.force_closure);
      ++stopped;
    }
  }
  EXPECT_GT(not_force_closure, kGrasps / 5);
  EXPECT_GT(stopped, kGrasps / 10);
}

// Thresholds a hair above and below each force-closure grasp's ε (from qhull): the early stop
// must report ε = 0 for the first and must not cut off the second, which keeps its exact ε.
TEST(GraspQualityRandom, ThresholdJustAboveOrBelowEpsilon) {
  std::mt19937_64 rng(31415);
  int tested = 0;
  for (int trial = 0; trial < 200 && tested < 40; ++trial) {
    SCOPED_TRACE("grasp " + std::to_string(trial));
    RandomGrasp g = MakeRandomGrasp(&rng);
    g.config.compute_volume = false;
    g.config.cone_edges = std::min(g.config.cone_edges, 8);  // qhull time (FastMatchesQhull has 16)
    const GraspQuality ref = CalcGraspQualityQhull(g.contacts, g.config);
    if (!ref.force_closure) continue;
    ++tested;
    QualityConfig above = g.config;
    above.force_closure_threshold = ref.epsilon * (1.0 + 1e-6);
    const GraspQuality cut = CalcGraspQuality(g.contacts, above);
    EXPECT_TRUE(internal::LastHullStats().stopped_below_floor);
    EXPECT_FALSE(cut.force_closure);
    EXPECT_EQ(cut.epsilon, 0.0);
    EXPECT_FALSE(CalcGraspQualityQhull(g.contacts, above).force_closure);
    QualityConfig below = g.config;
    below.force_closure_threshold = ref.epsilon * (1.0 - 1e-6);
    const GraspQuality kept = CalcGraspQuality(g.contacts, below);
    EXPECT_FALSE(internal::LastHullStats().stopped_below_floor);
    EXPECT_FALSE(internal::LastHullStats().used_fallback);
    EXPECT_TRUE(kept.force_closure);
    EXPECT_NEAR(kept.epsilon, ref.epsilon, 1e-9);
  }
  EXPECT_EQ(tested, 40);
}

TEST(GraspQualityRandom, SubsetsOfWrenchCoordinatesMatchQhull) {
  std::mt19937_64 rng(77);
  for (int trial = 0; trial < 120; ++trial) {
    SCOPED_TRACE("grasp " + std::to_string(trial));
    RandomGrasp g = MakeRandomGrasp(&rng);
    const int mask = std::uniform_int_distribution<int>(1, 62)(rng);
    for (int i = 0; i < 6; ++i) g.config.wrench_dims[i] = (mask >> i) & 1;
    const GraspQuality fast = CalcGraspQuality(g.contacts, g.config);
    EXPECT_FALSE(internal::LastHullStats().used_fallback);
    const GraspQuality ref = CalcGraspQualityQhull(g.contacts, g.config);
    EXPECT_NEAR(fast.epsilon, ref.epsilon, 1e-9);
    EXPECT_NEAR(fast.volume, ref.volume, 1e-9 * std::max(1.0, ref.volume));
  }
}

TEST(GraspQualityRandom, InvariantUnderRigidTransformOfTheWholeGrasp) {
  std::mt19937_64 rng(99);
  int tested = 0;
  while (tested < 60) {
    const RandomGrasp g = MakeRandomGrasp(&rng);
    const GraspQuality before = CalcGraspQuality(g.contacts, g.config);
    if (!before.force_closure) continue;
    ++tested;
    const Eigen::Isometry3d X = RandomPose(&rng);
    RandomGrasp moved = g;
    for (ContactPoint& c : moved.contacts) {
      c.p_m = X * c.p_m;
      c.normal = X.linear() * c.normal;
      c.tangent = X.linear() * c.tangent;
    }
    moved.config.center_of_mass_m = X * g.config.center_of_mass_m;
    const GraspQuality after = CalcGraspQuality(moved.contacts, moved.config);
    EXPECT_NEAR(after.epsilon, before.epsilon, 1e-10);
    EXPECT_NEAR(after.volume, before.volume, 1e-9 * before.volume);
    EXPECT_TRUE(after.force_closure);
    // Moving the contacts without the centre of mass changes the torques and hence ε.
    RandomGrasp contacts_only = moved;
    contacts_only.config.center_of_mass_m = g.config.center_of_mass_m;
    const GraspQuality shifted = CalcGraspQuality(contacts_only.contacts, contacts_only.config);
    EXPECT_GT(std::abs(shifted.epsilon - before.epsilon), 1e-6);
  }
}

// Moving the centre of mass by δ maps each wrench (f, τ) to (f, τ − δ × f / ρ): a shear of
// determinant 1, so the volume stays while ε changes.
TEST(GraspQualityRandom, VolumeDoesNotDependOnTheCentreOfMass) {
  std::mt19937_64 rng(123);
  for (int trial = 0; trial < 40; ++trial) {
    RandomGrasp g = MakeRandomGrasp(&rng);
    const GraspQuality a = CalcGraspQuality(g.contacts, g.config);
    g.config.center_of_mass_m += Vector3d(0.01, -0.02, 0.015);
    const GraspQuality b = CalcGraspQuality(g.contacts, g.config);
    EXPECT_NEAR(b.volume, a.volume, 1e-9 * a.volume);
    if (a.force_closure) {
      EXPECT_GT(std::abs(b.epsilon - a.epsilon), 1e-9);
    }
  }
}

TEST(GraspQualityRandom, OrderOfContactsDoesNotMatter) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    RandomGrasp g = MakeRandomGrasp(&rng);
    const GraspQuality a = CalcGraspQuality(g.contacts, g.config);
    std::reverse(g.contacts.begin(), g.contacts.end());
    const GraspQuality b = CalcGraspQuality(g.contacts, g.config);
    EXPECT_NEAR(a.epsilon, b.epsilon, 1e-12);
    EXPECT_NEAR(a.volume, b.volume, 1e-10 * std::max(a.volume, 1e-12));
  }
}

// The μ pyramid lies inside the μ' > μ pyramid (its edges are convex combinations of the
// normal, itself the mean of the μ' edges, and the μ' edges), so ε and the volume cannot
// decrease with μ; with ρ fixed and tiny μ, ε is proportional to μ for the antipodal pair.
TEST(GraspQualityFriction, MonotoneInFriction) {
  const std::vector<ContactPoint> sphere = SphereSixContacts(0.05);
  std::mt19937_64 rng(11);
  std::vector<RandomGrasp> grasps;
  while (grasps.size() < 10) {
    RandomGrasp g = MakeRandomGrasp(&rng);
    if (CalcGraspQuality(g.contacts, g.config).force_closure) grasps.push_back(g);
  }
  grasps.push_back(RandomGrasp{sphere, Config(0.5, 8, 0.05)});
  for (const RandomGrasp& g : grasps) {
    double last_eps = -1;
    double last_volume = -1;
    for (double mu = 0.1; mu <= 1.6; mu += 0.1) {
      QualityConfig c = g.config;
      c.friction = mu;
      const GraspQuality q = CalcGraspQuality(g.contacts, c);
      EXPECT_GE(q.epsilon, last_eps - 1e-12) << "mu = " << mu;
      EXPECT_GT(q.volume, last_volume) << "mu = " << mu;
      last_eps = q.epsilon;
      last_volume = q.volume;
    }
  }
  const std::vector<ContactPoint> antipodal = {
      Contact({0.03, 0, 0}, -Vector3d::UnitX(), Vector3d::UnitY()),
      Contact({-0.03, 0, 0}, Vector3d::UnitX(), Vector3d::UnitY())};
  const double e1 = CalcGraspQuality(antipodal, Config(0.1, 8, 0.03, kForces)).epsilon;
  const double e2 = CalcGraspQuality(antipodal, Config(0.2, 8, 0.03, kForces)).epsilon;
  EXPECT_NEAR(e2, 2 * e1, 1e-12);
  // Sphere: ε = μ/√3 is linear in μ (m = 4) until the forces limit.
  EXPECT_NEAR(CalcGraspQuality(sphere, Config(0.25, 4, 0.05)).epsilon, 0.25 / std::sqrt(3.0),
              1e-12);
}

// The planner's inner loop: CalcEpsilon on the benchmark's kind of grasp (5 contacts × 8 edges
// at random points of a sphere, force closure or not) allocates nothing once the thread's
// workspace has grown, and gives CalcGraspQuality's ε and force closure. The counter is checked
// to see allocations (a `new` and CalcGraspQuality's convention string are counted).
TEST(GraspQualityAllocation, CalcEpsilonAllocatesNothingAfterWarmUp) {
  if (!VSG_COUNT_MALLOC) GTEST_SKIP() << "heap counting is off under AddressSanitizer";
  std::mt19937_64 rng(4242);
  std::normal_distribution<double> gauss;
  const double r = 0.05;
  QualityConfig config = Config(0.5, 8, r);
  config.compute_volume = false;
  std::vector<std::vector<ContactPoint>> grasps;
  for (int g = 0; g < 64; ++g) {
    std::vector<ContactPoint> contacts;
    for (int i = 0; i < 5; ++i) {
      const Vector3d u = Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
      const Vector3d t = Vector3d(gauss(rng), gauss(rng), gauss(rng)).cross(u).normalized();
      contacts.push_back(Contact(r * u, -u, t));
    }
    grasps.push_back(contacts);
  }
  int force_closure = 0;
  for (const auto& contacts : grasps) {  // warm-up, and the same answers as CalcGraspQuality
    const EpsilonResult e = CalcEpsilon(contacts, config);
    const GraspQuality q = CalcGraspQuality(contacts, config);
    EXPECT_EQ(e.epsilon, q.epsilon);
    EXPECT_EQ(e.force_closure, q.force_closure);
    EXPECT_FALSE(internal::LastHullStats().used_fallback);
    force_closure += e.force_closure ? 1 : 0;
  }
  EXPECT_GT(force_closure, 5);
  EXPECT_LT(force_closure, 59);

  const long before = vsg::testing::MallocCalls();
  double sum = 0.0;
  for (const auto& contacts : grasps) sum += CalcEpsilon(contacts, config).epsilon;
  const long during = vsg::testing::MallocCalls() - before;
  EXPECT_EQ(during, 0);
  EXPECT_GT(sum, 0.0);

  const long probe = vsg::testing::MallocCalls();
  double* volatile probe_allocation = new double(sum);  // volatile: not elided
  delete probe_allocation;
  EXPECT_EQ(vsg::testing::MallocCalls() - probe, 1);
  const long string_copy = vsg::testing::MallocCalls();
  EXPECT_GT(CalcGraspQuality(grasps[0], config).convention.size(), 100u);
  EXPECT_GE(vsg::testing::MallocCalls() - string_copy, 1);
}

// Each thread has its own workspace: concurrent evaluations give the serial results.
TEST(GraspQualityRandom, ConcurrentEvaluationsAgree) {
  std::mt19937_64 rng(8);
  std::vector<RandomGrasp> grasps;
  for (int i = 0; i < 60; ++i) grasps.push_back(MakeRandomGrasp(&rng));
  std::vector<double> serial;
  for (const RandomGrasp& g : grasps)
    serial.push_back(CalcGraspQuality(g.contacts, g.config).epsilon);
  std::array<std::vector<double>, 2> parallel;
  std::array<std::thread, 2> threads;
  for (int t = 0; t < 2; ++t) {
    threads[t] = std::thread([&, t] {
      for (const RandomGrasp& g : grasps) {
        parallel[t].push_back(CalcGraspQuality(g.contacts, g.config).epsilon);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(parallel[0], serial);
  EXPECT_EQ(parallel[1], serial);
}

// --- The hull primitive on random point sets ---------------------------------------------------

TEST(HullQualityRandom, MatchesQhullIncludingFacetCount) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss;
  for (int d = 2; d <= 6; ++d) {
    for (int trial = 0; trial < 40; ++trial) {
      SCOPED_TRACE("d = " + std::to_string(d) + ", trial " + std::to_string(trial));
      // Up to 150 points: above 64 the new facets are linked by pivoting instead of by
      // ridge bit sets.
      const int n = std::uniform_int_distribution<int>(d + 1, trial % 2 ? 150 : 60)(rng);
      Eigen::MatrixXd p(d, n);
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < d; ++i) p(i, j) = gauss(rng);
      }
      // Shift so that the origin is sometimes outside.
      p.colwise() += 0.5 * Eigen::VectorXd::NullaryExpr(d, [&] { return gauss(rng); });
      const HullQuality fast = CalcHullQuality(p);
      EXPECT_FALSE(internal::LastHullStats().used_fallback);
      const HullQuality ref = CalcHullQualityQhull(p);
      EXPECT_EQ(fast.origin_inside, ref.origin_inside);
      EXPECT_NEAR(fast.epsilon, ref.epsilon, 1e-9);
      EXPECT_NEAR(fast.volume, ref.volume, 1e-9 * ref.volume);
      EXPECT_EQ(fast.num_facets, ref.num_facets);
      const HullQuality eps_only = CalcHullQuality(p, false);
      EXPECT_EQ(eps_only.epsilon, fast.epsilon);
      EXPECT_TRUE(std::isnan(eps_only.volume));
    }
  }
}

TEST(HullQualityDegenerate, DuplicatesInteriorAndFacetPoints) {
  // The hypercube with every vertex twice, its facet centres, edge midpoints and the origin:
  // heavy coplanarity and duplicates, same hull.
  const Eigen::MatrixXd cube = Hypercube(5);
  std::vector<Eigen::VectorXd> cols;
  for (int j = 0; j < cube.cols(); ++j) {
    cols.push_back(cube.col(j));
    cols.push_back(cube.col(j));
  }
  for (int i = 0; i < 5; ++i) {
    cols.push_back(Eigen::VectorXd::Unit(5, i));
    cols.push_back(-Eigen::VectorXd::Unit(5, i));
  }
  for (int j = 0; j < cube.cols(); ++j) {
    Eigen::VectorXd mid = cube.col(j);
    mid[j % 5] = 0;
    cols.push_back(mid);
  }
  cols.push_back(Eigen::VectorXd::Zero(5));
  Eigen::MatrixXd p(5, static_cast<Eigen::Index>(cols.size()));
  for (size_t j = 0; j < cols.size(); ++j) p.col(static_cast<Eigen::Index>(j)) = cols[j];
  const HullQuality q = CalcHullQuality(p);
  EXPECT_FALSE(internal::LastHullStats().used_fallback);
  EXPECT_NEAR(q.epsilon, 1.0, 1e-12);
  EXPECT_NEAR(q.volume, 32.0, 1e-9);
  EXPECT_EQ(q.num_facets, 10);
}

TEST(HullQualityDegenerate, OriginOutsideOnBoundaryAndFlat) {
  // Translating does not change the volume; the origin on a facet is not strictly inside.
  Eigen::MatrixXd cube = Hypercube(4);
  cube.row(0).array() += 1.0;  // x in [0, 2]: origin on the facet x = 0
  const HullQuality on = CalcHullQuality(cube);
  EXPECT_FALSE(on.origin_inside);
  EXPECT_EQ(on.epsilon, 0.0);
  EXPECT_NEAR(on.volume, 16.0, 1e-12);
  cube.row(1).array() += 3.0;
  const HullQuality out = CalcHullQuality(cube);
  EXPECT_FALSE(out.origin_inside);
  EXPECT_EQ(out.epsilon, 0.0);
  EXPECT_NEAR(out.volume, 16.0, 1e-12);
  EXPECT_EQ(out.num_facets, 8);
  // Flat: a square in the plane z = 0 of R³, around the origin.
  Eigen::MatrixXd flat(3, 4);
  flat << 1, -1, 1, -1, 1, 1, -1, -1, 0, 0, 0, 0;
  const HullQuality f = CalcHullQuality(flat);
  EXPECT_FALSE(f.origin_inside);
  EXPECT_EQ(f.epsilon, 0.0);
  EXPECT_EQ(f.volume, 0.0);
  const HullQuality fq = CalcHullQualityQhull(flat);
  EXPECT_FALSE(fq.origin_inside);
  EXPECT_EQ(fq.volume, 0.0);
  // 1-D.
  Eigen::MatrixXd line(1, 3);
  line << -0.5, 2.0, 0.1;
  const HullQuality l = CalcHullQuality(line);
  EXPECT_TRUE(l.origin_inside);
  EXPECT_DOUBLE_EQ(l.epsilon, 0.5);
  EXPECT_DOUBLE_EQ(l.volume, 2.5);
}

TEST(HullQualityDegenerate, RegularPolygonsIn2D) {
  for (const int m : {3, 4, 5, 8, 33}) {
    Eigen::MatrixXd p(2, m);
    for (int k = 0; k < m; ++k) {
      const double theta = 2 * std::numbers::pi * k / m;
      p(0, k) = std::cos(theta);
      p(1, k) = std::sin(theta);
    }
    const HullQuality q = CalcHullQuality(p);
    EXPECT_NEAR(q.epsilon, std::cos(std::numbers::pi / m), 1e-12) << m;
    EXPECT_NEAR(q.volume, 0.5 * m * std::sin(2 * std::numbers::pi / m), 1e-12) << m;
    EXPECT_EQ(q.num_facets, m);
  }
}

// --- Bad input ----------------------------------------------------------------------------------

TEST(GraspQualityValidation, RejectsBadConfig) {
  const std::vector<ContactPoint> contacts = SphereSixContacts(0.05);
  auto message = [&](const QualityConfig& c) {
    return InvalidArgumentMessage([&] { (void)CalcGraspQuality(contacts, c); });
  };
  EXPECT_EQ(message(Config(0.0, 8, 0.05)),
            "QualityConfig.friction = 0: the friction coefficient must be finite and > 0");
  EXPECT_EQ(message(Config(-1.0, 8, 0.05)),
            "QualityConfig.friction = -1: the friction coefficient must be finite and > 0");
  EXPECT_EQ(message(Config(NAN, 8, 0.05)),
            "QualityConfig.friction = nan: the friction coefficient must be finite and > 0");
  EXPECT_EQ(message(Config(0.5, 2, 0.05)),
            "QualityConfig.cone_edges = 2: the friction pyramid needs 3 to 1024 edges");
  EXPECT_NE(message(Config(0.5, 8, 0.0))
                .find("QualityConfig.torque_scale_m = 0: the torque "
                      "scale must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(message(Config(0.5, 8, -0.1)).find("torque_scale_m = -0.1"), std::string::npos);
  EXPECT_NE(message(Config(0.5, 8, INFINITY)).find("torque_scale_m = inf"), std::string::npos);
  QualityConfig c = Config(0.5, 8, 0.05);
  c.center_of_mass_m.y() = NAN;
  EXPECT_EQ(message(c), "QualityConfig.center_of_mass_m has a non-finite coordinate");
  c = Config(0.5, 8, 0.05, {false, false, false, false, false, false});
  EXPECT_EQ(message(c),
            "QualityConfig.wrench_dims: no wrench coordinate selected, at least one is required");
  c = Config(0.5, 8, 0.05);
  c.force_closure_threshold = -1;
  EXPECT_EQ(message(c), "QualityConfig.force_closure_threshold = -1: it must be finite and >= 0");
  // The reference validates the same way.
  EXPECT_EQ(InvalidArgumentMessage([&] { (void)CalcGraspQualityQhull(contacts, Config(0, 8, 1)); }),
            "QualityConfig.friction = 0: the friction coefficient must be finite and > 0");
  // A default config is rejected: ρ has no default.
  EXPECT_NE(message(QualityConfig{}).find("torque_scale_m = 0"), std::string::npos);
}

TEST(GraspQualityValidation, RejectsBadContactsNamingIndexAndField) {
  const QualityConfig config = Config(0.5, 8, 0.05);
  auto message = [&](const std::vector<ContactPoint>& contacts) {
    return InvalidArgumentMessage([&] { (void)CalcGraspQuality(contacts, config); });
  };
  std::vector<ContactPoint> c = SphereSixContacts(0.05);
  c[2].normal *= 0.5;
  EXPECT_EQ(message(c), "contact 2: normal has norm 0.5, it must be a unit vector (within 1e-6)");
  c = SphereSixContacts(0.05);
  c[3].normal.x() = NAN;
  EXPECT_EQ(message(c), "contact 3: normal has a non-finite coordinate");
  c = SphereSixContacts(0.05);
  c[1].p_m.z() = INFINITY;
  EXPECT_EQ(message(c), "contact 1: p_m has a non-finite coordinate");
  c = SphereSixContacts(0.05);
  c[4].tangent = (c[4].tangent + 0.1 * c[4].normal).normalized();
  EXPECT_NE(message(c).find("contact 4: tangent is not perpendicular to the normal (n.t1 = "),
            std::string::npos);
  c = SphereSixContacts(0.05);
  c[5].tangent *= 2;
  EXPECT_EQ(message(c), "contact 5: tangent has norm 2, it must be a unit vector (within 1e-6)");
  c = SphereSixContacts(0.05);
  c[0].tangent.y() = NAN;
  EXPECT_EQ(message(c), "contact 0: tangent has a non-finite coordinate");
  EXPECT_EQ(message({}), "contacts: none given, at least one contact is required");
  EXPECT_EQ(InvalidArgumentMessage([&] { (void)CalcContactWrenches({}, config); }),
            "contacts: none given, at least one contact is required");
}

TEST(HullQualityValidation, RejectsBadPoints) {
  EXPECT_EQ(InvalidArgumentMessage([] { (void)CalcHullQuality(Eigen::MatrixXd(7, 10)); }),
            "hull points: dimension 7, it must be 1 to 6 (one point per column)");
  EXPECT_EQ(InvalidArgumentMessage([] { (void)CalcHullQuality(Eigen::MatrixXd(3, 0)); }),
            "hull points: no points");
  Eigen::MatrixXd p = Hypercube(3);
  p(1, 5) = NAN;
  EXPECT_EQ(InvalidArgumentMessage([&] { (void)CalcHullQualityQhull(p); }),
            "hull points: column 5 has a non-finite coordinate");
}

TEST(GraspQualityConvention, StatesTheNumbers) {
  const GraspQuality q = CalcGraspQuality(SphereSixContacts(0.05), Config(0.5, 4, 0.05));
  EXPECT_EQ(q.convention,
            "Ferrari-Canny epsilon on the L1 grasp wrench space (convex hull of all contact "
            "wrenches), unit ball in (fx,fy,fz,tx,ty,tz); point contact with friction, m=4 "
            "pyramid edges f_k = n + mu (cos th_k t1 + sin th_k t2), th_k = 2 pi k/m, mu=0.5; "
            "torque = (p - c) x f / rho, rho=0.05 m; epsilon = distance from the origin to the "
            "nearest hull facet, 0 when not force closure (epsilon < 1e-06)");
  const GraspQuality planar =
      CalcGraspQuality(SphereSixContacts(0.05), Config(0.3, 6, 0.07, kPlanar));
  EXPECT_NE(planar.convention.find("unit ball in (fx,fy,tz)"), std::string::npos);
  EXPECT_NE(planar.convention.find("m=6 "), std::string::npos);
  EXPECT_NE(planar.convention.find("mu=0.3;"), std::string::npos);
  EXPECT_NE(planar.convention.find("rho=0.07 m"), std::string::npos);
}

TEST(GraspQualityWrenches, EdgeWrenchesFollowTheConvention) {
  const Vector3d c(0.01, 0.02, 0.03);
  const ContactPoint contact = Contact({0.05, 0.02, 0.03}, -Vector3d::UnitX(), Vector3d::UnitY());
  QualityConfig config = Config(0.5, 4, 0.04);
  config.center_of_mass_m = c;
  const Eigen::MatrixXd w = CalcContactWrenches(std::vector<ContactPoint>{contact}, config);
  ASSERT_EQ(w.rows(), 6);
  ASSERT_EQ(w.cols(), 4);
  // Edge 1: θ = π/2 → f = n + μ t2, t2 = n × t1 = −x × y = −z.
  const Vector3d f(-1, 0, -0.5);
  EXPECT_TRUE(w.col(1).head<3>().isApprox(f, 1e-12));
  const Vector3d tau = (contact.p_m - c).cross(f) / 0.04;
  EXPECT_TRUE(w.col(1).tail<3>().isApprox(tau, 1e-12));
}

}  // namespace
}  // namespace vsg::planner
