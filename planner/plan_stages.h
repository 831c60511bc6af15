#pragma once
/// @file
/// The grasp planner's stages (internal: shared by planner/plan*.cc, not installed). PlanGrasp
/// (planner/plan.cc) runs them in order:
///  - the hand's workspace (plan_workspace.cc): fingertip workspaces sampled and voxelised, the
///    grasp frame, the thumb-to-finger opening and reach tables;
///  - the finger form (plan_form.cc): how many fingers, from the object's size and weight;
///  - candidates (plan_candidates.cc): contacts about the centroid axis, on pinch lines and
///    through the centre of mass;
///  - feasibility (plan_feasibility.cc): hand placements in the workspaces, IK, collisions,
///    back-offs, fingertip paths, the cage, and the hold rules;
///  - the search (plan_search.cc): candidates checked per form and approach within budgets,
///    the feasible ones ranked (plan_ranking.cc);
///  - the plan's design (plan_design.cc): springs, collision springs, contact detection and
///    impedance for the chosen grasp;
///  - the rationale (plan_rationale.cc): every refusal and choice in words.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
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

#include "model/format.h"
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
#include "planner/quality.h"
#include "planner/rest_pose.h"
#include "planner/stands.h"
#include "planner/thin_parts.h"
#include "planner/wall_pinch.h"

namespace vsg::planner::internal {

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

inline std::string Mm(double metres) { return model::FormatFixed(metres * 1000.0, 1); }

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
  // The voxel indices Key packed.
  static std::array<int, 3> Indices(std::int64_t key) {
    const std::int64_t m = (1 << 21) - 1;
    return {static_cast<int>((key >> 42) & m) - (1 << 20),
            static_cast<int>((key >> 21) & m) - (1 << 20), static_cast<int>(key & m) - (1 << 20)};
  }
  static Vector3d Centre(std::int64_t key) {
    const std::array<int, 3> c = Indices(key);
    return kVoxel_m * Vector3d(c[0] + 0.5, c[1] + 0.5, c[2] + 0.5);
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
  // Occupied voxels among the 27 around p's: one read of a dense count grid over the occupied
  // voxels' bounding box grown by one voxel (FillDepth). The placement scan reads it for every
  // thumb voxel x finger x travel step (a hash lookup there was 8 % of an Allegro plan, perf,
  // session 18); a fingertip workspace spans about 0.2 m, 50^3 one-byte cells.
  int Count27(const Vector3d& p) const {
    const auto c = Cell(p);
    std::size_t index = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const int i = c[k] - depth_origin[k];
      if (i < 0 || i >= depth_cells[k]) return 0;
      index = index * static_cast<std::size_t>(depth_cells[k]) + static_cast<std::size_t>(i);
    }
    return depth[index];
  }
  std::array<int, 3> depth_origin{0, 0, 0};  // voxel index of the grid's first cell
  std::array<int, 3> depth_cells{0, 0, 0};
  std::vector<std::uint8_t> depth;  // row-major (x slowest); at most 27
  void FillDepth() {
    depth.clear();
    depth_cells = {0, 0, 0};
    if (keys.empty()) return;
    std::array<int, 3> lo = Indices(keys.front()), hi = lo;
    for (std::int64_t key : keys) {
      const auto c = Indices(key);
      for (std::size_t k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], c[k]);
        hi[k] = std::max(hi[k], c[k]);
      }
    }
    std::size_t n = 1;
    for (std::size_t k = 0; k < 3; ++k) {
      depth_origin[k] = lo[k] - 1;
      depth_cells[k] = hi[k] - lo[k] + 3;
      n *= static_cast<std::size_t>(depth_cells[k]);
    }
    depth.assign(n, 0);
    const auto sy = static_cast<std::size_t>(depth_cells[2]);
    const std::size_t sx = static_cast<std::size_t>(depth_cells[1]) * sy;
    for (std::int64_t key : keys) {
      const auto c = Indices(key);
      const std::size_t centre = static_cast<std::size_t>(c[0] - depth_origin[0]) * sx +
                                 static_cast<std::size_t>(c[1] - depth_origin[1]) * sy +
                                 static_cast<std::size_t>(c[2] - depth_origin[2]);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz)
            ++depth[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(centre) +
                                             dx * static_cast<std::ptrdiff_t>(sx) +
                                             dy * static_cast<std::ptrdiff_t>(sy) + dz)];
    }
  }
};

Workspace SampleWorkspace(const model::Hand& hand, model::HandKinematics& kin,
                          const InverseKinematics& ik, int f, const HandVector& q_mid);

// ---------------------------------------------------------------------------------------------

