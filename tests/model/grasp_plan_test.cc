#include "model/grasp_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include "model/sha256.h"

namespace vsg::model {
namespace {

using Json = nlohmann::ordered_json;
using Edit = std::function<void(Json&)>;

// Rotation matrix → quaternion → rotation matrix loses a few units in the last place.
constexpr double kRotationRoundTripTolerance = 5e-15;

const std::string kFixture = std::string(VSG_TEST_DATA_DIR) + "/plan_three_finger_glue_stick.json";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::string& FixtureText() {
  static const std::string text = ReadFile(kFixture);
  return text;
}

// The fixture with one edit applied, as JSON text.
std::string Edited(const Edit& edit) {
  Json j = Json::parse(FixtureText());
  edit(j);
  return j.dump(2);
}

// Parses `text` as "p.json" and expects std::invalid_argument whose message starts with
// "plan 'p.json': " and contains `expected` (usually "PATH: RULE").
void ExpectRejected(const std::string& text, const std::string& expected) {
  const std::string prefix = "plan 'p.json': ";
  try {
    GraspPlanFromJson(text, "p.json");
    ADD_FAILURE() << "accepted; expected an error containing: " << expected;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message: " << message;
    EXPECT_NE(message.find(expected, prefix.size()), std::string::npos)
        << "message: " << message << "\nexpected to contain: " << expected;
  }
}

void ExpectEditRejected(const Edit& edit, const std::string& expected) {
  ExpectRejected(Edited(edit), expected);
}

struct EditCase {
  std::string name;
  Edit edit;
  std::string expected;
};

void ExpectAllRejected(const std::vector<EditCase>& cases) {
  for (const EditCase& c : cases) {
    SCOPED_TRACE(c.name);
    ExpectEditRejected(c.edit, c.expected);
  }
}

double MaxRotationDifference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.linear() - b.linear()).cwiseAbs().maxCoeff();
}

// Field-by-field equality: every number exactly, rotations to within `rotation_tolerance`.
// (quaternions_as_read is a memo of the JSON digits, not plan content, and is not compared.)
void ExpectPlansEqual(const GraspPlan& a, const GraspPlan& b, double rotation_tolerance) {
  EXPECT_EQ(a.planner_version, b.planner_version);
  EXPECT_EQ(a.hand.name, b.hand.name);
  EXPECT_EQ(a.hand.sha256, b.hand.sha256);
  EXPECT_EQ(a.object.name, b.object.name);
  EXPECT_EQ(a.object.sha256, b.object.sha256);
  EXPECT_EQ(a.X_HO.translation(), b.X_HO.translation());
  EXPECT_LE(MaxRotationDifference(a.X_HO, b.X_HO), rotation_tolerance);
  EXPECT_EQ(a.approach, b.approach);
  EXPECT_EQ(a.arm.X_WH_grasp.translation(), b.arm.X_WH_grasp.translation());
  EXPECT_LE(MaxRotationDifference(a.arm.X_WH_grasp, b.arm.X_WH_grasp), rotation_tolerance);
  EXPECT_EQ(a.arm.approach_direction_W, b.arm.approach_direction_W);
  EXPECT_EQ(a.arm.approach_distance_m, b.arm.approach_distance_m);
  EXPECT_EQ(a.arm.approach_duration_s, b.arm.approach_duration_s);
  EXPECT_EQ(a.arm.lift_height_m, b.arm.lift_height_m);
  EXPECT_EQ(a.arm.lift_duration_s, b.arm.lift_duration_s);
  EXPECT_EQ(a.arm.hold_duration_s, b.arm.hold_duration_s);
  ASSERT_EQ(a.fingers.size(), b.fingers.size());
  for (std::size_t i = 0; i < a.fingers.size(); ++i) {
    SCOPED_TRACE("finger " + std::to_string(i));
    EXPECT_EQ(a.fingers[i].name, b.fingers[i].name);
    EXPECT_EQ(a.fingers[i].contact_point_H_m, b.fingers[i].contact_point_H_m);
    EXPECT_EQ(a.fingers[i].contact_normal_H, b.fingers[i].contact_normal_H);
    ASSERT_EQ(a.fingers[i].approach_path.size(), b.fingers[i].approach_path.size());
    for (std::size_t k = 0; k < a.fingers[i].approach_path.size(); ++k) {
      EXPECT_EQ(a.fingers[i].approach_path[k].t_s, b.fingers[i].approach_path[k].t_s);
      EXPECT_EQ(a.fingers[i].approach_path[k].p_H_m, b.fingers[i].approach_path[k].p_H_m);
    }
  }
  EXPECT_EQ(a.preshape, b.preshape);
  ASSERT_EQ(a.thumb_springs.size(), b.thumb_springs.size());
  for (std::size_t j = 0; j < a.thumb_springs.size(); ++j) {
    EXPECT_EQ(a.thumb_springs[j].finger, b.thumb_springs[j].finger);
    EXPECT_EQ(a.thumb_springs[j].rest_length_m, b.thumb_springs[j].rest_length_m);
    EXPECT_EQ(a.thumb_springs[j].stiffness_N_per_m, b.thumb_springs[j].stiffness_N_per_m);
    EXPECT_EQ(a.thumb_springs[j].damping_N_s_per_m, b.thumb_springs[j].damping_N_s_per_m);
    EXPECT_EQ(a.thumb_springs[j].engage_speed_m_per_s, b.thumb_springs[j].engage_speed_m_per_s);
  }
  ASSERT_EQ(a.collision_springs.size(), b.collision_springs.size());
  for (std::size_t j = 0; j < a.collision_springs.size(); ++j) {
    EXPECT_EQ(a.collision_springs[j].finger_a, b.collision_springs[j].finger_a);
    EXPECT_EQ(a.collision_springs[j].finger_b, b.collision_springs[j].finger_b);
    EXPECT_EQ(a.collision_springs[j].safe_distance_m, b.collision_springs[j].safe_distance_m);
    EXPECT_EQ(a.collision_springs[j].stiffness_N_per_m, b.collision_springs[j].stiffness_N_per_m);
    EXPECT_EQ(a.collision_springs[j].damping_N_s_per_m, b.collision_springs[j].damping_N_s_per_m);
  }
  EXPECT_EQ(a.contact_detection.threshold_N_m, b.contact_detection.threshold_N_m);
  EXPECT_EQ(a.contact_detection.filter_cutoff_Hz, b.contact_detection.filter_cutoff_Hz);
  EXPECT_EQ(a.contact_detection.min_duration_s, b.contact_detection.min_duration_s);
  EXPECT_EQ(a.impedance.stiffness_N_per_m, b.impedance.stiffness_N_per_m);
  EXPECT_EQ(a.impedance.damping_N_s_per_m, b.impedance.damping_N_s_per_m);
  EXPECT_EQ(a.torque_feedback.k_tau, b.torque_feedback.k_tau);
  EXPECT_EQ(a.completion.rest_speed_m_per_s, b.completion.rest_speed_m_per_s);
  EXPECT_EQ(a.completion.hold_time_s, b.completion.hold_time_s);
  EXPECT_EQ(a.quality.epsilon, b.quality.epsilon);
  EXPECT_EQ(a.quality.volume, b.quality.volume);
  EXPECT_EQ(a.quality.force_closure, b.quality.force_closure);
  EXPECT_EQ(a.quality.convention, b.quality.convention);
  EXPECT_EQ(a.rationale, b.rationale);
}

