#include "reports/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/format.h"
#include "reports/paper_reference.h"

namespace vsg::reports {
namespace internal {

std::string EscapeXml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        // XML 1.0 admits no C0 control character but tab, line feed and carriage return.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += "\xef\xbf\xbd";  // U+FFFD
        } else {
          out += c;
        }
    }
  }
  return out;
}

namespace {

// Length of a planned approach arrow before projection on the map [m] (the direction is a
// unit vector), and the horizontal share below which an approach counts as from above.
constexpr double kArrow_m = 0.03;
constexpr double kVerticalApproach = 0.2;

// model::FormatFixed without the sign of a value that rounds to zero ("-0.0" shown as "0.0").
std::string Fixed(double value, int decimals) {
  std::string s = model::FormatFixed(value, decimals);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string Esc(std::string_view text) { return EscapeXml(text); }

// A tick step of 1, 2 or 5 × 10^k giving about `target` intervals over `span`.
double NiceStep(double span, int target) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

// Ticks k·step within [lo, hi].
std::vector<double> Ticks(double lo, double hi, double step) {
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
    ticks.push_back(k * step);
  }
  return ticks;
}

// Decimals needed to print multiples of `step` exactly enough.
int DecimalsFor(double step) {
  int d = 0;
  while (d < 6 && std::fabs(step * std::pow(10.0, d) - std::round(step * std::pow(10.0, d))) > 1e-6)
    ++d;
  return d;
}

std::string Mm(const std::optional<double>& value_m) {
  return value_m ? Fixed(*value_m * 1000.0, 1) : std::string("none");
}

// A plot frame mapping data (x, y) to SVG pixels, y up.
struct Frame {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;            // data range
  double left = 0, top = 0, width = 1, height = 1;  // pixels
  [[nodiscard]] double X(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  [[nodiscard]] double Y(double y) const { return top + (y1 - y) / (y1 - y0) * height; }
};

std::string P(double v) { return Fixed(v, 2); }

void WriteAxes(std::ostream& out, const Frame& f, const std::string& x_label,
               const std::string& y_label, int x_target, int y_target, bool zero_lines) {
  const double xs = NiceStep(f.x1 - f.x0, x_target);
  const double ys = NiceStep(f.y1 - f.y0, y_target);
  const int xd = DecimalsFor(xs);
  const int yd = DecimalsFor(ys);
  out << "<g class=\"axes\">\n";
  out << "<rect x=\"" << P(f.left) << "\" y=\"" << P(f.top) << "\" width=\"" << P(f.width)
      << "\" height=\"" << P(f.height) << "\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\"/>\n";
  for (const double t : Ticks(f.x0, f.x1, xs)) {
    const double x = f.X(t);
    if (zero_lines && std::fabs(t) < 1e-9) {
      out << "<line x1=\"" << P(x) << "\" y1=\"" << P(f.top) << "\" x2=\"" << P(x) << "\" y2=\""
          << P(f.top + f.height) << "\" stroke=\"#999\" stroke-dasharray=\"3 3\"/>\n";
    }
    out << "<line x1=\"" << P(x) << "\" y1=\"" << P(f.top + f.height) << "\" x2=\"" << P(x)
        << "\" y2=\"" << P(f.top + f.height + 5) << "\" stroke=\"#333\"/>\n";
    out << "<text class=\"tick\" x=\"" << P(x) << "\" y=\"" << P(f.top + f.height + 17)
        << "\" text-anchor=\"middle\">" << Fixed(t, xd) << "</text>\n";
  }
  for (const double t : Ticks(f.y0, f.y1, ys)) {
    const double y = f.Y(t);
    if (zero_lines && std::fabs(t) < 1e-9) {
      out << "<line x1=\"" << P(f.left) << "\" y1=\"" << P(y) << "\" x2=\"" << P(f.left + f.width)
          << "\" y2=\"" << P(y) << "\" stroke=\"#999\" stroke-dasharray=\"3 3\"/>\n";
    }
    out << "<line x1=\"" << P(f.left - 5) << "\" y1=\"" << P(y) << "\" x2=\"" << P(f.left)
        << "\" y2=\"" << P(y) << "\" stroke=\"#333\"/>\n";
    out << "<text class=\"tick\" x=\"" << P(f.left - 8) << "\" y=\"" << P(y + 4)
        << "\" text-anchor=\"end\">" << Fixed(t, yd) << "</text>\n";
  }
  out << "<text class=\"axis-label\" x=\"" << P(f.left + f.width / 2) << "\" y=\""
      << P(f.top + f.height + 36) << "\" text-anchor=\"middle\">" << Esc(x_label) << "</text>\n";
  out << "<text class=\"axis-label\" transform=\"translate(" << P(f.left - 46) << ","
      << P(f.top + f.height / 2) << ") rotate(-90)\" text-anchor=\"middle\">" << Esc(y_label)
      << "</text>\n";
  out << "</g>\n";
}

std::string ControllerLabel(analysis::Controller c) {
  return c == analysis::Controller::kAdaptive ? "adaptive" : "non-adaptive";
}

std::string RateText(const analysis::CellRate& c) {
  if (c.inferred) return "inferred " + Fixed(c.inferred_rate * 100.0, 0) + " % (refinement)";
  return std::to_string(c.successes) + "/" + std::to_string(c.trials);
}

std::string_view PaintColor(CellPaint paint) {
  switch (paint) {
    case CellPaint::kBoth:
      return kColorBoth;
    case CellPaint::kAdaptiveOnly:
      return kColorAdaptiveOnly;
    case CellPaint::kNonAdaptiveOnly:
      return kColorNonAdaptiveOnly;
    case CellPaint::kNone:
      break;
  }
  return "none";
}

// ---- The Fig. 5 map ----------------------------------------------------------------------

void WriteMap(std::ostream& out, const ReportData& data, const analysis::CoverageReport& layer) {
  const bool viewer = !data.viewer_html.empty();
  const analysis::GridSpec& g = data.sweep.grid;
  const double half = g.step_m * 500.0;  // half a cell [mm]
  double x0 = -g.range_x_m * 1000.0 - half, x1 = g.range_x_m * 1000.0 + half;
  double y0 = -g.range_y_m * 1000.0 - half, y1 = g.range_y_m * 1000.0 + half;
  const double kTipRadius_mm = 8.0;
  auto grow = [&](double x, double y, double r) {
    x0 = std::min(x0, x - r);
    x1 = std::max(x1, x + r);
    y0 = std::min(y0, y - r);
    y1 = std::max(y1, y + r);
  };
  if (data.scene) {
    for (const auto& p : data.scene->object_footprint_m) grow(p[0] * 1000, p[1] * 1000, 0.0);
    for (const FingertipMark& t : data.scene->fingertips) {
      grow(t.contact_m[0] * 1000, t.contact_m[1] * 1000, kTipRadius_mm);
      grow((t.contact_m[0] - internal::kArrow_m * t.approach_m[0]) * 1000,
           (t.contact_m[1] - internal::kArrow_m * t.approach_m[1]) * 1000, 10.0);
    }
  }
  const double pad = std::max(2.0 * half, 5.0);
  x0 -= pad;
  x1 += pad;
  y0 -= pad;
  y1 += pad;
  const double kPlot_px = 520.0;
  const double scale = kPlot_px / std::max(x1 - x0, y1 - y0);  // px per mm, equal on both axes
  Frame f{x0, x1, y0, y1, 70.0, 16.0, (x1 - x0) * scale, (y1 - y0) * scale};
  const double legend_h = 128.0;
  const double width = std::max(f.left + f.width + 20.0, 600.0);
  const double height = f.top + f.height + 50.0 + legend_h;
  const std::string id = "coverage-map-" + std::to_string(layer.yaw_index);

  out << "<svg id=\"" << id << "\" class=\"map\" width=\"" << P(width) << "\" height=\""
      << P(height) << "\" viewBox=\"0 0 " << P(width) << " " << P(height)
      << "\" role=\"img\" aria-label=\"coverage map, yaw layer " << layer.yaw_index << "\">\n";
  out << "<defs><marker id=\"arrow-" << layer.yaw_index
      << "\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"7\" markerHeight=\"7\" "
         "orient=\"auto-start-reverse\"><path d=\"M 0 0 L 10 5 L 0 10 z\" fill=\"#222\"/>"
         "</marker></defs>\n";
  out << "<rect x=\"" << P(f.left) << "\" y=\"" << P(f.top) << "\" width=\"" << P(f.width)
      << "\" height=\"" << P(f.height) << "\" fill=\"#fff\"/>\n";
  // The sampled region.
  out << "<rect class=\"grid-extent\" x=\"" << P(f.X(-g.range_x_m * 1000 - half)) << "\" y=\""
      << P(f.Y(g.range_y_m * 1000 + half)) << "\" width=\""
      << P((2 * g.range_x_m * 1000 + 2 * half) * scale) << "\" height=\""
      << P((2 * g.range_y_m * 1000 + 2 * half) * scale)
      << "\" fill=\"#f4f4f4\" stroke=\"#ccc\"/>\n";
  out << "<g class=\"cells\">\n";
  const std::size_t n = layer.adaptive.cells.size();
  for (std::size_t i = 0; i < n && i < layer.non_adaptive.cells.size(); ++i) {
    const analysis::CellRate& a = layer.adaptive.cells[i];
    const analysis::CellRate& b = layer.non_adaptive.cells[i];
    const CellStyle style = ClassifyCell(a.rate(), b.rate());
    const bool tracked =
        std::binary_search(data.track_cells.begin(), data.track_cells.end(), a.cell.index);
    // A cell of neither controller is not painted, unless it has a 3D track to click.
    if (style.paint == CellPaint::kNone && !tracked) continue;
    const double cx = a.cell.error_x_m * 1000.0, cy = a.cell.error_y_m * 1000.0;
    const bool inferred = a.inferred || b.inferred;
    const std::string view_attrs =
        viewer
            ? " data-cell=\"" + Esc(CellViewId(a.cell.error_x_m, a.cell.error_y_m, a.cell.iyaw)) +
                  "\"" + (tracked ? " data-track=\"1\"" : "")
            : "";
    const std::string view_text = !viewer   ? ""
                                  : tracked ? " (3D track stored: click to view)"
                                            : " (no 3D track stored)";
    if (style.paint == CellPaint::kNone) {
      out << "<rect class=\"track-cell\" data-ix=\"" << a.cell.ix << "\" data-iy=\"" << a.cell.iy
          << "\"" << view_attrs << " x=\"" << P(f.X(cx - half)) << "\" y=\"" << P(f.Y(cy + half))
          << "\" width=\"" << P(2 * half * scale) << "\" height=\"" << P(2 * half * scale)
          << "\" fill=\"#ffffff\" fill-opacity=\"0\"><title>x " << Fixed(cx, 1) << " mm, y "
          << Fixed(cy, 1) << " mm: adaptive " << RateText(a) << ", non-adaptive " << RateText(b)
          << view_text << "</title></rect>\n";
    } else {
      out << "<rect class=\"cell " << ToString(style.paint) << (inferred ? " inferred" : "")
          << "\" data-ix=\"" << a.cell.ix << "\" data-iy=\"" << a.cell.iy << "\"" << view_attrs
          << " x=\"" << P(f.X(cx - half)) << "\" y=\"" << P(f.Y(cy + half)) << "\" width=\""
          << P(2 * half * scale) << "\" height=\"" << P(2 * half * scale) << "\" fill=\""
          << PaintColor(style.paint) << "\" fill-opacity=\"" << Fixed(style.opacity, 3) << "\""
          << (inferred ? " stroke=\"#777\" stroke-width=\"0.8\" stroke-dasharray=\"2 2\"" : "")
          << "><title>x " << Fixed(cx, 1) << " mm, y " << Fixed(cy, 1) << " mm: adaptive "
          << RateText(a) << ", non-adaptive " << RateText(b) << view_text << "</title></rect>\n";
    }
    if (tracked && viewer) {
      // A dot marks the cells with a stored track.
      out << "<circle class=\"track-mark\" cx=\"" << P(f.X(cx)) << "\" cy=\"" << P(f.Y(cy))
          << "\" r=\"2\" fill=\"#222\" pointer-events=\"none\"/>\n";
    }
  }
  out << "</g>\n";
  // Success-region outlines (rate 0.5, analysis::CalcCoverage).
  auto outline = [&](const analysis::ControllerCoverage& c, std::string_view color,
                     std::string_view cls) {
    for (const analysis::Polyline& line : c.outline) {
      out << "<polyline class=\"outline " << cls << "\" fill=\"none\" stroke=\"" << color
          << "\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\" points=\"";
      for (std::size_t k = 0; k < line.x_m.size(); ++k) {
        out << (k ? " " : "") << P(f.X(line.x_m[k] * 1000)) << "," << P(f.Y(line.y_m[k] * 1000));
      }
      out << "\"/>\n";
    }
  };
  outline(layer.adaptive, "#8b0000", "adaptive");
  outline(layer.non_adaptive, "#00441b", "non-adaptive");
  // The hand model's geometric envelope (stored with the sweep's scene; yaw not modelled).
  const bool envelope = data.scene && !data.scene->envelope_inside.empty() &&
                        data.scene->envelope_cells_x == g.cells_x() &&
                        data.scene->envelope_cells_y == g.cells_y();
  if (envelope) {
    const int nx = g.cells_x(), ny = g.cells_y();
    const double x0 = -((nx - 1) / 2) * g.step_m, y0 = -((ny - 1) / 2) * g.step_m;
    for (const analysis::Polyline& line :
         analysis::CalcOutline(data.scene->envelope_inside, nx, ny, x0, y0, g.step_m)) {
      out << "<polyline class=\"outline envelope\" fill=\"none\" stroke=\"#555\" "
             "stroke-width=\"2\" stroke-dasharray=\"8 3 2 3\" points=\"";
      for (std::size_t k = 0; k < line.x_m.size(); ++k) {
        out << (k ? " " : "") << P(f.X(line.x_m[k] * 1000)) << "," << P(f.Y(line.y_m[k] * 1000));
      }
      out << "\"><title>geometric envelope: the preshaped fingertips clear the shifted object on "
             "the arm approach and enclose its centre of mass</title></polyline>\n";
    }
  }
  if (data.scene) {
    out << "<polygon class=\"object\" fill=\"none\" stroke=\"#111\" stroke-width=\"2\" points=\"";
    for (std::size_t k = 0; k < data.scene->object_footprint_m.size(); ++k) {
      const auto& p = data.scene->object_footprint_m[k];
      out << (k ? " " : "") << P(f.X(p[0] * 1000)) << "," << P(f.Y(p[1] * 1000));
    }
    out << "\"><title>" << Esc(data.scene->object) << " at its expected place</title></polygon>\n";
    for (const FingertipMark& t : data.scene->fingertips) {
      const double cx = f.X(t.contact_m[0] * 1000), cy = f.Y(t.contact_m[1] * 1000);
      // approach_m is the unit approach direction; seen from above its horizontal part is
      // drawn foreshortened: tail = contact − kArrow_mm · approach (x, y).
      const double hx = t.approach_m[0], hy = t.approach_m[1];
      const double horizontal = std::hypot(hx, hy);
      const double ax = f.X((t.contact_m[0] - internal::kArrow_m * hx) * 1000);
      const double ay = f.Y((t.contact_m[1] - internal::kArrow_m * hy) * 1000);
      if (horizontal >= internal::kVerticalApproach) {
        // The arrow ends at the footprint's rim.
        const double d = std::hypot(cx - ax, cy - ay);
        const double rim = std::min(kTipRadius_mm * scale, 0.5 * d);
        const double ex = cx - (cx - ax) / d * rim;
        const double ey = cy - (cy - ay) / d * rim;
        out << "<line class=\"approach\" x1=\"" << P(ax - (cx - ax) / d * rim) << "\" y1=\""
            << P(ay - (cy - ay) / d * rim) << "\" x2=\"" << P(ex) << "\" y2=\"" << P(ey)
            << "\" stroke=\"#222\" stroke-width=\"1.5\" marker-end=\"url(#arrow-" << layer.yaw_index
            << ")\"/>\n";
      } else {
        // Approach (nearly) along the vertical: a cross in the footprint (arrow into the page).
        const double r = 0.5 * kTipRadius_mm * scale;
        out << "<path class=\"approach vertical\" d=\"M " << P(cx - r) << " " << P(cy - r) << " L "
            << P(cx + r) << " " << P(cy + r) << " M " << P(cx - r) << " " << P(cy + r) << " L "
            << P(cx + r) << " " << P(cy - r) << "\" stroke=\"#222\" stroke-width=\"1.2\"/>\n";
      }
      out << "<circle class=\"fingertip\" cx=\"" << P(cx) << "\" cy=\"" << P(cy) << "\" r=\""
          << P(kTipRadius_mm * scale) << "\" fill=\"#ffffff\" fill-opacity=\"0.35\" "
          << "stroke=\"#222\" stroke-width=\"1.5\"><title>" << Esc(t.finger)
          << ": planned contact</title></circle>\n";
      // The label sits at the arrow's tail (outside the object), or above the footprint for an
      // approach from above.
      double lx_px = cx, ly_px = cy - kTipRadius_mm * scale - 5.0;
      std::string_view anchor = "middle";
      if (horizontal >= internal::kVerticalApproach) {
        const double d = std::hypot(cx - ax, cy - ay);
        const double ux = (ax - cx) / d, uy = (ay - cy) / d;  // from the contact to the tail
        lx_px = ax + ux * (kTipRadius_mm * scale * 0.5 + 6.0);
        ly_px = ay + uy * (kTipRadius_mm * scale * 0.5 + 6.0) + 4.0;
        anchor = ux > 0.3 ? "start" : (ux < -0.3 ? "end" : "middle");
      }
      out << "<text class=\"finger-label\" x=\"" << P(lx_px) << "\" y=\"" << P(ly_px)
          << "\" text-anchor=\"" << anchor << "\">" << Esc(t.finger) << "</text>\n";
    }
  }
  WriteAxes(out, f, "object position error x [mm]", "object position error y [mm]", 8, 8, true);

  // Legend.
  const double ly = f.top + f.height + 50.0;
  const double lx = 20.0;
  auto swatch = [&](double x, double y, std::string_view color, const std::string& text) {
    out << "<rect x=\"" << P(x) << "\" y=\"" << P(y) << "\" width=\"14\" height=\"14\" fill=\""
        << color << "\"/><text class=\"legend\" x=\"" << P(x + 20) << "\" y=\"" << P(y + 12)
        << "\">" << Esc(text) << "</text>\n";
  };
  out << "<g class=\"legend\" id=\"" << id << "-legend\">\n";
  swatch(lx, ly, kColorBoth, "both controllers succeed");
  swatch(lx, ly + 20, kColorAdaptiveOnly, "only the adaptive controller succeeds");
  swatch(lx, ly + 40, kColorNonAdaptiveOnly, "only the non-adaptive controller succeeds");
  for (int k = 0; k < 5; ++k) {
    out << "<rect x=\"" << P(lx + k * 16) << "\" y=\"" << P(ly + 60) << "\" width=\"14\" "
        << "height=\"14\" fill=\"" << kColorBoth << "\" fill-opacity=\"" << Fixed(0.2 * (k + 1), 1)
        << "\"/>\n";
  }
  out << "<text class=\"legend\" x=\"" << P(lx + 84) << "\" y=\"" << P(ly + 72)
      << "\">opacity = success rate (both: the lower rate), 20 … 100 %</text>\n";
  const double rx = 330.0;
  out << "<line x1=\"" << P(rx) << "\" y1=\"" << P(ly + 7) << "\" x2=\"" << P(rx + 24) << "\" y2=\""
      << P(ly + 7) << "\" stroke=\"#8b0000\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"/>"
      << "<text class=\"legend\" x=\"" << P(rx + 30) << "\" y=\"" << P(ly + 12)
      << "\">50 % outline, adaptive</text>\n";
  out << "<line x1=\"" << P(rx) << "\" y1=\"" << P(ly + 27) << "\" x2=\"" << P(rx + 24)
      << "\" y2=\"" << P(ly + 27) << "\" stroke=\"#00441b\" stroke-width=\"1.5\" "
      << "stroke-dasharray=\"5 3\"/><text class=\"legend\" x=\"" << P(rx + 30) << "\" y=\""
      << P(ly + 32) << "\">50 % outline, non-adaptive</text>\n";
  out << "<rect x=\"" << P(rx + 5) << "\" y=\"" << P(ly + 40) << "\" width=\"14\" height=\"14\" "
      << "fill=\"" << kColorBoth
      << "\" stroke=\"#777\" stroke-dasharray=\"2 2\"/><text class=\"legend\" "
      << "x=\"" << P(rx + 30) << "\" y=\"" << P(ly + 52) << "\">dashed: rate inferred (refinement)"
      << "</text>\n";
  if (envelope) {
    out << "<line x1=\"" << P(rx) << "\" y1=\"" << P(ly + 67) << "\" x2=\"" << P(rx + 24)
        << "\" y2=\"" << P(ly + 67) << "\" stroke=\"#555\" stroke-width=\"2\" "
        << "stroke-dasharray=\"8 3 2 3\"/><text class=\"legend\" x=\"" << P(rx + 30) << "\" y=\""
        << P(ly + 72) << "\">geometric envelope of the preshape</text>\n";
  }
  out << "<rect x=\"" << P(rx) << "\" y=\"" << P(ly + 80) << "\" width=\"24\" height=\"12\" "
      << "fill=\"none\" stroke=\"#111\" stroke-width=\"2\"/><text class=\"legend\" x=\""
      << P(rx + 30) << "\" y=\"" << P(ly + 90) << "\">object at its expected place</text>\n";
  out << "<circle cx=\"" << P(lx + 7) << "\" cy=\"" << P(ly + 92) << "\" r=\"7\" fill=\"none\" "
      << "stroke=\"#222\" stroke-width=\"1.5\"/><text class=\"legend\" x=\"" << P(lx + 20)
      << "\" y=\"" << P(ly + 96) << "\">planned fingertip contact</text>\n";
  out << "<line x1=\"" << P(lx) << "\" y1=\"" << P(ly + 112) << "\" x2=\"" << P(lx + 14)
      << "\" y2=\"" << P(ly + 112)
      << "\" stroke=\"#222\" stroke-width=\"1.5\" marker-end=\"url(#arrow-" << layer.yaw_index
      << ")\"/><text class=\"legend\" x=\"" << P(lx + 20) << "\" y=\"" << P(ly + 116)
      << "\">planned approach (\u00d7: from above)</text>\n";
  out << "</g>\n</svg>\n";
}

// ---- Metrics -----------------------------------------------------------------------------

void MetricRow(std::ostream& out, const std::string& name, const std::string& id,
               const std::optional<double>& a, const std::optional<double>& b, double factor,
               int decimals) {
  auto cell = [&](const std::optional<double>& v, const std::string& who) {
    out << "<td class=\"num\" id=\"" << id << "-" << who << "\"";
    if (v) {
      out << " data-value=\"" << model::FormatShortest(*v * factor) << "\">"
          << Fixed(*v * factor, decimals);
    } else {
      out << " data-value=\"none\">none";
    }
    out << "</td>";
  };
  out << "<tr><th scope=\"row\">" << Esc(name) << "</th>";
  cell(a, "adaptive");
  cell(b, "non-adaptive");
  out << "</tr>\n";
}

void WriteMetricsTable(std::ostream& out, const analysis::CoverageReport& layer) {
  const int k = layer.yaw_index;
  const std::string p = "m" + std::to_string(k) + "-";
  const auto& a = layer.adaptive;
  const auto& b = layer.non_adaptive;
  out << "<table class=\"metrics\" id=\"metrics-table-" << k << "\">\n<caption>Coverage, yaw "
      << Fixed(layer.yaw_rad * 180.0 / std::numbers::pi, 1) << "\u00b0</caption>\n"
      << "<thead><tr><th scope=\"col\">metric</th><th scope=\"col\">adaptive</th>"
      << "<th scope=\"col\">non-adaptive</th></tr></thead>\n<tbody>\n";
  MetricRow(out, "area [mm\u00b2]", p + "area-mm2", a.area_m2, b.area_m2, 1e6, 1);
  MetricRow(out, "area [cm\u00b2]", p + "area-cm2", a.area_m2, b.area_m2, 1e4, 2);
  MetricRow(out, "largest tolerated +x [mm]", p + "tol-plus-x", a.tolerated.plus_x_m,
            b.tolerated.plus_x_m, 1e3, 1);
  MetricRow(out, "largest tolerated \u2212x [mm]", p + "tol-minus-x", a.tolerated.minus_x_m,
            b.tolerated.minus_x_m, 1e3, 1);
  MetricRow(out, "largest tolerated +y [mm]", p + "tol-plus-y", a.tolerated.plus_y_m,
            b.tolerated.plus_y_m, 1e3, 1);
  MetricRow(out, "largest tolerated \u2212y [mm]", p + "tol-minus-y", a.tolerated.minus_y_m,
            b.tolerated.minus_y_m, 1e3, 1);
  out << "<tr><th scope=\"row\">successes / trials</th><td class=\"num\" id=\"" << p
      << "count-adaptive\">" << a.successes << "/" << a.trials << "</td><td class=\"num\" id=\""
      << p << "count-non-adaptive\">" << b.successes << "/" << b.trials << "</td></tr>\n";
  out << "<tr><th scope=\"row\">missing trials</th><td class=\"num\">" << a.missing_trials
      << "</td><td class=\"num\">" << b.missing_trials << "</td></tr>\n";
  if (a.inferred_cells > 0 || b.inferred_cells > 0) {
    out << "<tr><th scope=\"row\">cells inferred (refinement)</th><td class=\"num\">"
        << a.inferred_cells << "</td><td class=\"num\">" << b.inferred_cells << "</td></tr>\n";
  }
  auto both = [&](const std::string& name, const std::string& id, const std::optional<double>& v,
                  int decimals, const std::string& unit) {
    out << "<tr><th scope=\"row\">" << Esc(name) << "</th><td class=\"num\" colspan=\"2\" id=\""
        << p << id << "\" data-value=\"" << (v ? model::FormatShortest(*v) : std::string("none"))
        << "\">"
        << (v ? Fixed(*v, decimals) + unit : std::string("undefined (non-adaptive area 0)"))
        << "</td></tr>\n";
  };
  both("area ratio adaptive / non-adaptive", "ratio", layer.area_ratio, 2, "");
  both("area increase", "increase", layer.area_increase_percent, 0, " %");
  out << "</tbody>\n</table>\n";
}

const PaperCoverageFigure* MatchPaper(const ReportData& data) {
  if (!data.scene) return nullptr;
  std::string object = data.scene->object;
  std::transform(object.begin(), object.end(), object.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const int fingers = static_cast<int>(data.scene->fingertips.size());
  for (const PaperCoverageFigure& p : kPaperCoverageFigures) {
    if (p.fingers == fingers && object.find(p.object_keyword) != std::string::npos) return &p;
  }
  return nullptr;
}

std::string ToleratedText(const analysis::ToleratedError& t) {
  return "\u2212x " + Mm(t.minus_x_m) + ", +x " + Mm(t.plus_x_m) + ", \u2212y " + Mm(t.minus_y_m) +
         ", +y " + Mm(t.plus_y_m) + " mm";
}

void WritePaperTable(std::ostream& out, const ReportData& data) {
  const PaperCoverageFigure* match = MatchPaper(data);
  const analysis::CoverageReport& layer = data.layers.front();
  out << "<table class=\"paper\" id=\"paper-reference\">\n<caption>Beside the paper (Chen, Ott, "
         "Lii; DLR/HIT II, overhead grasps)</caption>\n<thead><tr><th scope=\"col\">set-up</th>"
         "<th scope=\"col\">area increase</th><th scope=\"col\">non-adaptive</th>"
         "<th scope=\"col\">adaptive</th></tr></thead>\n<tbody>\n";
  for (const PaperCoverageFigure& p : kPaperCoverageFigures) {
    out << "<tr" << (&p == match ? " class=\"match\"" : "") << "><td>paper: " << Esc(p.setup)
        << "</td><td class=\"num\">" << Fixed(p.area_increase_percent, 0) << " %</td><td>"
        << Esc(p.non_adaptive) << "</td><td>" << Esc(p.adaptive) << "</td></tr>\n";
  }
  std::string setup = "this sweep";
  if (data.scene) {
    setup += ": " + std::to_string(data.scene->fingertips.size()) + "-finger, " +
             data.scene->object + ", " + data.scene->hand;
  }
  out << "<tr class=\"this\" id=\"this-sweep\"><td>" << Esc(setup) << "</td><td class=\"num\">"
      << (layer.area_increase_percent ? Fixed(*layer.area_increase_percent, 0) + " %"
                                      : std::string("undefined"))
      << "</td><td>tolerates " << Esc(ToleratedText(layer.non_adaptive.tolerated))
      << "</td><td>tolerates " << Esc(ToleratedText(layer.adaptive.tolerated)) << "</td></tr>\n";
  const analysis::ObjectSetCounts counts = analysis::CountByPlan(data.records);
  out << "<tr><td>paper: " << kPaperObjectSet.objects << " everyday objects, random poses</td>"
      << "<td>successes</td><td class=\"num\">" << kPaperObjectSet.non_adaptive_successes << "/"
      << kPaperObjectSet.trials << "</td><td class=\"num\">" << kPaperObjectSet.adaptive_successes
      << "/" << kPaperObjectSet.trials << "</td></tr>\n";
  out << "<tr class=\"this\"><td>this sweep, all cells and yaw layers</td><td>successes</td>"
      << "<td class=\"num\" id=\"total-non-adaptive\">" << counts.total.non_adaptive_successes
      << "/" << counts.total.non_adaptive_trials << "</td><td class=\"num\" id=\"total-adaptive\">"
      << counts.total.adaptive_successes << "/" << counts.total.adaptive_trials << "</td></tr>\n";
  out << "</tbody>\n</table>\n";
  if (match == nullptr) {
    out << "<p class=\"note\">No set-up of the paper matches this sweep's fingers and object; "
           "the rows are for orientation only.</p>\n";
  }
}

// ---- Time series (Figs. 3–4) -------------------------------------------------------------

constexpr std::string_view kSeriesColors[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                              "#66a61e"};

// Trace of thumb spring i on panel k (0 distance [m], 1 spring force, 2 damping force [N]).
// The distance comes from the logged fingertip positions of the thumb and finger i + 1 (the
// scene's finger names) when they are there, since the executor's spring readings are 0 before
// it starts (arm approach); otherwise from spring<i>_length_m.
std::vector<double> Trace(const TrialSeries& s, const ReportData& data, int k, int i) {
  static constexpr std::string_view kSuffix[] = {"_length_m", "_spring_N", "_damping_N"};
  if (k == 0 && data.scene && static_cast<int>(data.scene->fingertips.size()) > i + 1) {
    const std::string& a = data.scene->fingertips[0].finger;
    const std::string& b = data.scene->fingertips[i + 1].finger;
    const SeriesColumn* pa[3] = {s.Find(a + "_tip_x"), s.Find(a + "_tip_y"), s.Find(a + "_tip_z")};
    const SeriesColumn* pb[3] = {s.Find(b + "_tip_x"), s.Find(b + "_tip_y"), s.Find(b + "_tip_z")};
    bool all = true;
    for (int d = 0; d < 3; ++d) all = all && pa[d] != nullptr && pb[d] != nullptr;
    if (all) {
      std::vector<double> v(s.t_s.size());
      for (std::size_t r = 0; r < v.size(); ++r) {
        v[r] = std::hypot(pa[0]->values[r] - pb[0]->values[r], pa[1]->values[r] - pb[1]->values[r],
                          pa[2]->values[r] - pb[2]->values[r]);
      }
      return v;
    }
  }
  return s.Find("spring" + std::to_string(i) + std::string(kSuffix[k]))->values;
}

void WriteSeries(std::ostream& out, const ReportData& data) {
  const TrialSeries& s = *data.series;
  const int springs = s.spring_count();
  const analysis::TrialSpec& spec = s.spec;
  out << "<p>Trial: " << Esc(ControllerLabel(spec.controller)) << " controller, error x "
      << Fixed(spec.trial.error_x_m * 1000, 1) << " mm, y " << Fixed(spec.trial.error_y_m * 1000, 1)
      << " mm, yaw " << Fixed(spec.trial.error_yaw_rad * 180.0 / std::numbers::pi, 1)
      << "\u00b0, seed " << spec.trial.seed << " (cell " << spec.cell_index << ", trial "
      << spec.trial_index << ").</p>\n";
  if (springs == 0 || s.t_s.size() < 2) {
    out << "<p class=\"note\" id=\"trial-series-empty\">The stored time series has " << s.t_s.size()
        << " rows and " << springs << " thumb springs: nothing to plot.</p>\n";
    return;
  }
  auto spring_name = [&](int i) {
    if (data.scene && static_cast<int>(data.scene->fingertips.size()) > i + 1) {
      return data.scene->fingertips[0].finger + "\u2013" + data.scene->fingertips[i + 1].finger;
    }
    return "thumb\u2013finger " + std::to_string(i + 1);
  };
  struct Panel {
    std::string title, unit;
    double factor;
  };
  const Panel panels[] = {{"thumb\u2013finger distance", "mm", 1000.0},
                          {"spring force", "N", 1.0},
                          {"damping force", "N", 1.0}};
  const double kPanelH = 170.0, kGap = 60.0, kLeft = 80.0, kTop = 20.0, kWidth = 820.0;
  const double width = kLeft + kWidth + 200.0;
  const double height = kTop + 3 * (kPanelH + kGap) + 10.0;
  const double t0 = s.t_s.front(), t1 = std::max(s.t_s.back(), s.t_s.front() + 1e-6);
  out << "<svg id=\"trial-series\" class=\"series\" width=\"" << P(width) << "\" height=\""
      << P(height) << "\" viewBox=\"0 0 " << P(width) << " " << P(height)
      << "\" role=\"img\" aria-label=\"trial time series\">\n";
  for (int k = 0; k < 3; ++k) {
    const Panel& panel = panels[k];
    double lo = 0.0, hi = 0.0;
    bool first = true;
    for (int i = 0; i < springs; ++i) {
      for (const double v : Trace(s, data, k, i)) {
        lo = first ? v * panel.factor : std::min(lo, v * panel.factor);
        hi = first ? v * panel.factor : std::max(hi, v * panel.factor);
        first = false;
      }
    }
    if (hi - lo < 1e-9) {
      lo -= 1.0;
      hi += 1.0;
    }
    const double margin = 0.05 * (hi - lo);
    Frame f{t0, t1, lo - margin, hi + margin, kLeft, kTop + k * (kPanelH + kGap), kWidth, kPanelH};
    // Phase bands.
    std::size_t start = 0;
    int band = 0;
    for (std::size_t r = 1; r <= s.phase.size(); ++r) {
      if (r == s.phase.size() || s.phase[r] != s.phase[start]) {
        const double xa = f.X(s.t_s[start]);
        const double xb = f.X(r == s.phase.size() ? s.t_s.back() : s.t_s[r]);
        out << "<rect class=\"phase\" x=\"" << P(xa) << "\" y=\"" << P(f.top) << "\" width=\""
            << P(std::max(xb - xa, 0.0)) << "\" height=\"" << P(f.height) << "\" fill=\""
            << (band % 2 ? "#eef2f7" : "#f9f9f9") << "\"><title>" << Esc(s.phase[start])
            << "</title></rect>\n";
        if (k == 0 && xb - xa > 60.0) {
          out << "<text class=\"phase-label\" x=\"" << P(xa + 3) << "\" y=\"" << P(f.top + 12)
              << "\">" << Esc(s.phase[start]) << "</text>\n";
        }
        ++band;
        start = r;
      }
    }
    for (int i = 0; i < springs; ++i) {
      const std::vector<double> values = Trace(s, data, k, i);
      out << "<polyline class=\"trace\" fill=\"none\" stroke=\""
          << kSeriesColors[i % std::size(kSeriesColors)] << "\" stroke-width=\"1.5\" points=\"";
      for (std::size_t r = 0; r < values.size(); ++r) {
        out << (r ? " " : "") << P(f.X(s.t_s[r])) << "," << P(f.Y(values[r] * panel.factor));
      }
      out << "\"/>\n";
    }
    WriteAxes(out, f, "time [s]", panel.title + " [" + panel.unit + "]", 10, 5, false);
    for (int i = 0; i < springs; ++i) {
      const double y = f.top + 14 + i * 18;
      out << "<line x1=\"" << P(kLeft + kWidth + 12) << "\" y1=\"" << P(y) << "\" x2=\""
          << P(kLeft + kWidth + 34) << "\" y2=\"" << P(y) << "\" stroke=\""
          << kSeriesColors[i % std::size(kSeriesColors)] << "\" stroke-width=\"2\"/>"
          << "<text class=\"legend\" x=\"" << P(kLeft + kWidth + 40) << "\" y=\"" << P(y + 4)
          << "\">" << Esc(spring_name(i)) << "</text>\n";
    }
  }
  out << "</svg>\n";
}

// ---- Inputs ------------------------------------------------------------------------------

void Item(std::ostream& out, const std::string& term, const std::string& value) {
  out << "<dt>" << Esc(term) << "</dt><dd>" << Esc(value) << "</dd>\n";
}

std::string YawList(const std::vector<double>& yaw_rad) {
  std::string s;
  for (std::size_t k = 0; k < yaw_rad.size(); ++k) {
    s += (k ? ", " : "") + Fixed(yaw_rad[k] * 180.0 / std::numbers::pi, 2) + "\u00b0";
  }
  return s;
}

// Detection per controller (issue 16): over the trials where a finger physically touched the
// object and the executor then detected a contact, the latency from touch to detection and how
// far the object had moved when it was detected; and the touches never detected. Stores before
// schema version 5 did not record the touch: the table then says so.
void WriteDetectionTable(std::ostream& out, const ReportData& data) {
  out << "<h2>Contact detection</h2>\n";
  bool recorded = false;
  for (const analysis::TrialRecord& r : data.records) recorded = recorded || r.first_touch_finger >= 0;
  if (!recorded) {
    out << "<p class=\"note\" id=\"detection-none\">No trial of this sweep records a touch (no "
           "contact, or a store before schema version 5).</p>\n";
    return;
  }
  auto percentile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
  };
  out << "<table id=\"detection\"><caption>From the first touch (contact force above the "
         "trial's threshold) to the executor's first detection</caption>\n<tr><th>controller</th>"
         "<th>touched</th><th>detected</th><th>latency median [ms]</th><th>latency 90 % [ms]</th>"
         "<th>displacement at detection median [mm]</th><th>max [mm]</th></tr>\n";
  for (const analysis::Controller c : {analysis::Controller::kAdaptive,
                                       analysis::Controller::kNonAdaptive}) {
    std::vector<double> latency_s, displacement_m;
    int touched = 0;
    for (const analysis::TrialRecord& r : data.records) {
      if (r.spec.controller != c || r.first_touch_finger < 0) continue;
      ++touched;
      if (r.first_contact_finger < 0) continue;
      latency_s.push_back(std::max(0.0, r.first_contact_time_s - r.first_touch_time_s));
      displacement_m.push_back(r.displacement_at_detection_m);
    }
    out << "<tr><td>" << Esc(ControllerLabel(c)) << "</td><td class=\"num\">" << touched
        << "</td><td class=\"num\">" << latency_s.size() << "</td>";
    if (latency_s.empty()) {
      out << "<td></td><td></td><td></td><td></td></tr>\n";
      continue;
    }
    out << "<td class=\"num\">" << Fixed(1e3 * percentile(latency_s, 0.5), 0)
        << "</td><td class=\"num\">" << Fixed(1e3 * percentile(latency_s, 0.9), 0)
        << "</td><td class=\"num\">" << Fixed(1e3 * percentile(displacement_m, 0.5), 1)
        << "</td><td class=\"num\">" << Fixed(1e3 * percentile(displacement_m, 1.0), 1)
        << "</td></tr>\n";
  }
  out << "</table>\n";
}

void WriteInputs(std::ostream& out, const ReportData& data) {
  const analysis::SweepInfo& w = data.sweep;
  const analysis::GridSpec& g = w.grid;
  out << "<section id=\"inputs\">\n<h2>Inputs that reproduce this report</h2>\n<dl>\n";
  Item(out, "results file", data.store_file);
  Item(out, "sweep", std::to_string(w.id) + ", created " + w.created_utc);
  Item(out, "plan SHA-256", w.plan_sha256);
  if (data.scene) Item(out, "hand / object", data.scene->hand + " / " + data.scene->object);
  Item(out, "grid",
       "x \u00b1" + Fixed(g.range_x_m * 1000, 1) + " mm, y \u00b1" + Fixed(g.range_y_m * 1000, 1) +
           " mm, step " + Fixed(g.step_m * 1000, 2) + " mm (" + std::to_string(g.cells_x()) +
           " \u00d7 " + std::to_string(g.cells_y()) + " cells), yaw " + YawList(g.yaw_rad));
  Item(out, "trials",
       std::to_string(g.trials_per_cell) +
           " seeded trials per cell and controller, "
           "base seed " +
           std::to_string(g.base_seed) + "; " + std::to_string(data.records.size()) + " of " +
           std::to_string(2LL * g.cell_count() * g.trials_per_cell) + " stored");
  Item(out, "software version (sweep)", w.software_version);
  Item(out, "physics (vsgrasp physics; --physics FILE.json)",
       w.physics_json.empty() ? std::string("not recorded (a store before schema version 5: the "
                                            "defaults of its software version)")
                              : w.physics_json);
  if (!data.generator_version.empty())
    Item(out, "report written by", "vsgrasp " + data.generator_version);
  out << "</dl>\n<p>Command (with <code>plan.json</code> the plan below):</p>\n<pre id=\"command\">"
      << Esc(ReproduceCommand(data)) << "</pre>\n";
  if (const std::string caveat = ReproduceCaveat(data); !caveat.empty()) {
    out << "<p class=\"note\" id=\"command-caveat\">" << Esc(caveat) << "</p>\n";
  }
  if (data.series) {
    const analysis::TrialSpec& s = data.series->spec;
    out << "<p>The trial of the time series alone:</p>\n<pre id=\"trial-command\">"
        << Esc("vsgrasp simulate --plan plan.json --error-mm " +
               Fixed(s.trial.error_x_m * 1000, 3) + "," + Fixed(s.trial.error_y_m * 1000, 3) +
               " --yaw-deg " + Fixed(s.trial.error_yaw_rad * 180.0 / std::numbers::pi, 6) +
               " --controller " + ControllerLabel(s.controller) + " --seed " +
               std::to_string(s.trial.seed) + " --log trial.csv")
        << "</pre>\n";
  }
  if (!data.plan_json.empty()) {
    out << "<details><summary>plan.json (" << data.plan_json.size()
        << " bytes)</summary>\n<pre id=\"plan-json\">" << Esc(data.plan_json)
        << "</pre>\n</details>\n";
  } else {
    out << "<p class=\"note\">The store holds no plan JSON for this sweep; the plan is known by "
           "its "
           "SHA-256 only.</p>\n";
  }
  out << "</section>\n";
}

constexpr std::string_view kCss = R"css(
body { font-family: system-ui, "DejaVu Sans", Arial, sans-serif; margin: 24px; color: #222;
       background: #fff; }
h1 { font-size: 22px; margin: 0 0 4px 0; }
h2 { font-size: 17px; margin: 22px 0 8px 0; }
.row { display: flex; flex-wrap: wrap; gap: 28px; align-items: flex-start; }
table { border-collapse: collapse; font-size: 13px; margin-bottom: 14px; }
caption { text-align: left; font-weight: bold; padding-bottom: 4px; }
th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.match td { background: #fff6d5; }
tr.this td { background: #eef6ee; font-weight: bold; }
svg text { font-size: 12px; fill: #222; }
svg text.axis-label { font-size: 13px; }
svg text.phase-label { font-size: 11px; fill: #667; }
.note { color: #666; font-size: 13px; }
pre { background: #f6f6f6; padding: 8px; overflow-x: auto; font-size: 12px; }
dt { font-weight: bold; float: left; clear: left; width: 220px; }
dd { margin-left: 230px; margin-bottom: 3px; }
)css";

// ---- The 3D viewer -----------------------------------------------------------------------

void WriteViewer(std::ostream& out, const ReportData& data) {
  out << "<h2 id=\"viewer-heading\">The trials in 3D</h2>\n";
  if (data.viewer_html.empty()) {
    out << "<p class=\"note\" id=\"viewer-none\">";
    if (!data.viewer_note.empty()) {
      out << Esc(data.viewer_note);
    } else if (!data.track_cells.empty()) {
      out << "The results file holds 3D tracks of " << data.track_cells.size()
          << " cells, but this report was written without its viewer (<code>vsgrasp report</code> "
             "embeds it)";
    } else {
      out << "This results file holds no 3D pose track of its trials";
    }
    out << ". Tracks are recorded by <code>vsgrasp coverage \u2026 --record-tracks boundary</code> "
           "(the default: the cells whose outcome differs from a neighbour's, and the trial "
           "of the time series) or <code>--record-tracks all</code>; resuming a finished sweep "
           "with <code>--resume --record-tracks \u2026</code> adds them by re-running only "
           "those trials. Then run <code>vsgrasp report</code> again.</p>\n";
    return;
  }
  out << "<section id=\"viewer\" data-shown=\"\">\n<p class=\"note\">The trial of the time "
         "series, both controllers side by side. Click a map cell marked with a dot to show "
         "its trials here (a cell without a stored track says so on hover and click); the page "
         "also honours <code>#cell=X_MM,Y_MM</code> in its address (with several seeds a cell "
         "shows its "
         "lowest stored trial; <code>#cell=X_MM,Y_MM/K</code> trial K). Drag to orbit, wheel to "
         "zoom, right drag to pan.</p>\n<p class=\"note\" id=\"viewer-cell-note\"></p>\n"
      << data.viewer_html << "\n<pre id=\"viewer-state\" hidden=\"hidden\"></pre>\n</section>\n";
}

// The report's own script (only with a viewer): map clicks and `#cell=` show that cell's
// trials in the viewer frame; the frame's state is mirrored into #viewer-state and the shown
// cell into #viewer's data-shown. No ']]>' in it (it sits in a CDATA section).
constexpr const char* kReportScript = R"JS(
(function () {
  'use strict';
  var frame = document.getElementById('viewer-frame');
  var section = document.getElementById('viewer');
  var state = document.getElementById('viewer-state');
  var note = document.getElementById('viewer-cell-note');
  if (!frame || !section) return;
  var hash = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    var i = kv.indexOf('=');
    if (i > 0) hash[decodeURIComponent(kv.slice(0, i))] = decodeURIComponent(kv.slice(i + 1));
  });
  function show(id, t) {
    frame.contentWindow.postMessage({ vsgShowSet: id, t: t === undefined ? 0 : t }, '*');
  }
  var pending = hash.cell !== undefined ? hash.cell : null, shownSet = null;
  function honourHash() {
    if (pending === null) return;
    var id = pending;
    pending = null;
    var cell = document.querySelector('[data-cell="' + id.split('/')[0] + '"]');
    if (cell && cell.hasAttribute('data-track')) {
      if (shownSet !== id) show(id, hash.t);  // (the frame may have read the address itself)
    } else {
      note.textContent = 'cell ' + id + ' mm: no 3D track stored';
    }
    section.scrollIntoView();
  }
  window.addEventListener('message', function (e) {
    var m = e.data;
    if (!m || !m.vsgViewerState) return;
    var st = m.vsgViewerState, r = frame.getBoundingClientRect();
    st.frame = [r.left + window.scrollX, r.top + window.scrollY, r.width, r.height];
    state.textContent = JSON.stringify(st);
    section.setAttribute('data-shown', m.vsgViewerState.set || '');
    shownSet = m.vsgViewerState.set;
    honourHash();
  });
  if (hash.viewer !== undefined) section.scrollIntoView();
  Array.prototype.forEach.call(document.querySelectorAll('[data-cell]'), function (r) {
    r.style.cursor = 'pointer';
    r.addEventListener('click', function () {
      var id = r.getAttribute('data-cell');
      if (r.hasAttribute('data-track')) {
        note.textContent = '';
        show(id, 0);
        section.scrollIntoView();
      } else {
        note.textContent = 'cell ' + id + ' mm: no 3D track stored (record with --record-tracks all)';
      }
    });
  });
})();
)JS";

}  // namespace
}  // namespace internal

void WriteHtmlReport(const ReportData& data, std::ostream& out) {
  using internal::Esc;
  if (data.layers.empty()) {
    throw std::invalid_argument("report: no coverage layer computed (call ComputeLayers first)");
  }
  std::string title = "vsgrasp coverage report, sweep " + std::to_string(data.sweep.id);
  if (data.scene) title += ": " + data.scene->hand + " / " + data.scene->object;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>"
      << Esc(title) << "</title>\n<style>" << internal::kCss << "</style>\n</head>\n<body>\n";
  out << "<h1>" << Esc(title) << "</h1>\n<p class=\"note\">Tolerated object position error, "
      << "adaptive (virtual-spring) against non-adaptive grasp, on identical seeded trials "
      << "(view from above, as the paper's Fig. 5).</p>\n";
  for (const analysis::CoverageReport& layer : data.layers) {
    out << "<h2>Coverage map, yaw error "
        << internal::Fixed(layer.yaw_rad * 180.0 / std::numbers::pi, 1)
        << "\u00b0</h2>\n<div class=\"row\">\n<div>\n";
    internal::WriteMap(out, data, layer);
    out << "</div>\n<div>\n";
    internal::WriteMetricsTable(out, layer);
    out << "</div>\n</div>\n";
    if (&layer == &data.layers.front()) internal::WritePaperTable(out, data);
  }
  internal::WriteDetectionTable(out, data);
  out << "<h2>Time series of one trial (as the paper's Figs. 3\u20134)</h2>\n";
  if (data.series) {
    internal::WriteSeries(out, data);
  } else {
    out << "<p class=\"note\" id=\"trial-series-none\">The sweep stored no trial time "
           "series.</p>\n";
  }
  internal::WriteViewer(out, data);
  internal::WriteInputs(out, data);
  if (!data.viewer_html.empty())
    out << "<script>//<![CDATA[\n" << internal::kReportScript << "//]]>\n</script>\n";
  out << "</body>\n</html>\n";
}

}  // namespace vsg::reports
