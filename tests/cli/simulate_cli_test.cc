// End-to-end tests of `vsgrasp simulate` and `vsgrasp quality` through the real executable:
// every bad input is refused before anything runs, with the flag or file named; a real trial
// prints its outcome and writes its time series.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "datasets/plans.h"
#include "tests/cli/run_cli.h"

namespace {

using vsg::testing::CliResult;
using vsg::testing::RunCli;

constexpr const char* kPlan = "builtin:dlr-hit-ii/glue-stick/3-finger-top";

TEST(SimulateCliTest, BadErrorFlagIsBadInputNamingTheFlag) {
  for (const char* bad : {"3", "1,2,3", "x,1", "1,nan", "1,inf", ","}) {
    const CliResult r =
        RunCli(std::string("simulate --plan ") + kPlan + " --error-mm '" + bad + "'");
    EXPECT_EQ(r.rc, 3) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--error-mm"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << "nothing may run on bad input: " << r.out;
  }
}

TEST(SimulateCliTest, UnknownControllerAndPlanAreNamed) {
  CliResult r = RunCli(std::string("simulate --plan ") + kPlan + " --controller greedy");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("--controller: 'greedy' is not one of: adaptive, non-adaptive"),
            std::string::npos)
      << r.err;
  r = RunCli("simulate --plan builtin:dlr-hit-ii/glue-stick/7-finger-top");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("7-finger-top"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3-finger-top"), std::string::npos) << "known plans listed: " << r.err;
  r = RunCli("simulate --plan /nonexistent/plan.json");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("/nonexistent/plan.json"), std::string::npos) << r.err;
  r = RunCli("simulate");
  EXPECT_EQ(r.rc, 2) << "--plan is required: a usage error";
}

// The physical parameters: listed by `vsgrasp physics`, set by --physics FILE and --set (the
// file first), reported back by the trial, and refused at the boundary naming the flag or file.
TEST(SimulateCliTest, PhysicsFromAFileAndSetFlagsReachTheTrial) {
  const CliResult list = RunCli("physics --json");
  ASSERT_EQ(list.rc, 0) << list.err;
  const auto table = nlohmann::json::parse(list.out);
  ASSERT_GE(table.size(), 10u);
  EXPECT_EQ(table[0].at("name"), "contact.friction");
  vsg::testing::TempDir dir("physics_cli");
  const auto file = dir.path() / "physics.json";
  std::ofstream(file) << R"({"actuator.coulomb_friction_N_m": 0.01, "trial.mass_spread": 0})";
  const CliResult r = RunCli(std::string("simulate --plan ") + kPlan + " --physics '" +
                             file.string() +
                             "' --set actuator.coulomb_friction_N_m=0.02 --json");
  ASSERT_TRUE(r.rc == 0 || r.rc == 4) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("physics_changes"), "actuator.coulomb_friction_N_m=0.02, trial.mass_spread=0");
  // No mass spread: the trial's object mass is the built-in glue stick's 40 g exactly.
  EXPECT_EQ(j.at("object_mass_kg").get<double>(), 0.04);
  const CliResult bad = RunCli(std::string("simulate --plan ") + kPlan +
                               " --set actuator.rotor_inertia_kg_m2=-1");
  EXPECT_EQ(bad.rc, 3);
  EXPECT_NE(bad.err.find("--set: actuator.rotor_inertia_kg_m2 = -1 kg m^2 is outside"),
            std::string::npos)
      << bad.err;
  // The friction pairs: contact.friction alone sets every pair as before the split (the trial
  // reports the finger-object coefficient in force; no spread, so exactly the value), a pair's
  // own value wins over it.
  for (const auto& [text, want] : std::vector<std::pair<std::string, double>>{
           {R"({"contact.friction": 0.7, "trial.friction_spread": 0})", 0.7},
           {R"({"contact.friction": 0.7, "contact.finger_object_friction": 0.3,
                "trial.friction_spread": 0})",
            0.3}}) {
    std::ofstream(file) << text;
    const CliResult f = RunCli(std::string("simulate --plan ") + kPlan + " --physics '" +
                               file.string() + "' --json");
    ASSERT_TRUE(f.rc == 0 || f.rc == 4) << f.err;
    EXPECT_EQ(nlohmann::json::parse(f.out).at("friction").get<double>(), want) << text;
  }
  std::ofstream(file) << R"({"actuator.rotor_inertia": 1e-4})";
  const CliResult unknown =
      RunCli(std::string("simulate --plan ") + kPlan + " --physics '" + file.string() + "'");
  EXPECT_EQ(unknown.rc, 3);
  EXPECT_NE(unknown.err.find("physics '" + file.string() +
                             "': unknown physics parameter 'actuator.rotor_inertia'"),
            std::string::npos)
      << unknown.err;
}

TEST(SimulateCliTest, UnwritableLogIsRefusedBeforeTheTrial) {
  const CliResult r =
      RunCli(std::string("simulate --plan ") + kPlan + " --log /nonexistent/dir/t.csv");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("--log: cannot write '/nonexistent/dir/t.csv'"), std::string::npos)
      << r.err;
}