// Grasp frame G of the hand for a finger set, in H: z the palm normal (the mean direction the
// non-thumb fingers extend in, base joint → fingertip sphere, with every coordinate at 0 clamped
// into its limits, i.e. straight), x from the fingers' base joints to the thumb's, perpendicular
// to z. (The workspaces' centroids or a mid configuration do not do: the thumb can cross over
// the fingers there.)
Matrix3d GraspFrameInHand(const model::Hand& hand, const InverseKinematics& ik,
                          const std::vector<int>& fingers);

struct Candidate {
  model::Approach approach{model::Approach::kTop};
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
inline Matrix3d HandInWorld(const Candidate& c, const Matrix3d& R_HG) {
  return c.R_WG * Eigen::AngleAxisd(c.hand_yaw_rad, Vector3d::UnitZ()).toRotationMatrix() *
         Eigen::AngleAxisd(c.pitch_rad, Vector3d::UnitY()).toRotationMatrix() * R_HG.transpose();
}

// Angle wrapped into (−π, π].
inline double WrapAngle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2 * std::numbers::pi : a;
}

// PlacementRequest::yaw_rad of a candidate: the azimuth of x_G (top) or of z_G (side) in W.
inline double PlacementYaw(const Candidate& c) {
  const Vector3d v =
      c.approach == model::Approach::kTop ? Vector3d(c.R_WG.col(0)) : Vector3d(c.R_WG.col(2));
  return std::atan2(v.y(), v.x());
}

// PlacementRequest::standoff_m of a hand placement g (the grasp centre in H) with hand
// orientation R_WH: (c − o_H) · z_G, o_H = c − R_WH g.
inline double Standoff(const Candidate& c, const Matrix3d& R_WH, const Vector3d& g) {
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
  double finger_clearance_m{0.0};  // finger to finger, contacts and preshape
  std::vector<std::string> parked;
  double predicted_tolerance_m{0.0};  // PredictedTolerance
  double score{0.0};
  // CalcJointLimitedHoldFactor at q_touch: the most s × the weight the fingertips' joint
  // torques hold at these contacts (≥ 1 for a feasible grasp).
  double joint_hold_factor{std::numeric_limits<double>::infinity()};
};

// A finger opened in joint space from its contact (Planner::OpenFingerInJointSpace).
struct JointOpening {
  HandVector q;            // the hand with the finger opened
  double back_off_m{0.0};  // fingertip sphere centre to its touch point [m]
  std::string stop;        // what stopped it short of the target, "" if it reached it
  // The opening as the hand moved: q0 (the contact) first, q last, no coordinate of two
  // consecutive ones more than the opening's step apart. Reversed, the finger's approach path.
  std::vector<HandVector> path;
};

// The worst alignment of the thumb-to-finger lines with the inward normals at their ends
// (1: every line along both normals), over the non-thumb contacts, at most 1.
inline double Antipodality(const Candidate& c) {
  double anti = 1.0;
  for (std::size_t i = 1; i < c.contact_W.size(); ++i) {
    const Vector3d line = (c.contact_W[i] - c.contact_W[0]).normalized();
    anti = std::min({anti, -c.normal_out_W[0].dot(line), c.normal_out_W[i].dot(line)});
  }
  return anti;
}

