#include "cli/trial_view.h"

namespace vsg::cli {

reports::ViewerTrack ToViewerTrack(const TrialToView& trial) {
  reports::ViewerTrack out;
  out.controller = trial.controller;
  out.outcome = std::string(sim::ToString(trial.result->outcome)) + ": " + trial.result->detail;
  out.poses = *trial.track;
  return out;
}

std::string MakeTrialViewPage(const model::Hand& hand, const model::TriangleMesh& object_mesh,
                              const model::GraspPlan& plan, const std::string& title,
                              const std::vector<std::string>& legend,
                              const std::vector<TrialToView>& trials,
                              const std::string& three_dir) {
  reports::ViewerScene scene =
      reports::MakePlanScene(hand, object_mesh, plan, plan.arm.lift_height_m);
  scene.title = title;
  scene.legend_lines = legend;
  std::vector<reports::ViewerTrack> tracks;
  for (const TrialToView& t : trials) tracks.push_back(ToViewerTrack(t));
  return reports::MakeViewerPage(hand, scene, tracks, three_dir);
}

}  // namespace vsg::cli