TEST(SimulateCliTest, PlanForAnotherHandIsRefused) {
  const CliResult r = RunCli(std::string("simulate --plan ") + kPlan + " --hand allegro-v4");
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("allegro-v4"), std::string::npos) << r.err;
}

// A real trial: the object 150 mm away from where the plan expects it is out of every finger's
// reach, so the fingers close on air: no_grasp, exit 4, and the log has one row per 10 ms of
// simulated time with the documented columns. The 2-finger plan: its thumb and index stop
// short of each other (the 3-finger plan's index and middle meet in the baseline's overshoot,
// a real contact the executor detects; that trial is no_grasp too, checked below).
TEST(SimulateCliTest, ObjectOutOfReachIsNoGraspWithLogAndJson) {
  const auto dir = vsg::testing::TestDir("simulate_cli");
  const auto log = dir / "trial.csv";
  const CliResult meet = RunCli(std::string("simulate --plan ") + kPlan +
                                " --error-mm 150,0 --controller non-adaptive --json");
  ASSERT_EQ(meet.rc, 4) << meet.out << meet.err;
  EXPECT_EQ(nlohmann::json::parse(meet.out).at("outcome"), "no_grasp") << meet.out;
  const CliResult r = RunCli(
      "simulate --plan builtin:dlr-hit-ii/glue-stick/2-finger-top --error-mm 150,0 "
      "--controller non-adaptive --json --log " +
      log.string());
  ASSERT_EQ(r.rc, 4) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("outcome"), "no_grasp");
  EXPECT_EQ(j.at("first_touch_finger"), "none");
  EXPECT_DOUBLE_EQ(j.at("error_m")[0].get<double>(), 0.150);
  // Far from the object, the hand at rest at the end of its paths settles the trial before
  // the grasp timeout (3 s after the arm approach), after the arm approach and the closing of
  // the plan's fingertip paths.
  EXPECT_NE(j.at("detail").get<std::string>().find("rests at the end of its paths"),
            std::string::npos)
      << j.at("detail");
  const auto plan = nlohmann::json::parse(
      vsg::datasets::BuiltinPlanJson("builtin:dlr-hit-ii/glue-stick/2-finger-top"));
  const double closing_s = plan.at("fingers")[0].at("approach_path").back().at("t_s");
  EXPECT_GT(j.at("sim_time_s").get<double>(),
            plan.at("arm").at("approach_duration_s").get<double>() + closing_s);
  EXPECT_LT(j.at("sim_time_s").get<double>(), 3.5);
  EXPECT_EQ(j.at("controllers_part_time_s").get<double>(), -1.0)
      << "nothing touched: the controllers never parted";
  EXPECT_NEAR(j.at("real_time_factor").get<double>(),
              j.at("sim_time_s").get<double>() / j.at("wall_time_s").get<double>(), 1e-9);
  std::stringstream csv(vsg::testing::ReadWholeFile(log));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,phase,thumb_tip_x", 0), 0u) << header;
  EXPECT_NE(header.find("spring0_damping_N"), std::string::npos);
  int rows = 0;
  double last_t = 0.0;
  while (std::getline(csv, line)) {
    ++rows;
    last_t = std::stod(line.substr(0, line.find(',')));
  }
  EXPECT_NEAR(last_t, j.at("sim_time_s").get<double>(), 0.011);
  EXPECT_NEAR(rows, last_t / 0.01, 2.0) << "one row per 10 ms";
}

TEST(QualityCliTest, MissingFileIsBadInputAndJsonIsValid) {
  CliResult r = RunCli("quality /nonexistent/contacts.json");
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("/nonexistent/contacts.json"), std::string::npos) << r.err;
  // Six frictional contacts on the axes of a sphere, pushing to its centre, hold any wrench.
  const auto dir = vsg::testing::TestDir("quality_cli");
  const auto path = dir / "c.json";
  {
    nlohmann::json j;
    j["friction"] = 0.5;
    j["cone_edges"] = 8;
    j["torque_scale_m"] = 0.05;
    j["center_of_mass_m"] = {0, 0, 0};
    const double p[6][3] = {{0.05, 0, 0}, {-0.05, 0, 0}, {0, 0.05, 0},
                            {0, -0.05, 0}, {0, 0, 0.05}, {0, 0, -0.05}};
    const double t[6][3] = {{0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}, {1, 0, 0}};
    for (int i = 0; i < 6; ++i) {
      j["contacts"].push_back({{"position_m", {p[i][0], p[i][1], p[i][2]}},
                               {"normal", {-p[i][0] / 0.05, -p[i][1] / 0.05, -p[i][2] / 0.05}},
                               {"tangent", {t[i][0], t[i][1], t[i][2]}}});
    }
    std::ofstream(path) << j.dump();
  }
  r = RunCli("quality --json " + path.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_TRUE(out.at("force_closure").get<bool>());
  EXPECT_GT(out.at("epsilon").get<double>(), 0.0);
  EXPECT_GT(out.at("volume").get<double>(), 0.0);
  EXPECT_NE(out.at("convention").get<std::string>().find("rho=0.05"), std::string::npos);
}

}  // namespace
