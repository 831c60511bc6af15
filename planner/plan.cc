#include "planner/plan.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "model/kinematics.h"
#include "model/sha256.h"
#include "planner/collision.h"
#include "planner/contact_support.h"
#include "planner/fingertip_touch.h"
#include "planner/grip_fit.h"
#include "planner/hold.h"
#include "planner/ik.h"
#include "planner/lift_hold.h"
#include "planner/pinch_margin.h"
#include "planner/placement_centre.h"
#include "planner/plan_internal.h"
#include "planner/quality.h"
#include "planner/rest_pose.h"
#include "planner/stands.h"
#include "planner/thin_parts.h"
#include "planner/wall_pinch.h"

namespace vsg::planner {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using model::HandVector;
using Clock = std::chrono::steady_clock;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kVoxel_m = 0.004;     // fingertip workspace voxels
constexpr double kMaxCage_m = 0.06;    // cage tolerance cap (the paper's ±60 mm grid)
constexpr double kCageScale_m = 0.01;  // predicted tolerance that counts as much as the best ε
constexpr double kMinFacing = 0.5;     // cos 60°: contact normal vs the finger's closing ray
constexpr double kBackOffStep_m = 0.002;
constexpr double kTouchGapTolerance_m = 0.001;
constexpr int kPlacementsTried = 4;
constexpr int kTravelTries = 2;  // placements tried first for their predicted fingertip travel

std::string Mm(double metres) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", metres * 1000.0);
  return b;
}
std::string Num(double v, const char* format = "%.3g") {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// ---------------------------------------------------------------------------------------------
// Fingertip workspaces, sampled on a grid of each finger's coordinates and voxelised.

struct Workspace {
  std::vector<Vector3d> p_H;
  std::vector<HandVector> q;   // full vectors (other fingers at the mid configuration)
  std::vector<double> margin;  // smallest normalised distance to a limit
  std::unordered_map<std::int64_t, int> voxel;  // voxel → sample with the largest margin
  std::vector<std::int64_t> keys;               // occupied voxels, in insertion order

  static std::int64_t Key(int ix, int iy, int iz) {
    return (static_cast<std::int64_t>(ix + (1 << 20)) << 42) |
           (static_cast<std::int64_t>(iy + (1 << 20)) << 21) |
           static_cast<std::int64_t>(iz + (1 << 20));
  }
  static std::array<int, 3> Cell(const Vector3d& p) {
    return {static_cast<int>(std::floor(p.x() / kVoxel_m)),
            static_cast<int>(std::floor(p.y() / kVoxel_m)),
            static_cast<int>(std::floor(p.z() / kVoxel_m))};
  }
  static Vector3d Centre(std::int64_t key) {
    const std::int64_t m = (1 << 21) - 1;
    const int iz = static_cast<int>(key & m) - (1 << 20);
    const int iy = static_cast<int>((key >> 21) & m) - (1 << 20);
    const int ix = static_cast<int>((key >> 42) & m) - (1 << 20);
    return kVoxel_m * Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
  }
  int Find(const Vector3d& p) const {
    const auto c = Cell(p);
    const auto it = voxel.find(Key(c[0], c[1], c[2]));
    return it == voxel.end() ? -1 : it->second;
  }
  // Up to k samples among the voxel of p and its 26 neighbours, nearest first.
  std::vector<int> NearestK(const Vector3d& p, std::size_t k) const {
    const auto c = Cell(p);
    std::vector<std::pair<double, int>> found;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = voxel.find(Key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == voxel.end()) continue;
          found.emplace_back((p_H[static_cast<std::size_t>(it->second)] - p).squaredNorm(),
                             it->second);
        }
    std::sort(found.begin(), found.end());
    std::vector<int> out;
    for (std::size_t i = 0; i < found.size() && i < k; ++i) out.push_back(found[i].second);
    return out;
  }
  // Occupied voxels among the 27 around p's (one lookup in `depth`, filled by FillDepth).
  int Count27(const Vector3d& p) const {
    const auto c = Cell(p);
    const auto it = depth.find(Key(c[0], c[1], c[2]));
    return it == depth.end() ? 0 : it->second;
  }
  std::unordered_map<std::int64_t, int> depth;
  void FillDepth() {
    depth.clear();
    const std::int64_t m = (1 << 21) - 1;
    for (std::int64_t key : keys) {
      const int iz = static_cast<int>(key & m) - (1 << 20);
      const int iy = static_cast<int>((key >> 21) & m) - (1 << 20);
      const int ix = static_cast<int>((key >> 42) & m) - (1 << 20);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) ++depth[Key(ix + dx, iy + dy, iz + dz)];
    }
  }
};

Workspace SampleWorkspace(const model::Hand& hand, model::HandKinematics& kin,
                          const InverseKinematics& ik, int f, const HandVector& q_mid) {
  const model::Finger& finger = hand.fingers()[static_cast<std::size_t>(f)];
  const int n = finger.num_coordinates;
  const int levels = n <= 3 ? 16 : 8;
  int total = 1;
  for (int i = 0; i < n; ++i) total *= levels;
  Workspace w;
  HandVector q = q_mid;
  for (int s = 0; s < total; ++s) {
    int rest = s;
    double margin = 1.0;
    for (int i = 0; i < n; ++i) {
      const int k = finger.first_coordinate + i;
      const int level = rest % levels;
      rest /= levels;
      const double u = (level + 0.5) / levels;
      q[k] = ik.lower_limits()[k] + u * (ik.upper_limits()[k] - ik.lower_limits()[k]);
      margin = std::min(margin, std::min(u, 1.0 - u));
    }
    kin.Update(q);
    const int index = static_cast<int>(w.p_H.size());
    w.p_H.push_back(kin.p_HS(f));
    w.q.push_back(q);
    w.margin.push_back(margin);
    const auto c = Workspace::Cell(kin.p_HS(f));
    const std::int64_t key = Workspace::Key(c[0], c[1], c[2]);
    const auto [it, inserted] = w.voxel.emplace(key, index);
    if (inserted) {
      w.keys.push_back(key);
    } else if (margin > w.margin[static_cast<std::size_t>(it->second)]) {
      it->second = index;
    }
  }
  w.FillDepth();
  return w;
}

// ---------------------------------------------------------------------------------------------

// Grasp frame G of the hand for a finger set, in H: z the palm normal (the mean direction the
// non-thumb fingers extend in, base joint → fingertip sphere, with every coordinate at 0 clamped
// into its limits, i.e. straight), x from the fingers' base joints to the thumb's, perpendicular
// to z. (The workspaces' centroids or a mid configuration do not do: the thumb can cross over
// the fingers there.)
Matrix3d GraspFrameInHand(const model::Hand& hand, const InverseKinematics& ik,
                          const std::vector<int>& fingers) {
  model::HandKinematics kin(hand);
  const HandVector q0 = HandVector::Zero(hand.num_coordinates())
                            .cwiseMax(ik.lower_limits())
                            .cwiseMin(ik.upper_limits());
  kin.Update(q0);
  auto base = [&](int f) {
    const int j = hand.fingers()[static_cast<std::size_t>(f)].chain.front();
    return Vector3d(kin.X_HL(hand.joints()[static_cast<std::size_t>(j)].child_link).translation());
  };
  Vector3d z = Vector3d::Zero(), p_f = Vector3d::Zero();
  for (std::size_t i = 1; i < fingers.size(); ++i) {
    z += (kin.p_HS(fingers[i]) - base(fingers[i])).normalized();
    p_f += base(fingers[i]);
  }
  z.normalize();
  p_f /= static_cast<double>(fingers.size() - 1);
  Vector3d x = base(fingers[0]) - p_f;
  x -= x.dot(z) * z;
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  // The side the fingers flex to (every coordinate but the first, abduction, 0.3 rad further
  // within its limits): the thumb must oppose there. A thumb mounted behind or beside the palm
  // (the Allegro's, whose base is 18 mm behind the palm's centre plane) is not on that side at
  // rest, and the flexion side is the opposition axis instead.
  Vector3d flex = Vector3d::Zero();
  for (std::size_t i = 1; i < fingers.size(); ++i) {
    const model::Finger& fg = hand.fingers()[static_cast<std::size_t>(fingers[i])];
    HandVector q = q0;
    for (int k = fg.first_coordinate + 1; k < fg.first_coordinate + fg.num_coordinates; ++k) {
      q[k] = std::min(q0[k] + 0.3, ik.upper_limits()[k]);
    }
    kin.Update(q);
    flex += kin.p_HS(fingers[i]);
    kin.Update(q0);
    flex -= kin.p_HS(fingers[i]);
  }
  flex -= flex.dot(z) * z;
  if (flex.norm() > 1e-9 && flex.normalized().dot(x) < 0.0) x = flex.normalized();
  Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

struct Candidate {
  std::string approach;  // "top" / "side"
  double yaw_rad{0.0};
  double height_m{0.0};          // grasp centre height in W
  double spread{0.0};            // azimuth spread [rad] (top) or finger spacing [m] (side)
  double pitch_rad{0.0};         // hand tilt about y_G relative to the approach
  double hand_yaw_rad{0.0};      // then turned about z_G (the approach axis); pinch lines only
  double thumb_offset_rad{0.0};  // thumb azimuth from the opposition of the fingers (top)
  double arc_shift_rad{0.0};     // the fingers' arc centred at π + this in G (top)
  double ramp_m{0.0};            // each next non-thumb finger this much higher (top)
  Matrix3d R_WG{Matrix3d::Identity()};
  Vector3d c_W{Vector3d::Zero()};
  // Side only: the grasp frame rolled 180 deg about the approach, y_G down instead of up, so the
  // hand's unused fingers and the palm beyond them are above the grasp instead of below it.
  bool rolled{false};
  // Per plan finger (thumb first, hand order):
  std::vector<Vector3d> contact_W, normal_out_W, touch_W;
  double epsilon{0.0};
  double antipodality{0.0};
  double rank{0.0};
  // From a pinch line of the object (ObjectGeometry::FindGraspLines) instead of rays towards
  // the vertical axis through the centroid: the line's width and the approach's tilt from
  // straight down [deg].
  bool local{false};
  double line_width_m{0.0};
  double tilt_deg{0.0};
  int line{-1};     // index of the pinch line
  int variant{-1};  // orientation class about the line: thumb end, tilt, pitch
};

// The hand's orientation in W for a candidate: the grasp frame, turned about the approach axis
// z_G by hand_yaw_rad, pitched about y_G by pitch_rad, then the hand's own grasp frame.
Matrix3d HandInWorld(const Candidate& c, const Matrix3d& R_HG) {
  return c.R_WG * Eigen::AngleAxisd(c.hand_yaw_rad, Vector3d::UnitZ()).toRotationMatrix() *
         Eigen::AngleAxisd(c.pitch_rad, Vector3d::UnitY()).toRotationMatrix() * R_HG.transpose();
}

// Angle wrapped into (−π, π].
double WrapAngle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

// PlacementRequest::yaw_rad of a candidate: the azimuth of x_G (top) or of z_G (side) in W.
double PlacementYaw(const Candidate& c) {
  const Vector3d v = c.approach == "top" ? Vector3d(c.R_WG.col(0)) : Vector3d(c.R_WG.col(2));
  return std::atan2(v.y(), v.x());
}

// PlacementRequest::standoff_m of a hand placement g (the grasp centre in H) with hand
// orientation R_WH: (c − o_H) · z_G, o_H = c − R_WH g.
double Standoff(const Candidate& c, const Matrix3d& R_WH, const Vector3d& g) {
  return (R_WH * g).dot(c.R_WG.col(2));
}

// A hand placement on the voxelised workspaces: g is the grasp centre in H.
struct Placement {
  double depth{0.0};  // occupied workspace voxels around the touch and 12 mm back-off points
  // Predicted fingertip travel [m]: the smallest over the fingers of how far the voxels from
  // the touch point outwards along the contact normal (the closing direction, at the contact
  // height when the normal is horizontal) stay in that finger's workspace, in 4 mm steps up
  // to PlanRequest::preshape_clearance_m: the back-off the preshape can get there.
  double travel_m{0.0};
  Vector3d g{Vector3d::Zero()};
  bool by_travel{false};  // listed first by Prioritised for its travel
};

struct Feasible {
  Candidate c;
  Isometry3d X_WH{Isometry3d::Identity()};
  HandVector q_touch, q_pre;
  double ik_residual_m{0.0};
  FingertipApproach paths;
  double cage_min_m{0.0}, cage_mean_m{0.0};
  double opening_m{0.0};
  double clearance_m{0.0};
  std::vector<double> back_off_m, tilt_deg;
  std::vector<std::string> back_off_limit;  // what stopped a back-off short, "" if none
  // Per finger: its joint-space opening reversed (preshape → contact), empty if it backed off
  // along a line (the approach's FingerJointPath).
  std::vector<FingerJointPath> opening_paths;
  double finger_clearance_m{0.0};           // finger to finger, contacts and preshape
  std::vector<std::string> parked;
  double predicted_tolerance_m{0.0};  // PredictedTolerance
  double score{0.0};
  // CalcJointLimitedHoldFactor at q_touch: the most s × the weight the fingertips' joint
  // torques hold at these contacts (≥ 1 for a feasible grasp).
  double joint_hold_factor{std::numeric_limits<double>::infinity()};
};

// A finger opened in joint space from its contact (Planner::OpenFingerInJointSpace).
struct JointOpening {
  HandVector q;             // the hand with the finger opened
  double back_off_m{0.0};   // fingertip sphere centre to its touch point [m]
  std::string stop;         // what stopped it short of the target, "" if it reached it
  // The opening as the hand moved: q0 (the contact) first, q last, no coordinate of two
  // consecutive ones more than the opening's step apart. Reversed, the finger's approach path.
  std::vector<HandVector> path;
};

// min(smallest fingertip back-off, smallest cage tolerance) [m].
double PredictedTolerance(const Feasible& f) {
  double t = f.cage_min_m;
  for (double b : f.back_off_m) t = std::min(t, b);
  return t;
}

class Planner {
 public:
  Planner(const model::Hand& hand, const model::Object& object, const PlanRequest& request,
          const ObjectGeometry& geometry, double width_m, std::vector<Workspace> workspace,
          Clock::time_point start)
      : width_m_(width_m),
        hand_(hand),
        object_(object),
        request_(request),
        geometry_(geometry),
        start_(start),
        kin_(hand),
        ik_(hand, FastIk(request)),
        march_(hand, MarchIk(request)),
        checker_(hand, geometry) {
    friction_ = request.friction.value_or(object.friction);
    open_in_joint_space_ = request.open_in_joint_space;
    const Vector3d c_O = geometry.principal_axes().p_OCm_m;
    X_WO_.translation() = Vector3d(-c_O.x(), -c_O.y(), -geometry.min_corner_m().z());
    height_m_ = geometry.max_corner_m().z() - geometry.min_corner_m().z();
    com_W_ = X_WO_ * c_O;
    q_mid_ = 0.5 * (ik_.lower_limits() + ik_.upper_limits());
    workspace_ = std::move(workspace);
    // The palm's reference points: the hand frame's origin and every finger's base joint (its
    // first joint's child frame, fixed in the palm).
    kin_.Update(q_mid_);
    palm_points_H_.push_back(Vector3d::Zero());
    for (const model::Finger& f : hand.fingers()) {
      const int j = f.chain.front();
      palm_points_H_.push_back(
          kin_.X_HL(hand.joints()[static_cast<std::size_t>(j)].child_link).translation());
    }
  }

  const Isometry3d& X_WO() const { return X_WO_; }
  const Vector3d& com_W() const { return com_W_; }
  HandCollisionChecker& checker() { return checker_; }
  double friction() const { return friction_; }
  bool TimedOut() const {
    return std::chrono::duration<double>(Clock::now() - start_).count() > request_.timeout_s;
  }
  int generated() const { return generated_; }
  std::map<std::string, int>& rejections() { return rejections_; }
  int checked() const { return checked_; }
  int samples() const { return samples_; }
  const std::vector<Workspace>& workspace() const { return workspace_; }
  // PlanRequest::open_in_joint_space for the following Checks.
  void set_open_in_joint_space(bool on) { open_in_joint_space_ = on; }
  Matrix3d GraspFrame(const std::vector<int>& fingers) const {
    return GraspFrameInHand(hand_, ik_, fingers);
  }

  static IkConfig MarchIk(const PlanRequest& r) {
    IkConfig c = FastIk(r);
    c.num_restarts = 0;
    c.max_iterations = 40;
    return c;
  }
  static IkConfig FastIk(const PlanRequest& r) {
    IkConfig c;
    c.tolerance_m = std::min(r.ik_tolerance_m, 1e-5);
    c.max_iterations = 60;
    c.num_restarts = 2;
    return c;
  }

  // Fingers of an n-finger set: the thumb and the first n − 1 other fingers, hand order.
  std::vector<int> FingerSet(int n) const {
    std::vector<int> f{0};
    for (int i = 1; i < hand_.num_fingers() && static_cast<int>(f.size()) < n; ++i) f.push_back(i);
    return f;
  }

  std::vector<Candidate> Generate(const std::vector<int>& fingers, const std::string& approach,
                                  const Matrix3d& R_HG);
  // Candidates from the object's pinch lines (set by SetLines), from above, tilted or from the
  // side, for any part of the object whose width fits the opening.
  std::vector<Candidate> GenerateLocal(const std::vector<int>& fingers, const std::string& approach,
                                       const Matrix3d& R_HG);
  // What GenerateCentreOfMass found: the chords above the table and their widths [m], and why
  // touch points were dropped (GenerateLocal with touch_contacts_).
  struct CentreAccount {
    int chords{0};
    double min_width_m{0.0}, max_width_m{0.0};
    int unrested{0};     // no rest: the closing sphere starts in the object or misses it
    int off_line{0};     // the rest normal faces the closing line at more than 60 deg, or the
                         // sphere is on the table
    int unsupported{0};  // the face too short above the contact for the lift's sag (Supported)
    double unsupported_tilt_rad{0.0};  // the largest normal tilt after that sag
    double sag_m{0.0};                 // the sag allowance [m]
    int unclosed{0};     // the contacts not in force closure (epsilon <= 0)
    int beyond_reach{0};  // touch points farther apart than the fingers reach
  };
  // GenerateLocal's candidates (3+ fingers) on the chords through the centre of mass
  // (placement_centre.h) up to max_width_m, the fingertips at rest on the surface
  // (fingertip_touch.h), and what became of them.
  std::vector<Candidate> GenerateCentreOfMass(const std::vector<int>& fingers,
                                              const std::string& approach, const Matrix3d& R_HG,
                                              double max_width_m, CentreAccount* account);
  // first_O: lines listed before all others, without the spacing rule, for 2-finger pinches
  // only (FindCentrePinchLines); the others as before (at most 96, spaced).
  void SetLines(const std::vector<GraspLine>& lines_O, const std::vector<GraspLine>& first_O = {});
  int lines() const { return static_cast<int>(lines_W_.size()); }
  // Of the last GenerateLocal: candidates dropped because a finger's touch point lies farther
  // from the thumb's than the sampled workspaces reach, and the smallest such miss [m].
  int reach_rejected() const { return reach_rejected_; }
  // Candidates dropped because a fingertip's face ends too close above its contact (see
  // planner/contact_support.h), and the largest normal tilt found there [rad].
  int unsupported() const { return unsupported_; }
  double unsupported_tilt_rad() const { return unsupported_tilt_rad_; }
  double sag_allowance_m() const { return last_sag_m_; }
  double reach_miss_m() const { return reach_miss_m_; }
  // On rejection *why is the rule (a fixed text, counted) and *detail, when given, the numbers
  // of this candidate's failure (the IK's miss, where).
  std::optional<Feasible> Check(const Candidate& c, const std::vector<int>& fingers,
                                const Matrix3d& R_HG, std::string* why,
                                std::string* detail = nullptr,
                                const std::vector<Placement>* placements = nullptr);
  // The hand positions (the grasp centre in H) at which every touch point and its back-off lie
  // in the fingers' voxelised workspaces, with their depth scores; empty: beyond reach.
  std::vector<Placement> Placements(const Candidate& c, const std::vector<int>& fingers,
                                    const Matrix3d& R_HG) const;
  std::vector<Placement> Placements(const std::vector<int>& fingers, const std::vector<Vector3d>& d,
                                    const std::vector<Vector3d>& e,
                                    const std::vector<Vector3d>& out) const;
  // The longest predicted fingertip travel over the workspace placements of c (no palm
  // check: a cheap screen of hand pitches).
  double MaxTravel(const Candidate& c, const std::vector<int>& fingers, const Matrix3d& R_HG) const;
  // The placements Check tries, in order (see there).
  std::vector<Placement> Prioritised(const Candidate& c, const Matrix3d& R_WH,
                                     std::vector<Placement> all) const;

 private:
  // The slot of each plan finger (0 for the thumb, element 0): the non-thumb fingers ranked by
  // y_G (in H at the mid configuration), slot 1 the largest.
  std::vector<int> FingerSlots(const std::vector<int>& fingers, const Matrix3d& R_HG);
  bool Ray(const Vector3d& origin_W, const Vector3d& dir_W, Vector3d* p_W, Vector3d* n_W) const;
  // Whether the face under a fingertip of radius r at p_W (outward normal n_W) carries it
  // through the object's sag in the lift (planner/contact_support.h); counts the refusals.
  bool Supported(const Vector3d& p_W, const Vector3d& n_W, double r);

 public:
  // A 2-finger candidate's squeeze within the friction cone reduced by the grip's safety
  // factor, at its contacts and after the lift's sag (planner/pinch_margin.h); false with the
  // angles in *detail. Other candidates pass.
  // *worst_rad: the larger of its two angles (0 for other candidates).
  bool PinchKeepsMargin(const Candidate& c, std::string* detail, double* worst_rad) const;

 private:
  // Opens finger fi from q (its fingertip at touch_H) in joint space until its fingertip is
  // target_m from touch_H, see Check.
  // up_H: the world's up direction in H.
  JointOpening OpenFingerInJointSpace(int fi, const HandVector& q, const Vector3d& touch_H,
                                      const Vector3d& out_H, const Vector3d& up_H,
                                      double target_m);
  void CageTolerance(Feasible* f, const std::vector<int>& fingers) const;

  double width_m_;
  const model::Hand& hand_;
  const model::Object& object_;
  const PlanRequest& request_;
  const ObjectGeometry& geometry_;
  Clock::time_point start_;
  model::HandKinematics kin_;
  InverseKinematics ik_;
  InverseKinematics march_;  // continuation along paths: no random restarts
  HandCollisionChecker checker_;
  std::vector<Workspace> workspace_;
  Isometry3d X_WO_{Isometry3d::Identity()};
  Vector3d com_W_{Vector3d::Zero()};
  HandVector q_mid_;
  double height_m_{0.0};
  double friction_{0.5};
  int generated_{0}, checked_{0}, samples_{0};
  std::map<std::string, int> rejections_;
  // Pinch lines in W, best first, at most one per 8 mm and 20 deg.
  std::vector<GraspLine> lines_W_;
  // The first centre_lines_ of lines_W_ are SetLines' first_O (2-finger pinches only).
  std::size_t centre_lines_{0};
  // GenerateLocal's contacts where the fingertip spheres come to rest (fingertip_touch.h)
  // instead of at the line's ends and ray hits with their facet normals: GenerateCentreOfMass.
  bool touch_contacts_{false};
  CentreAccount touch_account_;
  std::optional<std::vector<GraspLine>> centre_chords_O_;
  double centre_chords_radius_m_{0.0}, centre_chords_width_m_{0.0};
  std::vector<Vector3d> palm_points_H_;
  // Per finger: thumb-to-fingertip displacements the workspaces allow (coarse voxels of
  // kReachVoxel_m → number of sample pairs), built on first use.
  std::vector<std::shared_ptr<const std::unordered_map<std::int64_t, int>>> reach_;
  int ReachCount(int finger, const Vector3d& v_H, double* miss_m);
  // Per finger: the hand's opening thumb-to-finger by direction, the largest sphere-centre
  // distance of the sampled workspaces along each 3-deg direction bin in H, built on first use.
  std::vector<std::shared_ptr<const std::vector<float>>> opening_;
  double OpeningSlack(int finger, const Vector3d& v_H);
  std::vector<Vector3d> OpeningReps(int finger) const;
  static std::vector<float> BuildOpeningTable(const std::vector<Vector3d>& thumb_reps,
                                              const std::vector<Vector3d>& finger_reps);
  std::unordered_map<std::int64_t, int> BuildReachMap(int finger) const;
  int reach_rejected_{0};
  int unsupported_{0};
  double last_sag_m_{kLiftSagAllowance_m};
  double unsupported_tilt_rad_{0.0};
  double reach_miss_m_{0.0};
  bool open_in_joint_space_{false};  // set from the request in the constructor
};

constexpr double kReachVoxel_m = 0.008;

std::int64_t CoarseKey(const Vector3d& p) {
  return Workspace::Key(static_cast<int>(std::floor(p.x() / kReachVoxel_m)),
                        static_cast<int>(std::floor(p.y() / kReachVoxel_m)),
                        static_cast<int>(std::floor(p.z() / kReachVoxel_m)));
}

constexpr int kOpeningBinsTheta = 60, kOpeningBinsPhi = 120;  // 3 deg

}  // namespace

