#pragma once
// Helpers shared by the sim tests and bench/sim_bench.cc: hands from URDF files, primitive test
// objects with exact mass properties, inverse kinematics and a simple fingertip-force grasp
// controller (a stand-in for the executor so the plant can be tested on its own).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/hand.h"
#include "model/kinematics.h"
#include "model/object.h"
#include "sim/plant.h"
#include "tests/model/reference_dynamics.h"

namespace vsg::sim::testing {

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline model::Hand LoadHandFile(const std::string& path) {
  return model::Hand::FromUrdf(ReadFile(path), path);
}

// A prism over a regular N-gon with fan caps (closed, outward), for the mesh contact path.
inline model::TriangleMesh PrismMesh(double R, double h, int N) {
  model::TriangleMesh m;
  for (int end = 0; end < 2; ++end) {
    const double z = end == 0 ? -0.5 * h : 0.5 * h;
    for (int i = 0; i < N; ++i) {
      const double a = 2.0 * M_PI * i / N;
      m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), z);
    }
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -0.5 * h);
  m.vertices.emplace_back(0, 0, 0.5 * h);
  for (int i = 0; i < N; ++i) {
    const int j = (i + 1) % N;
    m.triangles.push_back({i, j, N + j});
    m.triangles.push_back({i, N + j, N + i});
    m.triangles.push_back({bottom, j, i});
    m.triangles.push_back({bottom + 1, N + i, N + j});
  }
  return m;
}

inline model::Object MakeTestCylinder(double R, double h, double mass, double mu) {
  model::Object o;
  o.name = "test-cylinder";
  o.mesh = PrismMesh(R, h, 64);
  o.mass.mass_kg = mass;
  o.mass.volume_m3 = M_PI * R * R * h;
  const double ixx = mass * (3 * R * R + h * h) / 12.0;
  o.mass.I_Cm_kg_m2 = Eigen::Vector3d(ixx, ixx, 0.5 * mass * R * R).asDiagonal();
  o.friction = mu;
  o.primitive = model::Primitive{model::Primitive::Kind::kCylinder, R, h, Eigen::Vector3d::Zero()};
  return o;
}

inline model::Object MakeTestBox(const Eigen::Vector3d& s, double mass, double mu) {
  model::Object o;
  o.name = "test-box";
  o.mass.mass_kg = mass;
  o.mass.volume_m3 = s.prod();
  o.mass.I_Cm_kg_m2 = Eigen::Vector3d(mass * (s.y() * s.y() + s.z() * s.z()) / 12,
                                      mass * (s.x() * s.x() + s.z() * s.z()) / 12,
                                      mass * (s.x() * s.x() + s.y() * s.y()) / 12)
                          .asDiagonal();
  o.friction = mu;
  o.primitive = model::Primitive{model::Primitive::Kind::kBox, 0, 0, s};
  return o;
}

// Damped least squares IK of one finger's sphere centre to p_target (hand frame); returns the
// remaining error [m]. q is updated in place, within the limits.
inline double SolveFingerIk(const model::Hand& hand, int finger, const Eigen::Vector3d& target,
                            model::HandVector* q) {
  model::HandKinematics kin(hand);
  const model::Finger& f = hand.fingers()[finger];
  double err = 1e9;
  for (int it = 0; it < 300; ++it) {
    kin.Update(*q);
    const Eigen::Vector3d e = target - kin.p_HS(finger);
    err = e.norm();
    if (err < 1e-6) break;
    const model::FingerJacobian& J = kin.J_S(finger);
    const Eigen::MatrixXd Jd = J;
    const Eigen::MatrixXd A = Jd * Jd.transpose() + 1e-4 * Eigen::Matrix3d::Identity();
    const Eigen::VectorXd dq = Jd.transpose() * A.ldlt().solve(e);
    for (int c = 0; c < f.num_coordinates; ++c) {
      const int k = f.first_coordinate + c;
      (*q)[k] = std::clamp((*q)[k] + 0.5 * dq[c], hand.lower_limits()[k], hand.upper_limits()[k]);
    }
  }
  return err;
}

