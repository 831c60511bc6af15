// `vsgrasp plan --request FILE` (cli/plan_request_file.h): a request file plans what the same
// request given by flags plans, its placement pins reach the planner, and every bad element is
// named with its file and rule.

#include "cli/plan_request_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "cli/commands.h"
#include "cli/plan_command.h"
#include "datasets/catalogue.h"
#include "datasets/plans.h"
#include "model/grasp_plan.h"
#include "planner/plan.h"
#include "tests/expect_throws.h"
#include "tests/test_paths.h"

namespace vsg::cli {
namespace {

using vsg::testing::ExpectThrowsWith;

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class PlanRequestFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vsg_plan_request_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path Write(const std::string& name, const std::string& text) {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::filesystem::path dir_;
};

// Two paths to one plan: the flags and the file give the same request, so the same bytes.
TEST_F(PlanRequestFileTest, AFilePlansWhatTheSameFlagsPlan) {
  PlanOptions flags;
  flags.hand = "dlr-hit-ii";
  flags.object = "glue-stick";
  flags.fingers = "3";
  flags.approach = "top";
  flags.timeout_s = 600.0;  // sanitizer builds plan 10-30x slower
  flags.output = (dir_ / "flags.json").string();
  std::ostringstream out1;
  ASSERT_EQ(RunPlanCommand(flags, out1), kExitOk) << out1.str();

  PlanOptions file;
  file.request = Write("r.json", R"({"schema": "vsgrasp.plan_request/1", "hand": "dlr-hit-ii",
      "object": "glue-stick", "fingers": 3, "approach": "top", "timeout_s": 600,
      "preshape_clearance_m": 0.035, "note": "the flags' request"})")
                     .string();
  file.output = (dir_ / "file.json").string();
  std::ostringstream out2;
  ASSERT_EQ(RunPlanCommand(file, out2), kExitOk) << out2.str();
  const std::string a = ReadFile(flags.output);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadFile(file.output));
}

// A placement pin is a request to the planner: the file's pitch gives the plan the planner
// gives for that PlacementRequest, and it differs from the unpinned plan (the planner's own
// choice is pitched −25°, tests/planner: the 3-finger glue stick).
TEST_F(PlanRequestFileTest, PlacementPinsReachThePlanner) {
  PlanOptions o;
  o.request = Write("pin.json", R"({"schema": "vsgrasp.plan_request/1", "hand": "dlr-hit-ii",
      "object": "glue-stick", "fingers": "3", "approach": "top", "timeout_s": 600,
      "placement": {"pitch_rad": 0.0, "angle_tolerance_rad": 0.05}})")
                  .string();
  o.output = (dir_ / "pinned.json").string();
  std::ostringstream out;
  ASSERT_EQ(RunPlanCommand(o, out), kExitOk) << out.str();

  const datasets::LoadedHand hand = datasets::LoadHand("dlr-hit-ii");
  const datasets::LoadedObject object = datasets::LoadObject("glue-stick");
  planner::PlanRequest request;
  request.fingers = planner::FingerForm::kThree;
  request.approach = model::Approach::kTop;
  request.timeout_s = 600.0;
  request.hand_asset = {hand.name, hand.sha256};
  request.object_asset = {object.name, object.sha256};
  request.planner_version = std::string("vsgrasp ") + VSG_VERSION;
  request.placement.pitch_rad = 0.0;
  request.placement.angle_tolerance_rad = 0.05;
  planner::PlanResult pinned = planner::PlanGrasp(hand.hand, object.object, request);
  ASSERT_TRUE(pinned.plan.has_value()) << pinned.message;
  EXPECT_LE(std::abs(pinned.placement.pitch_rad), 0.05);
  pinned.plan->object = datasets::PlanObjectRecord(object, o.output);
  EXPECT_EQ(ReadFile(o.output), model::ToJson(*pinned.plan));

  request.placement = {};
  const planner::PlanResult free = planner::PlanGrasp(hand.hand, object.object, request);
  ASSERT_TRUE(free.plan.has_value()) << free.message;
  EXPECT_GT(std::abs(free.placement.pitch_rad), 0.05);
}