namespace internal {

int OpeningBinReference(const Vector3d& u) {
  const double theta = std::acos(std::clamp(u.z(), -1.0, 1.0));
  const double phi = std::atan2(u.y(), u.x()) + std::numbers::pi;
  const int it = std::min(kOpeningBinsTheta - 1,
                          static_cast<int>(theta / std::numbers::pi * kOpeningBinsTheta));
  const int ip = std::min(kOpeningBinsPhi - 1,
                          static_cast<int>(phi / (2 * std::numbers::pi) * kOpeningBinsPhi));
  return it * kOpeningBinsPhi + ip;
}

namespace {

// A strictly increasing function of the azimuth of (x, y) in [0, 4) over [0, 2π) (the
// "diamond angle"): no trigonometry.
double DiamondAngle(double x, double y) {
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

// The bin boundaries of OpeningBinReference as thresholds that need no trigonometry per call:
// θ ≥ kπ/60 ⟺ z ≤ cos(kπ/60) (acos decreasing); φ = azimuth of −u, so φ ≥ 2πj/120 ⟺
// DiamondAngle(−u) ≥ DiamondAngle of that boundary (monotone). Each is indexed by a uniform
// grid of cells narrower than the narrowest bin (z: 1 − cos 3° = 0.0014 at the poles; the
// diamond angle's derivative is at least 1/2, so its bins are at least 0.026 wide), which holds
// at most one boundary: the cell gives the bin of its lower edge and one comparison the rest.
constexpr int kZCells = 4096, kDiamondCells = 1024;
struct OpeningBinThresholds {
  // z[k − 1] = cos(kπ/60), k = 1 … 59, decreasing; the bin count #{k: z[k − 1] > z}.
  std::array<double, kOpeningBinsTheta - 1> z{};
  // diamond[j − 1], j = 1 … 119, increasing; the bin count #{j: diamond[j − 1] ≤ d}.
  std::array<double, kOpeningBinsPhi - 1> diamond{};
  std::array<int, kZCells> z_cell{};              // bin count at the cell's lower edge
  std::array<int, kDiamondCells> diamond_cell{};  // bin count at the cell's lower edge
  OpeningBinThresholds() {
    for (int k = 1; k < kOpeningBinsTheta; ++k)
      z[static_cast<std::size_t>(k - 1)] = std::cos(k * std::numbers::pi / kOpeningBinsTheta);
    for (int j = 1; j < kOpeningBinsPhi; ++j) {
      const double a = 2 * std::numbers::pi * j / kOpeningBinsPhi;
      diamond[static_cast<std::size_t>(j - 1)] = DiamondAngle(std::cos(a), std::sin(a));
    }
    for (int c = 0; c < kZCells; ++c) {
      const double lo = -1.0 + 2.0 * c / kZCells;
      z_cell[static_cast<std::size_t>(c)] =
          static_cast<int>(std::count_if(z.begin(), z.end(), [&](double t) { return t > lo; }));
    }
    for (int c = 0; c < kDiamondCells; ++c) {
      const double lo = 4.0 * c / kDiamondCells;
      diamond_cell[static_cast<std::size_t>(c)] = static_cast<int>(
          std::count_if(diamond.begin(), diamond.end(), [&](double t) { return t <= lo; }));
    }
  }
};

}  // namespace

// OpeningBinReference without its acos and atan2 (the opening table's millions of pairs spent
// half the planner's time there): the bin from the cell grids and one comparison; a vector
// within 1e-9 of a boundary (or of an axis) takes the reference formula, so the two agree on
// every input (tests/planner/plan_test.cc OpeningBinMatchesTheTrigonometricOne).
int OpeningBin(const Vector3d& u) {
  static const OpeningBinThresholds t;
  constexpr double kMargin = 1e-9;
  constexpr int nz = kOpeningBinsTheta - 1, nd = kOpeningBinsPhi - 1;
  const double z = u.z();
  if (!(std::abs(z) < 1.0 - kMargin)) return OpeningBinReference(u);
  const int cz = std::clamp(static_cast<int>((z + 1.0) * (0.5 * kZCells)), 0, kZCells - 1);
  int it = t.z_cell[static_cast<std::size_t>(cz)];  // at the lower edge; z is at or above it
  // The one threshold that can lie in the cell is z[it − 1]; z at or above it counts one less.
  if (it >= 1 && std::abs(t.z[static_cast<std::size_t>(it - 1)] - z) < kMargin) {
    return OpeningBinReference(u);
  }
  if (it < nz && std::abs(t.z[static_cast<std::size_t>(it)] - z) < kMargin) {
    return OpeningBinReference(u);
  }
  if (it >= 1 && t.z[static_cast<std::size_t>(it - 1)] <= z) --it;
  const double x = -u.x(), y = -u.y();
  if (std::abs(x) < kMargin || std::abs(y) < kMargin) return OpeningBinReference(u);
  const double d = DiamondAngle(x, y);
  const int cd = std::clamp(static_cast<int>(d * (kDiamondCells / 4.0)), 0, kDiamondCells - 1);
  int ip = t.diamond_cell[static_cast<std::size_t>(cd)];
  if (ip < nd && std::abs(t.diamond[static_cast<std::size_t>(ip)] - d) < kMargin) {
    return OpeningBinReference(u);
  }
  if (ip >= 1 && std::abs(t.diamond[static_cast<std::size_t>(ip - 1)] - d) < kMargin) {
    return OpeningBinReference(u);
  }
  if (ip < nd && t.diamond[static_cast<std::size_t>(ip)] <= d) ++ip;
  return it * kOpeningBinsPhi + ip;
}

}  // namespace internal

namespace {

using internal::OpeningBin;

// The thumb-to-finger tables (the opening by direction, the reach counts) are functions of two
// fingers' sampled workspaces only, i.e. of the hand: repeated plans with one hand (the
// benchmark over many objects, the tolerance optimiser of analysis/) build them once per
// process. An entry is found by the workspaces' sample positions compared exactly (not a hash),
// so a different hand, or the same name with other kinematics, never shares one. At most
// kTableCacheEntries, the oldest dropped first.
template <typename Table>
class HandTableCache {
 public:
  template <typename Build>
  std::shared_ptr<const Table> Get(const std::vector<Vector3d>& thumb_p_H,
                                   const std::vector<Vector3d>& finger_p_H, Build build) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (const Entry& e : entries_) {
        if (e.thumb == thumb_p_H && e.finger == finger_p_H) return e.table;
      }
    }
    auto table = std::make_shared<const Table>(build());
    const std::lock_guard<std::mutex> lock(mutex_);
    if (entries_.size() >= kTableCacheEntries) entries_.erase(entries_.begin());
    entries_.push_back({thumb_p_H, finger_p_H, table});
    return table;
  }

 private:
  static constexpr std::size_t kTableCacheEntries = 16;
  struct Entry {
    std::vector<Vector3d> thumb, finger;
    std::shared_ptr<const Table> table;
  };
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

// How much farther than |v_H| the finger's sphere centre can be from the thumb's along v_H's
// direction [m] (negative: the hand does not open that wide that way).
double Planner::OpeningSlack(int finger, const Vector3d& v_H) {
  if (opening_.empty()) opening_.resize(static_cast<std::size_t>(hand_.num_fingers()));
  auto& shared = opening_[static_cast<std::size_t>(finger)];
  if (!shared) {
    static HandTableCache<std::vector<float>> cache;
    const std::vector<Vector3d> a = OpeningReps(0), b = OpeningReps(finger);
    shared = cache.Get(a, b, [&] { return BuildOpeningTable(a, b); });
  }
  const std::vector<float>& table = *shared;
  const double len = v_H.norm();
  if (len < 1e-9) return 0.0;
  return table[static_cast<std::size_t>(OpeningBin(v_H / len))] - len;
}

// One sample per occupied workspace voxel of a finger (its largest-margin one).
std::vector<Vector3d> Planner::OpeningReps(int f) const {
  const Workspace& w = workspace_[static_cast<std::size_t>(f)];
  std::vector<Vector3d> out;
  for (std::int64_t key : w.keys) out.push_back(w.p_H[static_cast<std::size_t>(w.voxel.at(key))]);
  return out;
}

std::vector<float> Planner::BuildOpeningTable(const std::vector<Vector3d>& a,
                                              const std::vector<Vector3d>& b) {
  std::vector<float> table;
  {
    table.assign(static_cast<std::size_t>(kOpeningBinsTheta * kOpeningBinsPhi), 0.0f);
    for (const Vector3d& pa : a)
      for (const Vector3d& pb : b) {
        const Vector3d v = pb - pa;
        const double len = v.norm();
        if (len < 1e-9) continue;
        float& m = table[static_cast<std::size_t>(OpeningBin(v / len))];
        m = std::max(m, static_cast<float>(len));
      }
  }
  return table;
}

std::unordered_map<std::int64_t, int> Planner::BuildReachMap(int finger) const {
  std::unordered_map<std::int64_t, int> map;
  // The coarse cells each fingertip occupies, then every thumb-cell to finger-cell difference.
  auto cells = [&](int f) {
    std::unordered_map<std::int64_t, Vector3d> c;
    for (const Vector3d& p : workspace_[static_cast<std::size_t>(f)].p_H)
      c.emplace(CoarseKey(p), p);
    std::vector<Vector3d> out;
    for (const auto& [k, p] : c) out.push_back(p);
    return out;
  };
  const std::vector<Vector3d> a = cells(0), b = cells(finger);
  for (const Vector3d& pa : a)
    for (const Vector3d& pb : b) ++map[CoarseKey(pb - pa)];
  return map;
}

int Planner::ReachCount(int finger, const Vector3d& v_H, double* miss_m) {
  if (reach_.empty()) reach_.resize(static_cast<std::size_t>(hand_.num_fingers()));
  auto& shared = reach_[static_cast<std::size_t>(finger)];
  if (!shared) {
    static HandTableCache<std::unordered_map<std::int64_t, int>> cache;
    shared = cache.Get(workspace_[0].p_H, workspace_[static_cast<std::size_t>(finger)].p_H,
                       [&] { return BuildReachMap(finger); });
  }
  const std::unordered_map<std::int64_t, int>& map = *shared;
  const int ix = static_cast<int>(std::floor(v_H.x() / kReachVoxel_m));
  const int iy = static_cast<int>(std::floor(v_H.y() / kReachVoxel_m));
  const int iz = static_cast<int>(std::floor(v_H.z() / kReachVoxel_m));
  int count = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = map.find(Workspace::Key(ix + dx, iy + dy, iz + dz));
        if (it != map.end()) count += it->second;
      }
  if (count == 0 && miss_m != nullptr) {
    // How far the nearest allowed displacement is (search the cells within 5 voxels).
    double best = std::numeric_limits<double>::infinity();
    for (int dx = -5; dx <= 5; ++dx)
      for (int dy = -5; dy <= 5; ++dy)
        for (int dz = -5; dz <= 5; ++dz) {
          if (map.count(Workspace::Key(ix + dx, iy + dy, iz + dz)) == 0) continue;
          best = std::min(
              best,
              kReachVoxel_m * std::max(0.0, std::sqrt(double(dx * dx + dy * dy + dz * dz)) - 1.0));
        }
    *miss_m = best;
  }
  return count;
}

bool Planner::Supported(const Vector3d& p_W, const Vector3d& n_W, double r) {
  // The normal may tilt within the friction cone reduced by the grip's safety factor s: the
  // fingertip force along it still carries s x its share of the weight by friction.
  const double max_tilt = std::atan(friction_ / request_.springs.grip_safety_factor);
  const double sag = CalcLiftSagAllowance(
      object_.mass.mass_kg * model::kStandardGravity_m_per_s2,
      request_.springs.impedance_stiffness_N_per_m, request_.springs.grip_safety_factor);
  const FaceSupport fs = CheckFaceSupport(geometry_, X_WO_.inverse(), p_W, n_W, r, sag, max_tilt);
  last_sag_m_ = sag;
  if (!fs.supported) {
    ++unsupported_;
    unsupported_tilt_rad_ = std::max(unsupported_tilt_rad_, fs.tilt_rad);
  }
  return fs.supported;
}

bool Planner::PinchKeepsMargin(const Candidate& c, std::string* detail,
                               double* worst_rad) const {
  *worst_rad = 0.0;
  if (c.contact_W.size() != 2) return true;
  PinchMarginQuery q;
  for (std::size_t i = 0; i < 2; ++i) {
    q.centre_W[i] = c.touch_W[i];
    q.contact_W[i] = c.contact_W[i];
    q.normal_out_W[i] = c.normal_out_W[i].normalized();
  }
  q.sag_m = CalcLiftSagAllowance(object_.mass.mass_kg * model::kStandardGravity_m_per_s2,
                                 request_.springs.impedance_stiffness_N_per_m,
                                 request_.springs.grip_safety_factor);
  q.max_angle_rad = std::atan(friction_ / request_.springs.grip_safety_factor);
  const PinchMargin m = CheckPinchMargin(geometry_, X_WO_.inverse(), q);
  *worst_rad = std::max(m.angle_rad[0], m.angle_rad[1]);
  if (m.holds) return true;
  const auto deg = [](double a) { return Num(a / kDeg, "%.1f"); };
  *detail = "the line " + deg(m.contact_angle_rad[0]) + " and " + deg(m.contact_angle_rad[1]) +
            " deg off the inward normals at the contacts (thumb, finger), " +
            deg(m.sagged_angle_rad[0]) + " and " + deg(m.sagged_angle_rad[1]) + " after a " +
            Mm(q.sag_m) + " mm rise along the faces, more than atan(mu / " +
            Num(request_.springs.grip_safety_factor) + ") = " + deg(q.max_angle_rad) + " deg";
  return false;
}

bool Planner::Ray(const Vector3d& origin_W, const Vector3d& dir_W, Vector3d* p_W,
                  Vector3d* n_W) const {
  const Isometry3d X_OW = X_WO_.inverse();
  const std::optional<RayHit> hit = geometry_.CastRay(X_OW * origin_W, X_OW.linear() * dir_W);
  if (!hit || !hit->entering) return false;
  *p_W = X_WO_ * hit->p_O_m;
  *n_W = X_WO_.linear() * hit->normal_O;
  return true;
}

std::vector<int> Planner::FingerSlots(const std::vector<int>& fingers, const Matrix3d& R_HG) {
  const int n = static_cast<int>(fingers.size()), m = n - 1;
  kin_.Update(q_mid_);
  std::vector<int> order(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) order[static_cast<std::size_t>(i)] = i + 1;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return R_HG.col(1).dot(kin_.p_HS(fingers[static_cast<std::size_t>(a)])) >
           R_HG.col(1).dot(kin_.p_HS(fingers[static_cast<std::size_t>(b)]));
  });
  std::vector<int> slot_of(static_cast<std::size_t>(n), 0);
  for (int s = 0; s < m; ++s)
    slot_of[static_cast<std::size_t>(order[static_cast<std::size_t>(s)])] = s + 1;
  return slot_of;
}

