// The lazy bristle pool (sim/bristle_pool.h). Compiled as C++17 without NDEBUG (see
// sim/CMakeLists.txt).
#include "sim/bristle_pool.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace vsg::sim::internal {

BristlePool::BristlePool(int slots, std::vector<double> body_reach_m, double control_period_s)
    : lazy_(true),
      slots_(slots),
      control_period_s_(control_period_s),
      body_reach_m_(std::move(body_reach_m)) {
  if (slots < 1) {
    throw std::invalid_argument("bristle pool: slots must be >= 1 (got " + std::to_string(slots) +
                                ")");
  }
  if (!(control_period_s > 0.0)) {
    throw std::invalid_argument("bristle pool: the control period must be > 0");
  }
  for (int k = slots - 1; k >= 0; --k) free_.push_back(k);  // slot 0 first
  speed_.resize(body_reach_m_.size());
  to_zero_.reserve(static_cast<std::size_t>(slots));
}

bool BristlePool::Update(const SimTK::Transform* X_GB, const SimTK::SpatialVec* V_GB,
                         std::vector<ContactPair>& pairs, const std::vector<PairGroup>& groups,
                         const double* z, bool release) {
  to_zero_.clear();
  if (!lazy_) return true;
  for (std::size_t b = 0; b < body_reach_m_.size(); ++b) {
    speed_[b] = V_GB[b][1].norm() + V_GB[b][0].norm() * body_reach_m_[b];
  }
  const double dt = control_period_s_;
  for (const PairGroup& grp : groups) {
    const double group_gap = GroupGap(X_GB, grp);
    for (int i : grp.pairs) {
      ContactPair& p = pairs[i];
      if (!(p.mu > 0.0)) continue;
      // Reach within the next tick: 2 mm plus 3 ticks at the fastest point speed of both bodies.
      const double margin = 2e-3 + 3.0 * dt * (speed_[p.body1] + speed_[p.body2]);
      if (p.z_offset < 0) {
        if (group_gap >= margin || PairGap(X_GB, p) >= margin) continue;
        if (free_.empty()) return false;
        p.z_offset = kBristleStates * free_.back();  // a free slot holds z = 0
        free_.pop_back();
        ++assignments_;
      } else if (release && (group_gap > 2.0 * margin || PairGap(X_GB, p) > 2.0 * margin)) {
        double z_max = 0.0;
        for (int k = 0; k < kBristleStates; ++k) {
          z_max = std::max(z_max, std::abs(z[p.z_offset + k]));
        }
        if (z_max > 1e-12) continue;  // still relaxing
        // A free slot holds exactly 0 (the next pair to take it starts unstretched).
        if (z_max > 0.0) to_zero_.push_back(p.z_offset);
        free_.push_back(p.z_offset / kBristleStates);
        p.z_offset = -1;
      }
    }
  }
  peak_used_ = std::max(peak_used_, used());
  return true;
}

void BristlePool::Adopt(const BristlePool& old, const std::vector<ContactPair>* old_pairs,
                        std::vector<ContactPair>* pairs, bool grown) {
  if (pairs != nullptr && old_pairs != nullptr) {
    if (pairs->size() != old_pairs->size()) {
      throw std::invalid_argument("internal: a fork built a different set of pairs");
    }
    for (std::size_t i = 0; i < pairs->size(); ++i) (*pairs)[i].z_offset = (*old_pairs)[i].z_offset;
  }
  free_ = old.free_;
  for (int k = slots_ - 1; k >= old.slots_; --k) free_.insert(free_.begin(), k);
  assignments_ = old.assignments_;
  peak_used_ = old.peak_used_;
  growths_ = old.growths_ + (grown ? 1 : 0);
}

}  // namespace vsg::sim::internal
