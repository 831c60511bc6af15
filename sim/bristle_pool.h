#pragma once
/// @file
/// Internal to vsgrasp::sim (includes Simbody; compiled as C++17 without NDEBUG, see
/// sim/CMakeLists.txt): the lazy bristle pool of the plant's contact element (sim/plant.h,
/// "Lazy bristle states").

#include <SimTKsimbody.h>

#include <vector>

#include "sim/contact_model.h"

namespace vsg::sim::internal {

/// The friction (bristle) states of the frictional contact pairs, handed out in slots of
/// kBristleStates states from a pool of a fixed size.
///
/// At every tick, before the step, each frictional pair without a slot (ContactPair::z_offset
/// −1) whose group bound and own gap are both below a margin takes a free slot (a free slot
/// holds z = 0); a pair holding one whose group bound or own gap exceeds twice the margin and
/// whose states are all within 1e-12 of 0 gives it back. The margin is 2 mm plus 3 ticks of
/// the two bodies' fastest point speed (|v| + |ω| × reach, over the contact surfaces of the
/// body). States given back that are not exactly 0 must be zeroed by the caller (to_zero()):
/// the pool only reads them.
class BristlePool {
 public:
  /// No pool: every frictional pair holds its own states from the start (or Simbody's contact
  /// is in use). Update() is then a no-op.
  BristlePool() = default;
  /// A pool of `slots` (≥ 1) slots, slot 0 handed out first. body_reach_m, per
  /// MobilizedBodyIndex: how far the body's contact surfaces reach from its origin [m];
  /// control_period_s: one tick (> 0).
  /// @throws std::invalid_argument for a slot count < 1 or a period not > 0.
  BristlePool(int slots, std::vector<double> body_reach_m, double control_period_s);

  /// Whether the pool hands out slots (false: the default-constructed no-pool).
  bool lazy() const { return lazy_; }
  /// Its size [slots] (0 without a pool).
  int slots() const { return slots_; }
  /// Slots held by pairs now.
  int used() const { return slots_ - static_cast<int>(free_.size()); }

  /// One tick's hand-out and, when `release`, take-back over `pairs` (the contact element's:
  /// their z_offset is rewritten) grouped as `groups` (== GroupPairs(pairs)), with X_GB and
  /// V_GB the body poses and spatial velocities (arrays by MobilizedBodyIndex) and z the
  /// bristle states (kBristleStates × slots()). Returns false when a pair within reach finds no
  /// free slot (the pairs before it keep theirs; the caller rebuilds with a larger pool).
  bool Update(const SimTK::Transform* X_GB, const SimTK::SpatialVec* V_GB,
              std::vector<ContactPair>& pairs, const std::vector<PairGroup>& groups,
              const double* z, bool release);
  /// The state offsets of the slots the last Update gave back while their states were not
  /// exactly 0: the caller sets kBristleStates states from each to 0.
  const std::vector<int>& to_zero() const { return to_zero_; }

  /// Continues the run of `old` (a pool of the same or a smaller size over the same pairs):
  /// old's free slots, then this pool's additional ones, old's counters (one growth more when
  /// `grown`) and, when both plants have the contact element (pairs and old_pairs not null),
  /// each pair's slot from old_pairs into pairs.
  /// @throws std::invalid_argument when the pair lists differ in size.
  void Adopt(const BristlePool& old, const std::vector<ContactPair>* old_pairs,
             std::vector<ContactPair>* pairs, bool grown);

  /// Slots handed to pairs coming within reach, so far.
  long assignments() const { return assignments_; }
  /// Most slots held at once.
  int peak_used() const { return peak_used_; }
  /// Times the pool was rebuilt larger (Adopt with grown).
  int growths() const { return growths_; }

 private:
  bool lazy_{false};
  int slots_{0};
  double control_period_s_{0.0};
  std::vector<double> body_reach_m_;
  std::vector<int> free_;      // free slots, the next one handed out last
  std::vector<double> speed_;  // per body: fastest point speed [m/s] (scratch)
  std::vector<int> to_zero_;   // see to_zero()
  long assignments_{0};
  int peak_used_{0};
  int growths_{0};
};

}  // namespace vsg::sim::internal