std::vector<Candidate> Planner::Generate(const std::vector<int>& fingers,
                                         const std::string& approach, const Matrix3d& R_HG) {
  const int n = static_cast<int>(fingers.size());
  const double reach = (geometry_.max_corner_m() - geometry_.min_corner_m()).norm() + 0.05;
  const double r_max = [&] {
    double r = 0.0;
    for (int f : fingers)
      r = std::max(r, hand_.fingers()[static_cast<std::size_t>(f)].sphere_radius_m);
    return r;
  }();
  std::vector<double> heights;
  std::vector<double> spreads;
  if (approach == "top") {
    for (double d : {0.015, 0.022, 0.030, 0.040}) {
      if (d < 0.8 * height_m_) heights.push_back(height_m_ - d);
    }
    if (heights.empty()) heights.push_back(0.5 * height_m_);
    if (request_.placement.contact_height_m) heights = {*request_.placement.contact_height_m};
    // Neighbouring fingertips l_safe apart on a circle of radius width/2 + r: angular step Δ,
    // the outermost fingers (m − 1) Δ / 2 from the opposite of the thumb.
    const double l_safe = 2 * r_max + request_.springs.collision_margin_m;
    const double r_eff = 0.5 * width_m_ + r_max;
    const double step = 2 * std::asin(std::min(1.0, l_safe / (2 * r_eff)));
    if (n == 2) spreads = {0.0};
    for (double scale : {1.05, 1.2, 0.9}) {
      if (n >= 3) spreads.push_back(std::min(80 * kDeg, scale * 0.5 * (n - 2) * step));
    }
    // Four fingers side by side (the DLR/HIT II's) cannot all be l_safe apart on a small
    // circle: neighbours as close as the spheres and the finger clearance allow (the collision
    // springs then hold them apart), the arc of the tests/model/dlr_reach_test.cc grasp.
    if (n >= 4) {
      const double gap = 2 * r_max + 0.004;
      const double tight = 2 * std::asin(std::min(1.0, gap / (2 * r_eff)));
      for (double scale : {1.0, 1.15, 0.9}) spreads.push_back(scale * 0.5 * (n - 2) * tight);
    }
  } else {
    const double spacing0 = 2 * r_max + request_.springs.collision_margin_m + 0.002;
    if (n == 2) spreads = {0.0};
    if (n >= 3) spreads = {spacing0, spacing0 + 0.005};
    for (double u : {0.5, 0.65, 0.35, 0.8}) {
      const double z = u * height_m_;
      const double half_stack = 0.5 * (n - 2) * (n >= 3 ? spreads.back() : 0.0);
      if (z - half_stack > r_max + 0.01 && z + half_stack < height_m_ - 0.003) heights.push_back(z);
    }
    if (request_.placement.contact_height_m) heights = {*request_.placement.contact_height_m};
  }
  // A thumb that cannot oppose four fingers directly touches on the index side (the paper: the
  // thumb "located in closest proximity to the index finger"; dlr_reach_test.cc: 49 deg off
  // the opposition). Pairs (thumb offset from the opposition of the arc centre, arc centre
  // shift from π) [deg]; the second is dlr_reach_test.cc's set-up in the grasp frame of the
  // DLR/HIT II (thumb at 19 deg, fingers centred at 151 deg).
  std::vector<std::pair<double, double>> arcs{{0.0, 0.0}};
  if (approach == "top" && n >= 4) arcs = {{0.0, 0.0}, {48.0, -29.0}};
  // Four side-by-side fingers whose tips cannot all be at one height without a link of one
  // touching the next fingertip: each next finger (index → little) this much higher [m].
  std::vector<double> ramps{0.0};
  if (approach == "top" && n >= 4) ramps = {0.0, 0.008, 0.004};
  const int per_height = approach == "top" ? 12 : 24;
  std::vector<Candidate> out;
  std::vector<double> pitches{0.0, 20 * kDeg, -20 * kDeg, 45 * kDeg, -45 * kDeg};
  if (request_.placement.pitch_rad) pitches = {*request_.placement.pitch_rad};
  const std::optional<double> fixed_yaw = request_.placement.yaw_rad;
  const int m = n - 1;
  const std::vector<int> slot_of = FingerSlots(fingers, R_HG);
  // The contacts, their ε and antipodality do not depend on the hand's pitch: found once per
  // (arc, ramp, spread, height, yaw) and reused by every pitch (the same candidates in the same
  // order as finding them again).
  struct Contacts {
    bool ok{false};
    std::vector<Vector3d> contact_W, normal_out_W, touch_W;
    std::optional<double> epsilon;
  };
  const std::size_t memo_size =
      arcs.size() * ramps.size() * spreads.size() * heights.size() * per_height;
  std::vector<std::optional<Contacts>> memo(memo_size);
  for (double pitch : pitches)
    for (std::size_t ai = 0; ai < arcs.size(); ++ai)
      for (std::size_t ri = 0; ri < ramps.size(); ++ri) {
        const auto& [offset_deg, shift_deg] = arcs[ai];
        const double ramp = ramps[ri];
        const double thumb_offset = offset_deg * kDeg, arc_shift = shift_deg * kDeg;
        // Ramps only with the offset thumb and the near-level pitches (where they were needed).
        if (ramp != 0.0 && (offset_deg == 0.0 || std::abs(pitch) > 30 * kDeg)) continue;
        for (std::size_t si = 0; si < spreads.size(); ++si) {
          const double spread = spreads[si];
          for (std::size_t hi = 0; hi < heights.size(); ++hi) {
            const double h = heights[hi];
            for (int k = 0; k < per_height; ++k) {
              if (fixed_yaw && k % 12 != 0) continue;  // one yaw (and its rolled copy)
              std::optional<Contacts>& memo_entry =
                  memo[(((ai * ramps.size() + ri) * spreads.size() + si) * heights.size() + hi) *
                           static_cast<std::size_t>(per_height) +
                       static_cast<std::size_t>(k)];
              Candidate c;
              // k: yaw (12 steps of 30 deg), then side only the same in the rolled frame.
              c.rolled = k >= 12;
              c.thumb_offset_rad = thumb_offset;
              c.arc_shift_rad = arc_shift;
              c.ramp_m = ramp;
              c.pitch_rad = pitch;
              c.approach = approach;
              c.yaw_rad = fixed_yaw ? WrapAngle(*fixed_yaw) : (k % 12) * 30 * kDeg;
              c.height_m = h;
              c.spread = spread;
              const Vector3d dir(std::cos(c.yaw_rad), std::sin(c.yaw_rad), 0.0);
              if (approach == "top") {
                c.R_WG.col(2) = Vector3d(0, 0, -1);
                c.R_WG.col(0) = dir;
              } else {
                c.R_WG.col(2) = dir;
                c.R_WG.col(0) = (c.rolled ? -1.0 : 1.0) * Vector3d(-dir.y(), dir.x(), 0.0);
              }
              c.R_WG.col(1) = c.R_WG.col(2).cross(c.R_WG.col(0));
              c.c_W = Vector3d(com_W_.x(), com_W_.y(), h);
              if (!memo_entry) {
                memo_entry.emplace();
                const Vector3d x = c.R_WG.col(0), y = c.R_WG.col(1);
                // Slots: thumb, then the other fingers by decreasing y_G; each plan finger takes
                // the slot of its rank in y_G at the mid configuration.
                std::vector<std::pair<Vector3d, Vector3d>> slots;  // ray origin, direction
                {
                  const double a = arc_shift + thumb_offset;
                  const Vector3d radial = std::cos(a) * x + std::sin(a) * y;
                  slots.emplace_back(c.c_W + reach * radial, -radial);
                }
                for (int s = 0; s < m; ++s) {
                  const double w = m == 1 ? 0.0 : 0.5 * (m - 1) - s;  // +… −, decreasing
                  if (approach == "top") {
                    const double a = std::numbers::pi + arc_shift -
                                     (m == 1 ? 0.0 : w / (0.5 * (m - 1))) * spread;
                    const Vector3d radial = std::cos(a) * x + std::sin(a) * y;
                    slots.emplace_back(c.c_W + ramp * s * Vector3d::UnitZ() + reach * radial,
                                       -radial);
                  } else {
                    slots.emplace_back(c.c_W + w * spread * y - reach * x, x);
                  }
                }
                c.contact_W.resize(static_cast<std::size_t>(n));
                c.normal_out_W.resize(static_cast<std::size_t>(n));
                c.touch_W.resize(static_cast<std::size_t>(n));
                bool ok = true;
                for (int i = 0; i < n && ok; ++i) {
                  const auto& [o, d] =
                      slots[static_cast<std::size_t>(slot_of[static_cast<std::size_t>(i)])];
                  Vector3d p, nrm;
                  ok = Ray(o, d, &p, &nrm) && -d.dot(nrm) >= kMinFacing;
                  if (!ok) break;
                  const double r =
                      hand_
                          .fingers()[static_cast<std::size_t>(fingers[static_cast<std::size_t>(i)])]
                          .sphere_radius_m;
                  const Vector3d touch = p + r * nrm;
                  // The sphere must not cut into the surface elsewhere (concave parts).
                  const ClosestPoint cp = geometry_.FindClosestPoint(X_WO_.inverse() * touch);
                  ok = cp.signed_distance_m >= r - 2e-4 && touch.z() > r;
                  if (ok) ok = Supported(p, nrm, r);
                  c.contact_W[static_cast<std::size_t>(i)] = p;
                  c.normal_out_W[static_cast<std::size_t>(i)] = nrm;
                  c.touch_W[static_cast<std::size_t>(i)] = touch;
                }
                memo_entry->ok = ok;
                memo_entry->contact_W = c.contact_W;
                memo_entry->normal_out_W = c.normal_out_W;
                memo_entry->touch_W = c.touch_W;
              }
              const bool ok = memo_entry->ok;
              c.contact_W = memo_entry->contact_W;
              c.normal_out_W = memo_entry->normal_out_W;
              c.touch_W = memo_entry->touch_W;
              ++generated_;
              if (!ok) continue;
              // A rotated copy of a grasp already listed (a symmetric object) adds nothing.
              bool duplicate = false;
              for (const Candidate& o : out) {
                if (o.pitch_rad != c.pitch_rad || o.height_m != c.height_m || o.rolled != c.rolled)
                  continue;
                double d = 0.0;
                for (int i = 0; i < n; ++i) {
                  const auto ii = static_cast<std::size_t>(i);
                  d = std::max(d, (c.R_WG.transpose() * (c.touch_W[ii] - c.c_W) -
                                   o.R_WG.transpose() * (o.touch_W[ii] - o.c_W))
                                      .norm());
                  d = std::max(d, (c.R_WG.transpose() * c.normal_out_W[ii] -
                                   o.R_WG.transpose() * o.normal_out_W[ii])
                                          .norm() *
                                      0.01);
                }
                if (d < 0.001) {
                  duplicate = true;
                  break;
                }
              }
              if (duplicate) continue;
              std::vector<ContactPoint> contacts;
              for (int i = 0; i < n; ++i) {
                const Vector3d nin = -c.normal_out_W[static_cast<std::size_t>(i)];
                contacts.push_back(
                    {c.contact_W[static_cast<std::size_t>(i)], nin, nin.unitOrthogonal()});
              }
              QualityConfig qc;
              qc.friction = friction_;
              qc.torque_scale_m = geometry_.torque_scale_m();
              qc.center_of_mass_m = com_W_;
              qc.compute_volume = false;
              if (!memo_entry->epsilon) memo_entry->epsilon = CalcEpsilon(contacts, qc).epsilon;
              c.epsilon = *memo_entry->epsilon;
              // Three or more contacts that are not force closure (ε = 0: e.g. side rays at 30 deg
              // to a box face, outside the friction cone) are no precision grasp.
              if (n >= 3 && c.epsilon <= 0.0) continue;
              double anti = 1.0;
              for (int i = 1; i < n; ++i) {
                const Vector3d line =
                    (c.contact_W[static_cast<std::size_t>(i)] - c.contact_W[0]).normalized();
                anti = std::min({anti, -c.normal_out_W[0].dot(line),
                                 c.normal_out_W[static_cast<std::size_t>(i)].dot(line)});
              }
              c.antipodality = anti;
              c.rank = n == 2 ? anti : c.epsilon + 1e-3 * anti;
              out.push_back(std::move(c));
            }
          }
        }
      }
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.rank > b.rank + 1e-12; });
  // Which hand tilt suits a hand is not known in advance (the DLR/HIT II grasps nearly level,
  // the Allegro's short thumb meets its fingers only with the hand pitched 45 deg): the
  // checked candidates alternate, two of the 0 / ±20 deg pitches then one of ±45 deg, each
  // group by rank.
  std::vector<Candidate> level, steep, turns;
  for (Candidate& c : out) {
    (std::abs(c.pitch_rad) > 30 * kDeg ? steep : level).push_back(std::move(c));
  }
  std::size_t a = 0, b = 0;
  while (a < level.size() || b < steep.size()) {
    for (int k = 0; k < 2 && a < level.size(); ++k) turns.push_back(std::move(level[a++]));
    if (b < steep.size()) turns.push_back(std::move(steep[b++]));
  }
  return turns;
}