// min(smallest fingertip back-off, smallest cage tolerance) [m].
inline double PredictedTolerance(const Feasible& f) {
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

  std::vector<Candidate> Generate(const std::vector<int>& fingers, model::Approach approach,
                                  const Matrix3d& R_HG);
  // Candidates from the object's pinch lines (set by SetLines), from above, tilted or from the
  // side, for any part of the object whose width fits the opening.
  std::vector<Candidate> GenerateLocal(const std::vector<int>& fingers, model::Approach approach,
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
    int unclosed{0};                   // the contacts not in force closure (epsilon <= 0)
    int beyond_reach{0};               // touch points farther apart than the fingers reach
  };
  // GenerateLocal's candidates (3+ fingers) on the chords through the centre of mass
  // (placement_centre.h) up to max_width_m, the fingertips at rest on the surface
  // (fingertip_touch.h), and what became of them.
  std::vector<Candidate> GenerateCentreOfMass(const std::vector<int>& fingers,
                                              model::Approach approach, const Matrix3d& R_HG,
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
  // The placements before Prioritised (Placements' list unordered).
  std::vector<Placement> WorkspacePlacements(const Candidate& c, const std::vector<int>& fingers,
                                             const Matrix3d& R_HG) const;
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
                                      const Vector3d& out_H, const Vector3d& up_H, double target_m);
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

// The rule PinchKeepsMargin applies (planner/pinch_margin.h), as counted.
inline constexpr const char* kPinchMarginRule =
    "a 2-finger pinch whose line leaves the friction cone over the grip's safety factor at a "
    "contact or after the lift's sag (the object turns about the line)";

// The planner's hold rules for a candidate: "" when it passes, else the rule (a fixed text) and
// in *detail its numbers (plan_feasibility.cc).
// The spring-load rule's text (HoldRule, spring_load.h).
inline constexpr const char* kSpringLoadRule =
    "the springs' pull with each contact's share of the weight leaves a friction cone (the "
    "contact slides in the lift)";
std::string HoldRule(const Candidate& c, const SpringRequest& sr, double mu, double mass_kg,
                     const Vector3d& com_W, std::string* detail, bool spring_load = true);
bool JointHoldRule(const model::Hand& hand, const std::vector<int>& fingers, double mass_kg,
                   double mu, const Vector3d& com_W, Feasible* f, std::string* why,
                   std::string* detail);
bool SpringsFitRule(const model::Hand& hand, const std::vector<int>& fingers,
                    const SpringRequest& sr, double mass_kg, double mu, const Feasible& f,
                    std::string* why, std::string* detail);

// Every finger's workspace, sampled (plan_workspace.cc).
std::vector<Workspace> SampleWorkspaces(const model::Hand& hand);
// The largest fingertip force of finger f at q_mid along its worst direction [N].
double FingertipForceLimit(const model::Hand& hand, model::HandKinematics& kin,
                           const HandVector& q_mid, int f);

// The finger form for the object (plan_form.cc); *lines_out, when given, the pinch lines found.
FingerFormChoice ChooseFingerFormWith(const model::Hand& hand, const model::Object& object,
                                      const ObjectGeometry& geometry, const PlanRequest& request,
                                      const std::vector<Workspace>& workspace,
                                      std::vector<GraspLine>* lines_out = nullptr);

// The account of a form's pass through the centre of mass in words (plan_rationale.cc).
std::string CentreAccountText(const Planner::CentreAccount& a, std::size_t candidates,
                              const std::map<std::string, int>& why_before,
                              const std::map<std::string, int>& why_after);

}  // namespace vsg::planner::internal

namespace vsg::planner::internal {

// ------------------------------------------------------------------------------- the search

// The arm's transit from its start pose (PlanRequest::arm_start_*; unset: transit_rise_m above
// the approach start) to the start of the approach to the grasp pose X_WH_grasp, which the palm
// reaches along approach_W (unit, W) over PlanRequest::arm_approach_distance_m, the hand in the
// preshape q_pre (clamped into the joint limits) (plan_search.cc).
ArmTransit PlanTransitToApproach(Planner& planner, const model::Hand& hand,
                                 const PlanRequest& request, const Isometry3d& X_WH_grasp,
                                 const Vector3d& approach_W, const HandVector& q_pre);

// What one finger form's search from one approach side found (plan_search.cc), for the ranking
// and the words of a refusal.
struct ApproachTally {
  int fingers{0};
  model::Approach approach{model::Approach::kTop};
  std::vector<Feasible> feasible;
  std::size_t candidates{0}, axis{0}, local{0}, centre{0};  // candidates by source
  int checked{0};
  std::map<std::string, int> why;             // rejections by rule
  std::map<std::string, std::string> detail;  // the last numbers per rule
  // The pinch-margin refusals (PinchKeepsMargin) and the one with the smallest angle.
  int pinch_refused{0};
  std::string pinch_best_detail;
  // Candidates refused by the spring-load rule (kSpringLoadRule) in the pass, and whether the
  // feasible grasps are those it refused, checked without it because it refused every one
  // that got that far (kept aside, plan_search.cc).
  int spring_load_refused{0};
  bool spring_load_waived{false};
  // The pass through the centre of mass when it ran, and the rejections before it.
  std::optional<Planner::CentreAccount> centre_account;
  std::map<std::string, int> why_before_centre;
};

// The search over the finger forms (FingerFormChoice::order) and approach sides.
struct SearchOutcome {
  std::optional<Feasible> chosen;
  std::vector<int> chosen_fingers;
  std::string tried;  // "n-finger top: k candidates, c checked, f feasible; …"
  std::string last_why{"no candidate contacts on the surface"};
  // A requested arm start pose that is itself in collision fails every grasp's transit: that
  // is the answer (kNoArmPath), not "no reachable grasp".
  std::string start_pose_blocked;
  // Reachable grasps refused by the joint-torque hold rule (JointHoldRule), and the most any of
  // them held: all refused so, the object is too heavy for the hand where it can reach it.
  int joint_refused{0};
  double best_joint_hold{0.0};
  // Grasps the joints hold whose thumb springs do not fit (SpringsFitRule), and the first's rule.
  int springs_refused{0};
  std::string springs_refusal;
  std::vector<std::pair<int, std::string>> failed_forms;  // finger count, why no plan
  // What the chords through the centre of mass gave, per form and approach that tried them.
  std::string centre_notes;
  // Per form and approach without a feasible grasp: the rule that failed (PlanResult).
  std::vector<std::string> form_rejections;
  // The wall budget ran out in the search whose outcome this is (a deeper search that runs out
  // of it leaves the complete first pass's outcome, not timed out).
  bool timed_out{false};
  // SearchGrasps' deeper search of the (form, approach) pairs whose budget ran out, when it
  // ran: what it searched and what it found (empty: it did not run).
  std::string deeper_search;
};

// Candidates of each form in form.order from each requested side, checked within the budgets
// (PlanRequest::max_checked_candidates …), until a form has feasible grasps: those ranked
// (RankFeasible), the best chosen (plan_search.cc).
SearchOutcome SearchGrasps(Planner& planner, const model::Hand& hand, const model::Object& object,
                           const PlanRequest& request, const FingerFormChoice& form);

// Scores the feasible grasps of one form and approach and sorts them best first
// (plan_ranking.cc): the candidate's rank (ε and the contact geometry) relative to the best,
// plus the tolerance the geometry predicts over kCageScale_m.
void RankFeasible(std::vector<Feasible>* feasible);

// ------------------------------------------------------------------------------ the words

// Why a form and approach gave no feasible grasp (PlanResult::form_rejections).
std::string DescribeApproachRefusal(const ApproachTally& tally, const Planner& planner,
                                    bool part_grasp);
// Why no grasp was found: the status and the message (PlanResult).
std::pair<PlanStatus, std::string> DescribeNoGrasp(const SearchOutcome& search,
                                                   const Planner& planner, const model::Hand& hand,
                                                   const model::Object& object,
                                                   const PlanRequest& request,
                                                   const ObjectGeometry& geometry,
                                                   const FingerFormChoice& form);
// Why an object that does not stand and has no verified rest is refused.
std::string DescribeUnverifiedRest(const RestPose& rest);

}  // namespace vsg::planner::internal

