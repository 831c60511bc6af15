#pragma once
/// @file
/// The hand model: a kinematic tree read from URDF, with fingers as palm → fingertip chains,
/// coupled (mimic) joints folded into actuated coordinates, limits and fingertip spheres.
///
/// URDF conventions vsgrasp relies on (documented in README "Hand URDF conventions"):
///  - The root link is the hand base (palm). Every pose and Jacobian is expressed in its frame.
///  - A fingertip is a leaf link whose name ends in `_tip`; the finger's name is the link name
///    without that suffix. The fingertip frame is that link's frame.
///  - The thumb is the finger HandTraits::thumb_finger names (a traits sidecar next to the URDF,
///    model/hand_traits.h; "thumb", link `thumb_tip`, without one); it must exist and is listed
///    first. The other fingers keep the order in which their tip links appear in the
///    file (adjacent fingers in that order get collision springs).
///  - Each tip link carries `<collision name="fingertip">` with a `<sphere>`: the contact sphere,
///    its `<origin>` the sphere centre in the tip frame.
///  - Joints: revolute, continuous, prismatic and fixed. `<mimic joint= multiplier= offset=>`
///    couples a joint to an actuated joint of the same finger (θ = m·q + offset).
///  - Every movable joint lies on exactly one palm → fingertip chain (no palm DOF).
///  - Revolute and prismatic joints need `<limit lower upper effort velocity>` with lower < upper
///    and effort > 0; `effort` is the actuator torque (force) limit.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/enum_names.h"
#include "model/hand_traits.h"
#include "model/types.h"

namespace vsg::model {

/// Kind of a URDF joint.
enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };
/// The names of JointType in files, flags and messages (model/enum_names.h).
inline constexpr auto kJointTypeNames = MakeEnumTable<JointType>({
    {JointType::kRevolute, "revolute"},
    {JointType::kContinuous, "continuous"},
    {JointType::kPrismatic, "prismatic"},
    {JointType::kFixed, "fixed"},
});

/// Returns "revolute", "continuous", "prismatic" or "fixed".
std::string_view ToString(JointType type);

/// Primitive collision geometry attached to a link (from URDF `<collision>`).
struct CollisionShape {
  enum class Kind { kSphere, kBox, kCylinder };
  Kind kind{Kind::kSphere};
  std::string name;
  /// Pose of the geometry frame G in the link frame L.
  Eigen::Isometry3d X_LG{Eigen::Isometry3d::Identity()};
  /// Sphere: radius. Cylinder: radius, length (along G's z). Box: full sizes x, y, z. [m]
  double radius_m{0.0};
  double length_m{0.0};
  Eigen::Vector3d box_size_m{Eigen::Vector3d::Zero()};
};

/// A rigid link.
struct Link {
  std::string name;
  int parent_joint{-1};  ///< index into Hand::joints(), -1 for the root (palm)
  double mass_kg{0.0};
  Eigen::Vector3d p_LCm{Eigen::Vector3d::Zero()};   ///< centre of mass in the link frame [m]
  Eigen::Matrix3d I_Cm_L{Eigen::Matrix3d::Zero()};  ///< inertia about Cm, in L axes [kg·m²]
  std::vector<CollisionShape> collisions;
};

/// A joint between a parent and a child link. The joint frame coincides with the child frame.
struct Joint {
  std::string name;
  JointType type{JointType::kFixed};
  int parent_link{-1};
  int child_link{-1};
  /// Pose of the child (joint) frame in the parent link frame at zero joint value.
  Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};  ///< unit axis in the joint frame
  double lower{0.0};                               ///< [rad] or [m]; -inf for continuous joints
  double upper{0.0};                               ///< [rad] or [m]; +inf for continuous joints
  double effort_limit{0.0};                        ///< [N·m] or [N]
  double velocity_limit{0.0};                      ///< [rad/s] or [m/s]; 0 = not given
  double damping{0.0};                             ///< URDF <dynamics damping> [N·m·s/rad]
  double friction{0.0};                            ///< URDF <dynamics friction> [N·m]
  /// Index of the actuated coordinate this joint's value comes from; -1 for fixed joints.
  int coordinate{-1};
  /// Coupling θ = multiplier · q[coordinate] + offset (1, 0 for actuated joints).
  bool is_mimic{false};
  double mimic_multiplier{1.0};
  double mimic_offset{0.0};
};

/// A palm → fingertip chain.
struct Finger {
  std::string name;  ///< e.g. "thumb", "index"
  bool is_thumb{false};
  int tip_link{-1};         ///< the `<name>_tip` link
  std::vector<int> chain;   ///< joint indices from the palm to the tip link, in order
  int first_coordinate{0};  ///< this finger's actuated coordinates are contiguous:
  int num_coordinates{0};   ///< q[first_coordinate, first_coordinate + num_coordinates)
  Eigen::Vector3d p_TS{Eigen::Vector3d::Zero()};  ///< fingertip sphere centre in the tip frame
  double sphere_radius_m{0.0};
};

/// The kinematic and inertial model of a multi-finger hand. Immutable after construction.
class Hand {
 public:
  /// Parses a URDF document. `source` names it in error messages (a file name or "builtin:…").
  /// `traits` (datasets::LoadHand reads them from the hand's sidecar) name the thumb; the
  /// default HandTraits{} is the convention for a URDF without traits.
  /// @throws std::invalid_argument naming the source, the element and the rule broken (also
  ///         when no fingertip link belongs to the traits' thumb finger).
  static Hand FromUrdf(std::string_view urdf_xml, std::string_view source,
                       const HandTraits& traits = {});

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  /// The hand's traits (thumb, torque sensing, bus protocol) it was built with.
  const HandTraits& traits() const { return traits_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  /// Fingers, thumb first.
  const std::vector<Finger>& fingers() const { return fingers_; }
  int num_fingers() const { return static_cast<int>(fingers_.size()); }
  /// Number of actuated (independent) coordinates.
  int num_coordinates() const { return static_cast<int>(coordinate_joint_.size()); }
  /// Number of movable joints, coupled ones included.
  int num_movable_joints() const;
  /// The actuated joint behind coordinate k.
  const Joint& coordinate_joint(int k) const { return joints_[coordinate_joint_[k]]; }
  /// Finger index of coordinate k.
  int coordinate_finger(int k) const { return coordinate_finger_[k]; }
  /// Per-coordinate limits (of the actuated joint) [rad]/[m], and effort limits [N·m]/[N].
  const HandVector& lower_limits() const { return lower_; }
  const HandVector& upper_limits() const { return upper_; }
  const HandVector& effort_limits() const { return effort_; }

  /// Index of a finger / link / joint by name, or nullopt.
  std::optional<int> FindFinger(std::string_view name) const;
  std::optional<int> FindLink(std::string_view name) const;
  std::optional<int> FindJoint(std::string_view name) const;
  /// Coordinate index of the actuated joint `joint_name`, or nullopt (also for mimic/fixed).
  std::optional<int> FindCoordinate(std::string_view joint_name) const;
  /// Total mass of all links [kg].
  double total_mass_kg() const;

 private:
  Hand() = default;
  std::string name_;
  std::string source_;
  HandTraits traits_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<Finger> fingers_;
  std::vector<int> coordinate_joint_;
  std::vector<int> coordinate_finger_;
  HandVector lower_, upper_, effort_;
};

}  // namespace vsg::model