void Planner::SetLines(const std::vector<GraspLine>& lines_O,
                       const std::vector<GraspLine>& first_O) {
  // Only lines whose fingertip spheres (the hand's largest) stay 1 mm above the table at both
  // ends. Best first: the line's grip margin (the cone angle it leaves unused) and its distance
  // from the centre of mass in units of the torque scale ρ (gravity's torque about the grip
  // line); then at most one line per 8 mm of midpoint and 20 deg of direction.
  double r_max = 0.0;
  for (const model::Finger& f : hand_.fingers()) r_max = std::max(r_max, f.sphere_radius_m);
  const double rho = geometry_.torque_scale_m();
  std::vector<std::pair<double, GraspLine>> scored;
  auto to_world = [&](const GraspLine& l, GraspLine* w) {
    *w = l;
    w->entry_O_m = X_WO_ * l.entry_O_m;
    w->exit_O_m = X_WO_ * l.exit_O_m;
    return (w->entry_O_m + r_max * w->entry_normal_O).z() >= r_max + 0.001 &&
           (w->exit_O_m + r_max * w->exit_normal_O).z() >= r_max + 0.001;
  };
  for (const GraspLine& l : lines_O) {
    GraspLine w;
    if (!to_world(l, &w)) continue;
    const Vector3d mid = 0.5 * (w.entry_O_m + w.exit_O_m);
    scored.emplace_back(std::cos(l.cone_angle_rad) - 0.5 * (mid - com_W_).norm() / rho, w);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  lines_W_.clear();
  for (const GraspLine& l : first_O) {
    GraspLine w;
    if (to_world(l, &w) && lines_W_.size() < 96) lines_W_.push_back(w);
  }
  centre_lines_ = lines_W_.size();
  const double cos20 = std::cos(20 * kDeg);
  for (const auto& [score, l] : scored) {
    const Vector3d mid = 0.5 * (l.entry_O_m + l.exit_O_m);
    bool near = false;
    for (std::size_t ki = centre_lines_; ki < lines_W_.size(); ++ki) {
      const GraspLine& k = lines_W_[ki];
      near = (0.5 * (k.entry_O_m + k.exit_O_m) - mid).norm() < 0.008 &&
             std::abs(k.direction_O.dot(l.direction_O)) > cos20;
      if (near) break;
    }
    if (!near) lines_W_.push_back(l);
    if (lines_W_.size() - centre_lines_ >= 96) break;
  }
}

std::vector<Candidate> Planner::GenerateLocal(const std::vector<int>& fingers,
                                              const std::string& approach, const Matrix3d& R_HG) {
  const int n = static_cast<int>(fingers.size());
  const int m = n - 1;
  reach_rejected_ = 0;
  reach_miss_m_ = std::numeric_limits<double>::infinity();
  std::vector<Candidate> out;
  double r_max = 0.0;
  for (int f : fingers)
    r_max = std::max(r_max, hand_.fingers()[static_cast<std::size_t>(f)].sphere_radius_m);
  // Side by side fingers on the finger end, l_safe + 2 mm apart (the collision springs'
  // safe distance: PlanRequest::springs.collision_margin_m beyond touching spheres).
  const double spacing = 2 * r_max + request_.springs.collision_margin_m + 0.002;
  // The approach turned about the pinch line from straight down: from above or tilted by 30
  // deg (top), or level (side: the arm moves horizontally, as the side approach's contract).
  const std::vector<double> tilts =
      approach == "top" ? std::vector<double>{0.0, 30.0, -30.0} : std::vector<double>{90.0, -90.0};
  const std::vector<int> slot_of = FingerSlots(fingers, R_HG);
  const Isometry3d X_OW = X_WO_.inverse();
  // The centre lines (FindCentrePinchLines) are for the 2-finger pinch, which they keep from
  // turning the object about its line; three or more contacts off one line resist that turn.
  for (std::size_t li = n == 2 ? 0 : centre_lines_; li < lines_W_.size(); ++li) {
    const GraspLine& line = lines_W_[li];
    for (int thumb_at_exit = 0; thumb_at_exit < 2; ++thumb_at_exit) {
      const Vector3d p_t = thumb_at_exit ? line.exit_O_m : line.entry_O_m;
      const Vector3d n_t = thumb_at_exit ? line.exit_normal_O : line.entry_normal_O;
      const Vector3d p_f = thumb_at_exit ? line.entry_O_m : line.exit_O_m;
      const Vector3d n_f = thumb_at_exit ? line.entry_normal_O : line.exit_normal_O;
      const Vector3d x = (p_t - p_f).normalized();  // fingers → thumb
      const Vector3d mid = 0.5 * (p_t + p_f);
      const Vector3d down(0, 0, -1);
      Vector3d z0 = down - down.dot(x) * x;
      if (z0.norm() < 0.3) continue;  // a near-vertical line: one end faces the table
      z0.normalize();
      const Vector3d w0 = x.cross(z0);
      for (const double& tilt : tilts) {
        const Vector3d z = std::cos(tilt * kDeg) * z0 + std::sin(tilt * kDeg) * w0;
        if (z.z() > 0.05) continue;  // never from below the table
        const bool from_above = -z.z() >= std::cos(45 * kDeg);
        if (from_above != (approach == "top")) continue;
        Matrix3d R;
        R.col(0) = x;
        R.col(2) = z;
        R.col(1) = z.cross(x);
        Candidate base;
        {
          Candidate c;
          c.local = true;
          c.line = static_cast<int>(li);
          c.approach = approach;
          c.line_width_m = line.width_m;
          c.tilt_deg = std::acos(std::clamp(-z.z(), -1.0, 1.0)) / kDeg;
          c.yaw_rad = std::atan2(x.y(), x.x());
          c.height_m = mid.z();
          c.spread = spacing;
          c.R_WG = R;
          c.c_W = mid;
          // From the side, y_G down: the unused fingers and the palm beyond them are above.
          c.rolled = approach == "side" && R.col(1).z() < 0.0;
          c.contact_W.resize(static_cast<std::size_t>(n));
          c.normal_out_W.resize(static_cast<std::size_t>(n));
          c.touch_W.resize(static_cast<std::size_t>(n));
          bool ok = true;
          for (int i = 0; i < n && ok; ++i) {
            const auto ii = static_cast<std::size_t>(i);
            const int slot = slot_of[ii];
            const double r = hand_.fingers()[static_cast<std::size_t>(fingers[ii])].sphere_radius_m;
            Vector3d p, nrm, touch;
            if (touch_contacts_) {
              // Each fingertip sphere closes along the line (the thumb along -x, the fingers
              // along +x, side by side fingers on parallel lines) and rests where it first
              // touches the surface, with the normal it meets there (fingertip_touch.h). The
              // line's ends start 5 mm beyond the sphere's radius; the side by side fingers as
              // the rays below.
              Vector3d from, dir;
              double travel;
              if (slot == 0 || m == 1) {
                const Vector3d& end = slot == 0 ? p_t : p_f;
                dir = slot == 0 ? Vector3d(-x) : x;
                from = end - (r + 0.005) * dir;
                travel = r + 0.005 + 0.25 * line.width_m;
              } else {
                const double w = 0.5 * (m - 1) - (slot - 1);  // +… −, decreasing y_G
                const double out = 0.5 * line.width_m + r + request_.preshape_clearance_m;
                from = mid + w * spacing * R.col(1) - out * x;
                dir = x;
                travel = out + 0.25 * line.width_m;
              }
              const std::optional<FingertipTouch> rest =
                  TouchFingertip(geometry_, X_OW * from, X_OW.linear() * dir, r, travel);
              ok = rest.has_value();
              if (!ok) {
                ++touch_account_.unrested;
                break;
              }
              p = X_WO_ * rest->contact_O_m;
              nrm = X_WO_.linear() * rest->normal_out_O;
              touch = X_WO_ * rest->centre_O_m;
              // Facing the closing finger, the sphere clear of the table (1 mm).
              ok = nrm.dot(-dir) >= kMinFacing && touch.z() > r + 0.001;
              if (!ok) ++touch_account_.off_line;
              if (ok) {
                ok = Supported(p, nrm, r);
                if (!ok) ++touch_account_.unsupported;
              }
            } else {
              if (slot == 0) {
                p = p_t;
                nrm = n_t;
              } else if (m == 1) {
                p = p_f;
                nrm = n_f;
              } else {
                const double w = 0.5 * (m - 1) - (slot - 1);  // +… −, decreasing y_G
                const Vector3d o = mid + w * spacing * R.col(1) - (0.5 * line.width_m + 0.02) * x;
                ok = Ray(o, x, &p, &nrm) && nrm.dot(-x) >= kMinFacing &&
                     (p - o).dot(x) < 0.5 * line.width_m + 0.02 + 0.25 * line.width_m;
                if (!ok) break;
              }
              touch = p + r * nrm;
              const ClosestPoint cp = geometry_.FindClosestPoint(X_OW * touch);
              // The sphere clear of the surface elsewhere and of the table (1 mm).
              ok = cp.signed_distance_m >= r - 2e-4 && touch.z() > r + 0.001;
              if (ok) ok = Supported(p, nrm, r);
            }
            c.contact_W[ii] = p;
            c.normal_out_W[ii] = nrm;
            c.touch_W[ii] = touch;
          }
          ++generated_;
          if (!ok) continue;
          const PlacementRequest& pl = request_.placement;
          if (pl.contact_height_m &&
              std::abs(c.c_W.z() - *pl.contact_height_m) > pl.height_tolerance_m) {
            continue;
          }
          if (pl.yaw_rad &&
              std::abs(WrapAngle(PlacementYaw(c) - *pl.yaw_rad)) > pl.angle_tolerance_rad) {
            continue;
          }
          base = std::move(c);
        }
        // The hand's pitch about y_G from its workspaces: every 5 deg within +-60 deg, the
        // fingers' displacement from the thumb looked up in the sampled thumb-to-finger
        // displacements; the two best-supported pitches (at least 15 deg apart) are kept.
        // The hand is also turned about the approach axis by 0, +-15 or +-30 deg.
        std::vector<std::pair<int, std::pair<double, double>>> support;
        for (int yk = -2; yk <= 2; ++yk) {
          for (int k = -12; k <= 12; ++k) {
            const std::optional<double> fixed_pitch = request_.placement.pitch_rad;
            if (fixed_pitch && k != 0) continue;  // the requested pitch only
            Candidate t = base;
            t.pitch_rad = fixed_pitch ? *fixed_pitch : 5.0 * k * kDeg;
            t.hand_yaw_rad = 15.0 * yk * kDeg;
            const Matrix3d R_HW = HandInWorld(t, R_HG).transpose();
            int reach = std::numeric_limits<int>::max();
            double slack = std::numeric_limits<double>::infinity();
            for (int i = 1; i < n && reach > 0; ++i) {
              const auto ii = static_cast<std::size_t>(i);
              const Vector3d v = R_HW * (base.touch_W[ii] - base.touch_W[0]);
              reach = std::min(reach, ReachCount(fingers[ii], v, nullptr));
              slack = std::min(slack, OpeningSlack(fingers[ii], v));
            }
            // Ranked by the opening left along the thumb-finger lines (the preshape backs off
            // along them), in 0.1 mm, among the orientations the reach map supports.
            if (reach > 0 && slack > 0.0) {
              support.push_back({static_cast<int>(slack * 1e4), {t.pitch_rad, t.hand_yaw_rad}});
            }
          }
        }
        std::stable_sort(support.begin(), support.end(),
                         [](const auto& u, const auto& v) { return u.first > v.first; });
        std::vector<std::pair<double, double>> pitches;  // (pitch, hand yaw)
        for (const auto& [count, py] : support) {
          bool apart = true;
          for (const auto& q : pitches) {
            apart =
                apart && std::hypot(q.first - py.first, q.second - py.second) >= 15 * kDeg - 1e-9;
          }
          if (apart) pitches.push_back(py);
          if (pitches.size() >= 2) break;
        }
        for (std::size_t pi = 0; pi < pitches.size(); ++pi) {
          const double pitch = pitches[pi].first;
          Candidate c = base;
          c.pitch_rad = pitch;
          c.hand_yaw_rad = pitches[pi].second;
          c.variant = static_cast<int>(100 * thumb_at_exit + 10 * (&tilt - tilts.data()) + pi);
          // The fingers' reach: each touch point as seen from the thumb's, in the hand frame.
          const Matrix3d R_HW = HandInWorld(c, R_HG).transpose();
          int reach = std::numeric_limits<int>::max();
          double miss = 0.0;
          for (int i = 1; i < n; ++i) {
            const auto ii = static_cast<std::size_t>(i);
            double mi = 0.0;
            reach = std::min(reach,
                             ReachCount(fingers[ii], R_HW * (c.touch_W[ii] - c.touch_W[0]), &mi));
            if (reach == 0) {
              miss = mi;
              break;
            }
          }
          if (reach == 0) {
            ++reach_rejected_;
            reach_miss_m_ = std::min(reach_miss_m_, miss);
            continue;
          }
          std::vector<ContactPoint> contacts;
          for (int i = 0; i < n; ++i) {
            const Vector3d nin = -c.normal_out_W[static_cast<std::size_t>(i)];
            contacts.push_back(
                {c.contact_W[static_cast<std::size_t>(i)], nin, nin.unitOrthogonal()});
          }
          double anti = 1.0;
          for (int i = 1; i < n; ++i) {
            const Vector3d l =
                (c.contact_W[static_cast<std::size_t>(i)] - c.contact_W[0]).normalized();
            anti = std::min({anti, -c.normal_out_W[0].dot(l),
                             c.normal_out_W[static_cast<std::size_t>(i)].dot(l)});
          }
          c.antipodality = anti;
          const double rho = geometry_.torque_scale_m();
          const double off_com = (mid - com_W_).norm() / rho;
          if (n >= 3) {
            QualityConfig qc;
            qc.friction = friction_;
            qc.torque_scale_m = rho;
            qc.center_of_mass_m = com_W_;
            qc.compute_volume = false;
            c.epsilon = CalcEpsilon(contacts, qc).epsilon;
            if (c.epsilon <= 0.0) {
              if (touch_contacts_) ++touch_account_.unclosed;
              continue;
            }
            c.rank = c.epsilon + 1e-3 * anti - 0.05 * off_com;
          } else {
            c.rank = anti - 0.5 * off_com;
          }
          // From above, a contact deep below the object's top puts the finger links along its
          // side: the depth below the top, in units of ρ, counts against it.
          if (approach == "top") c.rank -= 0.3 * (height_m_ - mid.z()) / rho;
          // More ways to reach the pair (workspace sample pairs) rank a little higher: a
          // placement well inside the workspaces rather than at their edge.
          c.rank += 0.02 * std::min(1.0, reach / 200.0);
          out.push_back(std::move(c));
        }
      }
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.rank > b.rank + 1e-12; });
  // Coarse to fine: which hand orientation about a line suits a hand (the thumb's end, the
  // approach's tilt, the hand's pitch) is not known in advance, and on a symmetric object every
  // line is alike. So the checks take the best line of every orientation class first, then the
  // second best of each, and so on.
  std::map<int, int> seen;
  std::vector<std::pair<int, std::size_t>> keyed;
  for (std::size_t i = 0; i < out.size(); ++i) {
    keyed.emplace_back(seen[out[i].variant]++, i);
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Candidate> turns;
  turns.reserve(out.size());
  for (const auto& [round, i] : keyed) turns.push_back(std::move(out[i]));
  return turns;
}

std::vector<Candidate> Planner::GenerateCentreOfMass(const std::vector<int>& fingers,
                                                     const std::string& approach,
                                                     const Matrix3d& R_HG, double max_width_m,
                                                     CentreAccount* account) {
  double r_max = 0.0;
  for (int f : fingers)
    r_max = std::max(r_max, hand_.fingers()[static_cast<std::size_t>(f)].sphere_radius_m);
  CentreOfMassChordQuery q;
  q.sphere_radius_m = r_max;
  q.max_width_m = std::max(1e-3, max_width_m);
  q.min_width_m = std::min(0.002, q.max_width_m);
  q.max_cone_angle_rad = 0.75 * std::atan(friction_);  // as FindPinchLines
  // The chords depend on the sphere and the widths only: found once per radius and width for
  // every form and approach that comes here.
  const Isometry3d X_OW = X_WO_.inverse();
  if (!centre_chords_O_ || centre_chords_radius_m_ != r_max ||
      centre_chords_width_m_ != q.max_width_m) {
    centre_chords_O_ = FindCentreOfMassChords(geometry_, X_OW * com_W_, q);
    centre_chords_radius_m_ = r_max;
    centre_chords_width_m_ = q.max_width_m;
  }
  std::vector<GraspLine> lines_W;
  for (const GraspLine& l : *centre_chords_O_) {
    GraspLine w = l;
    w.entry_O_m = X_WO_ * l.entry_O_m;
    w.exit_O_m = X_WO_ * l.exit_O_m;
    w.entry_normal_O = X_WO_.linear() * l.entry_normal_O;
    w.exit_normal_O = X_WO_.linear() * l.exit_normal_O;
    w.direction_O = X_WO_.linear() * l.direction_O;
    // The fingertip spheres 1 mm above the table at both ends (as SetLines).
    if ((w.entry_O_m + r_max * w.entry_normal_O).z() >= r_max + 0.001 &&
        (w.exit_O_m + r_max * w.exit_normal_O).z() >= r_max + 0.001) {
      lines_W.push_back(w);
    }
  }
  // GenerateLocal on these lines alone, with the contacts at rest.
  lines_W_.swap(lines_W);
  const std::size_t centre_lines = centre_lines_;
  centre_lines_ = 0;
  touch_contacts_ = true;
  touch_account_ = CentreAccount{};
  touch_account_.chords = static_cast<int>(lines_W_.size());
  for (const GraspLine& l : lines_W_) {
    const bool first = touch_account_.min_width_m == 0.0;
    touch_account_.min_width_m = first ? l.width_m : std::min(touch_account_.min_width_m, l.width_m);
    touch_account_.max_width_m = std::max(touch_account_.max_width_m, l.width_m);
  }
  // The form's own counts (its "no candidates" account) stay those of its pinch lines: this
  // pass has its own account.
  const int reach_rejected = reach_rejected_, unsupported = unsupported_;
  const double reach_miss_m = reach_miss_m_, unsupported_tilt_rad = unsupported_tilt_rad_;
  unsupported_tilt_rad_ = 0.0;
  std::vector<Candidate> out = GenerateLocal(fingers, approach, R_HG);
  touch_account_.beyond_reach = reach_rejected_;
  touch_account_.unsupported_tilt_rad = unsupported_tilt_rad_;
  touch_account_.sag_m = last_sag_m_;
  *account = touch_account_;
  reach_rejected_ = reach_rejected;
  reach_miss_m_ = reach_miss_m;
  unsupported_ = unsupported;
  unsupported_tilt_rad_ = unsupported_tilt_rad;
  touch_contacts_ = false;
  centre_lines_ = centre_lines;
  lines_W_.swap(lines_W);
  return out;
}

std::vector<Placement> Planner::Placements(const std::vector<int>& fingers,
                                           const std::vector<Vector3d>& d,
                                           const std::vector<Vector3d>& e,
                                           const std::vector<Vector3d>& out) const {
  const int n = static_cast<int>(fingers.size());
  // Hand base placement on the voxelised workspaces.
  const Workspace& thumb = workspace_[static_cast<std::size_t>(fingers[0])];
  std::vector<Placement> best;
  for (std::int64_t key : thumb.keys) {
    const Vector3d g = Workspace::Centre(key) - d[0];
    bool ok = true;
    for (int i = 1; i < n && ok; ++i) {
      ok = workspace_[static_cast<std::size_t>(fingers[static_cast<std::size_t>(i)])].Count27(
               g + d[static_cast<std::size_t>(i)]) > 0;
    }
    if (!ok) continue;
    int touch_min = 27, back_min = 27;
    for (int i = 0; i < n; ++i) {
      const Workspace& w =
          workspace_[static_cast<std::size_t>(fingers[static_cast<std::size_t>(i)])];
      touch_min = std::min(touch_min, w.Count27(g + d[static_cast<std::size_t>(i)]));
      back_min = std::min(back_min, w.Count27(g + e[static_cast<std::size_t>(i)]));
    }
    double travel = request_.preshape_clearance_m;
    for (int i = 0; i < n && travel > 0.0; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const Workspace& w = workspace_[static_cast<std::size_t>(fingers[ii])];
      double t = 0.0;
      while (t < travel - 1e-9) {
        const double next = std::min(travel, t + kVoxel_m);
        if (w.Count27(g + d[ii] + next * out[ii]) == 0) break;
        t = next;
      }
      travel = std::min(travel, t);
    }
    best.push_back({static_cast<double>(touch_min + back_min), travel, g});
  }
  return best;
}

std::vector<Placement> Planner::Placements(const Candidate& c, const std::vector<int>& fingers,
                                           const Matrix3d& R_HG) const {
  const int n = static_cast<int>(fingers.size());
  const Matrix3d R_HW = HandInWorld(c, R_HG).transpose();
  const Vector3d palm_H = -R_HG.col(2);
  std::vector<Vector3d> d(static_cast<std::size_t>(n)), e(static_cast<std::size_t>(n)),
      o(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    d[ii] = R_HW * (c.touch_W[ii] - c.c_W);
    const Vector3d out_H = R_HW * c.normal_out_W[ii];
    e[ii] = d[ii] + 0.012 * (out_H + 0.7 * palm_H).normalized();
    o[ii] = out_H;
  }
  return Prioritised(c, R_HW.transpose(), Placements(fingers, d, e, o));
}

double Planner::MaxTravel(const Candidate& c, const std::vector<int>& fingers,
                          const Matrix3d& R_HG) const {
  const int n = static_cast<int>(fingers.size());
  const Matrix3d R_HW = HandInWorld(c, R_HG).transpose();
  const Vector3d palm_H = -R_HG.col(2);
  std::vector<Vector3d> d(static_cast<std::size_t>(n)), e(static_cast<std::size_t>(n)),
      o(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    d[ii] = R_HW * (c.touch_W[ii] - c.c_W);
    o[ii] = R_HW * c.normal_out_W[ii];
    e[ii] = d[ii] + 0.012 * (o[ii] + 0.7 * palm_H).normalized();
  }
  double best = 0.0;
  for (const Placement& p : Placements(fingers, d, e, o)) best = std::max(best, p.travel_m);
  return best;
}

std::vector<Placement> Planner::Prioritised(const Candidate& c, const Matrix3d& R_WH,
                                            std::vector<Placement> all) const {
  // Only placements whose palm is above the table and out of the object (as in Check), at the
  // requested standoff if any: first the kTravelTries with the longest predicted fingertip
  // travel (the preshape opens widest there), then the best 4 x kPlacementsTried by depth
  // (well inside the workspaces), giving up after as many blocked ones.
  const Isometry3d X_OW = X_WO_.inverse();
  const PlacementRequest& pl = request_.placement;
  auto usable = [&](const Placement& p) {
    if (pl.standoff_m &&
        std::abs(Standoff(c, R_WH, p.g) - *pl.standoff_m) > pl.standoff_tolerance_m) {
      return false;
    }
    const Vector3d origin_W = c.c_W - R_WH * p.g;
    for (const Vector3d& b_H : palm_points_H_) {
      const Vector3d b_W = origin_W + R_WH * b_H;
      if (b_W.z() <= 0.0 || geometry_.Contains(X_OW * b_W)) return false;
    }
    return true;
  };
  std::stable_sort(all.begin(), all.end(),
                   [](const Placement& a, const Placement& b) { return a.depth > b.depth; });
  std::vector<Placement> by_travel = all;
  std::stable_sort(by_travel.begin(), by_travel.end(), [](const Placement& a, const Placement& b) {
    return a.travel_m > b.travel_m + 1e-9;
  });
  std::vector<Placement> kept;
  int blocked = 0;
  for (const Placement& p : by_travel) {
    if (static_cast<int>(kept.size()) >= kTravelTries || blocked >= 4 * kPlacementsTried) break;
    if (usable(p)) {
      kept.push_back(p);
      kept.back().by_travel = true;
    } else {
      ++blocked;
    }
  }
  const std::size_t travel_kept = kept.size();
  blocked = 0;
  for (const Placement& p : all) {
    bool listed = false;
    for (std::size_t k = 0; k < travel_kept; ++k) listed = listed || kept[k].g == p.g;
    if (listed) continue;
    if (usable(p)) {
      kept.push_back(p);
      if (static_cast<int>(kept.size() - travel_kept) >= 4 * kPlacementsTried) break;
    } else if (++blocked >= 4 * kPlacementsTried) {
      break;
    }
  }
  return kept;
}

std::optional<Feasible> Planner::Check(const Candidate& c, const std::vector<int>& fingers,
                                       const Matrix3d& R_HG, std::string* why, std::string* detail,
                                       const std::vector<Placement>* placements) {
  ++checked_;
  std::vector<Placement> own;
  const int n = static_cast<int>(fingers.size());
  const Matrix3d R_WH = HandInWorld(c, R_HG);
  const Matrix3d R_HW = R_WH.transpose();
  const Vector3d palm_H = -R_HG.col(2);
  std::vector<Vector3d> d(static_cast<std::size_t>(n)), e(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    d[ii] = R_HW * (c.touch_W[ii] - c.c_W);
    const Vector3d out_H = R_HW * c.normal_out_W[ii];
    e[ii] = d[ii] + 0.012 * (out_H + 0.7 * palm_H).normalized();
  }
  if (placements == nullptr) {
    std::vector<Vector3d> o(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      o[static_cast<std::size_t>(i)] = R_HW * c.normal_out_W[static_cast<std::size_t>(i)];
    }
    const std::vector<Placement> all = Placements(fingers, d, e, o);
    if (all.empty()) {
      *why =
          "no hand placement puts every touch point and its back-off in the finger workspaces "
          "(beyond the fingers' reach: a kinematic limit)";
      return std::nullopt;
    }
    own = Prioritised(c, R_WH, all);
    placements = &own;
  }
  // The placements in Prioritised's order (the widest-opening first), at least 3 mm apart:
  // kTravelTries + kPlacementsTried of them.
  std::vector<Vector3d> tries;
  std::size_t travel_tries = 0;  // the first ones, placed for their predicted travel
  for (const Placement& p : *placements) {
    bool far = true;
    for (const Vector3d& t : tries) far = far && (t - p.g).norm() >= 0.003;
    if (!far) continue;
    tries.push_back(p.g);
    if (p.by_travel) ++travel_tries;
    if (static_cast<int>(tries.size()) >= kPlacementsTried + kTravelTries) break;
  }
  const PlacementRequest& pl = request_.placement;
  if (tries.empty()) {
    *why =
        "every hand placement that reaches the touch points puts the palm in the table or "
        "the object";
    return std::nullopt;
  }
  CollisionQuery touching;
  for (int fi : fingers) touching.contact_fingers[static_cast<std::size_t>(fi)] = true;
  touching.contact_tolerance_m = kTouchGapTolerance_m;
  CollisionQuery none;
  none.stop_at_first = true;
  // A placement whose IK misses one fingertip by a few millimetres is tried again moved by that
  // miss (the other fingers usually have the slack): the workspace voxels are coarser than the
  // reach. At most 3 x kPlacementsTried placements in all.
  std::optional<Feasible> first_feasible;
  for (std::size_t ti = 0; ti < tries.size(); ++ti) {
    Vector3d g = tries[ti];
    // A requested standoff exactly: the placement moved along the approach onto it.
    if (pl.standoff_m) g += (*pl.standoff_m - Standoff(c, R_WH, g)) * (R_HW * c.R_WG.col(2));
    Feasible f;
    f.c = c;
    f.q_touch = q_mid_;
    f.X_WH.linear() = R_WH;
    f.X_WH.translation() = c.c_W - R_WH * g;
    const Isometry3d X_HW = f.X_WH.inverse();
    double residual = 0.0;
    bool reached = true;
    double miss_m = std::numeric_limits<double>::infinity();
    int miss_finger = -1;
    Vector3d miss_H = Vector3d::Zero();
    for (int i = 0; i < n && reached; ++i) {
      const int fi = fingers[static_cast<std::size_t>(i)];
      const Workspace& w = workspace_[static_cast<std::size_t>(fi)];
      const Vector3d target = g + d[static_cast<std::size_t>(i)];
      const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(fi)];
      // A finger with more coordinates than its 3-D target has a family of solutions: IK from
      // the nearest workspace samples in turn, the first whose links stay out of the object and
      // the table wins (else the first that converged).
      std::vector<int> seeds = w.NearestK(target, fg.num_coordinates > 3 ? 12 : 1);
      if (seeds.empty()) seeds.push_back(-1);
      std::optional<IkResult> first;
      bool free = false;
      for (int s : seeds) {
        HandVector seed = f.q_touch;
        if (s >= 0) {
          seed.segment(fg.first_coordinate, fg.num_coordinates) =
              w.q[static_cast<std::size_t>(s)].segment(fg.first_coordinate, fg.num_coordinates);
        }
        IkResult r = ik_.SolveFinger(fi, target, seed);
        // The solver aims 10x tighter than the request; a residual within the request's
        // ik_tolerance_m is a reached touch point.
        if (r.status != IkStatus::kConverged && r.residual_m > request_.ik_tolerance_m) {
          if (r.residual_m < miss_m) {
            miss_m = r.residual_m;
            miss_finger = fi;
            miss_H = ik_.CalcSphereCentre(fi, r.q) - target;
          }
          continue;
        }
        if (seeds.size() == 1) {
          first = std::move(r);
          break;
        }
        CollisionQuery mine = touching;
        const CollisionReport report = checker_.CheckCollision(r.q, f.X_WH, X_WO_, mine);
        free = std::none_of(report.pairs.begin(), report.pairs.end(),
                            [&](const CollisionPair& p) { return p.finger == fi; });
        if (!first || free) first = std::move(r);
        if (free) break;
      }
      reached = first.has_value();
      if (!reached) break;
      residual = std::max(residual, first->residual_m);
      f.q_touch.segment(fg.first_coordinate, fg.num_coordinates) =
          first->q.segment(fg.first_coordinate, fg.num_coordinates);
    }
    if (!reached) {
      if (miss_finger >= 0 && miss_m < 0.006 && tries.size() < 3 * kPlacementsTried) {
        // g is the grasp centre in H: moving it by the miss moves every target by it.
        tries.push_back(g + miss_H);
      }
      *why = "the IK does not reach every touch point";
      if (detail != nullptr && miss_finger >= 0) {
        *detail = "IK miss " + Mm(miss_m) + " mm for the " +
                  hand_.fingers()[static_cast<std::size_t>(miss_finger)].name + " at yaw " +
                  Num(c.yaw_rad / kDeg, "%.0f") + " deg, pitch " + Num(c.pitch_rad / kDeg, "%.0f") +
                  " deg, " + Mm(c.height_m) + " mm high";
      }
      continue;
    }
    f.ik_residual_m = residual;
    // Park the other fingers: the first option that leaves the touch configuration free.
    std::vector<int> others;
    for (int k = 0; k < hand_.num_fingers(); ++k) {
      if (std::find(fingers.begin(), fingers.end(), k) == fingers.end()) others.push_back(k);
    }
    bool parked = others.empty();
    for (int option = 0; option < 4 && !parked; ++option) {
      HandVector q = f.q_touch;
      for (int k : others) {
        const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(k)];
        const int k0 = fg.first_coordinate;
        for (int j = k0; j < k0 + fg.num_coordinates; ++j) {
          q[j] = option == 1 ? ik_.upper_limits()[j] : ik_.lower_limits()[j];
        }
        if (option == 1 || fg.num_coordinates < 2) continue;
        if (option == 2) {
          q[k0] = q_mid_[k0];
          continue;
        }
        // Option 0: the abduction (first coordinate) at the limit that puts the sphere farther
        // from the object's axis; option 3: at the other limit.
        std::array<double, 2> dist{};
        for (int side = 0; side < 2; ++side) {
          HandVector qq = q;
          qq[k0] = side == 0 ? ik_.lower_limits()[k0] : ik_.upper_limits()[k0];
          const Vector3d p = f.X_WH * ik_.CalcSphereCentre(k, qq);
          dist[static_cast<std::size_t>(side)] = std::hypot(p.x() - com_W_.x(), p.y() - com_W_.y());
        }
        const bool upper = (dist[1] > dist[0]) == (option == 0);
        q[k0] = upper ? ik_.upper_limits()[k0] : ik_.lower_limits()[k0];
      }
      if (!checker_.CheckCollision(q, f.X_WH, X_WO_, touching).in_collision()) {
        f.q_touch = q;
        parked = true;
        for (int k : others) f.parked.push_back(hand_.fingers()[static_cast<std::size_t>(k)].name);
      }
    }
    if (!parked) {
      // Finger by finger from the workspace samples: the fingertip high above the table and far
      // from the object's vertical axis first (a long straight finger would reach the table,
      // a curled one the object), the first whose links stay free.
      HandVector q = f.q_touch;
      bool all = true;
      for (int k : others) {
        const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(k)];
        const Workspace& w = workspace_[static_cast<std::size_t>(k)];
        std::vector<std::pair<double, int>> order;
        for (std::size_t i = 0; i < w.p_H.size(); ++i) {
          const Vector3d p = f.X_WH * w.p_H[i];
          order.emplace_back(-(p.z() + std::hypot(p.x() - com_W_.x(), p.y() - com_W_.y())),
                             static_cast<int>(i));
        }
        const std::size_t keep = std::min<std::size_t>(order.size(), 12);
        std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep),
                          order.end());
        bool ok = false;
        for (std::size_t i = 0; i < keep && !ok; ++i) {
          HandVector qq = q;
          qq.segment(fg.first_coordinate, fg.num_coordinates) =
              w.q[static_cast<std::size_t>(order[i].second)].segment(fg.first_coordinate,
                                                                     fg.num_coordinates);
          const CollisionReport report = checker_.CheckCollision(qq, f.X_WH, X_WO_, touching);
          ok = std::none_of(report.pairs.begin(), report.pairs.end(),
                            [&](const CollisionPair& p) { return p.finger == k; });
          if (ok) q = qq;
        }
        all = all && ok;
      }
      if (all && !checker_.CheckCollision(q, f.X_WH, X_WO_, touching).in_collision()) {
        f.q_touch = q;
        parked = true;
        for (int k : others) f.parked.push_back(hand_.fingers()[static_cast<std::size_t>(k)].name);
      }
    }
    if (!parked) {
      const CollisionReport report = checker_.CheckCollision(f.q_touch, f.X_WH, X_WO_, touching);
      *why = "at the contacts " + (report.pairs.empty() ? std::string("a parked finger collides")
                                                        : Describe(hand_, report.pairs.front()));
      continue;
    }
    {
      CollisionQuery gaps = touching;
      const CollisionReport report = checker_.CheckCollision(f.q_touch, f.X_WH, X_WO_, gaps);
      bool gaps_ok = true;
      for (int fi : fingers) {
        gaps_ok = gaps_ok && std::abs(report.fingertip_gap_m[static_cast<std::size_t>(fi)]) <=
                                 kTouchGapTolerance_m;
      }
      if (!gaps_ok) {
        *why = "a fingertip sphere does not touch the mesh at its contact";
        continue;
      }
    }
    {
      const FingerClearanceReport fc = checker_.CalcFingerClearance(f.q_touch);
      if (fc.distance_m < request_.min_finger_clearance_m) {
        *why = "at the contacts two fingers are closer than " +
               Mm(request_.min_finger_clearance_m) + " mm (" + Describe(hand_, fc) + ")";
        continue;
      }
      f.finger_clearance_m = fc.distance_m;
    }
    // Preshape: every participating fingertip sphere backs off from its touch point along the
    // contact normal (tilted towards the palm only when the normal line is blocked) up to
    // preshape_clearance_m, as far as the IK, the joint limits and the links allow.
    f.q_pre = f.q_touch;
    bool backed = true;
    for (int i = 0; i < n && backed; ++i) {
      const int fi = fingers[static_cast<std::size_t>(i)];
      const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(fi)];
      const Vector3d touch_H = X_HW * c.touch_W[static_cast<std::size_t>(i)];
      const Vector3d out_H = X_HW.linear() * c.normal_out_W[static_cast<std::size_t>(i)];
      double best_b = 0.0, best_t = 0.0;
      std::string best_stop;
      HandVector best_q = f.q_touch;
      FingerJointPath best_path;
      const double target = request_.preshape_clearance_m;
      for (double tilt : {0.0, 15.0, 30.0, 50.0}) {
        const Vector3d dir =
            (std::cos(tilt * kDeg) * out_H + std::sin(tilt * kDeg) * palm_H).normalized();
        HandVector q = f.q_pre;
        double reached_b = 0.0;
        HandVector reached_q = q;
        std::string stop = "reached";
        int step = 0;
        const int steps = static_cast<int>(std::ceil(target / kBackOffStep_m - 1e-9));
        for (int k = 1; k <= steps; ++k) {
          const double b = std::min(target, k * kBackOffStep_m);
          const IkResult r = march_.SolveFinger(fi, touch_H + b * dir, q);
          if (r.status != IkStatus::kConverged) {
            stop = "joint limits";
            break;
          }
          const double jump =
              (r.q - q).segment(fg.first_coordinate, fg.num_coordinates).cwiseAbs().maxCoeff();
          if (jump > request_.fingertip_paths.max_joint_jump_rad) {
            stop = "an IK branch change";
            break;
          }
          q = r.q;
          if ((++step % 4 == 0 || k == steps) &&
              checker_.CheckCollision(q, f.X_WH, X_WO_, touching).in_collision()) {
            stop = "a link meeting the object or the table";
            break;
          }
          reached_b = b;
          reached_q = q;
        }
        if (reached_b > 0.0 &&
            checker_.CheckCollision(reached_q, f.X_WH, X_WO_, touching).in_collision()) {
          reached_b = 0.0;  // the last unchecked steps collided: give up this tilt
          stop = "a link meeting the object or the table";
        }
        if (reached_b > best_b + 1e-9) {
          best_b = reached_b;
          best_t = tilt;
          best_q = reached_q;
          best_stop = stop;
        }
        if (best_b >= target - 1e-9) break;
      }
      if (open_in_joint_space_ && best_b < target - 1e-9) {
        // The straight normal line leaves the finger's workspace within a few millimetres
        // when the finger works near the edge of its abduction range: the fingertip can only
        // move along its flexion arcs there. Open the finger in joint space instead: steps
        // along J_Sᵀ u (u the outward direction from the contact, blended with the direction
        // the fingertip has already moved), joints at a limit held, as a hand opens before a
        // grasp. The back-off is the fingertip's distance from its touch point; the opening
        // stops when the fingertip no longer moves mostly outwards (its displacement more than
        // 60 deg from the contact normal), so the object still lies ahead of the fingertip.
        const JointOpening open = OpenFingerInJointSpace(
            fi, f.q_pre, touch_H, out_H, f.X_WH.linear().transpose() * Vector3d::UnitZ(), target);
        if (open.back_off_m > best_b + 1e-9 &&
            !checker_.CheckCollision(open.q, f.X_WH, X_WO_, touching).in_collision()) {
          best_b = open.back_off_m;
          best_t = -1.0;  // joint-space opening, no straight line
          best_q = open.q;
          best_stop = open.stop;
          best_path.assign(open.path.rbegin(), open.path.rend());
        }
      }
      if (best_b < request_.min_back_off_m) {
        *why = "finger '" + fg.name + "' cannot back off " + Mm(request_.min_back_off_m) +
               " mm from its contact";
        backed = false;
        break;
      }
      f.q_pre.segment(fg.first_coordinate, fg.num_coordinates) =
          best_q.segment(fg.first_coordinate, fg.num_coordinates);
      f.back_off_m.push_back(best_b);
      f.tilt_deg.push_back(best_t);
      f.back_off_limit.push_back(best_b >= target - 1e-9 ? "" : best_stop);
      f.opening_paths.push_back(std::move(best_path));
    }
    if (backed) {
      const FingerClearanceReport fc = checker_.CalcFingerClearance(f.q_pre);
      if (fc.distance_m < request_.min_finger_clearance_m) {
        *why = "at the preshape two fingers are closer than " +
               Mm(request_.min_finger_clearance_m) + " mm (" + Describe(hand_, fc) + ")";
        continue;
      }
      f.finger_clearance_m = std::min(f.finger_clearance_m, fc.distance_m);
    }
    if (!backed) continue;
    // The preshaped hand at the grasp pose and along the arm's straight approach.
    const Vector3d arm_dir_W = c.R_WG.col(2);
    Isometry3d X_WH_start = f.X_WH;
    X_WH_start.translation() -= request_.arm_approach_distance_m * arm_dir_W;
    const std::array<HandWaypoint, 2> arm{HandWaypoint{f.q_pre, X_WH_start},
                                          HandWaypoint{f.q_pre, f.X_WH}};
    const PathCheckResult arm_check =
        checker_.CheckPath(arm, X_WO_, none, request_.fingertip_paths.resolution);
    samples_ += arm_check.samples_checked;
    if (!arm_check.collision_free) {
      *why = "the preshaped hand collides during the arm approach: " +
             Describe(hand_, arm_check.report.pairs.front());
      continue;
    }
    f.clearance_m = checker_.CalcMinimumDistance(f.q_pre, f.X_WH, X_WO_).distance_m;
    ApproachConfig paths_config = request_.fingertip_paths;
    if (open_in_joint_space_ && paths_config.joint_path_spacing_m <= 0.0)
      paths_config.joint_path_spacing_m = kJointPathSpacing_m;
    // A finger opened in joint space closes along its opening reversed: continuous by
    // construction, in the contact configuration's IK branch, ending exactly in it.
    f.paths = PlanFingertipApproach(checker_, march_, fingers, f.q_pre, f.q_touch, f.X_WH, X_WO_,
                                    f.opening_paths, paths_config);
    samples_ += f.paths.samples_checked;
    if (!f.paths.solved) {
      *why = f.paths.message;
      continue;
    }
    f.opening_m = std::numeric_limits<double>::infinity();
    for (int i = 1; i < n; ++i) {
      f.opening_m = std::min(f.opening_m, (f.paths.paths[0].front().p_H_m -
                                           f.paths.paths[static_cast<std::size_t>(i)].front().p_H_m)
                                              .norm());
    }
    CageTolerance(&f, fingers);
    // A placement chosen for its predicted travel is compared with the first of the
    // depth-ordered ones that works too (the prediction is on voxels; the preshape's IK, joint
    // limits and links decide): the larger predicted tolerance wins.
    if (!first_feasible && ti < travel_tries && travel_tries < tries.size()) {
      first_feasible = std::move(f);
      ti = travel_tries - 1;
      continue;
    }
    if (first_feasible && PredictedTolerance(*first_feasible) >= PredictedTolerance(f)) {
      return first_feasible;
    }
    return f;
  }
  return first_feasible;
}

