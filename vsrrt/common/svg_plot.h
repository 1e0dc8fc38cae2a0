#pragma once
// Line charts as standalone SVG text (no fonts, scripts or links to load): for the run report and the
// experiment figures in docs/.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vsrrt/common/xml_escape.h"  // EscapeXml, used with the charts

namespace vsrrt {

/// One line of a chart. Points whose x or y is not finite (or y <= 0 on a log axis) leave a gap.
struct PlotSeries {
  std::string label;        ///< Legend text (escaped); "" keeps the series out of the legend.
  std::vector<double> x;    ///< Abscissae, in data units.
  std::vector<double> y;    ///< Ordinates, in data units; same size as x.
  std::string color;        ///< Any SVG colour ("#1f77b4", "red"); "" takes the next palette colour.
  bool dashed = false;      ///< Dashed stroke instead of solid.
};

/// Layout and axes of a chart.
struct PlotOptions {
  std::string title;    ///< Above the plot area; "" for none.
  std::string x_label;  ///< Below the x axis.
  std::string y_label;  ///< Beside the y axis (rotated).
  bool log_y = false;   ///< Logarithmic y axis (decade ticks).
  int width = 640;      ///< [px]; @pre >= 200.
  int height = 360;     ///< [px]; @pre >= 150.
  /// Fixed y range ends (data units); unset ends follow the data (and the h_lines), rounded to ticks.
  std::optional<double> y_min, y_max;
  /// Dashed horizontal reference lines (y in data units, label), e.g. a convergence threshold.
  std::vector<std::pair<double, std::string>> h_lines;
};

/// Renders the series as an SVG line chart: axes with 1-2-5 (or decade) ticks, grid, legend, title.
/// The plot area is the `<rect class="plot-area">` element; x maps linearly onto its width, y linearly
/// (or by log10) onto its height, larger values up. Lines are clipped to the plot area. All text is
/// XML-escaped.
/// @throws vsrrt::Error when there are no series, a series' x and y sizes differ, no point is drawable,
///         the size is below 200 x 150, or y_min/y_max are not finite, not increasing, or <= 0 on a log axis.
std::string LinePlotSvg(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace vsrrt
