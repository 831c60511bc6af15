// The HTML report on a synthetic results store with a known success pattern: cell paints and
// opacities, metrics equal to CalcCoverage's and to the hand-computed areas, well-formed
// self-contained markup, escaping.

#include "reports/html_report.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "analysis/metrics.h"
#include "reports/report_data.h"
#include "reports/summary.h"
#include "tests/reports/report_test_util.h"

namespace vsg::reports {
namespace {

using test::kAdaptiveSuccesses;
using test::kNonAdaptiveSuccesses;
using test::kTrials;

struct Fixture {
  test::TempDir dir{"html"};
  std::filesystem::path db = dir.path() / "results.sqlite";
  ReportData data;
  std::string html;
  Fixture() {
    test::WriteSyntheticStore(db);
    analysis::ResultsStore store(db);
    LoadOptions options;
    options.generator_version = "9.9.9";
    data = LoadReportData(store, options);
    std::ostringstream out;
    WriteHtmlReport(data, out);
    html = out.str();
  }
};

Fixture& Shared() {
  static Fixture f;
  return f;
}

// The value of attribute `name` inside one tag's text.
std::string Attr(const std::string& tag, const std::string& name) {
  const std::regex re(" " + name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(tag, m, re) ? m[1].str() : std::string();
}

// The text of the element with id `id` (up to its first '<' after the start tag).
std::string TextById(const std::string& html, const std::string& id) {
  const std::size_t at = html.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "<missing " + id + ">";
  const std::size_t gt = html.find('>', at);
  return html.substr(gt + 1, html.find('<', gt) - gt - 1);
}

std::string DataValueById(const std::string& html, const std::string& id) {
  const std::size_t at = html.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "<missing " + id + ">";
  return Attr(html.substr(at - 1, html.find('>', at) - at + 1), "data-value");
}

TEST(HtmlReportTest, MapCellsHaveTheExpectedPaintsAndOpacities) {
  const std::string& html = Shared().html;
  // Expected paint and opacity per (ix, iy), straight from the pattern tables.
  std::map<std::pair<int, int>, std::pair<std::string, double>> expected;
  int both = 0, red = 0, blue = 0;
  for (int iy = 0; iy < 5; ++iy) {
    for (int ix = 0; ix < 5; ++ix) {
      const int a = kAdaptiveSuccesses[iy][ix], n = kNonAdaptiveSuccesses[iy][ix];
      if (a > 0 && n > 0) {
        expected[{ix, iy}] = {"both", std::min(a, n) / double(kTrials)};
        ++both;
      } else if (a > 0) {
        expected[{ix, iy}] = {"adaptive-only", a / double(kTrials)};
        ++red;
      } else if (n > 0) {
        expected[{ix, iy}] = {"non-adaptive-only", n / double(kTrials)};
        ++blue;
      }
    }
  }
  ASSERT_EQ(both, 5);
  ASSERT_EQ(red, 8);
  ASSERT_EQ(blue, 1);

  const std::regex cell_re("<rect class=\"cell ([a-z-]+)\"[^>]*>");
  int seen_both = 0, seen_red = 0, seen_blue = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), cell_re);
       it != std::sregex_iterator(); ++it) {
    const std::string tag = (*it)[0].str();
    const std::string paint = (*it)[1].str();
    const int ix = std::stoi(Attr(tag, "data-ix"));
    const int iy = std::stoi(Attr(tag, "data-iy"));
    const auto e = expected.find({ix, iy});
    ASSERT_NE(e, expected.end()) << "unexpected painted cell " << ix << "," << iy;
    EXPECT_EQ(paint, e->second.first) << "cell " << ix << "," << iy;
    EXPECT_NEAR(std::stod(Attr(tag, "fill-opacity")), e->second.second, 5e-4)
        << "cell " << ix << "," << iy;
    const std::string fill = Attr(tag, "fill");
    if (paint == "both") {
      EXPECT_EQ(fill, kColorBoth);
      ++seen_both;
    } else if (paint == "adaptive-only") {
      EXPECT_EQ(fill, kColorAdaptiveOnly);
      ++seen_red;
    } else {
      EXPECT_EQ(fill, kColorNonAdaptiveOnly);
      ++seen_blue;
    }
  }
  EXPECT_EQ(seen_both, both);
  EXPECT_EQ(seen_red, red);
  EXPECT_EQ(seen_blue, blue);
}

