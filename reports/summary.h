#pragma once
/// @file
/// Machine-readable summaries of a coverage report: one CSV row per map cell, and one JSON
/// document with the sweep, the metrics per yaw layer (analysis::CalcCoverage), the success
/// counts, the paper's reference figures and the reproducing command.

#include <ostream>

#include "reports/report_data.h"

namespace vsg::reports {

/// Writes the header
/// `yaw_index,yaw_rad,ix,iy,error_x_mm,error_y_mm,adaptive_trials,adaptive_successes,
/// adaptive_rate,non_adaptive_trials,non_adaptive_successes,non_adaptive_rate,paint,opacity,
/// inferred` and one row per cell of every yaw layer (paint as ToString(CellPaint); rates are
/// CellRate::rate(), inferred 1 when a refined sweep inferred either controller's rate).
/// @throws std::invalid_argument if data.layers is empty.
void WriteCsvSummary(const ReportData& data, std::ostream& out);

/// Writes one JSON object: {"schema": 1, "sweep": {...}, "layers": [{"yaw_rad", "adaptive":
/// {"area_m2", "trials", "successes", "missing_trials", "tolerated_m": {"plus_x", ...}},
/// "non_adaptive": {...}, "area_ratio", "area_increase_percent"}], "counts": {...},
/// "paper": {...}, "command": "..."}; undefined values (ratio with a zero non-adaptive area, a
/// tolerated error when the centre fails) are null.
/// @throws std::invalid_argument if data.layers is empty.
void WriteJsonSummary(const ReportData& data, std::ostream& out);

}  // namespace vsg::reports
