// The contact patch's resistance to spin about its normal (sim/contact_model.h, "Torsion"),
// evaluated on one sphere pressed into the table plane and compared with contact mechanics:
// - sticking: the torque is −k_θ θ with Lubkin's twist stiffness of a Hertz contact,
//   k_θ = 16/3 · G* · a³, G* the combined shear modulus (κ E*/4, as the tangential law's);
// - full slip: the torque is the friction μ p(r) at lever r integrated over the patch under the
//   Hertz pressure p(r) = 3 f_n / (2π a²) · √(1 − r²/a²), here by numerical quadrature, which
//   must equal the closed form 3π/16 · μ a f_n the model uses;
// - the twist state follows the relative spin while sticking and flows back onto the limit
//   beyond it; the damping torque opposes the spin; both bodies get equal and opposite torques;
//   scale 0 gives the point contacts of before.
// Compiled like the Simbody translation units of vsg_sim (C++17, without NDEBUG).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/contact_model.h"

namespace vsg::sim::internal {
namespace {

using SimTK::SpatialVec;
using SimTK::Transform;
using SimTK::Vec3;

constexpr double kR = 0.01;        // fingertip sphere radius [m]
constexpr double kDepth = 2e-4;    // penetration [m]
constexpr double kE = 7.07e6;      // combined Hertz modulus E* [Pa] (2e7 Pa pads in series)
constexpr double kMu = 0.6;
constexpr double kKappa = 0.82;    // κ = 4 G*/E* for ν = 0.3

struct Rig {
  std::vector<ContactPair> pairs;
  std::vector<PairGroup> groups;
  FrictionParams fp;
  Transform X[2];
  SpatialVec V[2];
  SpatialVec F[2];
  ContactCache cache;