// A pseudo-random valid plan: 2…5 fingers, random names, poses, paths, parameters across
// orders of magnitude and strings with escapes and non-ASCII characters.
GraspPlan RandomPlan(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto position = [&] {
    return Eigen::Vector3d(0.4 * unit(rng) - 0.2, 0.4 * unit(rng) - 0.2, 0.4 * unit(rng) - 0.2);
  };
  auto direction = [&] {
    return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized().eval();
  };
  auto positive = [&] { return std::exp(std::log(1e-4) + unit(rng) * std::log(1e8)); };
  auto pose = [&] {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                     .normalized()
                     .toRotationMatrix();
    X.translation() = position();
    return X;
  };
  const std::vector<std::string> texts = {"",
                                          "plain",
                                          "quote \" backslash \\ slash /",
                                          "tab\tnewline\nreturn\r",
                                          "\x01\x1f control",
                                          "é ü ß",
                                          "€ 𝛆 ∑ τ",
                                          "{\"not\": \"json\"}",
                                          "mu = 0.5, rho = 0.051 m"};
  auto text = [&] { return texts[rng() % texts.size()]; };
  auto name = [&] {
    std::string s = text();
    return s.empty() ? std::string("x") : s;
  };

  GraspPlan plan;
  plan.planner_version = name();
  plan.hand = {name(), Sha256Hex(name() + std::to_string(rng()))};
  plan.object = {name(), Sha256Hex(name() + std::to_string(rng()))};
  plan.X_HO = pose();
  plan.approach = (rng() % 2) ? Approach::kTop : Approach::kSide;
  plan.arm.X_WH_grasp = pose();
  plan.arm.approach_direction_W = direction();
  plan.arm.approach_distance_m = (rng() % 4 == 0) ? 0.0 : positive();
  plan.arm.approach_duration_s = positive();
  plan.arm.lift_height_m = positive();
  plan.arm.lift_duration_s = positive();
  plan.arm.hold_duration_s = positive();

  std::vector<std::string> others = {"index", "middle", "ring", "little"};
  std::shuffle(others.begin(), others.end(), rng);
  const std::size_t n = 2 + rng() % 4;
  std::vector<std::string> names = {"thumb"};
  names.insert(names.end(), others.begin(), others.begin() + static_cast<long>(n - 1));
  for (const std::string& finger_name : names) {
    PlannedFinger finger;
    finger.name = finger_name;
    finger.contact_point_H_m = position();
    finger.contact_normal_H = direction();
    double t = 0.0;
    const int points = 2 + static_cast<int>(rng() % 5);
    for (int k = 0; k < points; ++k) {
      finger.approach_path.push_back({t, position()});
      t += 1e-3 + unit(rng);
    }
    plan.fingers.push_back(finger);
  }
  const int joints = 1 + static_cast<int>(rng() % 20);
  for (int k = 0; k < joints; ++k) {
    plan.preshape.emplace_back(
        "j" + std::to_string(joints - k) + "_" + std::to_string(rng() % 1000),
        6.0 * unit(rng) - 3.0);
  }
  // Thumb springs in a random order of the fingers; collision springs as the rule demands.
  std::vector<std::string> spring_order(names.begin() + 1, names.end());
  std::shuffle(spring_order.begin(), spring_order.end(), rng);
  for (const std::string& finger_name : spring_order) {
    plan.thumb_springs.push_back(
        {finger_name, positive(), positive(), (rng() % 5 == 0) ? 0.0 : positive()});
  }
  for (std::size_t j = 0; j + 2 < names.size(); ++j) {
    plan.collision_springs.push_back(
        {names[j + 1], names[j + 2], positive(), positive(), (rng() % 5 == 0) ? 0.0 : positive()});
  }
  plan.contact_detection = {positive(), positive(), positive()};
  plan.impedance = {positive(), positive()};
  plan.torque_feedback.k_tau = (rng() % 3 == 0) ? 1.0 : 1.0 + 10.0 * unit(rng);
  plan.completion = {positive(), positive()};
  plan.quality = {0.3 * unit(rng), 1e-6 * unit(rng), rng() % 2 == 0, name()};
  plan.rationale = text();
  return plan;
}

// ---------------------------------------------------------------------------------------------
// The fixture