// Relative mesh paths are found beside the request, built-in names stay names.
TEST_F(PlanRequestFileTest, ResolvesPathsAgainstTheRequestsFolder) {
  PlanOptions o;
  ParsePlanRequest(R"({"schema": "vsgrasp.plan_request/1", "hand": "dlr-hit-ii",
      "object": "meshes/can.ply"})",
                   "r.json", "/data/requests", &o);
  EXPECT_EQ(o.hand, "dlr-hit-ii");
  EXPECT_EQ(o.object, "/data/requests/meshes/can.ply");
  ParsePlanRequest(R"({"schema": "vsgrasp.plan_request/1", "hand": "/abs/hand.urdf",
      "object": "glue-stick"})",
                   "r.json", "/data/requests", &o);
  EXPECT_EQ(o.hand, "/abs/hand.urdf");
  EXPECT_EQ(o.object, "glue-stick");
}

// A boolean request field `field` sets `member`: off when the field is absent, on with true,
// off with false.
void ExpectOffUnlessTurnedOn(const std::string& field, bool PlanOptions::*member) {
  SCOPED_TRACE(field);
  const std::string head = R"({"schema": "vsgrasp.plan_request/1", "hand": "dlr-hit-ii", )"
                           R"("object": "glue-stick")";
  PlanOptions o;
  ParsePlanRequest(head + "}", "r.json", "", &o);
  EXPECT_FALSE(o.*member);
  ParsePlanRequest(head + ", \"" + field + "\": true}", "r.json", "", &o);
  EXPECT_TRUE(o.*member);
  PlanOptions off;
  ParsePlanRequest(head + ", \"" + field + "\": false}", "r.json", "", &off);
  EXPECT_FALSE(off.*member);
}

// The joint-space opening is off unless the request turns it on (the DLR/HIT II built-ins'
// requests do), the same as `vsgrasp plan --open-joint-space`.
TEST_F(PlanRequestFileTest, OpenInJointSpaceDefaultsOffAndCanBeTurnedOn) {
  ExpectOffUnlessTurnedOn("open_in_joint_space", &PlanOptions::open_joint_space);
}

// The margin rest lengths are off unless asked for, by the file's `margin_rest_lengths` or
// `vsgrasp plan --margin-rest-lengths`; asked for, the planner designs them for the tolerated
// shifts and says so in the rationale (planner/plan_design.cc), with other rest lengths than
// the same request's without them (the built-in 3-finger plan).
TEST_F(PlanRequestFileTest, MarginRestLengthsDefaultOffAndReachThePlanner) {
  ExpectOffUnlessTurnedOn("margin_rest_lengths", &PlanOptions::margin_rest_lengths);
  const std::string head = R"({"schema": "vsgrasp.plan_request/1", "hand": "dlr-hit-ii", )"
                           R"("object": "glue-stick")";
  ExpectThrowsWith(
      [&] {
        PlanOptions bad;
        ParsePlanRequest(head + R"(, "margin_rest_lengths": 1})", "r.json", "", &bad);
      },
      "request 'r.json': margin_rest_lengths: must be true or false, got 1");

  PlanOptions file;
  file.request =
      vsg::test_paths::SourcePath("datasets/plan_requests/dlr-hit-ii/glue-stick/3-finger-top.json");
  file.timeout_s = 600.0;  // sanitizer builds plan 10-30x slower
  ReadPlanRequestFile(file.request, &file);
  file.request.clear();
  file.margin_rest_lengths = true;
  file.output = (dir_ / "margin.json").string();
  std::ostringstream out;
  ASSERT_EQ(RunPlanCommand(file, out), kExitOk) << out.str();
  const model::GraspPlan with = model::GraspPlanFromJson(ReadFile(file.output), "margin.json");
  EXPECT_EQ(with.rationale.find("margin not requested"), std::string::npos) << with.rationale;
  EXPECT_EQ(with.rationale.find("no rest-length margin"), std::string::npos) << with.rationale;
  const model::GraspPlan without =
      datasets::LoadPlan("builtin:dlr-hit-ii/glue-stick/3-finger-top").plan;
  ASSERT_EQ(with.thumb_springs.size(), without.thumb_springs.size());
  bool differs = false;
  for (std::size_t i = 0; i < with.thumb_springs.size(); ++i) {
    differs =
        differs || with.thumb_springs[i].rest_length_m != without.thumb_springs[i].rest_length_m;
  }
  EXPECT_TRUE(differs) << "the margin left every rest length as the planned chords give it";
}