TEST(HtmlReportTest, MetricsTableEqualsCalcCoverageAndTheHandComputedAreas) {
  const Fixture& f = Shared();
  analysis::ResultsStore store(f.db);
  const analysis::SweepInfo sweep = store.ListSweeps().front();
  const analysis::CoverageReport c = analysis::CalcCoverage(sweep.grid, store.LoadTrials(sweep.id));
  // The oracle: the areas worked out by hand from the pattern.
  ASSERT_NEAR(c.adaptive.area_m2 * 1e6, test::kAdaptiveArea_mm2, 1e-9);
  ASSERT_NEAR(c.non_adaptive.area_m2 * 1e6, test::kNonAdaptiveArea_mm2, 1e-9);

  const std::string& html = f.html;
  EXPECT_DOUBLE_EQ(std::stod(DataValueById(html, "m0-area-mm2-adaptive")),
                   c.adaptive.area_m2 * 1e6);
  EXPECT_DOUBLE_EQ(std::stod(DataValueById(html, "m0-area-mm2-non-adaptive")),
                   c.non_adaptive.area_m2 * 1e6);
  EXPECT_EQ(TextById(html, "m0-area-mm2-adaptive"), "200.0");
  EXPECT_EQ(TextById(html, "m0-area-mm2-non-adaptive"), "68.8");
  EXPECT_EQ(TextById(html, "m0-area-cm2-adaptive"), "2.00");
  ASSERT_TRUE(c.area_ratio.has_value());
  EXPECT_DOUBLE_EQ(std::stod(DataValueById(html, "m0-ratio")), *c.area_ratio);
  EXPECT_DOUBLE_EQ(*c.area_ratio, 200.0 / 68.75);
  EXPECT_EQ(TextById(html, "m0-ratio"), "2.91");
  EXPECT_DOUBLE_EQ(std::stod(DataValueById(html, "m0-increase")), *c.area_increase_percent);
  EXPECT_EQ(TextById(html, "m0-increase"), "191 %");
  // Tolerated errors: adaptive passes (rate ≥ 0.5) out to 5 mm in ±x, ±y (the 10 mm cells have
  // 1/4); non-adaptive only the centre (neighbours 1/4) → 0.
  for (const char* axis : {"plus-x", "minus-x", "plus-y", "minus-y"}) {
    EXPECT_EQ(TextById(html, std::string("m0-tol-") + axis + "-adaptive"), "5.0") << axis;
    EXPECT_EQ(TextById(html, std::string("m0-tol-") + axis + "-non-adaptive"), "0.0") << axis;
  }
  EXPECT_DOUBLE_EQ(std::stod(DataValueById(html, "m0-tol-plus-x-adaptive")),
                   *c.adaptive.tolerated.plus_x_m * 1e3);
  EXPECT_EQ(TextById(html, "m0-count-adaptive"), "32/100");
  EXPECT_EQ(TextById(html, "m0-count-non-adaptive"), "11/100");
  EXPECT_EQ(TextById(html, "total-adaptive"), "32/100");
  // The paper's figures beside them, the 3-finger glue-stick row marked as the match.
  EXPECT_NE(html.find("<tr class=\"match\"><td>paper: 3-finger, \u03c630 mm glue stick</td>"
                      "<td class=\"num\">391 %</td>"),
            std::string::npos);
  for (const char* figure :
       {"333 %", "246 %", "fails at 15 mm", "tolerates 20 mm", "tolerates up to 45 mm",
        "tolerates up to 35 mm", "231/240", "188/240"}) {
    EXPECT_NE(html.find(figure), std::string::npos) << figure;
  }
}

