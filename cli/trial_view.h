#pragma once
/// @file
/// The 3D view of simulated trials (`vsgrasp simulate --view`): sim's pose tracks turned into
/// the viewer's tracks (reports/viewer.h) and the page of a plan with them.

#include <string>
#include <vector>

#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/mesh.h"
#include "model/pose_track.h"
#include "reports/viewer.h"
#include "sim/trial.h"

namespace vsg::cli {

/// One trial to show: its controller's name, its result and its track.
struct TrialToView {
  std::string controller;
  const sim::TrialResult* result{nullptr};
  const model::PoseTrack* track{nullptr};
};

/// The viewer's track of a sim track (the same samples; the page rounds them).
reports::ViewerTrack ToViewerTrack(const TrialToView& trial);

/// The page: the plan's scene (MakePlanScene, the camera with room for the lift) with the
/// trials' tracks; `title` and `legend` as the page shows them.
/// @throws what reports::MakeViewerPage throws.
std::string MakeTrialViewPage(const model::Hand& hand, const model::TriangleMesh& object_mesh,
                              const model::GraspPlan& plan, const std::string& title,
                              const std::vector<std::string>& legend,
                              const std::vector<TrialToView>& trials, const std::string& three_dir);

}  // namespace vsg::cli