void Planner::CageTolerance(Feasible* f, const std::vector<int>& fingers) const {
  const Isometry3d X_OW = X_WO_.inverse();
  const Vector3d a = f->c.R_WG.col(2);  // arm travel direction
  // The object's position errors are horizontal (it stands on the table): from above the
  // directions perpendicular to the approach, from the side the grasp frame's horizontal x_G and
  // the approach itself (y_G is vertical there).
  const Vector3d x = f->c.R_WG.col(0);
  const Vector3d y = f->c.approach == "side" ? a : Vector3d(f->c.R_WG.col(1));
  double min_tol = kMaxCage_m, sum = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double phi = 2 * std::numbers::pi * k / 8;
    const Vector3d e = std::cos(phi) * x + std::sin(phi) * y;       // object shift direction
    const Vector3d side = Vector3d::UnitZ().cross(e).normalized();  // horizontal, across e
    double tol = kMaxCage_m;
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      const double r = hand_.fingers()[static_cast<std::size_t>(fingers[i])].sphere_radius_m;
      const Vector3d s_W = f->X_WH * f->paths.paths[i].front().p_H_m;
      for (int j = 0; j <= 4; ++j) {
        const Vector3d p = s_W - (request_.arm_approach_distance_m * j / 4.0) * a;
        const std::array<std::pair<Vector3d, double>, 3> rays{
            std::pair{p, r}, std::pair{Vector3d(p + r * side), 0.0},
            std::pair{Vector3d(p - r * side), 0.0}};
        for (const auto& [o, shrink] : rays) {
          const std::optional<RayHit> hit =
              geometry_.CastRay(X_OW * o, X_OW.linear() * (-e), kMaxCage_m + r);
          if (hit) tol = std::min(tol, std::max(0.0, hit->distance_m - shrink));
        }
      }
    }
    min_tol = std::min(min_tol, tol);
    sum += tol;
  }
  f->cage_min_m = min_tol;
  f->cage_mean_m = sum / 8;
}

// The grip a candidate's springs give (the plan's: the larger of CalcGripForce and the
// friction-cone hold rule CalcHoldGripForce, springs.h) and whether it holds the weight with
// its moment about the centre of mass (hold.h): the normal force at each contact is the
// springs' pull along its normal (per newton of spring force the thumb gets −Σ u_i, finger i
// u_i, a finger whose spring line leaves its friction cone slides off and gets none, as in
// CalcHoldCapacity), times that grip. Two contacts leave the object free to turn about their
// line. Returns the hold factor (≥ 1: held), 0 when the springs push no contact up.
struct HoldCheck {
  double factor{0.0};
  double grip_N{0.0};
  int sliding{0};  // fingers whose spring line leaves their friction cone (they hold nothing)
};
HoldCheck CheckHold(const std::vector<Vector3d>& touch_W, const std::vector<Vector3d>& contact_W,
                    const std::vector<Vector3d>& normal_out_W, const SpringRequest& sr,
                    double mu, double mass_kg, const Vector3d& com_W) {
  const std::size_t n = touch_W.size();
  std::vector<Vector3d> normals_in(n);
  for (std::size_t k = 0; k < n; ++k) normals_in[k] = -normal_out_W[k];
  HoldCheck out;
  for (std::size_t i = 1; i < n; ++i) {
    const Vector3d u = (touch_W[0] - touch_W[i]).normalized();
    const double a = u.dot(normals_in[i]);
    if (a <= 0.0 || (u - a * normals_in[i]).norm() > mu * a) ++out.sliding;
  }
  try {
    out.grip_N = std::max(CalcGripForce(sr, static_cast<int>(n), mu, mass_kg),
                          CalcHoldGripForce(sr, touch_W, normals_in, Vector3d::UnitZ(), mu,
                                            mass_kg));
  } catch (const std::invalid_argument&) {
    return out;  // no contact can push the object up
  }
  std::vector<Vector3d> f(n, Vector3d::Zero());
  for (std::size_t i = 1; i < n; ++i) {
    const Vector3d u = (touch_W[0] - touch_W[i]).normalized();
    const double a = u.dot(normals_in[i]);
    if (a <= 0.0 || (u - a * normals_in[i]).norm() > mu * a) continue;
    f[i] = u;
    f[0] -= u;
  }
  HoldQuery q;
  q.points_m = contact_W;
  q.normals_in = normals_in;
  for (std::size_t k = 0; k < n; ++k) {
    q.max_normal_N.push_back(std::max(0.0, f[k].dot(normals_in[k])) * out.grip_N);
  }
  q.center_of_mass_m = com_W;
  q.weight_N = mass_kg * model::kStandardGravity_m_per_s2;
  q.friction = mu;
  out.factor = CalcHoldFactor(q).factor;
  return out;
}

// A 2-finger pinch's largest turn about its line [deg]: two point contacts (no torsional
// friction) let the object turn about the line through them until its centre of mass hangs
// below it; the turn is the angle of the centre of mass, seen from the line, from straight
// down (180 deg with the centre of mass straight above the line).
constexpr double kMaxPinchTurn_deg = 20.0;  // a chosen limit (see HoldRule), not a physical one

// The rule PinchKeepsMargin applies (planner/pinch_margin.h), as counted.
constexpr const char* kPinchMarginRule =
    "a 2-finger pinch whose line leaves the friction cone over the grip's safety factor at a "
    "contact or after the lift's sag (the object turns about the line)";

// The planner's hold rules for a candidate: "" when it passes, else the rule (a fixed text) and
// in *detail its numbers.
std::string HoldRule(const Candidate& c, const SpringRequest& sr, double mu, double mass_kg,
                     const Vector3d& com_W, std::string* detail) {
  const std::size_t n = c.contact_W.size();
  if (n == 2) {
    // The turn of the object about the pinch line until its centre of mass hangs below it. A
    // lying object pinched across at its centre's height turns up to 90 deg (the lying marker,
    // measured: it swung 60 deg into the table in the lift, the DLR/HIT II's arm stalled), an
    // object whose centre of mass lies above the line turns over. The limit is the planner's
    // choice of what a lift may shake the object by.
    const Vector3d u = (c.contact_W[1] - c.contact_W[0]).normalized();
    Vector3d r = com_W - c.contact_W[0];
    r -= r.dot(u) * u;  // from the line to the centre of mass, across the line
    Vector3d down(0, 0, -1);
    down -= down.dot(u) * u;
    if (down.norm() > 1e-6 && r.norm() > 1e-4) {
      const double turn =
          std::acos(std::clamp(r.normalized().dot(down.normalized()), -1.0, 1.0)) / kDeg;
      if (turn > kMaxPinchTurn_deg) {
        *detail = "the centre of mass lies " + Mm(r.norm()) + " mm from the line, " +
                  Num(turn, "%.0f") + " deg from straight below it, more than " +
                  Num(kMaxPinchTurn_deg, "%.0f") + " deg";
        return "a 2-finger pinch whose line is not above the centre of mass: the object turns "
               "about the line (point contacts)";
      }
    }
  }
  // The moment with 3+ fingers only for the pinch-line candidates, which lie anywhere on the
  // object (a mug's handle: measured, the 3-finger handle grasp met the force rule, held 0.65 x
  // the weight with its moment and dropped); the candidates about the vertical centroid axis
  // surround it, and their hold stays the force rule's (the paper's 5-finger spray-bottle grasp,
  // fingers 8 mm apart in height, lifts in simulation though this model of the springs' normal
  // forces gives it 0.09-0.3).
  if (n >= 3 && !c.local) return "";
  const HoldCheck h = CheckHold(c.touch_W, c.contact_W, c.normal_out_W, sr, mu, mass_kg, com_W);
  if (h.factor < 1.0) {
    const std::string sliding = std::to_string(h.sliding) + " of " + std::to_string(n - 1) +
                                " fingers' spring lines to the thumb outside their friction cones";
    if (!(h.grip_N > 0.0)) {
      // CalcHoldGripForce found no grip that holds: not a grip of 0 N.
      *detail = "no grip holds: the springs push no contact up by friction (" + sliding +
                ": those tips slide off and push nothing)";
    } else {
      *detail = "friction holds " + Num(h.factor, "%.2f") + " x the weight at the grip " +
                Num(h.grip_N) + " N per thumb spring" +
                (h.sliding > 0 ? " (" + sliding + ")" : std::string());
    }
    return "the grip does not hold the weight with its moment about the centre of mass at "
           "these contacts (friction cones)";
  }
  return "";
}

// The joint-torque hold rule at a reachable grasp (hold.h CalcJointLimitedHoldFactor at the
// touch configuration): the fingertips must be able to hold the weight with its moment at
// these contacts within their joint effort limits, pushing along any direction their joints
// allow and with friction. Below 1 × the weight no grip of these fingers holds the object here
// (a physical bound, not a margin); the margin the plan keeps above 1 is the springs' business
// (the grip safety factor, lowered to this factor when it is less: Plan's springs). Sets
// f->joint_hold_factor; false with the rule and its numbers when it fails.
bool JointHoldRule(const model::Hand& hand, const std::vector<int>& fingers, double mass_kg,
                   double mu, const Vector3d& com_W, Feasible* f, std::string* why,
                   std::string* detail) {
  model::HandKinematics kin(hand);
  kin.Update(f->q_touch);
  std::vector<Vector3d> normals_in;
  for (const Vector3d& n : f->c.normal_out_W) normals_in.push_back(-n);
  const double weight_N = mass_kg * model::kStandardGravity_m_per_s2;
  // The moment as HoldRule takes it: with 3+ fingers only for the pinch-line candidates (the
  // axis candidates surround the centre of mass; HoldRule says why).
  const bool moment = fingers.size() == 2 || f->c.local;
  f->joint_hold_factor = CalcJointLimitedHoldFactor(kin, fingers, f->X_WH.linear(), f->c.contact_W,
                                                    normals_in, com_W, weight_N, mu, moment)
                             .factor;
  if (f->joint_hold_factor >= 1.0) return true;
  *why =
      "the fingertips' joint torque limits cannot hold the weight at these contacts (friction "
      "cones, J^T at the touch configuration)";
  *detail = "at most " + Num(f->joint_hold_factor, "%.2f") + " x the weight " + Num(weight_N) +
            " N, mu " + Num(mu);
  return false;
}

// The thumb springs' rule at a reachable grasp (grip_fit.h FitThumbSprings): the grip the plan
// would give these contacts must fit the fingertips' force limits along the springs at the
// contact configuration (ChooseThumbStiffness's rule, the one the plan's spring design applies),
// asked of every reachable grasp instead of the chosen one alone. false with the rule and its
// numbers when it fails.
bool SpringsFitRule(const model::Hand& hand, const std::vector<int>& fingers,
                    const SpringRequest& sr, double mass_kg, double mu, const Feasible& f,
                    std::string* why, std::string* detail) {
  // Every field given (designated): g++ 12 at -O1 with the sanitizers reports the default
  // X_WH's Identity() as maybe-uninitialized when it is built and then overwritten.
  const GripFitQuery q{.fingers = fingers,
                       .q_touch = f.q_touch,
                       .X_WH = f.X_WH,
                       .touch_W = f.c.touch_W,
                       .normals_out_W = f.c.normal_out_W,
                       .friction = mu,
                       .mass_kg = mass_kg};
  const GripFit fit = FitThumbSprings(hand, sr, q);
  if (fit.stiffness.ok) return true;
  *why = "the thumb springs' grip does not fit the fingertip force limits at these contacts";
  *detail = fit.stiffness.why;
  return false;
}

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string HashHand(const model::Hand& hand) {
  model::Sha256 h;
  h.Update(hand.source());
  h.Update("\n");
  h.Update(hand.name());
  return h.FinishHex();
}

std::string HashMesh(const model::TriangleMesh& mesh) {
  model::Sha256 h;
  for (const auto& v : mesh.vertices) {
    h.Update(std::string_view(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double)));
  }
  for (const auto& t : mesh.triangles) {
    h.Update(std::string_view(reinterpret_cast<const char*>(t.data()), sizeof(t)));
  }
  return h.FinishHex();
}

