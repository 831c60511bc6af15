#pragma once
/// @file
/// The 3D viewer page: one self-contained HTML file (no network) that shows a grasp plan, and
/// optionally one or two recorded trials of it, with three.js (Debian's libjs-three, read from
/// /usr/share/javascript at page-writing time and inlined).
///
/// What it draws, in the world frame W (z up, the table top at z = 0): the table, the object
/// mesh, every collision shape of the hand's links posed by forward kinematics (the same
/// kinematic tree as model::HandKinematics, evaluated in the page), the planned contacts with
/// their inward normals, the fingertips' planned approach paths, and the virtual springs
/// between the thumb and each finger (rest length, stiffness, damping in the legend). A trial
/// adds a time track: per sample the palm pose, the joint angles, the object pose, per finger
/// the contact point and the force on the object, per thumb spring its length and force;
/// play, pause, a scrub slider and a speed choice; two tracks side by side or one at a time.
///
/// The page honours a URL fragment: `#t=end` or `#t=SECONDS` shows that instant, `#track=K`
/// shows track K alone, `#split=1` both side by side (the default with two tracks). After
/// drawing, the element `<pre id="viewer-state">` holds JSON with what is shown (the time, per
/// track the object position and the fingertip sphere centres its forward kinematics gave, the
/// number of resources the page fetched): a check a test can read from the rendered DOM.
///
/// The camera (ViewerCamera) is fixed by the page writer so a reader can project a point to
/// the screen: a perspective camera with vertical field of view fov_deg at eye_W looking at
/// target_W, z up. The legend keeps a column of its own on the left; the views share the rest
/// of the window, side by side; the state's "views" lists each view's rectangle
/// [left, top, width, height] in CSS pixels.
///
/// A page with track sets (ViewerSets: the report's map cells) shows one set at a time and
/// reports the shown set's id as "set" in the state; inside a frame it also posts the state to
/// the embedding page ({vsgViewerState: state}).

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "model/grasp_plan.h"
#include "model/hand.h"
#include "model/mesh.h"
#include "model/pose_track.h"
#include "model/types.h"

