// Planner runs over every built-in object and the YCB meshes (VSG_YCB_DIR) with both built-in
// hands: a plan (IK within 1 mm, ε > 0 for 3+ fingers) or a stated status; never an exception.
// Prints one line per run with the status, the time and the reason.

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "datasets/catalogue.h"
#include "planner/plan.h"

namespace vsg::planner {
namespace {

// Every built-in object with both built-in hands: a plan (then ε > 0 for 3+ fingers and the IK
// within 1 mm) or a stated status with a reason; never an exception.
TEST(PlanTest, BuiltinObjectsGetAPlanOrAReason) {
  for (const char* h : {"dlr-hit-ii", "allegro-v4"}) {
    const datasets::LoadedHand hand = datasets::LoadHand(h);
    for (const datasets::CatalogueEntry& o : datasets::BuiltinObjects()) {
      const datasets::LoadedObject object = datasets::LoadObject(o.name);
      const PlanResult r = PlanGrasp(hand.hand, object.object);
      EXPECT_FALSE(r.message.empty());
      if (r.status == PlanStatus::kSolved) {
        EXPECT_LE(r.ik_residual_m, 1e-3);
        if (r.plan->fingers.size() >= 3) {
          EXPECT_GT(r.plan->quality.epsilon, 0.0);
        }
      }
      std::printf("%-12s %-14s %-20s %.3f s CPU  %s\n", h, o.name.c_str(),
                  std::string(ToString(r.status)).c_str(), r.cpu_s, r.message.c_str());
    }
  }
}

std::filesystem::path YcbDir() {
  const char* dir = std::getenv("VSG_YCB_DIR");
  if (dir == nullptr || !std::filesystem::is_directory(dir)) return {};
  return dir;
}

// The YCB meshes with both hands (a plan or a stated status, the IK residual, epsilon, the
// fallback named, the DLR/HIT II's cracker box) are checked by PlanYcbMatrixTest
// (plan_ycb_matrix_test.cc) on the same plans: each CTest test is its own process, so a
// second test here planned all 24 again (about 50 s of the slow suite).

// The Allegro V4 and the YCB bleach cleanser (1.131 kg): every form fails, and in forms where
// the spring-load rule refused every grasp that got that far the kept-aside ones are checked
// without it (planner/plan_search.cc), which finds nothing feasible either. Each candidate is
// counted once in the rejections, by the rule that finally refused it: a form's count of a rule
// (the global tally, PlanResult::fallbacks' "most often") is the sum of its approaches' counts
// of it (ApproachTally, PlanResult::form_rejections), each at most that approach's most frequent
// count. Before the single pass, the search repeated without the rule counted its candidates a
// second time in the global tally only (the 4-finger form: 908 x against 108 + 440).
// The count N of "most often: RULE (N x)" in a refusal line (the first " (N x)" after it; the
// rule's own text may hold parentheses), or none.
std::optional<int> MostOftenCount(const std::string& s) {
  const std::string key = "most often: ";
  const std::size_t start = s.find(key);
  if (start == std::string::npos) return std::nullopt;
  for (std::size_t p = s.find(" (", start + key.size()); p != std::string::npos;
       p = s.find(" (", p + 1)) {
    std::size_t q = p + 2;
    while (q < s.size() && std::isdigit(static_cast<unsigned char>(s[q]))) ++q;
    if (q > p + 2 && s.compare(q, 3, " x)") == 0) return std::stoi(s.substr(p + 2, q - p - 2));
  }
  return std::nullopt;
}

TEST(PlanTest, SpringLoadWaiverCountsEachCandidateOnce) {
  if (YcbDir().empty()) GTEST_SKIP() << "VSG_YCB_DIR is unset or missing: no YCB meshes";
  const std::filesystem::path mesh = YcbDir() / "021_bleach_cleanser.ply";
  ASSERT_TRUE(std::filesystem::is_regular_file(mesh)) << mesh;
  const datasets::LoadedObject object = datasets::LoadObject(mesh.string());
  const datasets::LoadedHand hand = datasets::LoadHand("allegro-v4");
  PlanRequest req;
  req.timeout_s = 120.0;  // the counts of the whole search, not of a timed-out part
  const PlanResult r = PlanGrasp(hand.hand, object.object, req);
  ASSERT_NE(r.status, PlanStatus::kSolved) << r.message;
  ASSERT_NE(r.status, PlanStatus::kTimeout) << r.message;
  // Per finger count: the sum of its approaches' most frequent counts, and their candidates.
  // (Parsed by hand: std::regex here trips GCC 12's -Wmaybe-uninitialized inside <regex> in the
  // sanitizer build, which treats warnings as errors.)
  std::map<int, int> approach_top_sum;
  long candidates = 0;
  for (const std::string& f : r.form_rejections) {
    SCOPED_TRACE(f);
    // "N-finger top|side: C candidates, ..."
    ASSERT_TRUE(f.size() > 9 && std::isdigit(static_cast<unsigned char>(f[0])) &&
                f.compare(1, 8, "-finger ") == 0);
    const std::size_t colon = f.find(": ");
    ASSERT_NE(colon, std::string::npos);
    ASSERT_NE(f.find(" candidates", colon), std::string::npos);
    const int n = f[0] - '0';
    candidates += std::stol(f.substr(colon + 2));
    if (const std::optional<int> top = MostOftenCount(f)) approach_top_sum[n] += *top;
  }
  ASSERT_FALSE(approach_top_sum.empty()) << "no \"most often\" count parsed";
  ASSERT_FALSE(r.fallbacks.empty()) << r.message;
  int compared = 0;
  for (const std::string& fb : r.fallbacks) {
    SCOPED_TRACE(fb);
    const std::optional<int> top = MostOftenCount(fb);
    if (!top) continue;
    const int n = fb[0] - '0';
    ASSERT_TRUE(approach_top_sum.count(n));
    EXPECT_LE(*top, approach_top_sum[n]);
    ++compared;
  }
  EXPECT_GE(compared, 3);  // the 4-, 3- and 2-finger forms all fail
  // And over the whole search: no more refusals than candidates.
  long refused = 0;
  for (const auto& [why, count] : r.rejections) refused += count;
  EXPECT_LE(refused, candidates);
  std::printf("allegro-v4 bleach: %ld refusals of %ld candidates, %.1f s CPU\n", refused,
              candidates, r.cpu_s);
}

// The power drill lying as scanned (0.895 kg): its centre of mass lies inside the handle where
// it joins the body. A plan, or a refusal that says what the grasps across the part holding the
// centre of mass gave (planner/placement_centre.h), with the finger form's width taken across
// the centroid axis (not the 13.2 mm ridge beside it at 0.8 of the height that main 88fd01f
// reported) and no "grip of 0 N" (a grip that holds nothing is said so). Measured (this
// change): dlr-hit-ii 1 chord 61.3 mm through the centre of mass, its touch points on the
// rounded handle, whose normal tilts 24 deg after the 5 mm lift sag (atan(mu / 2) = 14 deg
// allowed), or on faces turned more than 60 deg off the closing line; allegro-v4 no chord within
// its opening and cone (the 62.3 mm chord's rest normals 21.6 deg off it, 20 deg allowed).
TEST(PlanTest, PowerDrillRefusalAccountsForItsCentreOfMass) {
  if (YcbDir().empty()) GTEST_SKIP() << "VSG_YCB_DIR is unset or missing: no YCB meshes";
  const std::filesystem::path mesh = YcbDir() / "035_power_drill.ply";
  ASSERT_TRUE(std::filesystem::is_regular_file(mesh)) << mesh;
  const datasets::LoadedObject object = datasets::LoadObject(mesh.string());
  for (const char* h : {"dlr-hit-ii", "allegro-v4"}) {
    SCOPED_TRACE(h);
    const datasets::LoadedHand hand = datasets::LoadHand(h);
    const PlanResult r = PlanGrasp(hand.hand, object.object);
    std::printf("%-12s %s\n", h, r.message.c_str());
    // The width across the centroid axis: the handle's, 40-65 mm (measured 43.8 mm).
    EXPECT_GE(r.finger_form.object_width_m, 0.040) << r.finger_form.reason;
    EXPECT_LE(r.finger_form.object_width_m, 0.065) << r.finger_form.reason;
    for (const std::string& f : r.form_rejections) {
      EXPECT_EQ(f.find("at the grip 0 N"), std::string::npos) << f;
    }
    if (r.status == PlanStatus::kSolved) continue;
    // The last 3+-finger form tried, both approaches, says what the chords through the centre
    // of mass gave, in its rejection and in the message (the pass runs only there; a 2-finger
    // form short of the fingertip-force count is tried after it).
    int last_multi = 0;
    for (int m : r.finger_form.order) {
      if (m >= 3) last_multi = m;
    }
    ASSERT_GE(last_multi, 3);
    const std::string last = std::to_string(last_multi) + "-finger ";
    int accounted = 0;
    for (const std::string& f : r.form_rejections) {
      if (f.rfind(last, 0) != 0) continue;
      if (f.find(" form: ") != std::string::npos) continue;  // the form's summary line
      EXPECT_NE(f.find("through the centre of mass: "), std::string::npos) << f;
      ++accounted;
    }
    EXPECT_EQ(accounted, 2);  // top and side
    EXPECT_NE(r.message.find("through the centre of mass: "), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace vsg::planner