TEST(HtmlReportTest, IsWellFormedSelfContainedAndEscaped) {
  const Fixture& f = Shared();
  const std::string& html = f.html;
  EXPECT_EQ(test::CheckTagBalance(html), "");
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("url(http"), std::string::npos);
  // The plan JSON holds <, & and quotes: it appears escaped, never raw.
  EXPECT_EQ(html.find("synthetic <plan>"), std::string::npos);
  EXPECT_NE(html.find("synthetic &lt;plan&gt; &amp; \\&quot;test\\&quot;"), std::string::npos);
  for (const char* id : {"coverage-map-0", "metrics-table-0", "paper-reference", "trial-series",
                         "inputs", "command", "trial-command", "plan-json"}) {
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
  // Map furniture: the object outline, 3 fingertip footprints, 2 arrows and 1 vertical mark.
  EXPECT_NE(html.find("<polygon class=\"object\""), std::string::npos);
  std::size_t tips = 0, arrows = 0;
  for (std::size_t p = 0; (p = html.find("<circle class=\"fingertip\"", p)) != std::string::npos;
       ++p)
    ++tips;
  for (std::size_t p = 0; (p = html.find("<line class=\"approach\"", p)) != std::string::npos; ++p)
    ++arrows;
  EXPECT_EQ(tips, 3u);
  EXPECT_EQ(arrows, 2u);
  EXPECT_NE(html.find("class=\"approach vertical\""), std::string::npos);
  EXPECT_NE(html.find("object position error x [mm]"), std::string::npos);
  // The scene's geometric envelope: one closed outline (the plus of 5 cells) and its legend.
  std::size_t envelopes = 0;
  for (std::size_t p = 0; (p = html.find("class=\"outline envelope\"", p)) != std::string::npos;
       ++p)
    ++envelopes;
  EXPECT_EQ(envelopes, 1u);
  EXPECT_NE(html.find("geometric envelope of the preshape"), std::string::npos);
  // Time series: three panels of 2 traces, labelled with the scene's finger names.
  std::size_t traces = 0;
  for (std::size_t p = 0; (p = html.find("<polyline class=\"trace\"", p)) != std::string::npos; ++p)
    ++traces;
  EXPECT_EQ(traces, 6u);
  EXPECT_NE(html.find("thumb\u2013index"), std::string::npos);
  EXPECT_NE(html.find("thumb\u2013middle"), std::string::npos);
  EXPECT_NE(html.find("damping force [N]"), std::string::npos);
  EXPECT_NE(html.find("vsgrasp coverage --plan plan.json --range-mm 10 --step-mm 5 --trials 4 "
                      "--seed 7 --db results.sqlite"),
            std::string::npos);
  EXPECT_NE(html.find(f.data.sweep.plan_sha256), std::string::npos);
  EXPECT_NE(html.find("vsgrasp 9.9.9"), std::string::npos);

  if (std::system("command -v xmllint > /dev/null 2>&1") == 0) {
    const std::filesystem::path file = f.dir.path() / "report.html";
    std::ofstream(file) << html;
    const std::string cmd = "xmllint --noout '" + file.string() + "' > '" +
                            (f.dir.path() / "xmllint.log").string() + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << "xmllint (XML mode) rejects the report:\n"
                                           << test::ReadText(f.dir.path() / "xmllint.log");
  }
}

