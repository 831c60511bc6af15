// The planner's ranking (planner/plan_stages.h): the feasible grasps of a form and approach
// scored and sorted best first.
#include "planner/plan_stages.h"

namespace vsg::planner::internal {

void RankFeasible(std::vector<Feasible>* feasible) {
  double best_rank = 0.0;
  for (const Feasible& f : *feasible) best_rank = std::max(best_rank, f.c.rank);
  for (Feasible& f : *feasible) {
    // The tolerance the geometry predicts: the object's position error the fingertips
    // accommodate along their paths is at most how far each starts from its contact (the
    // smallest back-off) and at most the cage's smallest shift before a preshape fingertip is
    // met during the arm's approach.
    f.predicted_tolerance_m = PredictedTolerance(f);
    f.score = (best_rank > 0 ? f.c.rank / best_rank : 0.0) + f.predicted_tolerance_m / kCageScale_m;
  }
  std::stable_sort(feasible->begin(), feasible->end(),
                   [](const Feasible& a, const Feasible& b) { return a.score > b.score; });
}

}  // namespace vsg::planner::internal