TEST_F(PlanRequestFileTest, NamesTheFileTheElementAndTheRule) {
  auto expect = [](const std::string& body, const std::string& message) {
    PlanOptions o;
    ExpectThrowsWith([&] { ParsePlanRequest(body, "req.json", "", &o); }, message);
  };
  const std::string head = R"("schema": "vsgrasp.plan_request/1", "hand": "dlr-hit-ii", )"
                           R"("object": "glue-stick")";
  expect("{", "request 'req.json': JSON: malformed: ");
  expect("[1]", "request 'req.json': top level: must be a JSON object, got [1]");
  expect(R"({"hand": "dlr-hit-ii", "object": "glue-stick"})",
         "request 'req.json': schema: missing (must be \"vsgrasp.plan_request/1\")");
  expect(R"({"schema": "vsgrasp.plan_request/2", "hand": "h", "object": "o"})",
         "request 'req.json': schema: must be \"vsgrasp.plan_request/1\", got "
         "\"vsgrasp.plan_request/2\"");
  expect(R"({"schema": "vsgrasp.plan_request/1", "object": "glue-stick"})",
         "request 'req.json': hand: missing (a built-in name or a file path)");
  expect(R"({"schema": "vsgrasp.plan_request/1", "hand": 3, "object": "glue-stick"})",
         "request 'req.json': hand: must be a string, got 3");
  expect("{" + head + R"(, "fingerz": 3})",
         "request 'req.json': fingerz: unknown field (known: schema, hand, object, fingers, ");
  expect("{" + head + R"(, "fingers": 4})",
         "request 'req.json': fingers: must be \"auto\", 2, 3 or 5, got 4");
  expect("{" + head + R"(, "approach": "below"})",
         "request 'req.json': approach: must be \"auto\", \"top\" or \"side\", got \"below\"");
  expect("{" + head + R"(, "mass_kg": -1})",
         "request 'req.json': mass_kg: -1 must be in (0, inf] kg");
  expect("{" + head + R"(, "preshape_clearance_m": 35})",
         "request 'req.json': preshape_clearance_m: 35 must be in (0, 0.1] m");
  expect("{" + head + R"(, "timeout_s": "long"})",
         "request 'req.json': timeout_s: must be a number, got \"long\"");
  expect("{" + head + R"(, "plan_arm_transit": 1})",
         "request 'req.json': plan_arm_transit: must be true or false, got 1");
  expect("{" + head + R"(, "open_in_joint_space": "no"})",
         "request 'req.json': open_in_joint_space: must be true or false, got \"no\"");
  expect("{" + head + R"(, "placement": 0.1})",
         "request 'req.json': placement: must be a JSON object, got 0.1");
  expect("{" + head + R"(, "placement": {"pitch": 0}})",
         "request 'req.json': placement.pitch: unknown field (known: contact_height_m, ");
  expect("{" + head + R"(, "placement": {"pitch_rad": 2}})",
         "request 'req.json': placement.pitch_rad: 2 must be in [-1.5708, 1.5708] rad");
  expect("{" + head + R"(, "placement": {"contact_height_m": 0}})",
         "request 'req.json': placement.contact_height_m: 0 must be in (0, 10] m");
  expect("{" + head + R"(, "placement": {"standoff_tolerance_m": 0.1}})",
         "request 'req.json': placement.standoff_tolerance_m: 0.1 must be in (0, 0.05] m");
  PlanOptions o;
  ExpectThrowsWith([&] { ReadPlanRequestFile("/nonexistent/r.json", &o); },
                   "request '/nonexistent/r.json': cannot read (no such file)");
}

// The command line: --request replaces --hand/--object and refuses the flags it replaces.
TEST_F(PlanRequestFileTest, CommandLine) {
  {
    CLI::App app;
    std::function<int()> run;
    AddPlanCommand(app, run);
    const char* argv[] = {"vsgrasp", "plan", "--request", "r.json", "--fingers", "2"};
    EXPECT_THROW(app.parse(6, const_cast<char**>(argv)), CLI::ValidationError);
  }
  {
    CLI::App app;
    std::function<int()> run;
    AddPlanCommand(app, run);
    const char* argv[] = {"vsgrasp", "plan", "--object", "glue-stick"};
    EXPECT_THROW(app.parse(4, const_cast<char**>(argv)), CLI::RequiredError);
  }
  {
    CLI::App app;
    std::function<int()> run;
    AddPlanCommand(app, run);
    const std::string missing = (dir_ / "missing.json").string();
    const char* argv[] = {"vsgrasp", "plan", "--request", missing.c_str(), "--json"};
    app.parse(5, const_cast<char**>(argv));
    ASSERT_TRUE(run);
    ExpectThrowsWith([&] { (void)run(); }, "request '" + missing + "': cannot read (no such file)");
  }
}

}  // namespace
}  // namespace vsg::cli