// Places finger f's sphere centre at horizontal distance `dist` from the vertical line through
// axis_xy (hand frame, axis along H z) and at height z (H z), by Gauss–Newton with a
// finite-difference Jacobian. Returns the remaining residual norm [m].
inline double SolveFingerOnCylinder(const model::Hand& hand, int finger,
                                    const Eigen::Vector2d& axis_xy, double dist, double z,
                                    model::HandVector* q) {
  model::HandKinematics kin(hand);
  const model::Finger& f = hand.fingers()[finger];
  auto residual = [&](const model::HandVector& qq) {
    kin.Update(qq);
    const Eigen::Vector3d p = kin.p_HS(finger);
    return Eigen::Vector2d((p.head<2>() - axis_xy).norm() - dist, 0.3 * (p.z() - z));
  };
  double err = 1e9;
  for (int it = 0; it < 1000; ++it) {
    const Eigen::Vector2d r = residual(*q);
    err = r.norm();
    if (err < 1e-7) break;
    Eigen::MatrixXd J(2, f.num_coordinates);
    for (int c = 0; c < f.num_coordinates; ++c) {
      model::HandVector qp = *q;
      qp[f.first_coordinate + c] += 1e-6;
      J.col(c) = (residual(qp) - r) / 1e-6;
    }
    const Eigen::Matrix2d A = J * J.transpose() + 1e-6 * Eigen::Matrix2d::Identity();
    Eigen::VectorXd dq = -J.transpose() * A.ldlt().solve(r);
    if (dq.norm() > 0.05) dq *= 0.05 / dq.norm();  // small steps: stay on the approach side
    for (int c = 0; c < f.num_coordinates; ++c) {
      const int k = f.first_coordinate + c;
      (*q)[k] = std::clamp((*q)[k] + dq[c], hand.lower_limits()[k], hand.upper_limits()[k]);
    }
  }
  return err;
}

// Squeezes the object: each fingertip is pushed towards a point on the object axis with force
// f_N (the thumb with the sum of the others so the grasp is balanced), plus gravity
// compensation and joint damping. τ = Σ J_Sᵀ f − D q̇ − τ_g.
class SqueezeController {
 public:
  SqueezeController(const model::Hand& hand, double force_N, double damping)
      : hand_(hand), kin_(hand), force_(force_N), damping_(damping) {}

  // axis point and direction in H.
  model::HandVector Compute(const PlantSample& s, const Eigen::Vector3d& g_H,
                            const Eigen::Vector3d& a_H, const Eigen::Vector3d& u_H) {
    kin_.Update(s.q);
    model::HandVector tau_g;
    tau_g = model::testing::ReferenceGravityForces(kin_, g_H);
    model::HandVector tau = -tau_g - damping_ * s.qd;
    Eigen::Vector3d thumb_force = Eigen::Vector3d::Zero();
    for (int f = 1; f < hand_.num_fingers(); ++f) {
      Eigen::Vector3d d = a_H - kin_.p_HS(f);
      d -= d.dot(u_H) * u_H;
      const Eigen::Vector3d F = force_ * d.normalized();
      thumb_force -= F;
      const model::Finger& fi = hand_.fingers()[f];
      tau.segment(fi.first_coordinate, fi.num_coordinates) += kin_.J_S(f).transpose() * F;
    }
    const model::Finger& th = hand_.fingers()[0];
    tau.segment(th.first_coordinate, th.num_coordinates) += kin_.J_S(0).transpose() * thumb_force;
    return tau;
  }

 private:
  const model::Hand& hand_;
  model::HandKinematics kin_;
  double force_;
  double damping_;
};

// The object origin in W of every row of a trial's CSV log (sim/trial.h RunTrial: the columns
// obj_x, obj_y, obj_z); empty when the log has no such columns.
inline std::vector<Eigen::Vector3d> ObjectPositionsFromTrialCsv(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) header.push_back(c);
  }
  std::vector<Eigen::Vector3d> p_WO;
  const long col = std::find(header.begin(), header.end(), "obj_x") - header.begin();
  if (col + 2 >= static_cast<long>(header.size())) return p_WO;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (col + 2 >= static_cast<long>(f.size())) break;
    p_WO.emplace_back(std::stod(f[col]), std::stod(f[col + 1]), std::stod(f[col + 2]));
  }
  return p_WO;
}

}  // namespace vsg::sim::testing

