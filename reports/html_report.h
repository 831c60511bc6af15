#pragma once
/// @file
/// The self-contained HTML coverage report (inline SVG and CSS, no external resource): the
/// paper's Fig. 5 map per yaw layer, the metrics table beside the paper's figures, one trial's
/// time series in the style of Figs. 3–4, the trials in 3D and the inputs that reproduce it.
/// Without a viewer (ReportData::viewer_html empty) the report has no script; with one it has
/// the viewer's iframe (srcdoc) and one script of its own (map clicks and `#cell=ID`), in a
/// CDATA section so the document stays well-formed XML.
///
/// Element ids a reader (or a test) can rely on: `coverage-map-<k>` (the map SVG of yaw layer
/// k), `metrics-table-<k>`, `paper-reference`, `trial-series` (SVG, present when the data has
/// a series), `inputs`. Map cells are `<rect class="cell <paint>">` with paint as
/// ToString(CellPaint), `fill-opacity` the cell opacity and `data-ix`/`data-iy` the cell.
/// Metric cells carry `data-value` with the exact number (17 significant digits). With a
/// viewer, map cells also carry `data-cell` (CellViewId) and, when a track is stored,
/// `data-track="1"` (an unpainted cell with a track is a `<rect class="track-cell">`); the
/// section `viewer` says the shown cell in `data-shown` and mirrors the viewer's state in
/// `<pre id="viewer-state">`.

#include <ostream>
#include <string>
#include <string_view>

#include "reports/report_data.h"

namespace vsg::reports {

/// Map colours (paper Fig. 5): both succeed, only adaptive, only non-adaptive.
inline constexpr std::string_view kColorBoth = "#1a9850";
inline constexpr std::string_view kColorAdaptiveOnly = "#d73027";
inline constexpr std::string_view kColorNonAdaptiveOnly = "#4575b4";

/// Writes the report as one HTML document (polyglot: also well-formed XML).
/// Precondition: data.layers is filled (ComputeLayers / LoadReportData).
/// @throws std::invalid_argument if data.layers is empty.
void WriteHtmlReport(const ReportData& data, std::ostream& out);

namespace internal {
/// `text` with &, <, >, " and ' replaced by entities, safe in element text and attributes.
[[nodiscard]] std::string EscapeXml(std::string_view text);
}  // namespace internal

}  // namespace vsg::reports