namespace vsg::planner::internal {

// ------------------------------------------------------------------------- the plan's design

// A thumb spring as designed, with the numbers the rationale states.
struct ThumbSpringDesign {
  std::string finger;
  double chord_m{0.0};      // thumb to finger at the planned touch points
  double min_chord_m{0.0};  // the shortest over the counted tolerated errors
  double rest_m{0.0};
  double force_N{0.0};        // at the planned chord
  double force_limit_N{0.0};  // the finger's fingertip force limit along the spring
  double damping_N_s_per_m{0.0};
  double damping_ratio{0.0};
  double effective_mass_kg{0.0};
};

// A collision spring between neighbouring fingers as designed.
struct CollisionSpringDesign {
  std::string finger_a, finger_b;
  double distance_m{0.0};  // sphere centres apart at the contacts
  double safe_m{0.0};      // l_safe
};

// The chosen grasp made a plan (plan_design.cc): the plan's springs, collision springs,
// contact detection, impedance and quality, or the rule that refuses it.
struct PlanDesign {
  bool ok{false};
  PlanStatus status{PlanStatus::kSolved};  // the refusal's status when !ok
  std::string refusal;
  model::GraspPlan plan;  // without rationale and arm transit
  GraspQuality quality;
  double grip_force_N{0.0};  // per thumb spring at the planned chord
  std::vector<ThumbSpringDesign> thumb_springs;
  std::vector<CollisionSpringDesign> collision_springs;
  // For the words: how the grip force was raised, the joints' margin, why no rest-length margin.
  std::string hold_note, safety_note, margin_note;
  std::string search_note;  // SearchOutcome::deeper_search of the chosen grasp
  StiffnessChoice stiffness;
  int errors_given{0};    // tolerated object shifts offered to the rest-length margin
  SensingChoice sensing;  // the request's, else the hand traits'
  double noise_N_m{0.0};  // σ of the contact detector's signal
  double fingertip_mass_kg{0.0};
};

// The plan's record of its hand and mesh when the request names none (SHA-256, hex).
std::string HashHand(const model::Hand& hand);
std::string HashMesh(const model::TriangleMesh& mesh);

PlanDesign DesignPlan(Planner& planner, const model::Hand& hand, const model::Object& object,
                      const PlanRequest& request, const ObjectGeometry& geometry, const Feasible& f,
                      const std::vector<int>& fingers);

// The plan's rationale (plan_rationale.cc): the grasp, how it was chosen, its preshape, paths
// and springs in words.
std::string DescribePlan(const PlanDesign& d, const Feasible& f, const model::Object& object,
                         const PlanRequest& request, const PlanResult& result);
// PlanResult::message of a solved plan.
std::string DescribeSolved(const Feasible& f, int fingers, double epsilon,
                           const SearchOutcome& search);

}  // namespace vsg::planner::internal
