#include "cli/trial_view.h"

namespace vsg::cli {

reports::ViewerTrack ToViewerTrack(const TrialToView& trial) {
  reports::ViewerTrack out;
  out.controller = trial.controller;
  out.outcome = std::string(sim::ToString(trial.result->outcome)) + ": " + trial.result->detail;
  out.phase_names = trial.track->phase_names;
  out.samples.reserve(trial.track->samples.size());
  for (const sim::TrialTrackSample& s : trial.track->samples) {
    reports::ViewerSample v;
    v.t_s = s.t_s;
    v.phase = s.phase;
    v.X_WH = s.X_WH;
    v.q = s.q;
    v.X_WO = s.X_WO;
    v.p_contact_W_m = s.finger_contact_point_W_m;
    // The force the finger puts on the object: the opposite of the object's on the finger.
    v.F_on_object_W_N.reserve(s.finger_force_W_N.size());
    for (const Eigen::Vector3d& F : s.finger_force_W_N) v.F_on_object_W_N.push_back(-F);
    v.detected = s.detected;
    v.spring_length_m = s.spring_length_m;
    v.spring_force_N = s.spring_force_N;
    out.samples.push_back(std::move(v));
  }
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
