// RunQualityCommand (cli/quality_command.cc, compiled into this test).

#include "cli/quality_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "planner/quality.h"

namespace vsg::cli {
namespace {

const std::string kData = VSG_TEST_DATA_DIR;

struct Result {
  int code;
  std::string out;
  std::string err;
};

Result RunCommand(const std::string& path, bool json) {
  std::ostringstream out;
  std::ostringstream err;
  const int code = RunQualityCommand(path, json, out, err);
  return {code, out.str(), err.str()};
}

std::string WriteTemp(const std::string& name, const std::string& content) {
  const std::string path = testing::TempDir() + "/vsg_quality_" + name + ".json";
  std::ofstream(path) << content;
  return path;
}

/// A valid input with `replace` substituted for `what` (which must occur in it).
std::string Variant(const std::string& what, const std::string& replace) {
  std::string text = R"({"friction": 0.5, "cone_edges": 4, "torque_scale_m": 0.05,
    "center_of_mass_m": [0, 0, 0],
    "contacts": [
      {"position_m": [0.05, 0, 0], "normal": [-1, 0, 0], "tangent": [0, 1, 0]},
      {"position_m": [-0.05, 0, 0], "normal": [1, 0, 0], "tangent": [0, 1, 0]}]})";
  const auto at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  if (at != std::string::npos) text.replace(at, what.size(), replace);
  return text;
}

TEST(QualityCommand, SphereSixContactsText) {
  const Result r = RunCommand(kData + "/sphere_six_contacts.json", false);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // Oracle: ε = μ/√3 for m = 4, ρ = r (grasp-quality-oracles.md row 5).
  EXPECT_NE(r.out.find("epsilon        0.288675135\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("force closure  yes\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("convention     Ferrari-Canny epsilon on the L1 grasp wrench space"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("m=4 pyramid edges"), std::string::npos);
  EXPECT_NE(r.out.find("rho=0.05 m"), std::string::npos);
}

TEST(QualityCommand, SphereSixContactsJsonMatchesTheReference) {
  const Result r = RunCommand(kData + "/sphere_six_contacts.json", true);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.size(), 4u);
  EXPECT_NEAR(j.at("epsilon").get<double>(), 0.5 / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(j.at("force_closure").get<bool>());
  // The volume, against qhull on the same contacts.
  std::vector<planner::ContactPoint> contacts;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d e = sign * Eigen::Vector3d::Unit(axis);
      contacts.push_back({0.05 * e, -e, Eigen::Vector3d::Unit((axis + 1) % 3)});
    }
  }
  planner::QualityConfig config;
  config.friction = 0.5;
  config.cone_edges = 4;
  config.torque_scale_m = 0.05;
  const planner::GraspQuality ref = planner::CalcGraspQualityQhull(contacts, config);
  EXPECT_NEAR(j.at("volume").get<double>(), ref.volume, 1e-9 * ref.volume);
  EXPECT_EQ(j.at("convention").get<std::string>(), ref.convention);
}

TEST(QualityCommand, PlanarDiskWithWrenchDims) {
  const Result r = RunCommand(kData + "/planar_disk.json", true);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // Oracle row 2, μ = 1: ε = μ/√(μ² + 2); the hull is a tetrahedron of volume 8μ²/3.
  EXPECT_NEAR(j.at("epsilon").get<double>(), 1 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(j.at("volume").get<double>(), 8.0 / 3.0, 1e-12);
  EXPECT_NE(j.at("convention").get<std::string>().find("unit ball in (fx,fy,tz)"),
            std::string::npos);
}

TEST(QualityCommand, TwoContactsAreNotForceClosure) {
  const Result r = RunCommand(kData + "/two_contacts.json", false);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("epsilon        0\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("force closure  no\n"), std::string::npos) << r.out;
}

TEST(QualityCommand, MissingFileAndBadJson) {
  const std::string missing = testing::TempDir() + "/vsg_quality_does_not_exist.json";
  Result r = RunCommand(missing, false);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "vsgrasp quality: cannot open '" + missing + "': No such file or directory\n");
  const std::string broken = WriteTemp("broken", "{\"friction\": 0.5,");
  r = RunCommand(broken, false);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("vsgrasp quality: '" + broken + "': not valid JSON: "), std::string::npos)
      << r.err;
  const std::string overflow = WriteTemp("overflow", Variant("0.05,\n", "1e999,\n"));
  r = RunCommand(overflow, false);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("number overflow"), std::string::npos) << r.err;
}