  explicit Rig(double torsion_scale = 1.0) {
    ContactPair p;
    p.body1 = SimTK::MobilizedBodyIndex(1);
    p.body2 = SimTK::MobilizedBodyIndex(0);  // Ground carries the plane
    p.r1 = kR;
    p.shape = PairShape::kTablePlane;
    p.plane_height = 0.0;
    p.modulus_Pa = kE;
    p.dissipation_s_per_m = 0.0;  // the normal force is the elastic Hertz force alone
    p.mu = kMu;
    p.z_offset = 0;
    pairs.push_back(p);
    groups = GroupPairs(pairs);
    fp.stiffness_ratio = kKappa;
    fp.damping_time_s = 2e-4;
    fp.relaxation_time_s = 1e-3;
    fp.torsion_scale = torsion_scale;
    X[0] = Transform();
    X[1] = Transform(Vec3(0.0, 0.0, kR - kDepth));
    V[0] = V[1] = SpatialVec(Vec3(0), Vec3(0));
    cache.zdot.assign(kBristleStates, 0.0);
  }
  // Torque about +z on the sphere's body for twist theta [rad] and spin w [rad/s].
  double Eval(double theta, double w_z) {
    V[1] = SpatialVec(Vec3(0.0, 0.0, w_z), Vec3(0));
    F[0] = F[1] = SpatialVec(Vec3(0), Vec3(0));
    const double z[kBristleStates] = {0.0, 0.0, 0.0, theta};
    EvalContacts(X, V, pairs, groups, fp, z, F, cache);
    return F[1][0][2];
  }
};

double HertzForce() { return 4.0 / 3.0 * kE * std::sqrt(kR) * std::pow(kDepth, 1.5); }
double PatchRadius() { return std::sqrt(kR * kDepth); }
double LubkinStiffness() {
  const double G = kKappa * kE / 4.0;
  const double a = PatchRadius();
  return 16.0 / 3.0 * G * a * a * a;
}
// ∫₀ᵃ μ p(r) r · 2π r dr under the Hertz pressure, by the midpoint rule in the angle
// r = a sin φ (smooth integrand, no square-root end point).
double FullSlipTorqueByQuadrature(double fn) {
  const double a = PatchRadius();
  const double p0 = 3.0 * fn / (2.0 * SimTK::Pi * a * a);
  const int n = 20000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double phi = (i + 0.5) * (SimTK::Pi / 2.0) / n;
    const double r = a * std::sin(phi), dr = a * std::cos(phi) * (SimTK::Pi / 2.0) / n;
    sum += kMu * p0 * std::cos(phi) * r * 2.0 * SimTK::Pi * r * dr;
  }
  return sum;
}

TEST(PatchTorsionTest, NormalForceIsTheHertzForce) {
  Rig rig;
  rig.Eval(0.0, 0.0);
  ASSERT_TRUE(rig.cache.pairs[0].active);
  EXPECT_NEAR(rig.cache.pairs[0].normal_N, HertzForce(), 1e-12 * HertzForce());
  EXPECT_NEAR(rig.F[1][1][2], HertzForce(), 1e-12 * HertzForce());
}

TEST(PatchTorsionTest, StickingTwistGivesLubkinsStiffness) {
  Rig rig;
  const double k = LubkinStiffness();
  const double limit = 3.0 * SimTK::Pi / 16.0 * kMu * PatchRadius() * HertzForce();
  const double theta = 0.3 * limit / k;  // well below the slip limit
  const double tau = rig.Eval(theta, 0.0);
  EXPECT_NEAR(tau, -k * theta, 1e-9 * k * theta);
  // Equal and opposite on the plane's body, and no twist in the forces.
  EXPECT_NEAR(rig.F[0][0][2], k * theta, 1e-9 * k * theta);
  EXPECT_NEAR(rig.F[1][0][0], 0.0, 1e-15);
  EXPECT_NEAR(rig.F[1][0][1], 0.0, 1e-15);
  // Linear in θ below the limit.
  EXPECT_NEAR(rig.Eval(2.0 * theta, 0.0), 2.0 * tau, 1e-9 * std::abs(tau));
  // Sticking, the twist follows the spin exactly.
  rig.Eval(theta, 0.7);
  EXPECT_DOUBLE_EQ(rig.cache.zdot[3], 0.7);
}

TEST(PatchTorsionTest, FullSlipTorqueIsThePressureIntegral) {
  Rig rig;
  const double fn = HertzForce();
  const double by_quadrature = FullSlipTorqueByQuadrature(fn);
  ASSERT_NEAR(by_quadrature, 3.0 * SimTK::Pi / 16.0 * kMu * PatchRadius() * fn,
              1e-6 * by_quadrature);
  const double k = LubkinStiffness();
  const double theta_slip = by_quadrature / k;
  for (const double factor : {1.5, 4.0, 50.0}) {
    EXPECT_NEAR(rig.Eval(factor * theta_slip, 0.0), -by_quadrature, 1e-6 * by_quadrature);
    EXPECT_NEAR(rig.Eval(-factor * theta_slip, 0.0), by_quadrature, 1e-6 * by_quadrature);
    // Beyond the limit the twist flows back onto it with the relaxation time.
    const double excess = (factor - 1.0) * theta_slip;
    rig.Eval(factor * theta_slip, 0.0);
    EXPECT_NEAR(rig.cache.zdot[3], -excess / rig.fp.relaxation_time_s,
                1e-6 * excess / rig.fp.relaxation_time_s);
  }
}

TEST(PatchTorsionTest, DampingOpposesTheSpinAndAwayFromContactTheTwistRelaxes) {
  Rig rig;
  const double w = 0.05;  // rad/s, slow enough to stay below the limit
  const double tau = rig.Eval(0.0, w);
  EXPECT_NEAR(tau, -LubkinStiffness() * rig.fp.damping_time_s * w, 1e-9 * std::abs(tau));
  EXPECT_LT(tau * w, 0.0);  // dissipates
  // Lifted off the table: no torque, θ̇ = −θ/τ_r.
  rig.X[1] = Transform(Vec3(0.0, 0.0, kR + 1e-3));
  EXPECT_EQ(rig.Eval(0.01, w), 0.0);
  EXPECT_NEAR(rig.cache.zdot[3], -0.01 / rig.fp.relaxation_time_s, 1e-12);
}

TEST(PatchTorsionTest, ScaleZeroIsAPointContact) {
  Rig rig(0.0);
  EXPECT_EQ(rig.Eval(0.01, 0.3), 0.0);
  EXPECT_NEAR(rig.cache.pairs[0].normal_N, HertzForce(), 1e-12 * HertzForce());
}

}  // namespace
}  // namespace vsg::sim::internal