TEST(HtmlReportTest, EscapesEveryMarkupCharacter) {
  EXPECT_EQ(internal::EscapeXml("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(internal::EscapeXml(std::string("x\x01y\tz")), "x\xef\xbf\xbdy\tz");
  EXPECT_EQ(internal::EscapeXml("\u03c6 30 mm"), "\u03c6 30 mm");
}

TEST(HtmlReportTest, HostileNamesAreEscapedInTheMapAndInputs) {
  ReportData data = Shared().data;
  data.scene->object = "</svg><script>alert(1)</script>";
  data.scene->fingertips[0].finger = "th\"umb";
  std::ostringstream out;
  WriteHtmlReport(data, out);
  const std::string html = out.str();
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_NE(html.find("&lt;/svg&gt;&lt;script&gt;"), std::string::npos);
  EXPECT_NE(html.find("th&quot;umb"), std::string::npos);
  EXPECT_EQ(test::CheckTagBalance(html), "");
}

TEST(HtmlReportTest, WithoutSceneOrSeriesStillReportsAndSaysWhatIsMissing) {
  test::TempDir dir("bare");
  const std::filesystem::path db = dir.path() / "r.sqlite";
  test::WriteSyntheticStore(db, /*with_extras=*/false);
  analysis::ResultsStore store(db);
  const ReportData data = LoadReportData(store);
  EXPECT_FALSE(data.scene.has_value());
  EXPECT_FALSE(data.series.has_value());
  std::ostringstream out;
  WriteHtmlReport(data, out);
  const std::string html = out.str();
  EXPECT_EQ(test::CheckTagBalance(html), "");
  EXPECT_NE(html.find("id=\"trial-series-none\""), std::string::npos);
  EXPECT_NE(html.find("known by its SHA-256 only"), std::string::npos);
  EXPECT_NE(html.find("No set-up of the paper matches"), std::string::npos);
  EXPECT_EQ(html.find("<polygon class=\"object\""), std::string::npos);
  EXPECT_EQ(html.find("class=\"outline envelope\""), std::string::npos);
}

TEST(HtmlReportTest, ZeroNonAdaptiveAreaIsUndefinedNotInfinite) {
  ReportData data = Shared().data;
  for (analysis::TrialRecord& r : data.records) {
    if (r.spec.controller == analysis::Controller::kNonAdaptive) {
      r.success = false;
      r.outcome = "no_grasp";
    }
  }
  ComputeLayers(data);
  std::ostringstream out;
  WriteHtmlReport(data, out);
  const std::string html = out.str();
  EXPECT_EQ(TextById(html, "m0-ratio"), "undefined (non-adaptive area 0)");
  EXPECT_EQ(DataValueById(html, "m0-ratio"), "none");
  EXPECT_EQ(TextById(html, "m0-tol-plus-x-non-adaptive"), "none");
  const std::regex non_finite("[>\"\\s(-](inf|nan|-nan)[<\"\\s%)]");
  EXPECT_FALSE(std::regex_search(html, non_finite));
}

TEST(HtmlReportTest, InferredCellsOfARefinedSweepAreMarked) {
  ReportData data = Shared().data;
  analysis::CellRate& c = data.layers[0].adaptive.cells[0];  // ix 0, iy 0: no success so far
  c.inferred = true;
  c.inferred_rate = 1.0;
  data.layers[0].adaptive.inferred_cells = 1;
  std::ostringstream out;
  WriteHtmlReport(data, out);
  const std::string html = out.str();
  const std::size_t at = html.find(
      "<rect class=\"cell adaptive-only inferred\" data-ix=\"0\" "
      "data-iy=\"0\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(Attr(html.substr(at, html.find('>', at) - at), "fill-opacity"), "1.000");
  EXPECT_NE(html.find("adaptive inferred 100 % (refinement)"), std::string::npos);
  EXPECT_NE(html.find("cells inferred (refinement)"), std::string::npos);
  EXPECT_EQ(test::CheckTagBalance(html), "");
}

TEST(HtmlReportTest, DistanceTraceComesFromTheFingertipsWhenLogged) {
  // The synthetic log has every fingertip at the same point (distance 0) but spring lengths of
  // 50–80 mm: with the scene's finger names the distance panel plots the tips, without them the
  // spring lengths.
  ReportData data = Shared().data;
  auto first_trace_ys = [](const std::string& html) {
    const std::size_t at = html.find("<polyline class=\"trace\"");
    const std::string points = Attr(html.substr(at, html.find('>', at) - at), "points");
    std::set<std::string> ys;
    std::stringstream ss(points);
    for (std::string xy; ss >> xy;) ys.insert(xy.substr(xy.find(',') + 1));
    return ys;
  };
  std::ostringstream with_scene;
  WriteHtmlReport(data, with_scene);
  EXPECT_EQ(first_trace_ys(with_scene.str()).size(), 1u) << "a constant 0 distance expected";
  data.scene->fingertips.resize(1);
  std::ostringstream without;
  WriteHtmlReport(data, without);
  EXPECT_GT(first_trace_ys(without.str()).size(), 50u) << "the decaying spring length expected";
}

// Without tracks the viewer section says how to record them, and the report has no script;
// with a viewer (a stand-in frame here: the page itself is the viewer's, tested in the browser)
// every drawn cell names its view id, the cells with a stored track say so (a dot, data-track,
// the hover text), a cell of neither controller with a track is drawn to be clicked, and the
// report stays well-formed with its one script in a CDATA section.
TEST(HtmlReportTest, TheViewerSectionSaysHowToRecordTracksOrNamesTheCellsThatHaveThem) {
  ReportData data = Shared().data;
  std::ostringstream bare;
  WriteHtmlReport(data, bare);
  EXPECT_NE(bare.str().find("id=\"viewer-none\""), std::string::npos);
  EXPECT_NE(bare.str().find("--record-tracks boundary"), std::string::npos);
  EXPECT_EQ(bare.str().find("data-cell="), std::string::npos);

  const analysis::CoverageReport& layer = data.layers.front();
  int none_cell = -1, painted_cell = -1;
  for (const analysis::CellRate& c : layer.adaptive.cells) {
    const analysis::CellRate& n = layer.non_adaptive.cells[static_cast<std::size_t>(c.cell.index)];
    if (c.rate() == 0.0 && n.rate() == 0.0 && none_cell < 0) none_cell = c.cell.index;
    if (c.rate() > 0.0 && painted_cell < 0) painted_cell = c.cell.index;
  }
  ASSERT_GE(none_cell, 0);
  ASSERT_GE(painted_cell, 0);
  data.track_cells = {std::min(none_cell, painted_cell), std::max(none_cell, painted_cell)};
  data.viewer_html = "<iframe id=\"viewer-frame\" srcdoc=\"&lt;p&gt;x&lt;/p&gt;\"></iframe>";
  std::ostringstream out;
  WriteHtmlReport(data, out);
  const std::string html = out.str();
  EXPECT_EQ(html.find("id=\"viewer-none\""), std::string::npos);
  EXPECT_NE(html.find("<section id=\"viewer\""), std::string::npos);
  EXPECT_NE(html.find("<pre id=\"viewer-state\" hidden=\"hidden\"></pre>"), std::string::npos);
  std::size_t tracked = 0, marks = 0, scripts = 0;
  for (std::size_t p = 0; (p = html.find("data-track=\"1\"", p)) != std::string::npos; ++p)
    ++tracked;
  for (std::size_t p = 0; (p = html.find("class=\"track-mark\"", p)) != std::string::npos; ++p)
    ++marks;
  for (std::size_t p = 0; (p = html.find("<script", p)) != std::string::npos; ++p) ++scripts;
  EXPECT_EQ(tracked, 2u);
  EXPECT_EQ(marks, 2u);
  EXPECT_EQ(scripts, 1u);
  EXPECT_NE(html.find("class=\"track-cell\""), std::string::npos);  // the unpainted one
  EXPECT_NE(html.find("(3D track stored: click to view)"), std::string::npos);
  EXPECT_NE(html.find("(no 3D track stored)"), std::string::npos);
  const analysis::Cell& c = layer.adaptive.cells[static_cast<std::size_t>(painted_cell)].cell;
  EXPECT_NE(html.find("data-cell=\"" + CellViewId(c.error_x_m, c.error_y_m, 0) + "\" data-track"),
            std::string::npos);
  EXPECT_EQ(test::CheckTagBalance(html), "");
  if (std::system("command -v xmllint > /dev/null 2>&1") == 0) {
    test::TempDir dir("viewer_xml");
    const std::filesystem::path file = dir.path() / "report.html";
    std::ofstream(file) << html;
    const std::string cmd = "xmllint --noout '" + file.string() + "' > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << "xmllint (XML mode) rejects the report";
  }
  EXPECT_EQ(CellViewId(0.01, -0.02, 0), "10,-20");
  EXPECT_EQ(CellViewId(0.0025, -0.0, 0), "2.5,0");
  EXPECT_EQ(CellViewId(0.0, 0.005, 2), "0,5@2");
}

TEST(HtmlReportTest, RejectsDataWithoutLayers) {
  ReportData data;
  std::ostringstream out;
  try {
    WriteHtmlReport(data, out);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no coverage layer"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsg::reports
