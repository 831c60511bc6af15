#include "model/hand.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace vsg::model {
namespace {

constexpr std::string_view kTipSuffix = "_tip";
constexpr std::string_view kFingertipCollision = "fingertip";

[[noreturn]] void Fail(std::string_view source, const std::string& what) {
  throw std::invalid_argument("URDF '" + std::string(source) + "': " + what);
}

// Captures urdfdom's console_bridge messages during one parse so that they end up in our
// exception text instead of on stderr.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex& ParseMutex() {
  static std::mutex m;
  return m;
}

// Installs a handler for the lifetime of the object, restoring the previous one even when the
// parser throws.
class ScopedOutputHandler {
 public:
  explicit ScopedOutputHandler(console_bridge::OutputHandler* handler)
      : previous_(console_bridge::getOutputHandler()) {
    console_bridge::useOutputHandler(handler);
  }
  ~ScopedOutputHandler() { console_bridge::useOutputHandler(previous_); }
  ScopedOutputHandler(const ScopedOutputHandler&) = delete;
  ScopedOutputHandler& operator=(const ScopedOutputHandler&) = delete;

 private:
  console_bridge::OutputHandler* previous_;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = quat.normalized().toRotationMatrix();
  return X;
}

bool AllFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// Names of <link> elements in document order (urdfdom stores links in a map).
std::vector<std::string> LinkNamesInOrder(const std::string& xml) {
  std::vector<std::string> names;
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return names;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e != nullptr;
       e = e->NextSiblingElement("link")) {
    if (const char* n = e->Attribute("name")) names.emplace_back(n);
  }
  return names;
}

}  // namespace

std::string_view ToString(JointType type) { return kJointTypeNames.Name(type); }