namespace vsg::reports {

/// Where Debian's libjs-three puts three.js.
inline constexpr std::string_view kThreeJsDir = "/usr/share/javascript/three";

/// Colours of the page (a test looks for them).
inline constexpr std::string_view kViewerObjectColor = "#f0a030";
inline constexpr std::string_view kViewerHandColor = "#3b6fb6";

/// One planned contact and approach, in W.
struct ViewerContact {
  std::string finger;
  Eigen::Vector3d p_W_m{Eigen::Vector3d::Zero()};  ///< contact point [m]
  Eigen::Vector3d n_W{Eigen::Vector3d::UnitX()};   ///< inward normal (unit)
  std::vector<Eigen::Vector3d> path_W_m;           ///< fingertip sphere centre path [m]
};

/// One virtual spring of the plan: thumb → finger (collision false) or between adjacent
/// fingers (collision true; rest length = the safe distance below which it pushes).
struct ViewerSpring {
  int finger_a{-1};  ///< index into the hand's fingers
  int finger_b{-1};
  bool collision{false};
  double rest_length_m{0.0};
  double stiffness_N_per_m{0.0};
  double damping_N_s_per_m{0.0};
};

/// The fixed camera of the page.
struct ViewerCamera {
  Eigen::Vector3d eye_W_m{0.4, -0.4, 0.3};
  Eigen::Vector3d target_W_m{Eigen::Vector3d::Zero()};
  double fov_deg{40.0};  ///< vertical field of view
};

/// The static scene: the plan.
struct ViewerScene {
  std::string title;
  std::vector<std::string> legend_lines;                  ///< extra text lines for the legend
  model::TriangleMesh object_mesh;                        ///< in the object frame O [m]
  Eigen::Isometry3d X_WO{Eigen::Isometry3d::Identity()};  ///< the object where the plan expects it
  Eigen::Isometry3d X_WH{Eigen::Isometry3d::Identity()};  ///< the palm at the grasp pose
  model::HandVector q;  ///< the preshape, actuated coordinates [rad]/[m]
  std::vector<ViewerContact> contacts;
  std::vector<ViewerSpring> springs;
  ViewerCamera camera;
};

/// One trial's track: its pose track (model/pose_track.h; per sample one thumb spring per
/// ViewerScene::springs entry, collision springs excluded) with the labels the page shows.
struct ViewerTrack {
  std::string controller;  ///< e.g. "adaptive"
  std::string outcome;     ///< e.g. "success: object rose …"
  model::PoseTrack poses;  ///< samples at increasing t_s
};

/// One stored trial in the results store's encoding (analysis/pose_track.h: EncodePoseTrack
/// bytes, base64 in the page), decoded by the page itself: a report carries many trials
/// compactly this way.
struct ViewerEncodedTrack {
  std::string controller;  ///< e.g. "adaptive"
  std::string outcome;     ///< e.g. "success"
  std::string encoded;     ///< EncodePoseTrack bytes
};

/// Trials shown together on demand (the report: the trials of one map cell, both
/// controllers). The page shows one set at a time; a message {vsgShowSet: id, t: 'end' or
/// seconds} from the embedding page (window.postMessage) or `#set=ID` switches to another.
struct ViewerTrackSet {
  std::string id;     ///< e.g. "10,-20" (the cell's error [mm])
  std::string label;  ///< e.g. "cell x 10 mm, y -20 mm, seed 7"
  std::vector<ViewerEncodedTrack> tracks;
};

/// The sets of a page and the one shown first.
struct ViewerSets {
  std::vector<ViewerTrackSet> sets;
  std::string initial;  ///< id of the set shown first: one of sets
};

/// How numbers are rounded in the page: positions to 0.1 mm, quaternion components and joint
/// angles to 1e-4 (rad), forces to 1 mN, times to 0.1 ms.
inline constexpr double kViewerPositionStep_m = 1e-4;
inline constexpr double kViewerAngleStep = 1e-4;
inline constexpr double kViewerForceStep_N = 1e-3;
inline constexpr double kViewerTimeStep_s = 1e-4;

/// The page's data (scene, hand, tracks) as JSON text, rounded as above. Exposed for tests.
/// @throws std::invalid_argument if a sample's sizes do not match the hand, or a number is not
///         finite.
/// With `sets` (non-empty sets), the tracks are those of the initial set and `tracks` must be
/// empty; every encoded track must decode (analysis::DecodePoseTrack) to the hand's numbers of
/// coordinates and fingers and the scene's thumb springs.
[[nodiscard]] std::string MakeViewerData(const model::Hand& hand, const ViewerScene& scene,
                                         const std::vector<ViewerTrack>& tracks,
                                         const ViewerSets& sets = {});

/// The whole page. `three_dir` is where three.js lives (build/three.min.js and
/// examples/js/controls/OrbitControls.js below it).
/// @throws std::runtime_error naming the missing file and the package ("install libjs-three")
///         when a script is absent; what MakeViewerData throws.
[[nodiscard]] std::string MakeViewerPage(
    const model::Hand& hand, const ViewerScene& scene, const std::vector<ViewerTrack>& tracks = {},
    const std::filesystem::path& three_dir = std::filesystem::path(kThreeJsDir),
    const ViewerSets& sets = {});

/// Builds the static scene of a plan: the object at the plan's expected pose (X_WH_grasp ·
/// X_HO), the palm at the grasp pose, the preshape (coordinates the plan does not list: 0
/// clamped into the limits), the contacts, normals and paths moved to W, the springs, and a
/// camera that sees the hand and the object (`lift_m` more room above, for a trial's lift).
/// Precondition: the plan was checked against the hand (datasets::CheckPlanAgainstHand).
/// @throws std::invalid_argument naming a plan finger or preshape joint the hand lacks.
[[nodiscard]] ViewerScene MakePlanScene(const model::Hand& hand,
                                        const model::TriangleMesh& object_mesh,
                                        const model::GraspPlan& plan, double lift_m = 0.0);

}  // namespace vsg::reports