JointOpening Planner::OpenFingerInJointSpace(int fi, const HandVector& q0,
                                             const Vector3d& touch_H, const Vector3d& out_H,
                                             const Vector3d& up_H, double target_m) {
  // 0.01 rad: the largest coordinate change per step, well inside the paths' 0.15 rad
  // max_joint_jump_rad, so the opening is one continuous joint motion; 400 steps span 4 rad.
  constexpr double kStep_rad = 0.01;
  constexpr int kMaxSteps = 400;
  // cos 60 deg: the fingertip's displacement must stay within 60 deg of the outward normal.
  constexpr double kMinOutward = 0.5;
  // How far below its contact height a fingertip may start: half its sphere radius, so the
  // closing path sweeps at about the contact height, rising less than r/2 over the back-off
  // (4.7 mm over 35 mm, 8 deg, on the DLR/HIT II) instead of touching low and lifting the
  // object's edge (PlanTest.PreshapeOpensWideAlongTheClosingDirection).
  const double kMaxBelow_m = 0.5 * hand_.fingers()[static_cast<std::size_t>(fi)].sphere_radius_m;
  const model::Finger& fg = hand_.fingers()[static_cast<std::size_t>(fi)];
  const int c0 = fg.first_coordinate, nc = fg.num_coordinates;
  // The opening keeps 0.03 rad inside the joint limits (or where the contact configuration
  // already is, if nearer): a path along a limit lies on the workspace boundary, where the
  // executor's Cartesian tracking and the IK that checks the written path are ill-conditioned
  // (the chords of the written points leave the workspace).
  constexpr double kLimitMargin_rad = 0.03;
  HandVector lo = ik_.lower_limits(), hi = ik_.upper_limits();
  for (int j = 0; j < nc; ++j) {
    const int cj = c0 + j;
    lo[cj] = std::min(lo[cj] + kLimitMargin_rad, q0[cj]);
    hi[cj] = std::max(hi[cj] - kLimitMargin_rad, q0[cj]);
  }
  JointOpening r{q0, 0.0, "joint limits", {q0}};
  HandVector q = q0;
  for (int k = 0; k < kMaxSteps; ++k) {
    kin_.Update(q);
    const Vector3d d = kin_.p_HS(fi) - touch_H;
    const double b = d.norm();
    Vector3d u = b > 1e-6 ? (out_H + d / b).normalized() : out_H;
    // Never from below the contact: the closing path is to sweep at the contact height (a
    // fingertip rising to its contact touches low and lifts the object's edge). Below it,
    // the downward part of u is dropped and an upward one added.
    if (d.dot(up_H) < 0.0) u = (u - std::min(0.0, u.dot(up_H)) * up_H + 0.5 * up_H).normalized();
    Eigen::VectorXd g = kin_.J_S(fi).transpose() * u;
    for (int j = 0; j < nc; ++j) {
      const int cj = c0 + j;
      if ((q[cj] <= lo[cj] + 1e-9 && g[j] < 0.0) || (q[cj] >= hi[cj] - 1e-9 && g[j] > 0.0))
        g[j] = 0.0;
    }
    const double g_max = g.cwiseAbs().maxCoeff();
    if (g_max < 1e-9) break;  // every useful joint at a limit
    HandVector qn = q;
    for (int j = 0; j < nc; ++j) {
      const int cj = c0 + j;
      qn[cj] = std::clamp(q[cj] + kStep_rad * g[j] / g_max, lo[cj], hi[cj]);
    }
    kin_.Update(qn);
    const Vector3d dn = kin_.p_HS(fi) - touch_H;
    const double bn = dn.norm();
    if (bn <= b + 1e-7) break;  // no further outwards within the limits
    if (dn.dot(up_H) < -kMaxBelow_m) {
      r.stop = "the fingertip going below the contact height";
      break;
    }
    if (out_H.dot(dn) < kMinOutward * bn) {
      r.stop = "the fingertip turning more than 60 deg from the contact normal";
      break;
    }
    if (bn >= target_m) {
      // Land on the target: bisect the step (the distance grows along it) and keep the end
      // at or just beyond target_m (40 halvings of a ~1 mm fingertip step: < 1e-12 m).
      double lo_s = 0.0, hi_s = 1.0;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo_s + hi_s);
        HandVector qm = q;
        qm.segment(c0, nc) += mid * (qn - q).segment(c0, nc);
        kin_.Update(qm);
        ((kin_.p_HS(fi) - touch_H).norm() >= target_m ? hi_s : lo_s) = mid;
      }
      r.q = q;
      r.q.segment(c0, nc) += hi_s * (qn - q).segment(c0, nc);
      r.back_off_m = target_m;
      r.stop.clear();
      r.path.push_back(r.q);
      break;
    }
    q = qn;
    r.q = q;
    r.back_off_m = bn;
    r.path.push_back(q);
  }
  return r;
}

double FingertipForceLimit(const model::Hand& hand, model::HandKinematics& kin,
                           const HandVector& q_mid, int f) {
  kin.Update(q_mid);
  const model::Finger& fg = hand.fingers()[static_cast<std::size_t>(f)];
  // τ = Jᵀ F: the largest F along the worst direction is min_k effort_k / ‖J column k‖.
  double limit = std::numeric_limits<double>::infinity();
  for (int i = 0; i < fg.num_coordinates; ++i) {
    const double lever = kin.J_S(f).col(i).norm();
    if (lever > 1e-9)
      limit = std::min(limit, hand.effort_limits()[fg.first_coordinate + i] / lever);
  }
  return limit;
}

std::vector<Workspace> SampleWorkspaces(const model::Hand& hand) {
  model::HandKinematics kin(hand);
  const InverseKinematics ik(hand, IkConfig{});
  const HandVector q_mid = 0.5 * (ik.lower_limits() + ik.upper_limits());
  std::vector<Workspace> w;
  for (int f = 0; f < hand.num_fingers(); ++f)
    w.push_back(SampleWorkspace(hand, kin, ik, f, q_mid));
  return w;
}

// The pinch lines a hand with this opening can use: no wider than the opening less the
// shortest back-off on both sides, the line within 3/4 of the friction cone (atan μ) at both
// ends so that a small error in the contact still holds.
std::vector<GraspLine> FindPinchLines(const ObjectGeometry& geometry, const PlanRequest& request,
                                      double opening_m, double mu) {
  GraspLineQuery q;
  q.max_width_m = std::max(0.0, opening_m - 2 * request.min_back_off_m);
  q.min_width_m = std::min(0.002, q.max_width_m);
  q.max_cone_angle_rad = 0.75 * std::atan(mu);
  return geometry.FindGraspLines(q);
}

FingerFormChoice ChooseFingerFormWith(const model::Hand& hand, const model::Object& object,
                                      const ObjectGeometry& geometry, const PlanRequest& request,
                                      const std::vector<Workspace>& workspace,
                                      std::vector<GraspLine>* lines_out = nullptr) {
  FingerFormChoice choice;
  const int available = hand.num_fingers();
  std::vector<int> forms;
  for (int n : {2, 3, 5}) {
    if (n <= available) forms.push_back(n);
  }
  if (available == 4) forms.push_back(4);  // a four-finger hand's widest form
  if (request.fingers != FingerForm::kAuto) {
    const int n = request.fingers == FingerForm::kTwo     ? 2
                  : request.fingers == FingerForm::kThree ? 3
                                                          : 5;
    if (n > available) {
      throw std::invalid_argument("finger form " + std::to_string(n) + ": hand '" + hand.name() +
                                  "' has " + std::to_string(available) + " fingers");
    }
  }
  // Width: line widths through the vertical centroid axis, horizontal directions every 15°, at
  // the heights a grasp uses (upper part and middle).
  const double z0 = geometry.min_corner_m().z(), z1 = geometry.max_corner_m().z();
  const Vector3d c = geometry.principal_axes().p_OCm_m;
  double width = std::numeric_limits<double>::infinity();
  for (double u : {0.5, 0.65, 0.8}) {
    for (int k = 0; k < 12; ++k) {
      const double a = k * 15 * kDeg;
      const CrossSection cs =
          geometry.CalcCrossSection(Vector3d(c.x(), c.y(), z0 + u * (z1 - z0)),
                                    Vector3d(std::cos(a), std::sin(a), 0), Vector3d::UnitZ());
      // A line whose surface points all lie on one side of the axis closes on a part beside
      // it, not across the object (the lying power drill at 0.8 of its height: the axis passes
      // above the handle and the line meets only a 13 mm ridge of the body beside it).
      if (cs.line_hit && cs.line_min_m < 0.0 && cs.line_max_m > 0.0) {
        width = std::min(width, cs.line_width_m);
      }
    }
  }
  if (!std::isfinite(width)) width = geometry.oriented_box().size_m.z();
  choice.object_width_m = width;
  // Hand opening: the widest thumb–index gap whose line lies within 30° of the opposition axis.
  model::HandKinematics kin(hand);
  IkConfig ikc;
  const InverseKinematics ik(hand, ikc);
  const HandVector q_mid = 0.5 * (ik.lower_limits() + ik.upper_limits());
  const double r_t = hand.fingers()[0].sphere_radius_m;
  const double r_i = hand.fingers()[1].sphere_radius_m;
  if (request.max_opening_m > 0.0) {
    choice.hand_opening_m = request.max_opening_m;
  } else {
    const Workspace& wt = workspace[0];
    const Workspace& wi = workspace[1];
    const Matrix3d R_HG = GraspFrameInHand(hand, ik, {0, 1});
    double best = 0.0;
    const double cos30 = std::cos(30 * kDeg);
    for (std::size_t a = 0; a < wt.p_H.size(); a += 2) {
      for (std::size_t b = 0; b < wi.p_H.size(); b += 2) {
        const Vector3d v = wt.p_H[a] - wi.p_H[b];
        const double bound = best + r_t + r_i;
        if (v.squaredNorm() <= bound * bound) continue;
        const double len = v.norm();
        if (v.dot(R_HG.col(0)) >= cos30 * len) best = len - r_t - r_i;
      }
    }
    choice.hand_opening_m = best;
  }
  // Weight against friction.
  const double mu = request.friction.value_or(object.friction);
  choice.weight_N = object.mass.mass_kg * model::kStandardGravity_m_per_s2;
  double f_tip = std::numeric_limits<double>::infinity();
  for (int f = 0; f < available; ++f)
    f_tip = std::min(f_tip, FingertipForceLimit(hand, kin, q_mid, f));
  choice.max_fingertip_force_N = f_tip;
  const double need = request.springs.grip_safety_factor * choice.weight_N;
  auto capacity = [&](int n) { return mu * 2.0 * (n - 1) * f_tip; };
  std::ostringstream why;
  why << "object width " << Mm(width) << " mm vs hand opening " << Mm(choice.hand_opening_m)
      << " mm; weight " << Num(choice.weight_N) << " N x safety "
      << request.springs.grip_safety_factor << " vs friction mu " << Num(mu)
      << " x fingertip force <= " << Num(f_tip) << " N";
  const std::vector<GraspLine> lines =
      mu > 0.0 ? FindPinchLines(geometry, request, choice.hand_opening_m, mu)
               : std::vector<GraspLine>{};
  choice.pinch_lines = static_cast<int>(lines.size());
  if (!lines.empty()) {
    choice.narrowest_pinch_m =
        std::min_element(lines.begin(), lines.end(), [](const auto& a, const auto& b) {
          return a.width_m < b.width_m;
        })->width_m;
  }
  if (lines_out != nullptr) *lines_out = lines;
  if (width > choice.hand_opening_m) {
    if (lines.empty()) {
      choice.too_large = true;
      why << ": too large for the hand (no part of it either: no pinch line up to "
          << Mm(std::max(0.0, choice.hand_opening_m - 2 * request.min_back_off_m))
          << " mm, the opening less two " << Mm(request.min_back_off_m)
          << " mm back-offs, within the friction cone)";
      choice.reason = why.str();
      return choice;
    }
    choice.part_grasp = true;
    why << ": wider than the opening across its centre, grasped at a part that fits ("
        << choice.pinch_lines << " pinch lines from " << Mm(choice.narrowest_pinch_m)
        << " mm wide)";
  }
  // The count above orders the forms, it does not refuse one: one scalar force per finger (the
  // worst direction's at mid-range joints) is neither what a fingertip presses with along its
  // contact normal at its contact configuration nor bounded by the thumb, which reacts every
  // finger's push, and it knows no contact whose normal carries weight. Each reachable grasp is
  // held to the joint torque limits at its own contacts instead (JointHoldRule). The count
  // still prunes: forms short of the margin are tried only when no form meets it.
  std::vector<int> strong;
  for (int n : forms) {
    if (capacity(n) >= need) strong.push_back(n);
  }
  if (strong.empty()) {
    why << ": the estimate holds only " << Num(capacity(forms.back())) << " N with "
        << forms.back() << " fingers, the joint torque limits at each grasp's contacts decide";
    for (auto it = forms.rbegin(); it != forms.rend(); ++it) strong.push_back(*it);
  }
  int preferred = 3;
  const double l_safe = 2 * r_i + request.springs.collision_margin_m;
  if (request.fingers != FingerForm::kAuto) {
    preferred = request.fingers == FingerForm::kTwo     ? 2
                : request.fingers == FingerForm::kThree ? 3
                                                        : 5;
    why << "; " << preferred << " fingers as requested";
  } else if (choice.part_grasp) {
    preferred = 2;
    why << "; 2 fingers pinch the part";
  } else if (width > 0.4 * choice.hand_opening_m) {
    preferred = forms.back();
    why << "; wider than 40 % of the opening: " << preferred << " fingers spread the load";
  } else if (2 * (width / 2 + r_i) * std::sin(50 * kDeg) < l_safe) {
    preferred = 2;
    why << "; too narrow for two fingertips side by side " << Mm(l_safe)
        << " mm apart (the collision springs' safe distance): 2 fingers";
  } else {
    why << "; 3 fingers: the thumb opposes two fingers for force closure";
  }
  if (std::find(strong.begin(), strong.end(), preferred) == strong.end()) {
    // A requested form is that form or nothing: never silently more fingers (and the count
    // does not refuse it: the joint torque limits at its grasps' contacts decide).
    if (request.fingers != FingerForm::kAuto) {
      why << ": the estimate holds only " << Num(capacity(preferred)) << " N with the "
          << preferred << " fingers requested (" << Num(need)
          << " N for the margin), the joint torque limits at each grasp's contacts decide";
      choice.order.push_back(preferred);
      choice.reason = why.str();
      return choice;
    }
    for (int n : strong) {
      if (n > preferred) {
        why << "; " << n << " fingers for the weight";
        preferred = n;
        break;
      }
    }
  }
  if (std::find(forms.begin(), forms.end(), preferred) == forms.end()) preferred = forms.back();
  choice.order.push_back(preferred);
  if (request.fingers == FingerForm::kAuto) {
    std::vector<int> rest;
    for (int n : strong) {
      if (n != preferred) rest.push_back(n);
    }
    std::stable_sort(rest.begin(), rest.end(), [&](int a, int b) {
      return std::abs(a - preferred) < std::abs(b - preferred) ||
             (std::abs(a - preferred) == std::abs(b - preferred) && a > b);
    });
    // Forms the count finds short of the margin come after those that meet it, the most fingers
    // first: tried only when those give no plan (the count is an estimate, the joint torque
    // limits at each grasp's contacts decide). Measured: the DLR/HIT II on the YCB bleach
    // bottle, the count 22.1 N for 3 fingers against 22.2 N, the 5-finger form reaching no
    // grasp and no other form tried, where 3-finger grasps hold 1.09 x the weight with its
    // moment within the joint torques. With none meeting it every form is in `strong` already.
    for (int n : rest) choice.order.push_back(n);
    for (auto it = forms.rbegin(); it != forms.rend(); ++it) {
      if (std::find(choice.order.begin(), choice.order.end(), *it) == choice.order.end())
        choice.order.push_back(*it);
    }
  }
  choice.reason = why.str();
  return choice;
}

}  // namespace

FingerFormChoice ChooseFingerForm(const model::Hand& hand, const model::Object& object,
                                  const ObjectGeometry& geometry, const PlanRequest& request) {
  request.Validate();
  return ChooseFingerFormWith(hand, object, geometry, request, SampleWorkspaces(hand));
}

// The account of a form's pass through the centre of mass (Planner::GenerateCentreOfMass):
// its chords, then why no touch point made a candidate, or how its candidates were rejected (the
// form's rejections after the pass less those before it).
std::string CentreAccountText(const Planner::CentreAccount& a, std::size_t candidates,
                              const std::map<std::string, int>& why_before,
                              const std::map<std::string, int>& why_after) {
  std::string t = "through the centre of mass: ";
  if (a.chords == 0) {
    return t +
           "no chord across the part that holds it within the opening less the back-offs and "
           "the friction cone";
  }
  t += std::to_string(a.chords) + (a.chords == 1 ? " chord " : " chords ") +
       (a.chords == 1 ? Mm(a.min_width_m) : Mm(a.min_width_m) + "-" + Mm(a.max_width_m)) +
       " mm across the part that holds it, " + std::to_string(candidates) + " candidates";
  if (candidates == 0) {
    std::string parts;
    auto add = [&parts](int count, const char* what) {
      if (count > 0) parts += (parts.empty() ? "" : ", ") + std::to_string(count) + " x " + what;
    };
    add(a.unrested, "a fingertip sphere closing along the chord starts in the object or misses it");
    add(a.off_line, "a fingertip rests on a face turned more than 60 deg from its closing line "
                    "or on the table");
    const std::string sag = "a fingertip's face too short above its contact: after a " +
                            Mm(a.sag_m) + " mm sag in the lift its normal tilts up to " +
                            Num(a.unsupported_tilt_rad / kDeg, "%.0f") +
                            " deg, past the friction cone over the safety factor";
    add(a.unsupported, sag.c_str());
    add(a.unclosed, "the contacts not in force closure");
    add(a.beyond_reach, "touch points farther apart than the fingers reach");
    if (!parts.empty()) t += " (" + parts + ")";
    return t;
  }
  std::string top;
  int top_count = 0;
  for (const auto& [why, count] : why_after) {
    const auto it = why_before.find(why);
    const int here = count - (it == why_before.end() ? 0 : it->second);
    if (here > top_count) {
      top = why;
      top_count = here;
    }
  }
  if (top_count > 0) t += ", most often: " + top + " (" + std::to_string(top_count) + " x)";
  return t;
}