Hand Hand::FromUrdf(std::string_view urdf_xml, std::string_view source, const HandTraits& traits) {
  const std::string xml(urdf_xml);
  urdf::ModelInterfaceSharedPtr urdf;
  {
    std::lock_guard<std::mutex> lock(ParseMutex());
    CaptureHandler capture;
    {
      const ScopedOutputHandler scoped(&capture);
      try {
        urdf = urdf::parseURDF(xml);
      } catch (const std::exception& e) {
        urdf.reset();
        capture.log(e.what(), console_bridge::CONSOLE_BRIDGE_LOG_ERROR, __FILE__, __LINE__);
      }
    }
    if (!urdf) {
      Fail(source, "not a valid URDF document" +
                       (capture.messages.empty() ? std::string() : ": " + capture.messages));
    }
  }

  Hand hand;
  hand.name_ = urdf->getName();
  hand.source_ = std::string(source);
  hand.traits_ = traits;
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) Fail(source, "no root link");

  // Links: root first, then the rest in a deterministic order (document order).
  std::map<std::string, int> link_index;
  std::vector<std::string> order = LinkNamesInOrder(xml);
  std::vector<std::string> names{root->name};
  for (const auto& n : order) {
    if (n != root->name && urdf->links_.count(n) != 0) names.push_back(n);
  }
  for (const auto& [n, l] : urdf->links_) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
  for (const std::string& n : names) {
    const urdf::LinkConstSharedPtr ul = urdf->links_.at(n);
    Link link;
    link.name = n;
    if (ul->inertial) {
      const auto& in = *ul->inertial;
      link.mass_kg = in.mass;
      const Eigen::Isometry3d X_LI = ToIsometry(in.origin);
      link.p_LCm = X_LI.translation();
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      link.I_Cm_L = X_LI.linear() * I * X_LI.linear().transpose();
      if (!std::isfinite(link.mass_kg) || link.mass_kg < 0.0 || !link.p_LCm.allFinite() ||
          !link.I_Cm_L.allFinite()) {
        Fail(source,
             "link '" + n + "' <inertial>: mass, origin and inertia must be finite, mass >= 0");
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link.I_Cm_L);
      if (link.mass_kg > 0.0 && eig.eigenvalues().minCoeff() < -1e-12) {
        Fail(source, "link '" + n + "' <inertia>: not positive semi-definite");
      }
    }
    for (const auto& uc : ul->collision_array) {
      if (!uc || !uc->geometry) continue;
      CollisionShape shape;
      shape.name = uc->name;
      shape.X_LG = ToIsometry(uc->origin);
      switch (uc->geometry->type) {
        case urdf::Geometry::SPHERE:
          shape.kind = CollisionShape::Kind::kSphere;
          shape.radius_m = static_cast<const urdf::Sphere&>(*uc->geometry).radius;
          break;
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*uc->geometry);
          shape.kind = CollisionShape::Kind::kBox;
          shape.box_size_m = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*uc->geometry);
          shape.kind = CollisionShape::Kind::kCylinder;
          shape.radius_m = c.radius;
          shape.length_m = c.length;
          break;
        }
        default:
          Fail(source, "link '" + n +
                           "' <collision>: only sphere, box and cylinder geometry is "
                           "supported (mesh collision geometry is not)");
      }
      const bool positive =
          shape.kind == CollisionShape::Kind::kBox
              ? (shape.box_size_m.array() > 0.0).all()
              : shape.radius_m > 0.0 &&
                    (shape.kind != CollisionShape::Kind::kCylinder || shape.length_m > 0.0);
      if (!positive || !AllFinite(shape.X_LG) || !shape.box_size_m.allFinite() ||
          !std::isfinite(shape.radius_m) || !std::isfinite(shape.length_m)) {
        Fail(source, "link '" + n + "' <collision>: sizes must be finite and positive");
      }
      link.collisions.push_back(shape);
    }
    link_index[n] = static_cast<int>(hand.links_.size());
    hand.links_.push_back(std::move(link));
  }

  // Joints, indexed in the order of their child links (so parents come before children only
  // where the document does; Kinematics sorts topologically).
  std::map<std::string, int> joint_index;
  for (const Link& link : hand.links_) {
    const urdf::LinkConstSharedPtr ul = urdf->links_.at(link.name);
    const urdf::JointConstSharedPtr uj = ul->parent_joint;
    if (!uj) continue;
    Joint j;
    j.name = uj->name;
    j.parent_link = link_index.at(uj->parent_link_name);
    j.child_link = link_index.at(uj->child_link_name);
    j.X_PJ = ToIsometry(uj->parent_to_joint_origin_transform);
    j.axis = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
    const std::string where = "joint '" + j.name + "'";
    if (!AllFinite(j.X_PJ) || !j.axis.allFinite())
      Fail(source, where + ": non-finite <origin> or <axis>");
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
        j.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        j.type = JointType::kFixed;
        break;
      default:
        Fail(source, where + ": type must be revolute, continuous, prismatic or fixed");
    }
    if (j.type != JointType::kFixed) {
      const double n = j.axis.norm();
      if (!(n > 1e-9)) Fail(source, where + ": <axis> must be non-zero");
      j.axis /= n;
    }
    if (uj->dynamics) {
      j.damping = uj->dynamics->damping;
      j.friction = uj->dynamics->friction;
    }
    if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
      if (!uj->limits)
        Fail(source,
             where + ": <limit> is required for a " + std::string(ToString(j.type)) + " joint");
      j.lower = uj->limits->lower;
      j.upper = uj->limits->upper;
      j.effort_limit = uj->limits->effort;
      j.velocity_limit = uj->limits->velocity;
      if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower < j.upper)) {
        Fail(source, where + " <limit>: lower and upper must be finite with lower < upper");
      }
    } else if (j.type == JointType::kContinuous) {
      j.lower = -std::numeric_limits<double>::infinity();
      j.upper = std::numeric_limits<double>::infinity();
      if (uj->limits) {
        j.effort_limit = uj->limits->effort;
        j.velocity_limit = uj->limits->velocity;
      }
    }
    if (uj->mimic) {
      j.is_mimic = true;
      j.mimic_multiplier = uj->mimic->multiplier;
      j.mimic_offset = uj->mimic->offset;
      if (!std::isfinite(j.mimic_multiplier) || !std::isfinite(j.mimic_offset)) {
        Fail(source, where + " <mimic>: multiplier and offset must be finite");
      }
    }
    if (j.type != JointType::kFixed && !j.is_mimic &&
        (!std::isfinite(j.effort_limit) || !(j.effort_limit > 0.0))) {
      Fail(source, where + " <limit>: effort must be a positive actuator limit");
    }
    joint_index[j.name] = static_cast<int>(hand.joints_.size());
    hand.links_[j.child_link].parent_joint = static_cast<int>(hand.joints_.size());
    hand.joints_.push_back(std::move(j));
  }

  // Fingers: leaf links named *_tip, in document order, thumb first.
  std::vector<int> tips;
  for (int l = 0; l < static_cast<int>(hand.links_.size()); ++l) {
    if (EndsWith(hand.links_[l].name, kTipSuffix)) tips.push_back(l);
  }
  if (tips.empty()) {
    Fail(source, "no fingertip link: name each fingertip link '<finger>_tip'");
  }
  if (static_cast<int>(tips.size()) > kMaxFingers) {
    Fail(source, std::to_string(tips.size()) + " fingertip links; at most " +
                     std::to_string(kMaxFingers) + " fingers are supported");
  }
  std::vector<int> joint_owner(hand.joints_.size(), -1);
  for (int tip : tips) {
    const Link& tl = hand.links_[tip];
    Finger f;
    f.name = tl.name.substr(0, tl.name.size() - kTipSuffix.size());
    f.is_thumb = f.name == traits.thumb_finger;
    f.tip_link = tip;
    if (!urdf->links_.at(tl.name)->child_links.empty()) {
      Fail(source, "link '" + tl.name + "': a fingertip link must be a leaf (it has children)");
    }
    const CollisionShape* sphere = nullptr;
    for (const CollisionShape& c : tl.collisions) {
      if (c.name == kFingertipCollision && c.kind == CollisionShape::Kind::kSphere) sphere = &c;
    }
    if (sphere == nullptr) {
      Fail(source,
           "link '" + tl.name +
               "': needs <collision name=\"fingertip\"> with a <sphere> (the contact sphere)");
    }
    f.p_TS = sphere->X_LG.translation();
    f.sphere_radius_m = sphere->radius_m;
    for (int l = tip; hand.links_[l].parent_joint >= 0;) {
      const int j = hand.links_[l].parent_joint;
      f.chain.push_back(j);
      l = hand.joints_[j].parent_link;
    }
    std::reverse(f.chain.begin(), f.chain.end());
    if (static_cast<int>(f.chain.size()) > kMaxChainJoints) {
      Fail(source, "finger '" + f.name + "': " + std::to_string(f.chain.size()) +
                       " joints on the chain, at most " + std::to_string(kMaxChainJoints));
    }
    hand.fingers_.push_back(std::move(f));
  }
  const auto thumbs = std::count_if(hand.fingers_.begin(), hand.fingers_.end(),
                                    [](const Finger& f) { return f.is_thumb; });
  if (thumbs != 1) {
    Fail(source, "the thumb '" + traits.thumb_finger + "' (hand traits: " + traits.source +
                     ") needs exactly one fingertip link '" + traits.thumb_finger +
                     std::string(kTipSuffix) + "' (found " + std::to_string(thumbs) + ")");
  }
  std::stable_partition(hand.fingers_.begin(), hand.fingers_.end(),
                        [](const Finger& f) { return f.is_thumb; });

  // Movable joints on exactly one chain; coordinates contiguous per finger.
  for (int fi = 0; fi < hand.num_fingers(); ++fi) {
    Finger& f = hand.fingers_[fi];
    f.first_coordinate = hand.num_coordinates();
    for (int j : f.chain) {
      Joint& joint = hand.joints_[j];
      if (joint.type == JointType::kFixed) continue;
      if (joint_owner[j] >= 0) {
        Fail(source, "joint '" + joint.name + "' is shared by fingers '" +
                         hand.fingers_[joint_owner[j]].name + "' and '" + f.name +
                         "': movable joints in the palm are not supported");
      }
      joint_owner[j] = fi;
      if (!joint.is_mimic) {
        joint.coordinate = hand.num_coordinates();
        hand.coordinate_joint_.push_back(j);
        hand.coordinate_finger_.push_back(fi);
      }
    }
    f.num_coordinates = hand.num_coordinates() - f.first_coordinate;
    if (f.num_coordinates == 0) Fail(source, "finger '" + f.name + "' has no actuated joint");
    if (f.num_coordinates > kMaxFingerDofs) {
      Fail(source, "finger '" + f.name + "': " + std::to_string(f.num_coordinates) +
                       " actuated joints, at most " + std::to_string(kMaxFingerDofs));
    }
  }
  for (int j = 0; j < static_cast<int>(hand.joints_.size()); ++j) {
    Joint& joint = hand.joints_[j];
    if (joint.type != JointType::kFixed && joint_owner[j] < 0) {
      Fail(source, "joint '" + joint.name + "' is not on any palm → fingertip chain");
    }
    if (!joint.is_mimic) continue;
    const urdf::JointConstSharedPtr uj = urdf->joints_.at(joint.name);
    const auto src = joint_index.find(uj->mimic->joint_name);
    if (src == joint_index.end()) {
      Fail(source, "joint '" + joint.name + "' <mimic joint=\"" + uj->mimic->joint_name +
                       "\">: no such joint");
    }
    const Joint& sj = hand.joints_[src->second];
    if (sj.is_mimic || sj.coordinate < 0) {
      Fail(source, "joint '" + joint.name +
                       "' <mimic>: must follow an actuated (non-mimic, movable) joint");
    }
    if (joint_owner[src->second] != joint_owner[j]) {
      Fail(source, "joint '" + joint.name + "' <mimic>: must follow a joint of the same finger");
    }
    joint.coordinate = sj.coordinate;
  }

  const int n = hand.num_coordinates();
  hand.lower_.resize(n);
  hand.upper_.resize(n);
  hand.effort_.resize(n);
  for (int k = 0; k < n; ++k) {
    const Joint& j = hand.coordinate_joint(k);
    hand.lower_[k] = j.lower;
    hand.upper_[k] = j.upper;
    hand.effort_[k] = j.effort_limit;
  }
  return hand;
}

int Hand::num_movable_joints() const {
  return static_cast<int>(std::count_if(
      joints_.begin(), joints_.end(), [](const Joint& j) { return j.type != JointType::kFixed; }));
}

std::optional<int> Hand::FindFinger(std::string_view name) const {
  for (int i = 0; i < num_fingers(); ++i) {
    if (fingers_[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<int> Hand::FindLink(std::string_view name) const {
  for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
    if (links_[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<int> Hand::FindJoint(std::string_view name) const {
  for (int i = 0; i < static_cast<int>(joints_.size()); ++i) {
    if (joints_[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<int> Hand::FindCoordinate(std::string_view joint_name) const {
  for (int k = 0; k < num_coordinates(); ++k) {
    if (coordinate_joint(k).name == joint_name) return k;
  }
  return std::nullopt;
}

double Hand::total_mass_kg() const {
  double m = 0.0;
  for (const Link& l : links_) m += l.mass_kg;
  return m;
}

}  // namespace vsg::model
