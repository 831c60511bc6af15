#pragma once
/// @file
/// The 3D viewer section of a coverage report (`vsgrasp report`): the sweep's stored pose
/// tracks (analysis/pose_track.h) shown in the viewer page (reports/viewer.h) of the sweep's
/// stored plan, held in an iframe of the report (its srcdoc: three.js inlined once, no network).

#include <string>

#include "analysis/results_store.h"
#include "reports/report_data.h"

namespace vsg::cli {

/// Fills data->viewer_html (and data->viewer_note when it cannot): one track set per stored
/// (cell, trial index), both controllers side by side; the set of the report's time-series
/// trial shown first (else the first set). Nothing when the sweep stored no track; a note
/// instead of the viewer when the plan JSON is not stored, the plan's hand or object cannot be
/// loaded from here, a track does not fit the hand, or three.js is missing (`three_dir`).
/// The mesh drawn is the object as the simulator gets it (datasets::LoadPlanObject: a scan
/// beyond the contact budget simplified); its triangle count is in the legend.
void AddReportViewer(const analysis::ResultsStore& store, reports::ReportData* data,
                     const std::string& three_dir);

}  // namespace vsg::cli