PlanResult PlanGrasp(const model::Hand& hand, const model::Object& object,
                     const PlanRequest& request) {
  request.Validate();
  const Clock::time_point start = Clock::now();
  const double cpu_start = ThreadCpuSeconds();
  PlanResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    result.cpu_s = ThreadCpuSeconds() - cpu_start;
    return result;
  };
  std::optional<ObjectGeometry> geometry;
  try {
    geometry.emplace(object.mesh);
  } catch (const std::invalid_argument& e) {
    return finish(PlanStatus::kInvalidMesh, "object '" + object.name + "': " + e.what());
  }
  if (hand.num_fingers() < 2 || !hand.fingers()[0].is_thumb) {
    throw std::invalid_argument("hand '" + hand.name() + "': needs a thumb and another finger");
  }
  // The planner puts the object upright on the table (Planner: X_WO a translation). One that
  // falls over from there is planned where it comes to rest (planner/rest_pose.h): turned onto
  // that rest, planned, the plan's object pose composed with the turn; refused only when that
  // rest is not verified (a grasp would close on a falling object).
  if (const RestPose rest =
          FindRestPose(object.mesh.vertices, geometry->principal_axes().p_OCm_m);
      !rest.stands_upright) {
    const StandCheck& stand = rest.upright;
    if (!rest.verified) {
      return finish(PlanStatus::kDoesNotStand,
                    "object does not stand: upright on the table its centre of mass (" +
                        Num(1e3 * stand.upright_com_height_m, "%.1f") +
                        " mm high) falls by " + Num(1e3 * stand.com_drop_m, "%.1f") +
                        " mm as it tips over " +
                        Num(stand.rest_tilt_rad * 180.0 / std::numbers::pi, "%.0f") +
                        " deg towards (" + Num(stand.fall_direction_O.x(), "%.2f") + ", " +
                        Num(stand.fall_direction_O.y(), "%.2f") +
                        ") of its mesh frame (its base does not carry it), and where it ends no "
                        "rest is verified: " + rest.why_not + ". A scan's underside is often "
                        "rounded or open: give a mesh whose base is flat where the object stands");
    }
    PlanRequest at_rest = request;
    if (at_rest.object_asset.sha256.empty()) at_rest.object_asset.sha256 = HashMesh(object.mesh);
    result = PlanGrasp(hand, RotateObject(object, rest.R_RO), at_rest);
    ComposeRestPose(rest, &result);
    return finish(result.status, std::move(result.message));
  }
  std::vector<Workspace> workspace = SampleWorkspaces(hand);
  std::vector<GraspLine> lines;
  result.finger_form = ChooseFingerFormWith(hand, object, *geometry, request, workspace, &lines);
  if (result.finger_form.too_large) {
    return finish(PlanStatus::kObjectTooLarge, "object too large: " + result.finger_form.reason);
  }
  Planner planner(hand, object, request, *geometry, result.finger_form.object_width_m,
                  std::move(workspace), start);
  result.X_WO = planner.X_WO();
  // A lying, elongated object: the pinch lines straight above its centre of mass first
  // (planner/thin_parts.h), for the hand's largest fingertip sphere, with FindPinchLines' width
  // and cone limits.
  std::vector<GraspLine> centre_lines;
  if (IsLyingElongated(*geometry) && planner.friction() > 0.0) {
    CentrePinchQuery cq;
    cq.sphere_radius_m = 0.0;
    for (const model::Finger& finger : hand.fingers()) {
      cq.sphere_radius_m = std::max(cq.sphere_radius_m, finger.sphere_radius_m);
    }
    cq.max_width_m = std::max(1e-3, result.finger_form.hand_opening_m - 2 * request.min_back_off_m);
    cq.max_cone_angle_rad = 0.75 * std::atan(planner.friction());
    centre_lines = FindCentrePinchLines(*geometry, cq);
  }
  planner.SetLines(lines, centre_lines);
  std::vector<std::string> approaches;
  if (request.approach != ApproachSide::kSide) approaches.push_back("top");
  if (request.approach != ApproachSide::kTop) approaches.push_back("side");
  std::string last_why = "no candidate contacts on the surface";
  // A requested arm start pose that is itself in collision fails every grasp's transit: that
  // is the answer (kNoArmPath), not "no reachable grasp".
  std::string start_pose_blocked;
  // Reachable grasps refused by the joint-torque hold rule (JointHoldRule), and the most any of
  // them held: all refused so, the object is too heavy for the hand where it can reach it.
  int joint_refused = 0;
  double best_joint_hold = 0.0;
  // Grasps the joints hold whose thumb springs do not fit (SpringsFitRule), and the first's rule.
  int springs_refused = 0;
  std::string springs_refusal;
  std::optional<Feasible> chosen;
  std::vector<int> chosen_fingers;
  std::string tried;
  std::vector<std::pair<int, std::string>> failed_forms;  // finger count, why no plan
  // What the chords through the centre of mass gave, per form and approach that tried them.
  std::string centre_notes;
  for (int n : result.finger_form.order) {
    const std::vector<int> fingers = planner.FingerSet(n);
    const Matrix3d R_HG = planner.GraspFrame(fingers);
    const std::map<std::string, int> rejections_before = planner.rejections();
    const int budget =
        request.fingers == FingerForm::kAuto
            ? request.max_checked_candidates
            : std::max(request.max_checked_candidates, request.requested_form_checked_candidates);
    std::string form_tried;
    for (const std::string& approach : approaches) {
      // Candidates about the vertical axis through the centroid (none for a part grasp) and
      // from the object's pinch lines, alternating, each list best first.
      const std::vector<Candidate> axis = result.finger_form.part_grasp
                                              ? std::vector<Candidate>{}
                                              : planner.Generate(fingers, approach, R_HG);
      const std::vector<Candidate> local = planner.GenerateLocal(fingers, approach, R_HG);
      std::vector<const Candidate*> candidates;
      for (std::size_t i = 0; i < std::max(axis.size(), local.size()); ++i) {
        if (i < axis.size()) candidates.push_back(&axis[i]);
        if (i < local.size()) candidates.push_back(&local[i]);
      }
      std::vector<Feasible> feasible;
      std::map<std::string, int> form_why;
      std::map<std::string, std::string> form_detail;
      // The pinch-margin refusal with the smallest angle (PinchKeepsMargin), for the summary.
      double pinch_best_rad = std::numeric_limits<double>::infinity();
      std::string pinch_best_detail;
      int pinch_refused = 0;
      int checked = 0, checked_axis = 0, checked_local = 0, unplaced = 0, unheld = 0;
      int transit_failures = 0;
      int primary_feasible = 0;
      // The arm's transit to a grasp (a grasp the arm cannot get to is no grasp), counting
      // the failures.
      auto arm_reaches = [&](Feasible& g) {
        std::string why;
        if (request.plan_arm_transit) {
          // A grasp the arm cannot get to is no grasp: the transit (as planned below) first.
          Isometry3d X_goal = g.X_WH;
          X_goal.translation() -= request.arm_approach_distance_m * g.c.R_WG.col(2);
          Isometry3d X_start = X_goal;
          X_start.translation().z() += request.transit_rise_m;
          if (request.arm_start_position_W_m) {
            X_start.translation() = *request.arm_start_position_W_m;
          }
          if (request.arm_start_orientation_W) {
            X_start.linear() = request.arm_start_orientation_W->normalized().toRotationMatrix();
          }
          const HandVector q_pre =
              g.q_pre.cwiseMax(hand.lower_limits()).cwiseMin(hand.upper_limits());
          const ArmTransit transit = PlanArmTransit(planner.checker(), q_pre, X_start, X_goal,
                                                    planner.X_WO(), request.arm_transit);
          if (!transit.solved) {
            // Each failed transit costs OMPL its time limit: after as many failures as
            // feasible grasps are compared, this form and approach stop here.
            if (++transit_failures >= request.feasible_candidates_compared) {
              checked_axis = checked_local = budget;
            }
            why = "no collision-free arm transit to the approach start";
            last_why = why + " (" + transit.message + ")";
            if (transit.message.find("the start pose is in collision") != std::string::npos) {
              start_pose_blocked = transit.message;
            }
            ++planner.rejections()[why];
            ++form_why[why];
            form_detail[why] = transit.message;
            return false;
          }
        }
        return true;
      };
      // When nothing above is feasible with 3+ fingers in the last form tried (the plan is
      // about to be refused), the chords through the centre of mass last (GenerateCentreOfMass:
      // the grasp whose moment about the centre of mass is least). Only there: a pass in an
      // earlier form cost the objects a later form plans 0.06 s of median planning time
      // (BM_PlanYcbMedian, dlr-hit-ii 0.77 -> 0.83 s) for no plan gained.
      // "Last" among the 3+-finger forms: a 2-finger form tried after them (a form short of the
      // fingertip-force count goes last) does not take the pass away from them.
      int last_multi = 0;
      for (int m : result.finger_form.order) {
        if (m >= 3) last_multi = m;
      }
      const bool last_form = n == last_multi;
      std::vector<Candidate> centre;
      std::optional<Planner::CentreAccount> centre_account;
      std::map<std::string, int> why_before_centre;
      for (std::size_t ci = 0;; ++ci) {
        if (ci == candidates.size()) {
          if (n < 3 || !last_form || centre_account || !feasible.empty() || planner.TimedOut()) {
            break;
          }
          centre_account.emplace();
          centre = planner.GenerateCentreOfMass(
              fingers, approach, R_HG,
              result.finger_form.hand_opening_m - 2 * request.min_back_off_m, &*centre_account);
          why_before_centre = form_why;
          for (const Candidate& k : centre) candidates.push_back(&k);
          if (ci == candidates.size()) break;
        }
        const Candidate* c = candidates[ci];
        // The axis candidates and the pinch-line ones each have the budget of full checks (the
        // axis candidates' search is the one before the pinch lines, unchanged).
        if (checked_axis >= budget && checked_local >= budget) break;
        if ((c->local ? checked_local : checked_axis) >= budget) continue;
        if (planner.TimedOut()) break;
        std::string why, detail;
        // The workspace placement first (cheap, about 0.1 ms): a candidate beyond the fingers'
        // reach does not use up the budget of full checks (IK, collisions, paths), up to 20
        // times that budget.
        const std::vector<Placement> placements = planner.Placements(*c, fingers, R_HG);
        if (placements.empty()) {
          why =
              "no hand placement puts every touch point and its back-off in the finger "
              "workspaces (beyond the fingers' reach: a kinematic limit) with the palm out of "
              "the table and the object";
          last_why = why;
          ++planner.rejections()[why];
          ++form_why[why];
          if (++unplaced >= 20 * budget) break;
          continue;
        }
        // The hold with the moment (CheckHold; cheap, a small linear program): contacts whose
        // friction cannot carry the weight and its moment about the centre of mass at the
        // springs' grip are no grasp, and a 2-finger pinch must hang the object below its line.
        {
          std::string hold_why = HoldRule(*c, request.springs, planner.friction(),
                                          object.mass.mass_kg, planner.com_W(), &detail);
          if (!hold_why.empty()) {
            last_why = hold_why + " (" + detail + ")";
            ++planner.rejections()[hold_why];
            ++form_why[hold_why];
            form_detail[hold_why] = detail;
            detail.clear();
            if (++unheld >= 20 * budget) break;
            continue;
          }
          // A 2-finger pinch's squeeze must keep its margin in the friction cones while the
          // lift turns the object about the line (planner/pinch_margin.h).
          double pinch_rad = 0.0;
          if (!planner.PinchKeepsMargin(*c, &detail, &pinch_rad)) {
            last_why = std::string(kPinchMarginRule) + " (" + detail + ")";
            ++planner.rejections()[kPinchMarginRule];
            ++form_why[kPinchMarginRule];
            form_detail[kPinchMarginRule] = detail;
            ++pinch_refused;
            if (pinch_rad < pinch_best_rad) {
              pinch_best_rad = pinch_rad;
              pinch_best_detail = detail;
            }
            detail.clear();
            if (++unheld >= 20 * budget) break;
            continue;
          }
        }
        ++checked;
        ++(c->local ? checked_local : checked_axis);
        std::optional<Feasible> f = planner.Check(*c, fingers, R_HG, &why, &detail, &placements);
        if (!f) {
          last_why = detail.empty() ? why : why + " (" + detail + ")";
          ++planner.rejections()[why];
          ++form_why[why];
          if (!detail.empty()) form_detail[why] = detail;
          continue;
        }
        if (!JointHoldRule(hand, fingers, object.mass.mass_kg, planner.friction(),
                           planner.com_W(), &*f, &why, &detail)) {
          last_why = why + " (" + detail + ")";
          ++planner.rejections()[why];
          ++form_why[why];
          form_detail[why] = detail;
          ++joint_refused;
          best_joint_hold = std::max(best_joint_hold, f->joint_hold_factor);
          continue;
        }
        if (!SpringsFitRule(hand, fingers, request.springs, object.mass.mass_kg,
                            planner.friction(), *f, &why, &detail)) {
          last_why = why + " (" + detail + ")";
          ++planner.rejections()[why];
          ++form_why[why];
          form_detail[why] = detail;
          if (springs_refused++ == 0) springs_refusal = detail;
          continue;
        }
        if (!arm_reaches(*f)) {
          // Fingers opened in joint space can make another placement of the hand the best
          // (Check) and the arm may not get there: the candidate again with the back-offs
          // along the normals only.
          if (std::none_of(f->tilt_deg.begin(), f->tilt_deg.end(),
                           [](double t) { return t < 0.0; }))
            continue;
          planner.set_open_in_joint_space(false);
          --transit_failures;  // one failure per candidate counts towards the limit
          f = planner.Check(*c, fingers, R_HG, &why, &detail, &placements);
          planner.set_open_in_joint_space(request.open_in_joint_space);
          if (!f || !arm_reaches(*f)) continue;
          // The same contacts: the joint hold as above, on the re-checked placement.
          if (!JointHoldRule(hand, fingers, object.mass.mass_kg, planner.friction(),
                             planner.com_W(), &*f, &why, &detail) ||
              !SpringsFitRule(hand, fingers, request.springs, object.mass.mass_kg,
                              planner.friction(), *f, &why, &detail)) {
            continue;
          }
        }
        feasible.push_back(std::move(*f));
        ++primary_feasible;
        // The same contacts with the hand pitched otherwise (the contacts do not depend on
        // it): the pitch whose workspace placements predict the longest fingertip travel, when
        // that beats this grasp's predicted tolerance by a voxel, is checked too and compared
        // with the others (the preshape opens widest there).
        if (!request.placement.pitch_rad) {
          const Feasible& base = feasible.back();
          double best_travel = PredictedTolerance(base) + kVoxel_m;
          std::optional<Candidate> sibling;
          for (int k = -12; k <= 12; ++k) {
            Candidate t = base.c;
            t.pitch_rad = 5.0 * k * kDeg;
            if (std::abs(t.pitch_rad - base.c.pitch_rad) < 1e-9) continue;
            const double travel = planner.MaxTravel(t, fingers, R_HG);
            if (travel > best_travel + 1e-9) {
              best_travel = travel;
              sibling = t;
            }
          }
          if (sibling) {
            const std::vector<Placement> sp = planner.Placements(*sibling, fingers, R_HG);
            std::string swhy, sdetail;
            std::optional<Feasible> g =
                planner.Check(*sibling, fingers, R_HG, &swhy, &sdetail, &sp);
            if (g &&
                JointHoldRule(hand, fingers, object.mass.mass_kg, planner.friction(),
                              planner.com_W(), &*g, &swhy, &sdetail) &&
                SpringsFitRule(hand, fingers, request.springs, object.mass.mass_kg,
                               planner.friction(), *g, &swhy, &sdetail) &&
                arm_reaches(*g)) {
              feasible.push_back(std::move(*g));
            }
          }
        }
        if (primary_feasible >= request.feasible_candidates_compared) break;
      }
      const std::string line =
          std::to_string(n) + "-finger " + approach + ": " + std::to_string(candidates.size()) +
          " candidates, " +
          std::to_string(std::min<int>(checked, static_cast<int>(candidates.size()))) +
          " checked, " + std::to_string(feasible.size()) + " feasible";
      if (feasible.empty()) {
        std::string rule = std::to_string(n) + "-finger " + approach + ": ";
        if (candidates.empty()) {
          rule += "no candidates: ";
          if (planner.lines() == 0) {
            rule +=
                "no pinch line up to the opening less the back-offs within the friction "
                "cone";
          } else if (planner.reach_rejected() > 0) {
            rule += std::to_string(planner.reach_rejected()) +
                    " pinch candidates with touch points farther apart than the fingers reach "
                    "(nearest miss " +
                    Mm(planner.reach_miss_m()) + " mm)";
          } else {
            rule +=
                "no contacts in force closure with the fingertip spheres clear of the "
                "surface and the table";
          }
          if (planner.unsupported() > 0) {
            rule += " (" + std::to_string(planner.unsupported()) +
                    " x a fingertip's face too short above its contact: after a " +
                    Mm(planner.sag_allowance_m()) + " mm sag in the lift its normal tilts up to " +
                    Num(planner.unsupported_tilt_rad() / kDeg, "%.0f") +
                    " deg, past the friction cone over the safety factor)";
          }
          if (!result.finger_form.part_grasp) rule += "; none about the centroid axis either";
        } else {
          rule += std::to_string(candidates.size()) + " candidates (" +
                  std::to_string(axis.size()) + " about the centroid axis, " +
                  std::to_string(local.size()) + " from pinch lines" +
                  (centre_account ? ", " + std::to_string(centre.size()) +
                                        " through the centre of mass"
                                  : std::string()) +
                  "), " +
                  std::to_string(std::min<int>(checked, static_cast<int>(candidates.size()))) +
                  " checked, 0 feasible";
          const auto top =
              std::max_element(form_why.begin(), form_why.end(),
                               [](const auto& a, const auto& b) { return a.second < b.second; });
          if (top != form_why.end()) {
            rule += "; most often: " + top->first + " (" + std::to_string(top->second) + " x)";
            const auto d = form_detail.find(top->first);
            if (d != form_detail.end()) rule += ", e.g. " + d->second;
          }
          if (pinch_refused > 0) {
            rule += "; " + std::to_string(pinch_refused) + " x " + kPinchMarginRule +
                    ", the nearest: " + pinch_best_detail;
          }
        }
        if (centre_account) {
          const std::string account = CentreAccountText(*centre_account, centre.size(),
                                                        why_before_centre, form_why);
          rule += "; " + account;
          centre_notes += (centre_notes.empty() ? "" : "; ") + std::to_string(n) + "-finger " +
                          approach + " " + account;
        }
        result.form_rejections.push_back(rule);
      }
      tried += (tried.empty() ? "" : "; ") + line;
      form_tried += (form_tried.empty() ? "" : "; ") + line;
      if (!feasible.empty()) {
        double best_rank = 0.0;
        for (const Feasible& f : feasible) best_rank = std::max(best_rank, f.c.rank);
        for (Feasible& f : feasible) {
          // The tolerance the geometry predicts: the object's position error the fingertips
          // accommodate along their paths is at most how far each starts from its contact
          // (the smallest back-off) and at most the cage's smallest shift before a preshape
          // fingertip is met during the arm's approach.
          f.predicted_tolerance_m = PredictedTolerance(f);
          f.score =
              (best_rank > 0 ? f.c.rank / best_rank : 0.0) + f.predicted_tolerance_m / kCageScale_m;
        }
        std::stable_sort(feasible.begin(), feasible.end(),
                         [](const Feasible& a, const Feasible& b) { return a.score > b.score; });
        chosen = feasible.front();
        chosen_fingers = fingers;
        break;
      }
      if (planner.TimedOut()) break;
    }
    if (chosen || planner.TimedOut()) break;
    // This form gave no plan: say so, with its most frequent rejection.
    std::string top_why;
    int top_count = 0;
    for (const auto& [why, count] : planner.rejections()) {
      const auto it = rejections_before.find(why);
      const int here = count - (it == rejections_before.end() ? 0 : it->second);
      if (here > top_count) {
        top_count = here;
        top_why = why;
      }
    }
    failed_forms.emplace_back(n, form_tried.empty() ? std::string("no candidates") : form_tried);
    if (top_count > 0) {
      failed_forms.back().second +=
          "; most often: " + top_why + " (" + std::to_string(top_count) + " x)";
    }
  }
  for (const auto& [count, why] : failed_forms) {
    result.fallbacks.push_back(std::to_string(count) + "-finger form: no reachable grasp (" + why +
                               ")");
  }
  result.candidates_generated = planner.generated();
  result.candidates_checked = planner.checked();
  result.collision_samples = planner.samples();
  for (const auto& [why, count] : planner.rejections()) result.rejections.emplace_back(why, count);
  std::stable_sort(result.rejections.begin(), result.rejections.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  if (!chosen) {
    if (planner.TimedOut()) {
      std::string heavy;
      if (springs_refused > 0) {
        heavy = "; " + std::to_string(springs_refused) +
                " reachable grasps the joint torque limits hold had thumb springs that do not fit "
                "the fingertip force limits (the first: " + springs_refusal + ")";
      }
      if (joint_refused > 0) {
        heavy += "; " + std::to_string(joint_refused) +
                 " reachable grasps refused by the fingertips' joint torque limits (at most " +
                 Num(best_joint_hold, "%.2f") + " x the weight)";
      }
      return finish(PlanStatus::kTimeout, "timeout after " + Num(request.timeout_s) + " s (" +
                                              tried + "); last rejection: " + last_why + heavy);
    }
    if (!start_pose_blocked.empty()) {
      return finish(PlanStatus::kNoArmPath,
                    "no collision-free arm transit from the start pose: " + start_pose_blocked);
    }
    if (springs_refused > 0) {
      return finish(PlanStatus::kObjectTooHeavy,
                    "object too heavy for the thumb springs: " + std::to_string(springs_refused) +
                        " reachable grasps the joint torque limits hold, none whose springs fit "
                        "the fingertip force limits (the first: " +
                        springs_refusal + "; " + tried + ")" +
                        (joint_refused > 0
                             ? "; " + std::to_string(joint_refused) +
                                   " more refused by the fingertips' joint torque limits (at "
                                   "most " +
                                   Num(best_joint_hold, "%.2f") + " x the weight)"
                             : std::string()));
    }
    if (joint_refused > 0) {
      return finish(PlanStatus::kObjectTooHeavy,
                    "object too heavy: " + std::to_string(joint_refused) +
                        " reachable grasps, the fingertips' joint torque limits hold at most " +
                        Num(best_joint_hold, "%.2f") + " x the weight at their contacts (" +
                        tried + "); last rejection: " + last_why +
                        (centre_notes.empty() ? "" : "; " + centre_notes));
    }
    // A vessel wider than the opening whose only parts that fit are its walls: whether any
    // pinch of them can hold it at all (planner/wall_pinch.h), the reason when none can.
    if (result.finger_form.part_grasp && planner.friction() > 0.0) {
      double r_max = 0.0;
      for (const model::Finger& finger : hand.fingers()) {
        r_max = std::max(r_max, finger.sphere_radius_m);
      }
      WallPinchQuery wq;
      wq.max_thickness_m =
          (2 * r_max + request.springs.collision_margin_m) / planner.friction();
      wq.max_normal_force_N = result.finger_form.max_fingertip_force_N;
      wq.friction = planner.friction();
      wq.weight_N = object.mass.mass_kg * model::kStandardGravity_m_per_s2;
      const std::string wall = DescribeWallPinchRefusal(BoundWallPinchHold(*geometry, wq), wq);
      if (!wall.empty()) {
        return finish(PlanStatus::kNoReachableGrasp, "no reachable grasp: " + wall + " (" +
                                                         tried + "); last rejection: " + last_why);
      }
    }
    return finish(PlanStatus::kNoReachableGrasp,
                  "no reachable grasp (" + tried + "); last rejection: " + last_why +
                      (centre_notes.empty() ? "" : "; " + centre_notes));
  }

  // ------------------------------------------------------------------------------ the plan
  const Feasible& f = *chosen;
  const std::vector<int>& fingers = chosen_fingers;
  const int n = static_cast<int>(fingers.size());
  const Isometry3d X_HW = f.X_WH.inverse();
  model::HandKinematics kin(hand);
  kin.Update(f.q_touch);
  model::GraspPlan plan;
  plan.planner_version = request.planner_version;
  plan.hand = {request.hand_asset.name.empty() ? hand.name() : request.hand_asset.name,
               request.hand_asset.sha256.empty() ? HashHand(hand) : request.hand_asset.sha256};
  plan.object = {
      request.object_asset.name.empty() ? object.name : request.object_asset.name,
      request.object_asset.sha256.empty() ? HashMesh(object.mesh) : request.object_asset.sha256};
  plan.X_HO = X_HW * planner.X_WO();
  plan.approach = f.c.approach;
  plan.arm.X_WH_grasp = f.X_WH;
  plan.arm.approach_direction_W = f.c.R_WG.col(2);
  plan.arm.approach_distance_m = request.arm_approach_distance_m;
  plan.arm.approach_duration_s = request.arm_approach_duration_s;
  plan.arm.lift_height_m = 0.05;
  plan.arm.lift_duration_s = 0.5;
  plan.arm.hold_duration_s = 1.0;
  std::vector<ContactPoint> contacts;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    model::PlannedFinger pf;
    pf.name = hand.fingers()[static_cast<std::size_t>(fingers[ii])].name;
    pf.contact_point_H_m = X_HW * f.c.contact_W[ii];
    pf.contact_normal_H = -(X_HW.linear() * f.c.normal_out_W[ii]).normalized();
    pf.approach_path = f.paths.paths[ii];
    contacts.push_back(
        {f.c.contact_W[ii], -f.c.normal_out_W[ii], (-f.c.normal_out_W[ii]).unitOrthogonal()});
    plan.fingers.push_back(std::move(pf));
  }
  for (int k = 0; k < hand.num_coordinates(); ++k) {
    plan.preshape.emplace_back(
        hand.coordinate_joint(k).name,
        std::clamp(f.q_pre[k], hand.lower_limits()[k], hand.upper_limits()[k]));
  }
  // Springs.
  // The grip's safety factor stays the requested one (a design margin, 2 by default: no source
  // gives it) for the springs; the margin the joints have at these contacts (JointHoldRule, at
  // least 1) is stated beside it when it is less. (Lowering the springs' factor to it, tried:
  // the Allegro mustard bottle dropped where the full grip, its drives saturating, lifted.)
  const SpringRequest& sr = request.springs;
  std::string safety_note;
  if (f.joint_hold_factor < sr.grip_safety_factor) {
    safety_note = "; the fingertips' joint torque limits hold " + Num(f.joint_hold_factor, "%.2f") +
                  " x the weight at these contacts (of the grip's safety factor " +
                  Num(sr.grip_safety_factor) + ")";
  }
  result.grip_force_N = CalcGripForce(sr, n, planner.friction(), object.mass.mass_kg);
  // The hold rule at the planned contacts (springs.h CalcHoldGripForce): fingers whose spring
  // line leaves their friction cone slide and hold nothing, so the others must squeeze harder.
  std::string hold_note;
  {
    std::vector<Vector3d> centres, normals_in;
    for (int i = 0; i < n; ++i) {
      centres.push_back(f.c.touch_W[static_cast<std::size_t>(i)]);
      normals_in.push_back(-f.c.normal_out_W[static_cast<std::size_t>(i)]);
    }
    try {
      const double hold = CalcHoldGripForce(sr, centres, normals_in, Vector3d::UnitZ(),
                                            planner.friction(), object.mass.mass_kg);
      if (hold > result.grip_force_N) {
        hold_note = " (raised from " + Num(result.grip_force_N) +
                    " N by the friction-cone hold rule at these contacts)";
        result.grip_force_N = hold;
      }
    } catch (const std::invalid_argument& e) {
      hold_note = std::string(" (the friction-cone hold rule finds no hold at these contacts: ") +
                  e.what() + ")";
    }
  }
  // Thumb springs designed for the tolerated errors (springs.h ChooseThumbStiffness): the
  // stiffness from the grip force and the squeeze bound, the rest lengths with margin for the
  // chords the object's shifts produce (CalcMarginRestLengths' model on the mesh's signed
  // distance), the damping following K within the sampled loop's bounds.
  const Matrix3d R_HW = X_HW.linear();
  std::vector<std::vector<Vector3d>> sphere_paths;
  std::vector<double> radii;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    std::vector<Vector3d> path;
    for (const model::PathPoint& pp : plan.fingers[ii].approach_path) path.push_back(pp.p_H_m);
    sphere_paths.push_back(std::move(path));
    radii.push_back(hand.fingers()[static_cast<std::size_t>(fingers[ii])].sphere_radius_m);
  }
  std::vector<double> dists;
  std::vector<int> others;
  std::vector<Vector3d> units;
  for (int i = 1; i < n; ++i) {
    // The planned touch points (the IK reaches them within ik_tolerance_m).
    const Vector3d x1 = X_HW * f.c.touch_W[0], xi = X_HW * f.c.touch_W[static_cast<std::size_t>(i)];
    const double dist = (x1 - xi).norm();
    dists.push_back(dist);
    others.push_back(fingers[static_cast<std::size_t>(i)]);
    units.push_back((x1 - xi) / dist);
  }
  const SpringBodies bodies = CalcSpringBodies(kin, fingers[0], others, units);
  // The object's signed distance in H from the mesh (ObjectGeometry's AABB tree and
  // pseudo-normals), the plan's pose of the object.
  const Isometry3d X_OH = plan.X_HO.inverse();
  const ObjectGeometry& geom = *geometry;
  const ObjectDistance distance = [&geom, X_OH](const Vector3d& p_H) {
    return geom.FindClosestPoint(X_OH * p_H).signed_distance_m;
  };
  // The tolerated errors: the cage in horizontal directions (SpringRequest::margin_*).
  const int margin_directions = sr.margin_directions, margin_rings = sr.margin_rings;
  const double max_shift_m = sr.max_margin_shift_m;
  MarginChords chords;
  std::string margin_note;
  double force_cap = std::numeric_limits<double>::infinity();
  for (double lim : bodies.finger_force_limit_N) force_cap = std::min(force_cap, lim);
  try {
    if (!sr.margin_rest_lengths) throw std::invalid_argument("not requested");
    const std::vector<Vector3d> errors =
        ToleratedErrors(sphere_paths, radii, distance, R_HW * Vector3d::UnitX(),
                        R_HW * Vector3d::UnitY(), max_shift_m, margin_directions, margin_rings);
    chords = CalcMarginChords(sr, sphere_paths, radii, distance, errors, R_HW * Vector3d::UnitZ(),
                              planner.friction(), object.mass.mass_kg,
                              std::isfinite(force_cap) ? force_cap : 1e9);
    // The plan's grip force stays the larger of the two hold rules (CalcGripForce's count, the
    // friction cone at the planned contacts): the model's own force at e = 0 is raised to it.
    chords.planned_force_N = std::max(chords.planned_force_N, result.grip_force_N);
  } catch (const std::invalid_argument& e) {
    // No margin model at this grasp (e.g. the hold rule on the mesh finds no hold within the
    // force limits): the planned chords alone, with the plan's grip force.
    chords = MarginChords{};
    chords.planned_chord_m = dists;
    chords.planned_force_N = result.grip_force_N;
    for (int i = 1; i < n; ++i) chords.contact_radius_sum_m.push_back(radii[0] + radii[i]);
    margin_note = sr.margin_rest_lengths
                      ? std::string(" (no rest-length margin: ") + e.what() + ")"
                      : std::string(" (margin not requested: the planned chords alone)");
  }
  const StiffnessChoice stiffness = ChooseThumbStiffness(sr, chords, bodies);
  if (!stiffness.ok) {
    result.plan.reset();
    return finish(PlanStatus::kObjectTooHeavy,
                  "object too heavy for the thumb springs: " + stiffness.why + hold_note +
                      safety_note);
  }
  const double K = stiffness.stiffness_N_per_m;
  result.grip_force_N = stiffness.rest.planned_grip_force_N;
  // The springs' squeeze and the weight at once within the joint limits (lift_hold.h). Refused
  // when both bounds fail: the squeeze as designed leaves the joints short of the weight with
  // its moment (the pessimistic bound: every contact keeps its squeeze), and no squeeze lets
  // them hold the grip's safety factor times it (the optimistic one: the best normal forces,
  // CalcJointLimitedHoldFactor with the moment). Measured: the DLR/HIT II bleach (0.18, 1.09:
  // dropped by both controllers at the designed squeeze and at 0.5-0.7 of it); an Allegro
  // 85 mm box at 0.89 with 2.80 lifts (the normal forces relax from the squeeze as the drives
  // saturate), so the pessimistic bound alone is not a refusal. A squeeze beyond the joint
  // limits saturates the drives, and what presses is not the designed grip: not judged here
  // (such grasps of the YCB mustard bottle and a heavy narrow box lift).
  {
    std::vector<Vector3d> normals_in;
    for (const Vector3d& no : f.c.normal_out_W) normals_in.push_back(-no);
    const double weight_N = object.mass.mass_kg * model::kStandardGravity_m_per_s2;
    const Vector3d com_W = planner.X_WO() * geometry->principal_axes().p_OCm_m;
    std::vector<double> squeeze;
    const LiftHoldResult lift =
        CalcPlanLiftHold(kin, fingers, f.X_WH.linear(), f.c.touch_W, f.c.contact_W, normals_in,
                         stiffness.rest.planned_force_N, com_W, weight_N, planner.friction(),
                         &squeeze);
    const double any_squeeze =
        lift.squeeze_feasible && lift.factor < 1.0
            ? CalcJointLimitedHoldFactor(kin, fingers, f.X_WH.linear(), f.c.contact_W,
                                         normals_in, com_W, weight_N, planner.friction(), true)
                  .factor
            : std::numeric_limits<double>::infinity();
    if (any_squeeze < sr.grip_safety_factor) {
      std::ostringstream o;
      o << "object too heavy: the springs' squeeze (";
      for (int i = 0; i < n; ++i) {
        o << (i > 0 ? ", " : "") << hand.fingers()[static_cast<std::size_t>(fingers[i])].name
          << " " << Num(squeeze[static_cast<std::size_t>(i)]) << " N";
      }
      o << " normal) leaves the fingertips' joint torque limits at most "
        << Num(lift.factor, "%.2f") << " x the weight " << Num(weight_N) << " N with its moment about the centre of mass "
        << "in the lift (mu " << Num(planner.friction()) << "), and at any squeeze at most "
        << Num(any_squeeze, "%.2f") << " x, short of the grip's safety factor "
        << Num(sr.grip_safety_factor) << ", at the chosen " << n << "-finger grasp";
      result.plan.reset();
      return finish(PlanStatus::kObjectTooHeavy, o.str());
    }
  }
  std::ostringstream springs;
  for (int i = 1; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i - 1);
    const int fi = fingers[static_cast<std::size_t>(i)];
    const double m_eff = bodies.reduced_mass_kg[ii];
    const double D = stiffness.damping_N_s_per_m[ii];
    const double rest = stiffness.rest.rest_length_m[ii];
    // Bumpless engagement at the planned fingertip speed: when phase 4 starts the free fingers
    // go on closing at the speed of their phase-1 paths instead of being pulled by K times the
    // whole remaining stretch (about 15 N from a wide preshape), which yanks the finger in
    // contact and pushes a light object over.
    plan.thumb_springs.push_back({hand.fingers()[static_cast<std::size_t>(fi)].name, rest, K, D,
                                  request.fingertip_paths.max_speed_m_per_s});
    result.effective_mass_kg.push_back(m_eff);
    result.thumb_damping_ratio.push_back(CalcDampingRatio(D, K, m_eff));
    springs << (i > 1 ? "; " : "") << "thumb-" << hand.fingers()[static_cast<std::size_t>(fi)].name
            << " " << Mm(dists[ii]) << " mm at contact (down to " << Mm(stiffness.rest.min_chord_m[ii])
            << " mm over the counted errors), rest " << Mm(rest) << " mm, "
            << Num(stiffness.rest.planned_force_N[ii]) << " N at the planned chord (fingertip limit "
            << Num(bodies.finger_force_limit_N[ii]) << " N), D " << Num(D)
            << " N s/m = " << Num(result.thumb_damping_ratio.back()) << " x critical for m_eff "
            << Num(m_eff * 1000) << " g";
  }
  springs << "; rest lengths with margin at " << stiffness.rest.errors_counted << " of "
          << chords.errors_given << " tolerated object shifts (cage in " << margin_directions
          << " directions x " << margin_rings << " rings, each rest length the smallest chord "
          << "less the force the hold rule needs there, at least " << Num(sr.min_grip_force_N)
          << " N, over K)" << margin_note << ". Stiffness: " << stiffness.why
          << ". The thumb pushes with " << Num(stiffness.thumb_push_N)
          << " N (the sum of the spring pulls), its fingertip force limit along it "
          << Num(stiffness.thumb_force_limit_N) << " N";
  if (stiffness.thumb_push_N > stiffness.thumb_force_limit_N) {
    springs << ": its drives saturate, and the hold's safety factor is "
            << Num(stiffness.grip_safety_factor * stiffness.thumb_force_limit_N /
                   stiffness.thumb_push_N)
            << " instead of " << Num(stiffness.grip_safety_factor);
  }
  std::ostringstream collision;
  for (int i = 1; i + 1 < n; ++i) {
    const int fa = fingers[static_cast<std::size_t>(i)],
              fb = fingers[static_cast<std::size_t>(i + 1)];
    const double r = std::max(hand.fingers()[static_cast<std::size_t>(fa)].sphere_radius_m,
                              hand.fingers()[static_cast<std::size_t>(fb)].sphere_radius_m);
    const double safe = 2 * r + sr.collision_margin_m;
    const Vector3d v = kin.p_HS(fa) - kin.p_HS(fb);
    const double K = sr.collision_stiffness_N_per_m;
    double D = sr.collision_damping_N_s_per_m;
    if (sr.collision_damping_ratio) {
      const Vector3d u = v.normalized();
      const double m_eff =
          1.0 / (1.0 / CalcEffectiveMass(kin, fa, u) + 1.0 / CalcEffectiveMass(kin, fb, u));
      D = CalcDamping(*sr.collision_damping_ratio, K, m_eff);
    }
    plan.collision_springs.push_back({hand.fingers()[static_cast<std::size_t>(fa)].name,
                                      hand.fingers()[static_cast<std::size_t>(fb)].name, safe, K,
                                      D});
    collision << (i > 1 ? "; " : "") << plan.collision_springs.back().finger_a << "-"
              << plan.collision_springs.back().finger_b << " " << Mm(v.norm())
              << " mm apart at contact"
              << (v.norm() < safe ? " (inside l_safe: the spring pushes them apart there)" : "");
  }
  const SensingChoice sensing = ResolveSensing(sr, hand);  // the request's, else the hand traits'
  const bool sensor = sensing.kind == TorqueSensing::kJointTorqueSensor;
  // σ_f: the joint torque sensors' noise after the momentum observer's low-pass
  // (CalcFilteredNoise, 5 σ_f: springs.h); an external-torque estimate's own noise as it is.
  const double noise = sensor ? CalcFilteredNoise(sensing.noise_N_m, sr.contact_filter_cutoff_Hz,
                                                  sr.control_period_s, true)
                              : sensing.noise_N_m;
  plan.contact_detection = {sr.threshold_sigmas * noise, sr.contact_filter_cutoff_Hz, 0.005};
  double m_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto& path = plan.fingers[static_cast<std::size_t>(i)].approach_path;
    Vector3d u = path.back().p_H_m - path.front().p_H_m;
    u = u.norm() > 1e-9 ? Vector3d(u.normalized()) : Vector3d::UnitZ();
    m_sum += CalcEffectiveMass(kin, fingers[static_cast<std::size_t>(i)], u);
  }
  const double m_tip = m_sum / n;
  plan.impedance = {sr.impedance_stiffness_N_per_m,
                    CalcDamping(sr.impedance_damping_ratio, sr.impedance_stiffness_N_per_m, m_tip)};
  // Eq. 11 needs the measured joint torque: without torque sensors k_τ = 1 (no feedback).
  plan.torque_feedback = {sensor ? 1.5 : 1.0};
  plan.completion = {0.005, 0.2};
  QualityConfig qc;
  qc.friction = planner.friction();
  qc.torque_scale_m = geometry->torque_scale_m();
  qc.center_of_mass_m = planner.X_WO() * geometry->principal_axes().p_OCm_m;
  const GraspQuality quality = CalcGraspQuality(contacts, qc);
  plan.quality = {quality.epsilon, quality.volume, quality.force_closure, quality.convention};

  std::ostringstream why;
  why << n << "-finger precision grasp from " << (f.c.approach == "top" ? "above" : "the side")
      << " of '" << object.name << "'. Finger form: " << result.finger_form.reason << ". ";
  for (const std::string& fallback : result.fallbacks) why << fallback << "; ";
  if (!result.fallbacks.empty()) why << "fell back to " << n << " fingers. ";
  if (f.c.local) {
    why << "Contacts on a pinch line of the mesh " << Mm(f.c.line_width_m)
        << " mm wide (within the friction cone at both ends), thumb-finger axis at yaw "
        << Num(f.c.yaw_rad / kDeg, "%.0f") << " deg, " << Mm(f.c.height_m)
        << " mm above the table, approach tilted " << Num(f.c.tilt_deg, "%.0f")
        << " deg from straight down, hand turned " << Num(f.c.hand_yaw_rad / kDeg, "%.0f")
        << " deg about the approach and pitched " << Num(f.c.pitch_rad / kDeg, "%.0f")
        << " deg about the grasp frame's y (the best supported by the sampled thumb-to-finger "
           "displacements)";
    if (n > 2) why << ", fingers side by side " << Mm(f.c.spread) << " mm apart";
  } else {
    why << "Contacts by ray casting on the mesh, "
        << (f.c.approach == "top" ? "at yaw " : "approach yaw ") << Num(f.c.yaw_rad / kDeg, "%.0f")
        << " deg, " << Mm(f.c.height_m) << " mm above the table, "
        << "hand pitched " << Num(f.c.pitch_rad / kDeg, "%.0f") << " deg about the grasp frame's y";
  }
  if (f.c.rolled) {
    why << ", grasp frame rolled 180 deg about the approach (the fingers stacked downwards, the "
           "unused ones and the palm beyond them above the grasp)";
  }
  if (n > 2 && !f.c.local) {
    why << (f.c.approach == "top" ? ", fingers +-" : ", fingers stacked ")
        << (f.c.approach == "top"
                ? Num(f.c.spread / kDeg * (n > 3 ? 1.5 : 1.0), "%.0f") + " deg about the axis"
                : Mm(f.c.spread) + " mm apart");
  }
  why << "; epsilon " << Num(quality.epsilon) << " (" << quality.convention << ")";
  if (n == 2)
    why << ", antipodality " << Num(f.c.antipodality)
        << " (2 contacts cannot resist torque about their line)";
  why << ". Chosen of " << result.candidates_checked
      << " checked candidates by epsilon and the cage "
      << "tolerance: the object may shift " << Mm(f.cage_min_m)
      << " mm (worst of 8 directions, mean " << Mm(f.cage_mean_m)
      << " mm) before it meets a preshaped fingertip during the approach. ";
  why << "IK residual " << Num(f.ik_residual_m * 1000, "%.2g") << " mm; preshape clearance "
      << Mm(request.preshape_clearance_m) << " mm requested, fingertips start";
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    why << (i > 0 ? "," : "") << " " << plan.fingers[ii].name << " " << Mm(f.back_off_m[ii])
        << " mm";
    if (f.tilt_deg[ii] < 0.0)
      why << " opened in joint space";
    else if (f.tilt_deg[ii] != 0.0)
      why << " at " << Num(f.tilt_deg[ii], "%.0f") << " deg to the palm";
    else
      why << " along the normal";
    if (!f.back_off_limit[ii].empty()) why << " (limited by " << f.back_off_limit[ii] << ")";
  }
  why << " from their contacts; finger-finger clearance "
      << Mm(f.finger_clearance_m) << " mm; opening " << Mm(f.opening_m) << " mm, clearance "
      << Mm(f.clearance_m) << " mm (FCL, arm approach " << Mm(request.arm_approach_distance_m)
      << " mm checked); "
      << "fingertip paths: ";
  if (f.paths.direct && !f.paths.straight) {
    // PlanFingertipApproach's given joint paths are the joint-space openings reversed.
    std::string opened, lines;
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      std::string& list = f.opening_paths[ii].empty() ? lines : opened;
      list += (list.empty() ? "" : ", ") + plan.fingers[ii].name;
    }
    why << "the joint-space openings reversed for " << opened
        << (lines.empty() ? "" : ", straight lines for " + lines);
  } else {
    why << f.paths.message;
  }
  why << ", " << Num(f.paths.duration_s) << " s. ";
  if (!f.parked.empty()) {
    why << "Parked:";
    for (const std::string& p : f.parked) why << " " << p;
    why << ". ";
  }
  why << "Springs: grip force " << Num(result.grip_force_N) << " N per thumb spring" << hold_note
      << safety_note
      << " (K " << Num(K) << " N/m, squeeze " << Mm(result.grip_force_N / K)
      << " mm at the planned chord without margin): " << springs.str();
  if (n > 2) {
    why << ". Collision springs K " << Num(sr.collision_stiffness_N_per_m)
        << " N/m, l_safe = 2 r + " << Mm(sr.collision_margin_m) << " mm: " << collision.str();
  }
  why << ". Torque sensing: " << ToString(sensing.kind) << "; contact threshold "
      << Num(plan.contact_detection.threshold_N_m) << " N m = " << Num(sr.threshold_sigmas)
      << " x sigma " << Num(noise) << " N m"
      << (sensor ? " (joint torque sensor noise " + Num(sensing.noise_N_m) + " N m after the " +
                       Num(sr.contact_filter_cutoff_Hz) + " Hz low-pass of the momentum observer)"
                 : std::string(" (external-torque estimate noise)"))
      << ", torque feedback k_tau " << Num(plan.torque_feedback.k_tau) << "; impedance "
      << Num(plan.impedance.stiffness_N_per_m) << " N/m, D_c "
      << Num(plan.impedance.damping_N_s_per_m) << " N s/m (zeta " << Num(sr.impedance_damping_ratio)
      << ", fingertip mass " << Num(m_tip * 1000) << " g).";
  plan.rationale = why.str();
  model::ValidateGraspPlan(plan, "planner");

  result.plan = std::move(plan);
  result.approach = f.c.approach;
  result.epsilon = quality.epsilon;
  result.ik_residual_m = f.ik_residual_m;
  result.predicted_tolerance_m = PredictedTolerance(f);
  result.placement.contact_height_m = f.c.c_W.z();
  result.placement.pitch_rad = f.c.pitch_rad;
  result.placement.yaw_rad = PlacementYaw(f.c);
  result.placement.standoff_m = (f.c.c_W - f.X_WH.translation()).dot(f.c.R_WG.col(2));
  result.cage_tolerance_m = f.cage_min_m;
  result.mean_cage_tolerance_m = f.cage_mean_m;
  result.preshape_opening_m = f.opening_m;
  result.preshape_hand_clearance_m = f.clearance_m;
  result.fingertip_clearance_m = f.back_off_m;
  result.fingertip_clearance_tilt_deg = f.tilt_deg;
  result.fingertip_clearance_limit = f.back_off_limit;
  result.finger_clearance_m = f.finger_clearance_m;
  result.straight_fingertip_paths = f.paths.straight;
  result.q_contact = f.q_touch;
  result.approach_q_path = f.paths.q_path;
  if (request.plan_arm_transit) {
    // The arm's transit from its start pose to the approach start, the hand in the preshape.
    model::ArmMotion& arm = result.plan->arm;
    Isometry3d X_goal = arm.X_WH_grasp;
    X_goal.translation() -= arm.approach_distance_m * arm.approach_direction_W;
    Isometry3d X_start = X_goal;
    X_start.translation().z() += request.transit_rise_m;
    if (request.arm_start_position_W_m) X_start.translation() = *request.arm_start_position_W_m;
    if (request.arm_start_orientation_W) {
      X_start.linear() = request.arm_start_orientation_W->normalized().toRotationMatrix();
    }
    const HandVector q_pre = f.q_pre.cwiseMax(hand.lower_limits()).cwiseMin(hand.upper_limits());
    const ArmTransit transit = PlanArmTransit(planner.checker(), q_pre, X_start, X_goal,
                                              planner.X_WO(), request.arm_transit);
    result.arm_transit_message = transit.message;
    if (!transit.solved) {
      result.plan.reset();
      return finish(PlanStatus::kNoArmPath,
                    "no collision-free arm transit from the start pose: " + transit.message);
    }
    arm.transit = transit.waypoints;
    result.arm_transit_clearance_m = transit.min_clearance_m;
    result.straight_arm_transit = transit.straight;
    result.plan->rationale += " Arm transit: " + std::to_string(transit.waypoints.size()) +
                              " poses over " + Num(transit.duration_s) + " s, " + transit.message +
                              ", clearance " + Mm(transit.min_clearance_m) + " mm (at least " +
                              Mm(transit.required_clearance_m) + ").";
    model::ValidateGraspPlan(*result.plan, "planner");
  }
  std::string fell_back;
  if (!failed_forms.empty()) {
    fell_back = " (fell back from the " + std::to_string(failed_forms.front().first) +
                "-finger form: no reachable grasp)";
  }
  return finish(PlanStatus::kSolved, std::to_string(n) + "-finger " + f.c.approach + " grasp" +
                                         fell_back + ", epsilon " + Num(quality.epsilon) +
                                         ", cage tolerance " + Mm(f.cage_min_m) + " mm (mean " +
                                         Mm(f.cage_mean_m) + " mm)");
}

}  // namespace vsg::planner
