#include "model/hand.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vsg::datasets::internal {
// Defined in the file generated from datasets/hands/*.urdf (datasets/embed_urdfs.cmake).
const std::vector<std::pair<std::string_view, std::string_view>>& BuiltinHandUrdfs();
}  // namespace vsg::datasets::internal

namespace vsg::model {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string_view BuiltinUrdf(std::string_view name) {
  for (const auto& [n, text] : datasets::internal::BuiltinHandUrdfs()) {
    if (n == name) return text;
  }
  throw std::runtime_error("no built-in hand '" + std::string(name) + "'");
}

Hand LoadBuiltin(std::string_view name) {
  return Hand::FromUrdf(BuiltinUrdf(name), "builtin:" + std::string(name));
}

std::string ReadTestFile(const std::string& file) {
  std::ifstream in(std::string(VSG_TEST_DATA_DIR) + "/" + file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open test file " + file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The message of the std::invalid_argument that parsing `file` throws, or a marker.
std::string RejectionOf(const std::string& file) {
  try {
    Hand::FromUrdf(ReadTestFile(file), file);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<accepted>";
}

#define EXPECT_CONTAINS(text, part)                          \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "expected to find\n  " << (part) << "\nin\n  " << (text)

const Joint& JointNamed(const Hand& hand, std::string_view name) {
  const std::optional<int> j = hand.FindJoint(name);
  if (!j) throw std::runtime_error("no joint " + std::string(name));
  return hand.joints()[*j];
}

const Link& LinkNamed(const Hand& hand, std::string_view name) {
  const std::optional<int> l = hand.FindLink(name);
  if (!l) throw std::runtime_error("no link " + std::string(name));
  return hand.links()[*l];
}

Eigen::Matrix3d SymmetricFromUpper(double xx, double xy, double xz, double yy, double yz,
                                   double zz) {
  Eigen::Matrix3d I;
  I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return I;
}

const std::vector<std::string> kDlrFingers = {"thumb", "index", "middle", "ring", "little"};
const std::vector<std::string> kAllegroFingers = {"thumb", "index", "middle", "ring"};

// ---------------------------------------------------------------------------------------------
// DLR/HIT Hand II

TEST(HandTest, DlrHitIiStructure) {
  const Hand hand = LoadBuiltin("dlr-hit-ii");
  EXPECT_EQ(hand.name(), "dlr-hit-ii");
  EXPECT_EQ(hand.source(), "builtin:dlr-hit-ii");
  ASSERT_EQ(hand.num_fingers(), 5);
  EXPECT_EQ(hand.num_movable_joints(), 20);
  EXPECT_EQ(hand.joints().size(), 25u);  // 20 movable + 5 fixed fingertip joints
  EXPECT_EQ(hand.num_coordinates(), 15);
  EXPECT_EQ(hand.links()[0].name, "palm");
  EXPECT_EQ(hand.links()[0].parent_joint, -1);
  for (int f = 0; f < 5; ++f) {
    const Finger& finger = hand.fingers()[f];
    const std::string& n = kDlrFingers[f];
    SCOPED_TRACE(n);
    EXPECT_EQ(finger.name, n);
    EXPECT_EQ(finger.is_thumb, f == 0);
    EXPECT_EQ(hand.links()[finger.tip_link].name, n + "_tip");
    EXPECT_EQ(finger.first_coordinate, 3 * f);
    EXPECT_EQ(finger.num_coordinates, 3);
    ASSERT_EQ(finger.chain.size(), 5u);
    for (int i = 0; i < 4; ++i) {
      const Joint& j = hand.joints()[finger.chain[i]];
      EXPECT_EQ(j.name, n + "_j" + std::to_string(i));
      EXPECT_EQ(j.type, JointType::kRevolute);
      EXPECT_EQ(hand.links()[j.child_link].name, n + "_link" + std::to_string(i));
    }
    EXPECT_EQ(hand.joints()[finger.chain[4]].type, JointType::kFixed);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(hand.coordinate_joint(3 * f + k).name, n + "_j" + std::to_string(k));
      EXPECT_EQ(hand.coordinate_finger(3 * f + k), f);
      EXPECT_EQ(hand.FindCoordinate(n + "_j" + std::to_string(k)), 3 * f + k);
    }
    // j3 is coupled 1:1 to j2 and is no coordinate of its own.
    const Joint& j3 = JointNamed(hand, n + "_j3");
    EXPECT_TRUE(j3.is_mimic);
    EXPECT_EQ(j3.coordinate, 3 * f + 2);
    EXPECT_EQ(j3.mimic_multiplier, 1.0);
    EXPECT_EQ(j3.mimic_offset, 0.0);
    EXPECT_FALSE(hand.FindCoordinate(n + "_j3").has_value());
    EXPECT_FALSE(JointNamed(hand, n + "_j2").is_mimic);
  }
}

TEST(HandTest, DlrHitIiLimitsAndEfforts) {
  const Hand hand = LoadBuiltin("dlr-hit-ii");
  // j0 -15..15 deg [DH]; j1 0..85 deg, j2 = j3 0..65 deg: the [DH] upper limits, with the lower
  // flexion limits at 0 (the straight finger) as in the other public models, not [DH]'s 5 deg:
  // the paper's 120 mm thumb-finger opening needs the straight fingers (dlr_reach_test.cc).
  // Effort estimates 1.15, 1.15, 0.6 (coordinates j0, j1, j2) and 0.35 N m for the coupled
  // distal joint j3.
  const double lower[3] = {-15 * kDeg, 0.0, 0.0};
  const double upper[3] = {15 * kDeg, 85 * kDeg, 65 * kDeg};
  const double effort[3] = {1.15, 1.15, 0.6};
  for (int f = 0; f < 5; ++f) {
    SCOPED_TRACE(kDlrFingers[f]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(hand.lower_limits()[3 * f + k], lower[k], 1e-15);
      EXPECT_NEAR(hand.upper_limits()[3 * f + k], upper[k], 1e-15);
      EXPECT_DOUBLE_EQ(hand.effort_limits()[3 * f + k], effort[k]);
      EXPECT_GT(hand.coordinate_joint(3 * f + k).velocity_limit, 0.0);
    }
    const Joint& j3 = JointNamed(hand, kDlrFingers[f] + "_j3");
    EXPECT_EQ(j3.lower, 0.0);
    EXPECT_NEAR(j3.upper, 65 * kDeg, 1e-15);
    EXPECT_DOUBLE_EQ(j3.effort_limit, 0.35);
  }
}

TEST(HandTest, DlrHitIiFingertipSpheres) {
  const Hand hand = LoadBuiltin("dlr-hit-ii");
  for (const Finger& f : hand.fingers()) {
    SCOPED_TRACE(f.name);
    EXPECT_DOUBLE_EQ(f.sphere_radius_m, 0.0093);
    // On the distal axis (tip z), one radius short of the fingertip frame.
    EXPECT_TRUE(f.p_TS.isApprox(Eigen::Vector3d(0, 0, -0.0093), 1e-15)) << f.p_TS.transpose();
  }
}

TEST(HandTest, DlrHitIiMassPropertiesAreTheCadValuesInSi) {
  const Hand hand = LoadBuiltin("dlr-hit-ii");
  struct Cad {
    const char* link;
    double mass;
    Eigen::Vector3d com_mm;
    Eigen::Matrix3d inertia_kg_mm2;
  };
  // [DH] p.7-9.
  const Cad cad[3] = {
      {"link1",
       0.044370598,
       {30.1645, -1.0131, 0.5081},
       SymmetricFromUpper(4.5023, -0.4481, -0.2599, 8.6611, -0.0058, 10.1060)},
      {"link2",
       0.027110192,
       {5.7272, -1.6164, -1.1568},
       SymmetricFromUpper(2.1829, 0.1551, -0.0360, 3.2900, 0.0076, 3.4692)},
      {"link3",
       0.018179709,
       {-0.8335, 6.1008, 1.7728},
       SymmetricFromUpper(1.8529, 0.0660, -0.0276, 0.7762, 0.1918, 1.8946)},
  };
  double finger_mass = 0.0;
  for (const Cad& c : cad) finger_mass += c.mass;
  for (const std::string& f : kDlrFingers) {
    for (const Cad& c : cad) {
      SCOPED_TRACE(f + "_" + c.link);
      const Link& link = LinkNamed(hand, f + "_" + c.link);
      EXPECT_DOUBLE_EQ(link.mass_kg, c.mass);
      EXPECT_LT((link.p_LCm - c.com_mm * 1e-3).norm(), 1e-15);
      EXPECT_LT((link.I_Cm_L - c.inertia_kg_mm2 * 1e-6).norm(), 1e-18);
    }
    EXPECT_DOUBLE_EQ(LinkNamed(hand, f + "_link0").mass_kg, 0.005);
    EXPECT_EQ(LinkNamed(hand, f + "_tip").mass_kg, 0.0);
  }
  EXPECT_DOUBLE_EQ(LinkNamed(hand, "palm").mass_kg, 1.15);
  EXPECT_NEAR(hand.total_mass_kg(), 1.15 + 5 * (0.005 + finger_mass), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Allegro Hand V4

TEST(HandTest, AllegroV4Structure) {
  const Hand hand = LoadBuiltin("allegro-v4");
  EXPECT_EQ(hand.name(), "allegro-v4");
  ASSERT_EQ(hand.num_fingers(), 4);
  EXPECT_EQ(hand.num_movable_joints(), 16);
  EXPECT_EQ(hand.joints().size(), 20u);
  EXPECT_EQ(hand.num_coordinates(), 16);
  for (int f = 0; f < 4; ++f) {
    const Finger& finger = hand.fingers()[f];
    const std::string& n = kAllegroFingers[f];
    SCOPED_TRACE(n);
    EXPECT_EQ(finger.name, n);
    EXPECT_EQ(finger.is_thumb, f == 0);
    EXPECT_EQ(finger.first_coordinate, 4 * f);
    EXPECT_EQ(finger.num_coordinates, 4);
    ASSERT_EQ(finger.chain.size(), 5u);
    for (int k = 0; k < 4; ++k) {
      const Joint& j = hand.coordinate_joint(4 * f + k);
      EXPECT_EQ(j.name, n + "_j" + std::to_string(k));
      EXPECT_FALSE(j.is_mimic);
      EXPECT_EQ(j.type, JointType::kRevolute);
      EXPECT_EQ(finger.chain[k], *hand.FindJoint(j.name));
    }
  }
}

TEST(HandTest, AllegroV4LimitsAxesAndEfforts) {
  const Hand hand = LoadBuiltin("allegro-v4");
  // [URDF] limits; [MAN] 0.7 N m.
  const double finger_limits[4][2] = {
      {-0.47, 0.47}, {-0.196, 1.61}, {-0.174, 1.709}, {-0.227, 1.618}};
  const double thumb_limits[4][2] = {
      {0.263, 1.396}, {-0.105, 1.163}, {-0.189, 1.644}, {-0.162, 1.719}};
  const Eigen::Vector3d finger_axes[4] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                          Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY()};
  const Eigen::Vector3d thumb_axes[4] = {-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(),
                                         Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY()};
  for (int f = 0; f < 4; ++f) {
    const bool thumb = f == 0;
    for (int k = 0; k < 4; ++k) {
      SCOPED_TRACE(kAllegroFingers[f] + std::to_string(k));
      const int c = 4 * f + k;
      EXPECT_DOUBLE_EQ(hand.lower_limits()[c], thumb ? thumb_limits[k][0] : finger_limits[k][0]);
      EXPECT_DOUBLE_EQ(hand.upper_limits()[c], thumb ? thumb_limits[k][1] : finger_limits[k][1]);
      EXPECT_DOUBLE_EQ(hand.effort_limits()[c], 0.7);
      EXPECT_DOUBLE_EQ(hand.coordinate_joint(c).velocity_limit, 7.0);
      EXPECT_TRUE(hand.coordinate_joint(c).axis.isApprox(thumb ? thumb_axes[k] : finger_axes[k]));
    }
  }
}

TEST(HandTest, AllegroV4SpheresMassesAndPalm) {
  const Hand hand = LoadBuiltin("allegro-v4");
  for (const Finger& f : hand.fingers()) {
    SCOPED_TRACE(f.name);
    EXPECT_DOUBLE_EQ(f.sphere_radius_m, 0.014);
    EXPECT_EQ(f.p_TS, Eigen::Vector3d::Zero());
  }
  // The public URDF masses (sum 0.9549 kg) scaled to the manual's 1.20 kg.
  const double scale = 1.20 / 0.9549;
  EXPECT_NEAR(hand.total_mass_kg(), 1.20, 1e-12);
  EXPECT_NEAR(LinkNamed(hand, "palm").mass_kg, 0.4154 * scale, 1e-15);
  EXPECT_NEAR(LinkNamed(hand, "index_link1").mass_kg, 0.065 * scale, 1e-15);
  EXPECT_NEAR(LinkNamed(hand, "ring_link3").mass_kg, 0.0096 * scale, 1e-15);
  EXPECT_NEAR(LinkNamed(hand, "thumb_link0").mass_kg, 0.0176 * scale, 1e-15);
  EXPECT_NEAR(LinkNamed(hand, "thumb_link3").mass_kg, 0.0388 * scale, 1e-15);
  EXPECT_NEAR(LinkNamed(hand, "middle_tip").mass_kg, 0.0168 * scale, 1e-15);
  // Box inertia of the proximal link box 19.6 x 27.5 x 54 mm, CoM at the box centre.
  const Link& proximal = LinkNamed(hand, "middle_link1");
  const double m = proximal.mass_kg;
  const Eigen::Vector3d d(0.0196, 0.0275, 0.054);
  EXPECT_TRUE(proximal.p_LCm.isApprox(Eigen::Vector3d(0, 0, 0.027)));
  EXPECT_NEAR(proximal.I_Cm_L(0, 0), m / 12 * (d.y() * d.y() + d.z() * d.z()), 1e-18);
  EXPECT_NEAR(proximal.I_Cm_L(1, 1), m / 12 * (d.x() * d.x() + d.z() * d.z()), 1e-18);
  EXPECT_NEAR(proximal.I_Cm_L(2, 2), m / 12 * (d.x() * d.x() + d.y() * d.y()), 1e-18);
  // Palm collision box 40.8 x 113 x 95 mm at (-9.3, 0, -47.5) mm.
  const Link& palm = LinkNamed(hand, "palm");
  ASSERT_EQ(palm.collisions.size(), 1u);
  EXPECT_EQ(palm.collisions[0].kind, CollisionShape::Kind::kBox);
  EXPECT_TRUE(palm.collisions[0].box_size_m.isApprox(Eigen::Vector3d(0.0408, 0.113, 0.095)));
  EXPECT_TRUE(palm.collisions[0].X_LG.translation().isApprox(Eigen::Vector3d(-0.0093, 0, -0.0475)));
}

// Each Allegro joint carries its CAN bus joint number in a comment inside the joint element.
TEST(HandTest, AllegroV4JointsNameTheirBusNumber) {
  const std::string text(BuiltinUrdf("allegro-v4"));
  const std::pair<std::string, int> firsts[4] = {
      {"index", 0}, {"middle", 4}, {"ring", 8}, {"thumb", 12}};
  for (const auto& [finger, first] : firsts) {
    for (int k = 0; k < 4; ++k) {
      const std::string name = finger + "_j" + std::to_string(k);
      SCOPED_TRACE(name);
      const size_t begin = text.find("<joint name=\"" + name + "\"");
      ASSERT_NE(begin, std::string::npos);
      const size_t end = text.find("</joint>", begin);
      const size_t bus = text.find("Allegro bus joint ", begin);
      ASSERT_LT(bus, end);
      EXPECT_EQ(std::stoi(text.substr(bus + 18, 3)), first + k);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Both built-in hands

TEST(HandTest, BuiltinInertiasArePhysical) {
  for (const char* name : {"dlr-hit-ii", "allegro-v4"}) {
    const Hand hand = LoadBuiltin(name);
    for (const Link& link : hand.links()) {
      SCOPED_TRACE(std::string(name) + " " + link.name);
      const bool movable =
          link.parent_joint >= 0 && hand.joints()[link.parent_joint].type != JointType::kFixed;
      if (movable || link.parent_joint < 0) {
        EXPECT_GT(link.mass_kg, 0.0);
      }
      if (link.mass_kg == 0.0) continue;
      EXPECT_LT((link.I_Cm_L - link.I_Cm_L.transpose()).norm(), 1e-20);
      Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(link.I_Cm_L).eigenvalues();
      std::sort(l.data(), l.data() + 3);
      EXPECT_GT(l[0], 0.0);
      EXPECT_GE(l[0] + l[1], l[2]);  // triangle inequality of principal moments
    }
  }
}

TEST(HandTest, BuiltinFingerLinksHaveCollisionPrimitives) {
  for (const char* name : {"dlr-hit-ii", "allegro-v4"}) {
    const Hand hand = LoadBuiltin(name);
    const Link& palm = LinkNamed(hand, "palm");
    EXPECT_FALSE(palm.collisions.empty()) << name;
    for (const Finger& f : hand.fingers()) {
      for (int i = 1; i <= 3; ++i) {
        const Link& link = LinkNamed(hand, f.name + "_link" + std::to_string(i));
        SCOPED_TRACE(std::string(name) + " " + link.name);
        ASSERT_FALSE(link.collisions.empty());
        for (const CollisionShape& c : link.collisions) {
          EXPECT_NE(c.kind, CollisionShape::Kind::kSphere);
          if (c.kind == CollisionShape::Kind::kCylinder) {
            EXPECT_GT(c.radius_m, 0.0);
            EXPECT_GT(c.length_m, 0.0);
          }
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// An unusual but valid hand

TEST(HandTest, PlanarOddHandOrderCouplingAndJointKinds) {
  const Hand hand = Hand::FromUrdf(ReadTestFile("planar_odd_hand.urdf"), "planar_odd_hand.urdf");
  ASSERT_EQ(hand.num_fingers(), 2);
  EXPECT_EQ(hand.fingers()[0].name, "thumb");  // though second in the document
  EXPECT_EQ(hand.fingers()[1].name, "index");
  EXPECT_EQ(hand.num_coordinates(), 4);
  EXPECT_EQ(hand.num_movable_joints(), 5);
  EXPECT_EQ(hand.FindCoordinate("thumb_a"), 0);
  EXPECT_EQ(hand.FindCoordinate("thumb_b"), 1);
  EXPECT_EQ(hand.FindCoordinate("index_slide"), 2);
  EXPECT_EQ(hand.FindCoordinate("index_turn"), 3);
  EXPECT_FALSE(hand.FindCoordinate("index_coupled").has_value());
  EXPECT_FALSE(hand.FindCoordinate("index_tip_joint").has_value());
  EXPECT_EQ(hand.fingers()[1].first_coordinate, 2);
  EXPECT_EQ(hand.fingers()[1].num_coordinates, 2);

  const Joint& coupled = JointNamed(hand, "index_coupled");
  EXPECT_TRUE(coupled.is_mimic);
  EXPECT_EQ(coupled.coordinate, 3);
  EXPECT_DOUBLE_EQ(coupled.mimic_multiplier, 2.0);
  EXPECT_DOUBLE_EQ(coupled.mimic_offset, 0.1);

  EXPECT_EQ(JointNamed(hand, "index_slide").type, JointType::kPrismatic);
  EXPECT_EQ(hand.lower_limits()[2], 0.0);
  EXPECT_EQ(hand.upper_limits()[2], 0.02);
  EXPECT_EQ(hand.effort_limits()[2], 5.0);
  EXPECT_EQ(JointNamed(hand, "index_turn").type, JointType::kContinuous);
  EXPECT_EQ(hand.lower_limits()[3], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(hand.upper_limits()[3], std::numeric_limits<double>::infinity());
  EXPECT_EQ(hand.effort_limits()[3], 0.5);

  // The contact sphere is the collision named "fingertip", not the first one.
  EXPECT_DOUBLE_EQ(hand.fingers()[0].sphere_radius_m, 0.008);
  EXPECT_TRUE(hand.fingers()[0].p_TS.isApprox(Eigen::Vector3d(-0.005, 0, 0)));
  EXPECT_DOUBLE_EQ(hand.fingers()[1].sphere_radius_m, 0.006);
  EXPECT_EQ(LinkNamed(hand, "thumb_tip").collisions.size(), 2u);

  // An <inertial> with rpy: the inertia is rotated into the link frame, I_L = R I_I R^T.
  const Link& l1 = LinkNamed(hand, "index_link1");
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d I_I = SymmetricFromUpper(1e-6, 1e-7, 0, 5e-6, 0, 5.5e-6);
  EXPECT_LT((l1.I_Cm_L - R * I_I * R.transpose()).norm(), 1e-20);
  EXPECT_TRUE(l1.p_LCm.isApprox(Eigen::Vector3d(0.02, 0.002, 0.001)));
  EXPECT_NEAR(hand.total_mass_kg(), 0.2 + 0.03 + 0.02 + 0.01 + 0.04 + 0.025, 1e-15);
}

TEST(HandTest, FindByName) {
  const Hand hand = LoadBuiltin("dlr-hit-ii");
  EXPECT_EQ(hand.FindFinger("thumb"), 0);
  EXPECT_EQ(hand.FindFinger("little"), 4);
  EXPECT_FALSE(hand.FindFinger("pinky").has_value());
  EXPECT_FALSE(hand.FindLink("ring_link9").has_value());
  EXPECT_FALSE(hand.FindJoint("").has_value());
  ASSERT_TRUE(hand.FindLink("ring_tip").has_value());
  EXPECT_EQ(*hand.FindLink("ring_tip"), hand.fingers()[3].tip_link);
}

TEST(HandTest, JointTypeNames) {
  EXPECT_EQ(ToString(JointType::kRevolute), "revolute");
  EXPECT_EQ(ToString(JointType::kContinuous), "continuous");
  EXPECT_EQ(ToString(JointType::kPrismatic), "prismatic");
  EXPECT_EQ(ToString(JointType::kFixed), "fixed");
}

// ---------------------------------------------------------------------------------------------
// Rejections: each bad file with its own message, naming the file and the element.

// Corrupted built-ins (truncated, bytes overwritten, spans deleted, numbers broken): the parser
// either accepts the result or throws std::invalid_argument naming the source, nothing else.
TEST(HandTest, CorruptedBuiltinsThrowOnlyInvalidArgument) {
  std::mt19937 rng(424242);
  int rejected = 0;
  for (const char* name : {"dlr-hit-ii", "allegro-v4"}) {
    const std::string original(BuiltinUrdf(name));
    std::uniform_int_distribution<size_t> pos(0, original.size() - 1);
    for (int i = 0; i < 200; ++i) {
      std::string text = original;
      switch (i % 4) {
        case 0:
          text.resize(pos(rng));
          break;
        case 1:
          for (int k = 0; k < 3; ++k) text[pos(rng)] = "<>\"/ 0.-e9"[rng() % 10];
          break;
        case 2: {
          const size_t at = pos(rng);
          text.erase(at, 40);
          break;
        }
        default: {
          const size_t at = text.find("xyz=\"", pos(rng));
          if (at != std::string::npos) text.replace(at + 5, 1, i % 8 == 3 ? "1e999 " : "- ");
        }
      }
      try {
        Hand::FromUrdf(text, "corrupted.urdf");
      } catch (const std::invalid_argument& e) {
        ++rejected;
        EXPECT_EQ(std::string(e.what()).rfind("URDF 'corrupted.urdf': ", 0), 0u) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "unexpected exception: " << e.what();
      }
    }
  }
  EXPECT_GT(rejected, 200);  // most corruptions break the document
}

TEST(HandTest, RejectsMalformedXml) {
  const std::string what = RejectionOf("malformed_xml.urdf");
  EXPECT_CONTAINS(what, "URDF 'malformed_xml.urdf': not a valid URDF document");
}

TEST(HandTest, RejectsEmptyDocument) {
  try {
    Hand::FromUrdf("", "empty.urdf");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_CONTAINS(e.what(), "URDF 'empty.urdf': not a valid URDF document");
  }
}

TEST(HandTest, RejectsHandWithoutThumb) {
  EXPECT_CONTAINS(RejectionOf("no_thumb.urdf"),
                  "URDF 'no_thumb.urdf': the thumb 'thumb' (hand traits: defaults) needs exactly "
                  "one fingertip link 'thumb_tip' (found 0)");
}

TEST(HandTest, RejectsHandWithoutFingertips) {
  EXPECT_CONTAINS(RejectionOf("no_fingertip.urdf"),
                  "URDF 'no_fingertip.urdf': no fingertip link: name each fingertip link "
                  "'<finger>_tip'");
}

TEST(HandTest, RejectsFingertipWithoutSphere) {
  EXPECT_CONTAINS(RejectionOf("tip_without_sphere.urdf"),
                  "URDF 'tip_without_sphere.urdf': link 'thumb_tip': needs <collision "
                  "name=\"fingertip\"> with a <sphere>");
}

TEST(HandTest, RejectsMimicOfUnknownJoint) {
  EXPECT_CONTAINS(RejectionOf("mimic_unknown_joint.urdf"),
                  "URDF 'mimic_unknown_joint.urdf': joint 'index_j1' <mimic "
                  "joint=\"index_j7\">: no such joint");
}

TEST(HandTest, RejectsMimicOfAnotherFingersJoint) {
  EXPECT_CONTAINS(RejectionOf("mimic_other_finger.urdf"),
                  "joint 'index_j1' <mimic>: must follow a joint of the same finger");
}

TEST(HandTest, RejectsMimicOfFixedJoint) {
  EXPECT_CONTAINS(RejectionOf("mimic_fixed_joint.urdf"),
                  "joint 'index_j1' <mimic>: must follow an actuated (non-mimic, movable) joint");
}

TEST(HandTest, RejectsRevoluteWithoutLimit) {
  // urdfdom's own check, carried into the message.
  EXPECT_CONTAINS(RejectionOf("revolute_without_limit.urdf"),
                  "URDF 'revolute_without_limit.urdf': not a valid URDF document: Joint "
                  "[index_j0] is of type REVOLUTE but it does not specify limits");
}

TEST(HandTest, RejectsNonFiniteOrigin) {
  // urdfdom refuses to read "nan" (and "inf", "1e999") as a number; its messages name the
  // component and the joint.
  const std::string what = RejectionOf("nonfinite_origin.urdf");
  EXPECT_CONTAINS(what, "URDF 'nonfinite_origin.urdf': not a valid URDF document: ");
  EXPECT_CONTAINS(what, "Unable to parse component [nan]");
  EXPECT_CONTAINS(what, "origin element for joint [index_j0]");
}

TEST(HandTest, RejectsMovableJointOffTheFingerChains) {
  EXPECT_CONTAINS(RejectionOf("joint_off_chain.urdf"),
                  "URDF 'joint_off_chain.urdf': joint 'camera_pan' is not on any palm → "
                  "fingertip chain");
}

TEST(HandTest, RejectsTipLinkWithChildren) {
  EXPECT_CONTAINS(RejectionOf("tip_with_children.urdf"),
                  "URDF 'tip_with_children.urdf': link 'thumb_tip': a fingertip link must be a "
                  "leaf (it has children)");
}

TEST(HandTest, RejectsActuatedJointWithoutEffort) {
  EXPECT_CONTAINS(RejectionOf("effort_zero.urdf"),
                  "URDF 'effort_zero.urdf': joint 'index_j0' <limit>: effort must be a positive "
                  "actuator limit");
}

TEST(HandTest, RejectsInvertedLimits) {
  EXPECT_CONTAINS(RejectionOf("limits_inverted.urdf"),
                  "URDF 'limits_inverted.urdf': joint 'index_j0' <limit>: lower and upper must "
                  "be finite with lower < upper");
}

TEST(HandTest, RejectsNegativeMass) {
  EXPECT_CONTAINS(RejectionOf("negative_mass.urdf"),
                  "URDF 'negative_mass.urdf': link 'index_link0' <inertial>: mass, origin and "
                  "inertia must be finite, mass >= 0");
}

TEST(HandTest, RejectsInertiaThatIsNotPositiveSemiDefinite) {
  EXPECT_CONTAINS(RejectionOf("inertia_not_psd.urdf"),
                  "URDF 'inertia_not_psd.urdf': link 'index_link0' <inertia>: not positive "
                  "semi-definite");
}

TEST(HandTest, RejectsMeshCollisionGeometry) {
  EXPECT_CONTAINS(RejectionOf("collision_mesh.urdf"),
                  "URDF 'collision_mesh.urdf': link 'index_link0' <collision>: only sphere, box "
                  "and cylinder geometry is supported");
}

}  // namespace
}  // namespace vsg::model