TEST(GraspPlanTest, FixtureHasThePlannedValues) {
  const GraspPlan plan = GraspPlanFromJson(FixtureText(), kFixture);
  EXPECT_EQ(plan.planner_version, "vsgrasp 0.1.0");
  EXPECT_EQ(plan.hand.name, "dlr-hit-ii");
  EXPECT_EQ(plan.hand.sha256, Sha256Hex("vsgrasp test fixture: dlr-hit-ii.urdf"));
  EXPECT_EQ(plan.object.sha256, Sha256Hex("vsgrasp test fixture: glue-stick-30mm"));
  // quaternion (0, 1, 0, 0): half a turn about x.
  EXPECT_EQ(plan.X_HO.linear(), Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal().toDenseMatrix());
  EXPECT_EQ(plan.X_HO.translation(), Eigen::Vector3d(0.03, 0.012, 0.2));
  EXPECT_EQ(plan.approach, Approach::kTop);
  EXPECT_EQ(plan.arm.approach_direction_W, Eigen::Vector3d(0.0, 0.0, -1.0));
  EXPECT_EQ(plan.arm.approach_duration_s, 2.0);
  // Where the plan puts the object in W: X_WO = X_WH X_HO, upright at 50 mm above the table.
  const Eigen::Isometry3d X_WO = plan.arm.X_WH_grasp * plan.X_HO;
  EXPECT_LT((X_WO.translation() - Eigen::Vector3d(0.5, 0.0, 0.05)).norm(), 1e-15);
  EXPECT_LT((X_WO.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-15);

  ASSERT_EQ(plan.fingers.size(), 3u);
  EXPECT_EQ(plan.fingers[0].name, "thumb");
  EXPECT_EQ(plan.fingers[1].name, "index");
  EXPECT_EQ(plan.fingers[2].name, "middle");
  EXPECT_EQ(plan.fingers[1].contact_normal_H, Eigen::Vector3d(0.8, -0.6, 0.0));
  ASSERT_EQ(plan.fingers[2].approach_path.size(), 3u);
  EXPECT_EQ(plan.fingers[2].approach_path[1].t_s, 0.4);
  EXPECT_EQ(plan.fingers[2].approach_path[2].p_H_m, Eigen::Vector3d(0.01056, -0.00258, 0.17));
  // Each path ends where a 9.3 mm fingertip sphere touches the contact from outside.
  for (const PlannedFinger& finger : plan.fingers) {
    const Eigen::Vector3d sphere_centre =
        finger.contact_point_H_m - 0.0093 * finger.contact_normal_H;
    EXPECT_LT((finger.approach_path.back().p_H_m - sphere_centre).norm(), 1e-15) << finger.name;
  }

  ASSERT_EQ(plan.preshape.size(), 15u);
  EXPECT_EQ(plan.preshape.front(), (std::pair<std::string, double>("thumb_j0", 0.0)));
  EXPECT_EQ(plan.preshape[8], (std::pair<std::string, double>("middle_j2", 0.15)));
  ASSERT_EQ(plan.thumb_springs.size(), 2u);
  EXPECT_EQ(plan.thumb_springs[1].finger, "middle");
  EXPECT_EQ(plan.thumb_springs[1].stiffness_N_per_m, 220.0);
  EXPECT_EQ(plan.thumb_springs[1].damping_N_s_per_m, 100.0);
  EXPECT_EQ(plan.thumb_springs[1].rest_length_m, 0.035);
  ASSERT_EQ(plan.collision_springs.size(), 1u);
  EXPECT_EQ(plan.collision_springs[0].finger_a, "index");
  EXPECT_EQ(plan.collision_springs[0].finger_b, "middle");
  EXPECT_EQ(plan.collision_springs[0].safe_distance_m, 0.025);
  EXPECT_EQ(plan.collision_springs[0].stiffness_N_per_m, 160.0);
  EXPECT_EQ(plan.contact_detection.filter_cutoff_Hz, 50.0);
  EXPECT_EQ(plan.torque_feedback.k_tau, 2.0);
  EXPECT_EQ(plan.completion.hold_time_s, 0.3);
  EXPECT_EQ(plan.quality.volume, 2.17e-05);
  EXPECT_TRUE(plan.quality.force_closure);
}

// The fixture is in the canonical form: writing what was read reproduces the file exactly.
TEST(GraspPlanTest, FixtureIsCanonicalToJsonOutput) {
  EXPECT_EQ(ToJson(GraspPlanFromJson(FixtureText(), kFixture)), FixtureText());
}

// docs/grasp-plan.md shows the fixture as its example; the two must not drift apart.
TEST(GraspPlanTest, DocumentationExampleIsTheFixture) {
  const std::string doc = ReadFile(std::string(VSG_TEST_DATA_DIR) + "/../../../docs/grasp-plan.md");
  const std::string open = "```json\n";
  const std::size_t begin = doc.find(open);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("```", begin + open.size());
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(doc.substr(begin + open.size(), end - begin - open.size()), FixtureText());
}

// ---------------------------------------------------------------------------------------------
// Round trip

TEST(GraspPlanTest, RoundTripIsFieldByFieldEqualAndByteStable) {
  GraspPlan plan = GraspPlanFromJson(FixtureText(), kFixture);
  // A rotation whose quaternion is not exactly representable, and the preshape out of order.
  plan.X_HO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  plan.arm.X_WH_grasp.linear() =
      Eigen::AngleAxisd(2.9, Eigen::Vector3d(-3, 1, 0.5).normalized()).toRotationMatrix();
  std::reverse(plan.preshape.begin(), plan.preshape.end());
  plan.rationale = "quotes \" and \\ and\nnewlines, é, €, 𝛆";
  const std::string first = ToJson(plan);
  const GraspPlan parsed = GraspPlanFromJson(first, "first");
  ExpectPlansEqual(plan, parsed, kRotationRoundTripTolerance);
  const std::string second = ToJson(parsed);
  EXPECT_EQ(first, second);
  // From the first parse on, the rotation matrices themselves are reproduced bit for bit.
  EXPECT_EQ(GraspPlanFromJson(second, "second").X_HO.linear(), parsed.X_HO.linear());
}

TEST(GraspPlanTest, RandomPlansRoundTrip) {
  std::mt19937_64 rng(0x5eed'9a5b);
  double worst_rotation_error = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const GraspPlan plan = RandomPlan(rng);
    ASSERT_NO_THROW(ValidateGraspPlan(plan, "random"));
    const std::string first = ToJson(plan);
    const GraspPlan parsed = GraspPlanFromJson(first, "random");
    ExpectPlansEqual(plan, parsed, kRotationRoundTripTolerance);
    worst_rotation_error =
        std::max({worst_rotation_error, MaxRotationDifference(plan.X_HO, parsed.X_HO),
                  MaxRotationDifference(plan.arm.X_WH_grasp, parsed.arm.X_WH_grasp)});
    const std::string second = ToJson(parsed);
    ASSERT_EQ(first, second);
    const GraspPlan again = GraspPlanFromJson(second, "random");
    EXPECT_EQ(again.X_HO.linear(), parsed.X_HO.linear());
    EXPECT_EQ(again.arm.X_WH_grasp.linear(), parsed.arm.X_WH_grasp.linear());
    if (HasFailure()) break;
  }
  std::ostringstream worst;
  worst << worst_rotation_error;
  RecordProperty("worst_rotation_error", worst.str());
  EXPECT_LE(worst_rotation_error, kRotationRoundTripTolerance);
}

TEST(GraspPlanTest, WritesUnitQuaternionsWithNonNegativeW) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    GraspPlan plan = GraspPlanFromJson(FixtureText(), kFixture);
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    plan.X_HO.linear() = q.toRotationMatrix();
    const Json j = Json::parse(ToJson(plan));
    const Json& written = j["X_HO"]["quaternion_wxyz"];
    const Eigen::Quaterniond w(written[0].get<double>(), written[1].get<double>(),
                               written[2].get<double>(), written[3].get<double>());
    EXPECT_GE(w.w(), 0.0);
    EXPECT_NEAR(w.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::abs(w.dot(q)), 1.0, 1e-15);  // the same rotation (q or −q)
  }
}