namespace vsg::sim::testing {

// The five-finger hold of the brief: a DLR/HIT II-like hand grasps a φ50 × 200 mm, 0.35 kg
// cylinder standing on the table from the side (palm vertical, the four fingers in a vertical
// row on one side of the cylinder, the thumb opposite), closes with a joint PD towards
// configurations `squeeze_rad` past first touch, lifts 50 mm in lift_s and holds for hold_s.
struct HoldResult {
  bool ok{false};
  double rise_m{0.0};          // object rise at the end
  double slip_m{0.0};          // hand rise − object rise
  double tilt_rad{0.0};
  double sim_s{0.0};
  double wall_s{0.0};
  std::vector<double> finger_force_N;
  PlantStats stats;
};

inline HoldResult RunFiveFingerHold(const model::Hand& hand, PlantConfig cfg,
                                    double close_s = 0.4, double lift_s = 0.5,
                                    double hold_s = 1.0, double squeeze_rad = 0.1,
                                    bool verbose = false, std::vector<double>* trace = nullptr) {
  const double R = 0.025, h = 0.2;
  const model::Object obj = MakeTestCylinder(R, h, 0.35, 0.6);
  // Palm x → world x, palm y → world z (up), palm z (the fingers) → world −y.
  Eigen::Matrix3d R_WH;
  R_WH << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  // The object axis in H: through (0.054, ·, 0.188), along H y; between the fingertips of the
  // slightly flexed fingers and the thumb.
  const Eigen::Vector3d a_H(0.054, 0.0, 0.188), u_H(0.0, 1.0, 0.0);
  PlantInitialState init;
  init.X_WH.linear() = R_WH;
  init.X_WH.translation() = -(R_WH * a_H) + Eigen::Vector3d(0, 0, 0.12);
  init.X_WO.translation() = Eigen::Vector3d(0, 0, 0.5 * h);
  auto line_distance = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d d = p - a_H;
    d -= d.dot(u_H) * u_H;
    return d.norm();
  };
  auto flexed = [&](double s, model::HandVector* qq) {
    for (int k = 0; k < qq->size(); ++k) {
      (*qq)[k] = hand.lower_limits()[k] + s * (hand.upper_limits()[k] - hand.lower_limits()[k]);
    }
    for (const model::Finger& f : hand.fingers()) (*qq)[f.first_coordinate] = 0.0;
  };
  // Preshape: open; closing target per finger: the flexion at first touch + squeeze_rad.
  model::HandVector q(hand.num_coordinates()), q_close(hand.num_coordinates());
  flexed(0.0, &q);
  q_close = q;
  {
    model::HandKinematics kin(hand);
    model::HandVector qs(hand.num_coordinates());
    const double touch = R + hand.fingers()[0].sphere_radius_m;
    for (int f = 0; f < hand.num_fingers(); ++f) {
      const model::Finger& fi = hand.fingers()[f];
      for (double sf = 0.0; sf < 1.0; sf += 0.002) {
        flexed(sf, &qs);
        kin.Update(qs);
        if (line_distance(kin.p_HS(f)) < touch) {
          for (int c = 1; c < fi.num_coordinates; ++c) {
            const int k = fi.first_coordinate + c;
            q_close[k] = std::min(qs[k] + squeeze_rad, hand.upper_limits()[k]);
          }
          if (verbose) {
            const Eigen::Vector3d p_W = init.X_WH * kin.p_HS(f);
            std::printf("finger %d touches at s %.3f, world z %.3f\n", f, sf, p_W.z());
          }
          break;
        }
      }
    }
  }
  init.q = q;
  Plant plant(hand, obj, cfg, init);
  model::HandKinematics ctl_kin(hand);
  auto control = [&](const PlantSample& s) {
    ctl_kin.Update(s.q);
    model::HandVector tau_g;
    tau_g = model::testing::ReferenceGravityForces(ctl_kin, plant.g_H());
    return model::HandVector(2.0 * (q_close - s.q) - 0.03 * s.qd - tau_g);
  };
  HoldResult out;
  const auto t0 = std::chrono::steady_clock::now();
  const double z_obj0 = plant.X_WO().translation().z();
  const double z_hand0 = plant.X_WH().translation().z();
  auto run = [&](double duration) {
    const long ticks = std::lround(duration / cfg.control_period_s);
    for (long i = 0; i < ticks; ++i) {
      (void)plant.SetTorqueCommand(control(plant.sample()));
      if (plant.Step() != StepStatus::kOk) return false;
      if (trace != nullptr && i % 10 == 0) {
        // Every 10 ticks: object position, then every actuated joint.
        const Eigen::Vector3d p = plant.X_WO().translation();
        trace->insert(trace->end(), {p.x(), p.y(), p.z()});
        for (int k = 0; k < plant.sample().q.size(); ++k) trace->push_back(plant.sample().q[k]);
      }
      if (verbose && i % 50 == 0) {
        const ContactSummary& c = plant.contacts();
        std::printf("t %.3f obj z %.4f tilt %.3f table %.2f palm %.2f hand-table %.2f f:",
                    plant.time_s(), plant.X_WO().translation().z(),
                    std::acos(std::clamp(plant.X_WO().linear()(2, 2), -1.0, 1.0)),
                    c.object_table_force_N, c.palm_force_N, c.hand_table_force_N);
        for (double f : c.finger_force_N) std::printf(" %.2f", f);
        std::printf("  real %ld\n", plant.stats().realizations);
      }
    }
    return true;
  };
  bool ok = run(close_s);
  if (ok && lift_s > 0.0) {
    plant.MoveArm(plant.X_WH().translation() + Eigen::Vector3d(0, 0, 0.05), lift_s);
    ok = run(lift_s + hold_s);
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.ok = ok;
  out.sim_s = plant.time_s();
  out.rise_m = plant.X_WO().translation().z() - z_obj0;
  out.slip_m = (plant.X_WH().translation().z() - z_hand0) - out.rise_m;
  out.tilt_rad = std::acos(std::clamp(plant.X_WO().linear()(2, 2), -1.0, 1.0));
  out.finger_force_N = plant.contacts().finger_force_N;
  out.stats = plant.stats();
  return out;
}

}  // namespace vsg::sim::testing
