// The planner's workspace stage (planner/plan_stages.h): fingertip workspaces, the grasp frame,
// the thumb-to-finger opening and reach tables.
#include "planner/plan_internal.h"
#include "planner/plan_stages.h"

namespace vsg::planner::internal {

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

namespace {

constexpr double kReachVoxel_m = 0.008;

std::int64_t CoarseKey(const Vector3d& p) {
  return Workspace::Key(static_cast<int>(std::floor(p.x() / kReachVoxel_m)),
                        static_cast<int>(std::floor(p.y() / kReachVoxel_m)),
                        static_cast<int>(std::floor(p.z() / kReachVoxel_m)));
}

constexpr int kOpeningBinsTheta = 60, kOpeningBinsPhi = 120;  // 3 deg

}  // namespace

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

namespace {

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

}  // namespace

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

}  // namespace vsg::planner::internal