TEST(GraspPlanTest, AcceptsIntegersNegativeWAndNearUnitQuaternions) {
  const std::string text = Edited([](Json& j) {
    j["torque_feedback"]["k_tau"] = 3;  // an integer where a number is expected
    j["X_HO"]["quaternion_wxyz"] = {-1.0000004, 0.0, 0.0, 0.0};  // −identity, |q| − 1 = 4e-7
  });
  GraspPlan plan = GraspPlanFromJson(text, "p.json");
  EXPECT_EQ(plan.torque_feedback.k_tau, 3.0);
  EXPECT_EQ(plan.X_HO.linear(), Eigen::Matrix3d::Identity());  // normalised on reading
  // Written back digit for digit while the rotation is unchanged ...
  EXPECT_NE(ToJson(plan).find("\"quaternion_wxyz\": [-1.0000004, 0.0, 0.0, 0.0]"),
            std::string::npos);
  // ... and as the canonical quaternion of the new rotation once it changes.
  plan.X_HO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Json written = Json::parse(ToJson(plan));
  const Json& q = written["X_HO"]["quaternion_wxyz"];
  EXPECT_NEAR(q[0].get<double>(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(q[1].get<double>(), 0.0);
  EXPECT_EQ(q[2].get<double>(), 0.0);
  EXPECT_NEAR(q[3].get<double>(), std::sqrt(0.5), 1e-15);
}

TEST(GraspPlanTest, WritesBackQuaternionDigitsAsRead) {
  // Seven digits, norm 1 − 2.4e-9: a hand-written quaternion survives a read and a write.
  const std::string text = Edited([](Json& j) {
    j["arm"]["X_WH_grasp"]["quaternion_wxyz"] = {0.7071068, 0.0, 0.7071068, 0.0};
  });
  const GraspPlan plan = GraspPlanFromJson(text, "p.json");
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((plan.arm.X_WH_grasp.linear() - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NE(ToJson(plan).find("\"quaternion_wxyz\": [0.7071068, 0.0, 0.7071068, 0.0]"),
            std::string::npos);
}

TEST(GraspPlanTest, KeepsThePreshapeJointOrder) {
  const std::string text = Edited([](Json& j) {
    j["preshape"] = Json::object();
    j["preshape"]["z_last_alphabetically"] = 0.5;
    j["preshape"]["a_first_alphabetically"] = -0.25;
  });
  const GraspPlan plan = GraspPlanFromJson(text, "p.json");
  ASSERT_EQ(plan.preshape.size(), 2u);
  EXPECT_EQ(plan.preshape[0].first, "z_last_alphabetically");
  EXPECT_EQ(plan.preshape[1].second, -0.25);
  const std::string written = ToJson(plan);
  EXPECT_LT(written.find("z_last_alphabetically"), written.find("a_first_alphabetically"));
}

TEST(GraspPlanTest, TwoAndFiveFingerPlansAreValid) {
  const GraspPlan two = GraspPlanFromJson(Edited([](Json& j) {
                                            j["fingers"].erase(2);
                                            j["thumb_springs"].erase(1);
                                            j["collision_springs"] = Json::array();
                                          }),
                                          "p.json");
  EXPECT_EQ(two.fingers.size(), 2u);
  EXPECT_TRUE(two.collision_springs.empty());

  GraspPlan five = GraspPlanFromJson(FixtureText(), kFixture);
  for (const std::string name : {"ring", "little"}) {
    PlannedFinger finger = five.fingers.back();
    finger.name = name;
    five.fingers.push_back(finger);
    five.thumb_springs.push_back({name, 0.05, 220.0, 100.0});
    five.collision_springs.push_back(
        {five.fingers[five.fingers.size() - 2].name, name, 0.03, 160.0, 80.0});
  }
  EXPECT_NO_THROW(ValidateGraspPlan(five, "five"));
  EXPECT_EQ(GraspPlanFromJson(ToJson(five), "five").collision_springs[2].finger_b, "little");
}

// ---------------------------------------------------------------------------------------------
// Schema rejections: unknown, missing and duplicate fields, types, non-finite numbers, version,
// malformed JSON.

TEST(GraspPlanSchemaTest, RejectsUnknownFieldsNamingThePath) {
  ExpectAllRejected({
      {"finger", [](Json& j) { j["fingers"][1]["springz"] = 1; },
       "fingers[1].springz: unknown field (expected: name, contact_point_H_m, contact_normal_H, "
       "approach_path)"},
      {"top level", [](Json& j) { j["colour"] = "red"; }, "colour: unknown field"},
      {"path point", [](Json& j) { j["fingers"][2]["approach_path"][1]["v_m_per_s"] = 0.0; },
       "fingers[2].approach_path[1].v_m_per_s: unknown field"},
      {"pose",
       [](Json& j) {
         j["arm"]["X_WH_grasp"]["rpy"] = {0, 0, 0};
       },
       "arm.X_WH_grasp.rpy: unknown field (expected: position_m, quaternion_wxyz)"},
      {"odd key", [](Json& j) { j["quality"]["ε value"] = 0.1; },
       "quality[\"ε value\"]: unknown field"},
  });
}

TEST(GraspPlanSchemaTest, RejectsMissingRequiredFields) {
  ExpectAllRejected({
      {"finger normal", [](Json& j) { j["fingers"][2].erase("contact_normal_H"); },
       "fingers[2].contact_normal_H: missing required field"},
      {"section", [](Json& j) { j.erase("quality"); }, "quality: missing required field"},
      {"spring", [](Json& j) { j["thumb_springs"][0].erase("rest_length_m"); },
       "thumb_springs[0].rest_length_m: missing required field"},
      {"rationale", [](Json& j) { j.erase("rationale"); }, "rationale: missing required field"},
      {"quaternion", [](Json& j) { j["X_HO"].erase("quaternion_wxyz"); },
       "X_HO.quaternion_wxyz: missing required field"},
  });
}

TEST(GraspPlanSchemaTest, RejectsWrongTypes) {
  ExpectAllRejected({
      {"string for number", [](Json& j) { j["thumb_springs"][0]["stiffness_N_per_m"] = "220"; },
       "thumb_springs[0].stiffness_N_per_m: expected a number, got the string \"220\""},
      {"object for array", [](Json& j) { j["fingers"] = Json::object(); },
       "fingers: expected an array, got an object"},
      {"number for bool", [](Json& j) { j["quality"]["force_closure"] = 1; },
       "quality.force_closure: expected true or false, got a number"},
      {"number for string", [](Json& j) { j["fingers"][0]["name"] = 5; },
       "fingers[0].name: expected a string, got a number"},
      {"bool for number", [](Json& j) { j["torque_feedback"]["k_tau"] = true; },
       "torque_feedback.k_tau: expected a number, got true"},
      {"short vector",
       [](Json& j) {
         j["fingers"][0]["contact_point_H_m"] = {0.1, 0.2};
       },
       "fingers[0].contact_point_H_m: expected an array of 3 numbers, got an array of 2 elements"},
      {"vector element", [](Json& j) { j["fingers"][0]["contact_point_H_m"][1] = "y"; },
       "fingers[0].contact_point_H_m[1]: expected a number, got the string \"y\""},
      {"quaternion of 3",
       [](Json& j) {
         j["X_HO"]["quaternion_wxyz"] = {1, 0, 0};
       },
       "X_HO.quaternion_wxyz: expected an array of 4 numbers, got an array of 3 elements"},
      {"section not object", [](Json& j) { j["impedance"] = 300.0; },
       "impedance: expected an object, got a number"},
      {"preshape array",
       [](Json& j) {
         j["preshape"] = {0.1, 0.2};
       },
       "preshape: expected an object {joint name: value}, got an array of 2 elements"},
      {"preshape value", [](Json& j) { j["preshape"]["index_j1"] = "0.3"; },
       "preshape.index_j1: expected a number, got the string \"0.3\""},
      {"path point", [](Json& j) { j["fingers"][1]["approach_path"][0] = 0.0; },
       "fingers[1].approach_path[0]: expected an object, got a number"},
  });
}

// The fixture text with one number (0.0693, the thumb's second path point x) replaced by `token`.
std::string WithThumbPathX(const std::string& token) {
  std::string text = FixtureText();
  const std::size_t at = text.find("0.0693");
  EXPECT_NE(at, std::string::npos);
  return text.replace(at, 6, token);
}

TEST(GraspPlanSchemaTest, RejectsNonFiniteNumbers) {
  const std::string path = "fingers[0].approach_path[1].position_m[0]: ";
  ExpectRejected(WithThumbPathX("1e999"),
                 path + "number 1e999 is out of range (numbers must be finite)");
  ExpectRejected(WithThumbPathX("-1e999"), path + "number -1e999 is out of range");
  ExpectRejected(WithThumbPathX("\"NaN\""), path + "expected a number, got the string \"NaN\"");
  ExpectRejected(WithThumbPathX("\"inf\""), path + "expected a number, got the string \"inf\"");
  ExpectRejected(WithThumbPathX("null"), path + "expected a number, got null");
  // NaN, Infinity are not JSON: a syntax error at the token.
  ExpectRejected(WithThumbPathX("NaN"), "malformed JSON: syntax error while parsing value");
  ExpectRejected(WithThumbPathX("Infinity"), "malformed JSON: syntax error while parsing value");
  // Underflow to a (finite) zero or subnormal is a number like any other.
  EXPECT_EQ(
      GraspPlanFromJson(WithThumbPathX("1e-400"), "p.json").fingers[0].approach_path[1].p_H_m.x(),
      0.0);
}

TEST(GraspPlanSchemaTest, RejectsDuplicateFields) {
  std::string text = FixtureText();
  const std::string thumb = "\"name\": \"thumb\",";
  text.insert(text.find(thumb), thumb + " ");
  ExpectRejected(text, "fingers[0].name: duplicate field");
  std::string preshape = FixtureText();
  preshape.insert(preshape.find("\"thumb_j1\""), "\"thumb_j0\": 0.5, ");
  ExpectRejected(preshape, "preshape.thumb_j0: duplicate field");
}

TEST(GraspPlanSchemaTest, RejectsWrongSchemaVersionSayingWhichIsSupported) {
  ExpectEditRejected([](Json& j) { j["schema"] = "vsgrasp.grasp_plan/0"; },
                     "schema: unsupported schema \"vsgrasp.grasp_plan/0\"; supported: "
                     "\"vsgrasp.grasp_plan/1\", \"vsgrasp.grasp_plan/2\"");
  // The version is checked before the fields: a newer plan with new fields reports its version.
  ExpectEditRejected(
      [](Json& j) {
        j["schema"] = "vsgrasp.grasp_plan/3";
        j["new_field"] = 1;
      },
      "schema: unsupported schema \"vsgrasp.grasp_plan/3\"");
  ExpectEditRejected([](Json& j) { j.erase("schema"); },
                     "schema: missing required field; supported: \"vsgrasp.grasp_plan/1\", "
                     "\"vsgrasp.grasp_plan/2\"");
  ExpectEditRejected([](Json& j) { j["schema"] = 1; }, "schema: expected a string, got a number");
}

// Version 2: version 1 plus an optional object path; still strict about everything else.
TEST(GraspPlanSchemaTest, VersionTwoAddsAnOptionalObjectPathAndNothingElse) {
  Json j = Json::parse(FixtureText());
  j["schema"] = "vsgrasp.grasp_plan/2";
  j["object"]["path"] = "../meshes/glue stick.obj";
  const GraspPlan plan = GraspPlanFromJson(j.dump(), "v2");
  EXPECT_EQ(plan.object.path, "../meshes/glue stick.obj");
  EXPECT_TRUE(plan.hand.path.empty());
  // Written as version 2 (it has a path), and read back to the same plan and bytes.
  const std::string text = ToJson(plan);
  EXPECT_NE(text.find("\"schema\": \"vsgrasp.grasp_plan/2\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"path\": \"../meshes/glue stick.obj\""), std::string::npos) << text;
  EXPECT_EQ(ToJson(GraspPlanFromJson(text, "again")), text);
  // A version-2 document without a path reads; it is written as version 1, the lowest version
  // that holds it, byte for byte the version-1 fixture.
  Json no_path = Json::parse(FixtureText());
  no_path["schema"] = "vsgrasp.grasp_plan/2";
  EXPECT_EQ(ToJson(GraspPlanFromJson(no_path.dump(2), "v2 without path")), FixtureText());
  // The path only in version 2, only for the object, never empty; other fields still unknown.
  ExpectEditRejected([](Json& p) { p["object"]["path"] = "m.obj"; },
                     "object.path: unknown field in schema \"vsgrasp.grasp_plan/1\" (an object "
                     "path needs schema \"vsgrasp.grasp_plan/2\")");
  ExpectEditRejected(
      [](Json& p) {
        p["schema"] = "vsgrasp.grasp_plan/2";
        p["hand"]["path"] = "hand.urdf";
      },
      "hand.path: unknown field (expected: name, sha256, traits_sha256 (optional))");
  ExpectEditRejected(
      [](Json& p) {
        p["schema"] = "vsgrasp.grasp_plan/2";
        p["object"]["path"] = "";
      },
      "object.path: must not be empty");
  ExpectEditRejected(
      [](Json& p) {
        p["schema"] = "vsgrasp.grasp_plan/2";
        p["object"]["path"] = 3;
      },
      "object.path: expected a string, got a number");
  ExpectEditRejected(
      [](Json& p) {
        p["schema"] = "vsgrasp.grasp_plan/2";
        p["object"]["url"] = "x";
      },
      "object.url: unknown field (expected: name, sha256, path (optional), mass_kg "
      "(optional), friction (optional))");
}

// Version 2 also records the object as planned: its mass [kg] and friction, each optional,
// finite and positive, written only when set, and never in version 1.
TEST(GraspPlanSchemaTest, VersionTwoRecordsTheObjectsMassAndFriction) {
  Json j = Json::parse(FixtureText());
  j["schema"] = "vsgrasp.grasp_plan/2";
  j["object"]["mass_kg"] = 0.118;
  j["object"]["friction"] = 0.7;
  const GraspPlan plan = GraspPlanFromJson(j.dump(), "v2 mass");
  ASSERT_TRUE(plan.object.mass_kg.has_value());
  ASSERT_TRUE(plan.object.friction.has_value());
  EXPECT_EQ(*plan.object.mass_kg, 0.118);
  EXPECT_EQ(*plan.object.friction, 0.7);
  EXPECT_TRUE(plan.object.path.empty());
  // A mass alone makes the plan version 2 (version 1 cannot hold it); the text reads back to
  // the same bytes, and the hand record takes no mass.
  const std::string text = ToJson(plan);
  EXPECT_NE(text.find("\"schema\": \"vsgrasp.grasp_plan/2\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"mass_kg\": 0.118"), std::string::npos) << text;
  EXPECT_EQ(ToJson(GraspPlanFromJson(text, "again")), text);
  GraspPlan without = plan;
  without.object.mass_kg.reset();
  without.object.friction.reset();
  EXPECT_EQ(ToJson(without), FixtureText());
  ExpectEditRejected([](Json& p) { p["object"]["mass_kg"] = 0.1; },
                     "object.mass_kg: unknown field in schema \"vsgrasp.grasp_plan/1\" (an "
                     "object mass needs schema \"vsgrasp.grasp_plan/2\")");
  ExpectEditRejected([](Json& p) { p["object"]["friction"] = 0.5; },
                     "object.friction: unknown field in schema \"vsgrasp.grasp_plan/1\"");
  for (const double bad : {0.0, -0.2}) {
    ExpectEditRejected(
        [bad](Json& p) {
          p["schema"] = "vsgrasp.grasp_plan/2";
          p["object"]["mass_kg"] = bad;
        },
        "object.mass_kg: must be > 0");
  }
  ExpectEditRejected(
      [](Json& p) {
        p["schema"] = "vsgrasp.grasp_plan/2";
        p["object"]["friction"] = "high";
      },
      "object.friction: expected a number, got the string \"high\"");
  ExpectEditRejected(
      [](Json& p) {
        p["schema"] = "vsgrasp.grasp_plan/2";
        p["hand"]["mass_kg"] = 1.0;
      },
      "hand.mass_kg: unknown field (expected: name, sha256, traits_sha256 "
      "(optional))");
}

// Version 2 records the hash of the hand's traits beside its URDF's (model::HandTraitsSha256):
// optional, a SHA-256 digest, written only when set, never in version 1, never for the object.
TEST(GraspPlanSchemaTest, VersionTwoRecordsTheHandTraitsHash) {
  const std::string digest(64, 'a');
  Json j = Json::parse(FixtureText());
  j["schema"] = "vsgrasp.grasp_plan/2";
  j["hand"]["traits_sha256"] = digest;
  const GraspPlan plan = GraspPlanFromJson(j.dump(), "v2 traits");
  EXPECT_EQ(plan.hand.traits_sha256, digest);
  const std::string text = ToJson(plan);
  EXPECT_NE(text.find("\"schema\": \"vsgrasp.grasp_plan/2\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"traits_sha256\": \"" + digest + "\""), std::string::npos) << text;
  EXPECT_EQ(ToJson(GraspPlanFromJson(text, "again")), text);
  GraspPlan without = plan;
  without.hand.traits_sha256.clear();
  EXPECT_EQ(ToJson(without), FixtureText());
  ExpectEditRejected([&](Json& p) { p["hand"]["traits_sha256"] = digest; },
                     "hand.traits_sha256: unknown field in schema \"vsgrasp.grasp_plan/1\" (the "
                     "hand traits' hash needs schema \"vsgrasp.grasp_plan/2\")");
  ExpectEditRejected(
      [](Json& p) {
        p["schema"] = "vsgrasp.grasp_plan/2";
        p["hand"]["traits_sha256"] = "ABC";
      },
      "hand.traits_sha256: must be a SHA-256 digest: 64 lowercase hexadecimal characters, got "
      "\"ABC\"");
  ExpectEditRejected(
      [&](Json& p) {
        p["schema"] = "vsgrasp.grasp_plan/2";
        p["object"]["traits_sha256"] = digest;
      },
      "object.traits_sha256: unknown field (expected: name, sha256, path (optional), mass_kg "
      "(optional), friction (optional))");
}

// Line and column (1-based) of byte `offset` in `text`.
std::pair<std::size_t, std::size_t> LineColumn(const std::string& text, std::size_t offset) {
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(
                                   text.begin(), text.begin() + static_cast<long>(offset), '\n'));
  const std::size_t line_start = text.rfind('\n', offset - 1) + 1;
  return {line, offset - line_start + 1};
}

TEST(GraspPlanSchemaTest, RejectsMalformedJsonWithLineAndColumn) {
  {
    std::string text = FixtureText();
    const std::size_t comma = text.find("\"approach\": \"top\",") + 18;  // after the comma
    text.insert(comma, ",");
    const auto [line, column] = LineColumn(text, comma);
    EXPECT_EQ(line, 13u);
    ExpectRejected(text, "line 13, column " + std::to_string(column) +
                             ": malformed JSON: syntax error while parsing object key");
  }
  {
    std::string text = FixtureText();
    const std::size_t brace = text.rfind('}');
    ExpectRejected(text.substr(0, brace), "malformed JSON: syntax error while parsing object");
  }
  ExpectRejected("",
                 "line 1, column 1: malformed JSON: syntax error while parsing value - unexpected "
                 "end of input");
  ExpectRejected(
      FixtureText() + "{}",
      "malformed JSON: syntax error while parsing value - unexpected '{'; expected end of input");
  ExpectRejected(
      "{\"schema\": \"vsgrasp.grasp_plan/1\" // comment\n}",
      "line 1, column 35: malformed JSON: syntax error while parsing object - invalid literal");
  ExpectRejected(
      "{\"schema\": \"\xff\"}",
      "malformed JSON: syntax error while parsing value - invalid string: ill-formed UTF-8 byte");
  ExpectRejected("[]", "(document): expected a JSON object, got an array of 0 elements");
  ExpectRejected(std::string(1000, '[') + std::string(1000, ']'),
                 "[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]"
                 "[0][0][0][0][0]: nested deeper than 32 levels");
  ExpectRejected(std::string(1000, '['), "nested deeper than 32 levels");
}

// ---------------------------------------------------------------------------------------------
// ValidateGraspPlan rules, through the JSON form (GraspPlanFromJson calls it).

TEST(GraspPlanValidationTest, RejectsBadFingerSets) {
  ExpectAllRejected({
      {"one finger",
       [](Json& j) {
         j["fingers"].erase(2);
         j["fingers"].erase(1);
         j["thumb_springs"] = Json::array();
         j["collision_springs"] = Json::array();
       },
       "fingers: a grasp needs at least 2 fingers (the thumb first), got 1"},
      // The plan names no hand, so fingers[0] is the thumb whatever its name (the hand's traits
      // name it: executor::BuildExecutorConfig checks it against the hand); a thumb finger not
      // first then shows as a thumb spring to fingers[0].
      {"thumb not first", [](Json& j) { std::swap(j["fingers"][0], j["fingers"][1]); },
       "thumb_springs[0].finger: a thumb spring joins the thumb (fingers[0], \"index\") to "
       "another finger, got \"index\""},
      {"duplicate name", [](Json& j) { j["fingers"][2]["name"] = "index"; },
       "fingers[2].name: duplicate finger \"index\" (also fingers[1])"},
      {"second thumb", [](Json& j) { j["fingers"][2]["name"] = "thumb"; },
       "fingers[2].name: duplicate finger \"thumb\" (also fingers[0])"},
      {"empty name", [](Json& j) { j["fingers"][1]["name"] = ""; },
       "fingers[1].name: must not be empty"},
      {"six fingers",
       [](Json& j) {
         for (int k = 0; k < 3; ++k) j["fingers"].push_back(j["fingers"][1]);
       },
       "fingers: at most 5 fingers, got 6"},
  });
}

TEST(GraspPlanValidationTest, RejectsBadThumbSprings) {
  ExpectAllRejected({
      {"count", [](Json& j) { j["thumb_springs"].erase(1); },
       "thumb_springs: a 3-finger grasp needs 2 thumb springs (one per non-thumb finger), got 1"},
      {"not participating", [](Json& j) { j["thumb_springs"][1]["finger"] = "ring"; },
       "thumb_springs[1].finger: \"ring\" is not a participating finger (fingers: thumb, index, "
       "middle)"},
      {"to the thumb", [](Json& j) { j["thumb_springs"][0]["finger"] = "thumb"; },
       "thumb_springs[0].finger: a thumb spring joins the thumb (fingers[0], \"thumb\") to "
       "another finger, got \"thumb\""},
      {"twice", [](Json& j) { j["thumb_springs"][1]["finger"] = "index"; },
       "thumb_springs[1].finger: \"index\" already has a thumb spring (thumb_springs[0])"},
      {"stiffness", [](Json& j) { j["thumb_springs"][0]["stiffness_N_per_m"] = 0.0; },
       "thumb_springs[0].stiffness_N_per_m: must be > 0, got 0"},
      {"damping", [](Json& j) { j["thumb_springs"][1]["damping_N_s_per_m"] = -1.5; },
       "thumb_springs[1].damping_N_s_per_m: must be >= 0, got -1.5"},
      {"rest length", [](Json& j) { j["thumb_springs"][1]["rest_length_m"] = -0.01; },
       "thumb_springs[1].rest_length_m: must be > 0, got -0.01"},
      {"engage speed", [](Json& j) { j["thumb_springs"][0]["engage_speed_m_per_s"] = -0.05; },
       "thumb_springs[0].engage_speed_m_per_s: must be >= 0, got -0.05"},
      {"engage speed type", [](Json& j) { j["thumb_springs"][0]["engage_speed_m_per_s"] = "fast"; },
       "thumb_springs[0].engage_speed_m_per_s: expected a number"},
      {"unknown spring field", [](Json& j) { j["thumb_springs"][0]["engage"] = 1; },
       "thumb_springs[0].engage: unknown field (expected: finger, rest_length_m, "
       "stiffness_N_per_m, damping_N_s_per_m, engage_speed_m_per_s (optional))"},
  });
  // The optional engagement speed: absent means 0 (the paper's law) and is not written; a
  // positive value is read and written back.
  const GraspPlan without = GraspPlanFromJson(FixtureText(), kFixture);
  for (const ThumbSpring& spring : without.thumb_springs) {
    EXPECT_EQ(spring.engage_speed_m_per_s, 0.0);
  }
  EXPECT_EQ(ToJson(without).find("engage_speed_m_per_s"), std::string::npos);
  const GraspPlan with = GraspPlanFromJson(
      Edited([](Json& j) { j["thumb_springs"][1]["engage_speed_m_per_s"] = 0.04; }), "p.json");
  EXPECT_EQ(with.thumb_springs[1].engage_speed_m_per_s, 0.04);
  EXPECT_EQ(with.thumb_springs[0].engage_speed_m_per_s, 0.0);
  EXPECT_EQ(GraspPlanFromJson(ToJson(with), "again").thumb_springs[1].engage_speed_m_per_s, 0.04);
  // Any order of the non-thumb fingers, and zero damping, are fine.
  EXPECT_NO_THROW(GraspPlanFromJson(Edited([](Json& j) {
                                      std::swap(j["thumb_springs"][0], j["thumb_springs"][1]);
                                      j["thumb_springs"][0]["damping_N_s_per_m"] = 0.0;
                                    }),
                                    "p.json"));
}

TEST(GraspPlanValidationTest, RejectsBadCollisionSprings) {
  ExpectAllRejected({
      {"count", [](Json& j) { j["collision_springs"] = Json::array(); },
       "collision_springs: a 3-finger grasp needs 1 collision spring (one per pair of consecutive "
       "non-thumb fingers), got 0"},
      {"two-finger count",
       [](Json& j) {
         j["fingers"].erase(2);
         j["thumb_springs"].erase(1);
       },
       "collision_springs: a 2-finger grasp needs 0 collision springs"},
      {"reversed",
       [](Json& j) {
         std::swap(j["collision_springs"][0]["finger_a"], j["collision_springs"][0]["finger_b"]);
       },
       "collision_springs[0].finger_a: must be \"index\", fingers[1] (collision_springs[j] joins "
       "fingers[j+1] and fingers[j+2], consecutive non-thumb fingers in plan order), got "
       "\"middle\""},
      {"to the thumb", [](Json& j) { j["collision_springs"][0]["finger_b"] = "thumb"; },
       "collision_springs[0].finger_b: must be \"middle\", fingers[2]"},
      {"safe distance", [](Json& j) { j["collision_springs"][0]["safe_distance_m"] = 0.0; },
       "collision_springs[0].safe_distance_m: must be > 0, got 0"},
      {"stiffness", [](Json& j) { j["collision_springs"][0]["stiffness_N_per_m"] = -160.0; },
       "collision_springs[0].stiffness_N_per_m: must be > 0, got -160"},
      {"damping", [](Json& j) { j["collision_springs"][0]["damping_N_s_per_m"] = -80.0; },
       "collision_springs[0].damping_N_s_per_m: must be >= 0, got -80"},
  });
}

TEST(GraspPlanValidationTest, RejectsBadPathsNormalsAndDirections) {
  ExpectAllRejected({
      {"one point",
       [](Json& j) {
         j["fingers"][1]["approach_path"].erase(0);
         j["fingers"][1]["approach_path"].erase(0);
       },
       "fingers[1].approach_path: needs at least 2 points (the preshape at t_s = 0 and the "
       "contact), got 1"},
      {"start", [](Json& j) { j["fingers"][1]["approach_path"][0]["t_s"] = 0.1; },
       "fingers[1].approach_path[0].t_s: the path must start at t_s = 0, got 0.1"},
      {"equal times", [](Json& j) { j["fingers"][2]["approach_path"][2]["t_s"] = 0.4; },
       "fingers[2].approach_path[2].t_s: times must strictly increase, got 0.4 after 0.4"},
      {"decreasing", [](Json& j) { j["fingers"][0]["approach_path"][1]["t_s"] = 0.9; },
       "fingers[0].approach_path[2].t_s: times must strictly increase, got 0.8 after 0.9"},
      {"normal",
       [](Json& j) {
         j["fingers"][1]["contact_normal_H"] = {0.0, 2.0, 0.0};
       },
       "fingers[1].contact_normal_H: must be a unit vector (norm within 1e-6 of 1), norm is 2"},
      {"zero normal",
       [](Json& j) {
         j["fingers"][0]["contact_normal_H"] = {0.0, 0.0, 0.0};
       },
       "fingers[0].contact_normal_H: must be a unit vector (norm within 1e-6 of 1), norm is 0"},
      {"approach direction",
       [](Json& j) {
         j["arm"]["approach_direction_W"] = {0.0, 0.0, -0.5};
       },
       "arm.approach_direction_W: must be a unit vector (norm within 1e-6 of 1), norm is 0.5"},
      {"quaternion",
       [](Json& j) {
         j["X_HO"]["quaternion_wxyz"] = {1.0, 0.01, 0.0, 0.0};
       },
       "X_HO.quaternion_wxyz: must be a unit quaternion [w, x, y, z] (norm within 1e-6 of 1), "
       "norm is 1.00004999875"},
      {"arm quaternion",
       [](Json& j) {
         j["arm"]["X_WH_grasp"]["quaternion_wxyz"] = {0, 0, 0, 0};
       },
       "arm.X_WH_grasp.quaternion_wxyz: must be a unit quaternion"},
  });
  // A normal off unit length by less than the tolerance is accepted as written.
  const GraspPlan plan =
      GraspPlanFromJson(Edited([](Json& j) {
                          j["fingers"][0]["contact_normal_H"] = {-1.0000009, 0.0, 0.0};
                        }),
                        "p.json");
  EXPECT_EQ(plan.fingers[0].contact_normal_H.x(), -1.0000009);
}

TEST(GraspPlanValidationTest, RejectsBadGainsThresholdsAndDurations) {
  ExpectAllRejected({
      {"k_tau", [](Json& j) { j["torque_feedback"]["k_tau"] = 0.5; },
       "torque_feedback.k_tau: must be >= 1 (1 disables the feedback), got 0.5"},
      {"threshold", [](Json& j) { j["contact_detection"]["threshold_N_m"] = 0.0; },
       "contact_detection.threshold_N_m: must be > 0, got 0"},
      {"rest speed", [](Json& j) { j["completion"]["rest_speed_m_per_s"] = -0.01; },
       "completion.rest_speed_m_per_s: must be > 0, got -0.01"},
      {"cutoff", [](Json& j) { j["contact_detection"]["filter_cutoff_Hz"] = 0.0; },
       "contact_detection.filter_cutoff_Hz: must be > 0, got 0"},
      {"min duration", [](Json& j) { j["contact_detection"]["min_duration_s"] = 0.0; },
       "contact_detection.min_duration_s: must be > 0, got 0"},
      {"hold time", [](Json& j) { j["completion"]["hold_time_s"] = 0.0; },
       "completion.hold_time_s: must be > 0, got 0"},
      {"approach duration", [](Json& j) { j["arm"]["approach_duration_s"] = 0.0; },
       "arm.approach_duration_s: must be > 0, got 0"},
      {"lift duration", [](Json& j) { j["arm"]["lift_duration_s"] = -1.0; },
       "arm.lift_duration_s: must be > 0, got -1"},
      {"hold duration", [](Json& j) { j["arm"]["hold_duration_s"] = 0.0; },
       "arm.hold_duration_s: must be > 0, got 0"},
      {"lift height", [](Json& j) { j["arm"]["lift_height_m"] = 0.0; },
       "arm.lift_height_m: must be > 0, got 0"},
      {"approach distance", [](Json& j) { j["arm"]["approach_distance_m"] = -0.1; },
       "arm.approach_distance_m: must be >= 0, got -0.1"},
      {"impedance stiffness", [](Json& j) { j["impedance"]["stiffness_N_per_m"] = 0.0; },
       "impedance.stiffness_N_per_m: must be > 0, got 0"},
      {"impedance damping", [](Json& j) { j["impedance"]["damping_N_s_per_m"] = -6.0; },
       "impedance.damping_N_s_per_m: must be >= 0, got -6"},
      {"epsilon", [](Json& j) { j["quality"]["epsilon"] = -0.1; },
       "quality.epsilon: must be >= 0, got -0.1"},
      {"volume", [](Json& j) { j["quality"]["volume"] = -1e-6; },
       "quality.volume: must be >= 0, got -1e-06"},
  });
}

TEST(GraspPlanValidationTest, RejectsBadNamesHashesAndLabels) {
  const std::string upper(64, 'A');
  ExpectAllRejected({
      {"hash case", [&](Json& j) { j["hand"]["sha256"] = upper; },
       "hand.sha256: must be a SHA-256 digest: 64 lowercase hexadecimal characters, got \"" +
           upper + "\""},
      {"hash length", [](Json& j) { j["object"]["sha256"] = std::string(63, 'a'); },
       "object.sha256: must be a SHA-256 digest: 64 lowercase hexadecimal characters"},
      {"hash letters", [](Json& j) { j["object"]["sha256"] = std::string(63, 'a') + "g"; },
       "object.sha256: must be a SHA-256 digest"},
      {"planner version", [](Json& j) { j["planner_version"] = ""; },
       "planner_version: must not be empty"},
      {"hand name", [](Json& j) { j["hand"]["name"] = ""; }, "hand.name: must not be empty"},
      {"object name", [](Json& j) { j["object"]["name"] = ""; }, "object.name: must not be empty"},
      {"convention", [](Json& j) { j["quality"]["convention"] = ""; },
       "quality.convention: must not be empty"},
      {"joint name", [](Json& j) { j["preshape"][""] = 0.1; }, "preshape[\"\"]: must not be empty"},
      {"thumb spring finger", [](Json& j) { j["thumb_springs"][0]["finger"] = ""; },
       "thumb_springs[0].finger: must not be empty"},
      {"no preshape", [](Json& j) { j["preshape"] = Json::object(); },
       "preshape: must give the hand's actuated joints, got none"},
      {"approach label", [](Json& j) { j["approach"] = "front"; },
       "approach: must be \"top\" or \"side\", got \"front\""},
  });
}

// In-memory plans: non-finite numbers, rotations that are not rotations, invalid UTF-8, and
// ToJson refusing to write an invalid plan.
TEST(GraspPlanValidationTest, RejectsInvalidInMemoryPlans) {
  const GraspPlan valid = GraspPlanFromJson(FixtureText(), kFixture);
  auto expect = [](const GraspPlan& plan, const std::string& expected) {
    try {
      ValidateGraspPlan(plan, "mem");
      ADD_FAILURE() << "accepted; expected " << expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("plan 'mem': " + expected), std::string::npos)
          << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  GraspPlan p = valid;
  p.fingers[0].contact_point_H_m.y() = nan;
  expect(p, "fingers[0].contact_point_H_m[1]: must be a finite number, got nan");
  p = valid;
  p.thumb_springs[1].stiffness_N_per_m = inf;
  expect(p, "thumb_springs[1].stiffness_N_per_m: must be a finite number, got inf");
  p = valid;
  p.torque_feedback.k_tau = nan;
  expect(p, "torque_feedback.k_tau: must be a finite number, got nan");
  p = valid;
  p.preshape[3].second = -inf;
  expect(p, "preshape.index_j0: must be a finite number, got -inf");
  p = valid;
  p.X_HO.linear() *= 1.01;
  expect(p, "X_HO: rotation must be orthonormal with determinant +1");
  p = valid;
  p.arm.X_WH_grasp.linear() = -Eigen::Matrix3d::Identity();  // a reflection
  expect(p,
         "arm.X_WH_grasp: rotation must be orthonormal with determinant +1 (max |R^T R - I| = 0, "
         "det = -1)");
  p = valid;
  p.arm.X_WH_grasp.translation().z() = nan;
  expect(p, "arm.X_WH_grasp.position_m[2]: must be a finite number, got nan");
  p = valid;
  p.rationale = "bad \xc3\x28 byte";
  expect(p, "rationale: must be valid UTF-8");
  p = valid;
  p.fingers[1].name = "\xed\xa0\x80";  // an encoded surrogate
  expect(p, "fingers[1].name: must be valid UTF-8");
  p = valid;
  p.preshape.push_back(p.preshape[0]);
  expect(p, "preshape.thumb_j0: duplicate joint");

  p = valid;
  p.fingers[1].approach_path[1].t_s = nan;
  try {
    ToJson(p);
    ADD_FAILURE() << "ToJson wrote an invalid plan";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "plan '<in memory>': fingers[1].approach_path[1].t_s: must be a finite number, got "
              "nan");
  }
}

// ---------------------------------------------------------------------------------------------
// Fuzzing: damaged plans are rejected with std::invalid_argument, or parse; never anything else.

TEST(GraspPlanFuzzTest, EveryTruncationIsRejected) {
  const std::string& text = FixtureText();
  const std::size_t last_brace = text.rfind('}');
  for (std::size_t size = 0; size <= last_brace; ++size) {
    try {
      GraspPlanFromJson(std::string_view(text).substr(0, size), "cut.json");
      ADD_FAILURE() << "accepted a plan cut at byte " << size;
    } catch (const std::invalid_argument& e) {
      ASSERT_EQ(std::string(e.what()).rfind("plan 'cut.json': line ", 0), 0u) << e.what();
    }
  }
  EXPECT_NO_THROW(GraspPlanFromJson(std::string_view(text).substr(0, last_brace + 1), "cut.json"));
}

TEST(GraspPlanFuzzTest, MutatedPlansAreRejectedOrParse) {
  const std::string& valid = FixtureText();
  const std::vector<std::string> tokens = {"1e999",
                                           "-1e999",
                                           "NaN",
                                           "Infinity",
                                           "null",
                                           "\"NaN\"",
                                           "true",
                                           "[]",
                                           "{}",
                                           "-0",
                                           "1e-400",
                                           "18446744073709551616",
                                           "-9223372036854775809",
                                           "0x10",
                                           "01",
                                           "1.",
                                           ".5",
                                           "\"\\ud800\"",
                                           "\"\\u0000\"",
                                           "\xff",
                                           "\xc3",
                                           ",",
                                           ":",
                                           "\"",
                                           "\\",
                                           "[",
                                           "}",
                                           "0.5",
                                           "2",
                                           "\"thumb\""};
  std::mt19937_64 rng(0xf022);
  int rejected = 0;
  int parsed = 0;
  for (int iteration = 0; iteration < 5000; ++iteration) {
    std::string text = valid;
    const int mutations = 1 + static_cast<int>(rng() % 3);
    for (int m = 0; m < mutations && !text.empty(); ++m) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 6) {
        case 0:  // truncate
          text.resize(at);
          break;
        case 1:  // overwrite a byte
          text[at] = static_cast<char>(rng() % 256);
          break;
        case 2:  // delete a few bytes
          text.erase(at, 1 + rng() % 8);
          break;
        case 3:  // insert a token
          text.insert(at, tokens[rng() % tokens.size()]);
          break;
        case 4: {  // replace the number nearest after `at` with a token
          const std::size_t digit = text.find_first_of("0123456789", at);
          if (digit == std::string::npos) break;
          const std::size_t end = text.find_first_not_of("0123456789.e-+", digit);
          text.replace(digit, end - digit, tokens[rng() % tokens.size()]);
          break;
        }
        default: {  // duplicate a slice
          const std::size_t length = 1 + rng() % 64;
          text.insert(rng() % text.size(), text.substr(at, length));
          break;
        }
      }
    }
    try {
      const GraspPlan plan = GraspPlanFromJson(text, "fuzz.json");
      ++parsed;
      const std::string written = ToJson(plan);
      EXPECT_EQ(ToJson(GraspPlanFromJson(written, "again")), written);
    } catch (const std::invalid_argument& e) {
      ++rejected;
      ASSERT_EQ(std::string(e.what()).rfind("plan 'fuzz.json': ", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "iteration " << iteration << ": " << typeid(e).name() << ": " << e.what();
    }
  }
  RecordProperty("rejected", rejected);
  RecordProperty("parsed", parsed);
  EXPECT_GT(rejected, 4000);
  EXPECT_GT(parsed, 0);  // some mutations (e.g. inside the rationale) keep the plan valid
}

}  // namespace
}  // namespace vsg::model