struct BadCase {
  std::string name;
  std::string content;
  std::string message;  // after "vsgrasp quality: '<path>': "
};

TEST(QualityCommand, RejectsBadInputNamingFileAndField) {
  const std::vector<BadCase> cases = {
      {"top_array", "[1, 2]", "the top level must be a JSON object"},
      {"unknown", Variant("\"friction\"", "\"frction\""),
       "unknown field 'frction' (allowed: friction, cone_edges, torque_scale_m, "
       "center_of_mass_m, wrench_dims, contacts)"},
      {"unknown_in_contact",
       Variant("\"tangent\": [0, 1, 0]}]", "\"tangent\": [0, 1, 0], \"x\": 1}]"),
       "contacts[1]: unknown field 'x' (allowed: position_m, normal, tangent)"},
      {"duplicate", Variant("\"cone_edges\": 4,", "\"cone_edges\": 4, \"cone_edges\": 8,"),
       "field 'cone_edges' appears twice"},
      {"missing", Variant("\"torque_scale_m\": 0.05,", ""), "missing field 'torque_scale_m'"},
      {"missing_in_contact", Variant(", \"tangent\": [0, 1, 0]}]", "}]"),
       "contacts[1]: missing field 'tangent'"},
      {"not_integer", Variant("\"cone_edges\": 4", "\"cone_edges\": 4.5"),
       "cone_edges must be an integer"},
      {"too_few_edges", Variant("\"cone_edges\": 4", "\"cone_edges\": 2"),
       "cone_edges = 2: it must be 3 to 1024"},
      {"string_number", Variant("\"friction\": 0.5", "\"friction\": \"0.5\""),
       "friction must be a number"},
      {"short_vector", Variant("\"normal\": [-1, 0, 0]", "\"normal\": [-1, 0]"),
       "contacts[0].normal must be an array of 3 numbers"},
      {"null_coordinate",
       Variant("\"center_of_mass_m\": [0, 0, 0]", "\"center_of_mass_m\": [0, null, 0]"),
       "center_of_mass_m[1] must be a number"},
      {"empty_contacts",
       R"({"friction": 0.5, "cone_edges": 4, "torque_scale_m": 0.05,
           "center_of_mass_m": [0, 0, 0], "contacts": []})",
       "contacts must be a non-empty array of contact objects"},
      {"bad_dim", Variant("\"contacts\"", "\"wrench_dims\": [\"fx\", \"fq\"], \"contacts\""),
       "wrench_dims[1] = 'fq': not one of fx fy fz tx ty tz"},
      {"repeated_dim", Variant("\"contacts\"", "\"wrench_dims\": [\"tz\", \"tz\"], \"contacts\""),
       "wrench_dims[1] = 'tz' repeats"},
      {"empty_dims", Variant("\"contacts\"", "\"wrench_dims\": [], \"contacts\""),
       "wrench_dims must be a non-empty array of \"fx\" \"fy\" \"fz\" \"tx\" \"ty\" \"tz\""},
      // Rules the planner checks, reported with the file.
      {"non_unit_normal", Variant("\"normal\": [-1, 0, 0]", "\"normal\": [-2, 0, 0]"),
       "contact 0: normal has norm 2, it must be a unit vector (within 1e-6)"},
      {"tangent_not_perpendicular", Variant("\"tangent\": [0, 1, 0]}]", "\"tangent\": [1, 0, 0]}]"),
       "contact 1: tangent is not perpendicular to the normal (n.t1 = 1, |n.t1| must be <= "
       "1e-6)"},
      {"zero_friction", Variant("\"friction\": 0.5", "\"friction\": 0"),
       "QualityConfig.friction = 0: the friction coefficient must be finite and > 0"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = WriteTemp(c.name, c.content);
    const Result r = RunCommand(path, true);
    EXPECT_EQ(r.code, 3);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "vsgrasp quality: '" + path + "': " + c.message + "\n");
  }
}

}  // namespace
}  // namespace vsg::cli
