#include "vsrrt/common/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr double kEps = 1e-9;

// A pixel coordinate, two decimals.
std::string Px(double v) { return fmt::format("{:.2f}", v); }

// An axis: data range [lo, hi] (log10 of it on a log axis) mapped onto pixels [p0, p1].
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  double p0 = 0, p1 = 1;
  double Map(double v) const {
    const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
    const double t = ((log ? std::log10(v) : v) - a) / (b - a);
    return p0 + t * (p1 - p0);
  }
};

// 1, 2 or 5 times a power of ten, near range / target.
double NiceStep(double range, int target) {
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  return (norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10) * mag;
}

// A tick label for a linear axis whose ticks are `step` apart.
std::string LinearLabel(double t, double step, double max_abs) {
  if (std::abs(t) < step * 1e-6) t = 0;
  if (max_abs >= 1e6 || step < 1e-6) return fmt::format("{:g}", t);
  const int decimals = std::clamp(int(-std::floor(std::log10(step) + kEps)), 0, 10);
  return fmt::format("{:.{}f}", t, decimals);
}

struct Tick {
  double value;
  std::string label;  // "" for a minor (unlabelled) grid line
};

// Linear ticks within [lo, hi]; with `expand` the ends are first rounded out to whole steps.
std::vector<Tick> LinearTicks(double& lo, double& hi, bool expand_lo, bool expand_hi) {
  const double step = NiceStep(hi - lo, 5);
  if (expand_lo) lo = std::floor(lo / step + kEps) * step;
  if (expand_hi) hi = std::ceil(hi / step - kEps) * step;
  const double max_abs = std::max(std::abs(lo), std::abs(hi));
  std::vector<Tick> ticks;
  for (double k = std::ceil(lo / step - kEps); k * step <= hi + step * kEps && ticks.size() < 50; k += 1)
    ticks.push_back({k * step, LinearLabel(k * step, step, max_abs)});
  return ticks;
}

// Decade ticks within [lo, hi] (every n-th decade when there are many), minor 2..9 lines when few.
std::vector<Tick> LogTicks(double& lo, double& hi, bool expand_lo, bool expand_hi) {
  if (expand_lo) lo = std::pow(10.0, std::floor(std::log10(lo) + kEps));
  if (expand_hi) hi = std::pow(10.0, std::ceil(std::log10(hi) - kEps));
  if (!(hi > lo)) hi = lo * 10;
  const int k0 = int(std::ceil(std::log10(lo) - kEps)), k1 = int(std::floor(std::log10(hi) + kEps));
  const int decades = std::max(1, int(std::ceil(std::log10(hi / lo) - kEps)));
  const int stride = std::max(1, (decades + 7) / 8);
  std::vector<Tick> ticks;
  for (int k = k0; k <= k1; ++k)
    if ((k - k0) % stride == 0) ticks.push_back({std::pow(10.0, k), fmt::format("{:g}", std::pow(10.0, k))});
  if (decades <= 4)
    for (int k = k0 - 1; k <= k1; ++k)
      for (int m = 2; m <= 9; ++m) {
        const double v = m * std::pow(10.0, k);
        if (v > lo * (1 + kEps) && v < hi * (1 - kEps)) ticks.push_back({v, ""});
      }
  // Within one decade (fixed ends) no decade tick may fall inside: label the ends.
  if (std::count_if(ticks.begin(), ticks.end(), [](const Tick& t) { return !t.label.empty(); }) < 2) {
    ticks.push_back({lo, fmt::format("{:.3g}", lo)});
    ticks.push_back({hi, fmt::format("{:.3g}", hi)});
  }
  return ticks;
}

// FNV-1a, for a clip-path id that differs between the charts of one page.
std::uint64_t Hash(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Throws on input the chart cannot be drawn from (see LinePlotSvg's contract).
void CheckChartInput(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  if (series.empty()) Throw("LinePlotSvg '{}': no series to plot", options.title);
  if (options.width < 200 || options.height < 150)
    Throw("LinePlotSvg '{}': size {} x {} px is below 200 x 150", options.title, options.width, options.height);
  for (const auto& s : series)
    if (s.x.size() != s.y.size())
      Throw("LinePlotSvg '{}': series '{}' has {} x values but {} y values", options.title, s.label, s.x.size(),
            s.y.size());
  for (const auto& end : {options.y_min, options.y_max})
    if (end && (!std::isfinite(*end) || (options.log_y && *end <= 0)))
      Throw("LinePlotSvg '{}': y axis end {} is not finite{}", options.title, *end,
            options.log_y ? " and positive (log axis)" : "");
  if (options.y_min && options.y_max && !(*options.y_min < *options.y_max))
    Throw("LinePlotSvg '{}': y_min {} is not below y_max {}", options.title, *options.y_min, *options.y_max);
}

// Whether a point can be drawn: finite, and positive on a log axis.
bool Drawable(const PlotOptions& options, double x, double y) {
  return std::isfinite(x) && std::isfinite(y) && (!options.log_y || y > 0);
}

// The data ranges of the drawable points (the reference lines count towards y; fixed ends win); a flat
// range is widened so that the axes have a length.
struct DataRange {
  double x_lo, x_hi, y_lo, y_hi;
};
DataRange FindDataRange(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  DataRange r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
              std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i)
      if (Drawable(options, s.x[i], s.y[i])) {
        r.x_lo = std::min(r.x_lo, s.x[i]), r.x_hi = std::max(r.x_hi, s.x[i]);
        r.y_lo = std::min(r.y_lo, s.y[i]), r.y_hi = std::max(r.y_hi, s.y[i]);
      }
  if (!(r.x_lo <= r.x_hi))
    Throw("LinePlotSvg '{}': no drawable point (all values missing, not finite{})", options.title,
          options.log_y ? " or <= 0 on the log axis" : "");
  for (const auto& [y, label] : options.h_lines)
    if (Drawable(options, 0, y)) r.y_lo = std::min(r.y_lo, y), r.y_hi = std::max(r.y_hi, y);
  if (options.y_min) r.y_lo = *options.y_min;
  if (options.y_max) r.y_hi = *options.y_max;
  if (!(r.y_lo < r.y_hi)) {  // a flat line (or fixed ends around it): widen
    if (options.log_y) {
      if (!options.y_min) r.y_lo = std::min(r.y_lo, r.y_hi) / 2;
      if (!options.y_max || !(r.y_lo < r.y_hi)) r.y_hi = std::max(r.y_lo, r.y_hi) * 2;
    } else {
      const double pad = std::abs(r.y_hi) > 0 ? std::abs(r.y_hi) * 0.1 : 1;
      if (!options.y_min) r.y_lo = std::min(r.y_lo, r.y_hi) - pad;
      if (!options.y_max || !(r.y_lo < r.y_hi)) r.y_hi = std::max(r.y_lo, r.y_hi) + pad;
    }
  }
  if (!(r.x_lo < r.x_hi)) {
    const double pad = std::abs(r.x_hi) > 0 ? std::abs(r.x_hi) * 0.1 : 1;
    r.x_lo -= pad, r.x_hi += pad;
  }
  return r;
}

// The plot area [px] inside the chart.
struct PlotArea {
  double left, right, top, bottom;
};

std::string SeriesColor(const PlotSeries& s, size_t k) {
  return EscapeXml(s.color.empty() ? kPalette[k % std::size(kPalette)] : s.color);
}

// The lines, split at the gaps; a lone point between gaps becomes a dot. `drawn` collects points along
// the lines every few px, to place the legend.
std::string DrawSeries(const std::vector<PlotSeries>& series, const PlotOptions& options, const Axis& ax,
                       const Axis& ay, std::vector<std::pair<double, double>>& drawn) {
  std::string lines;
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const std::string color = SeriesColor(s, k);
    const std::string dash = s.dashed ? " stroke-dasharray=\"7 4\"" : "";
    std::vector<std::pair<double, double>> run;
    const auto flush = [&] {
      if (run.size() == 1) {
        drawn.push_back(run[0]);
        lines += fmt::format("<circle class=\"series-dot\" data-series=\"{}\" cx=\"{}\" cy=\"{}\" r=\"2.5\" fill=\"{}\"/>\n",
                             k, Px(run[0].first), Px(run[0].second), color);
      } else if (run.size() > 1) {
        for (size_t i = 0; i + 1 < run.size(); ++i) {
          const auto [xa, ya] = run[i];
          const auto [xb, yb] = run[i + 1];
          const int steps = std::min(1000, 1 + int(std::hypot(xb - xa, yb - ya) / 4));
          for (int j = 0; j < steps; ++j) drawn.emplace_back(xa + (xb - xa) * j / steps, ya + (yb - ya) * j / steps);
        }
        drawn.push_back(run.back());
        std::string points;
        for (const auto& [px, py] : run) {
          if (!points.empty()) points += ' ';
          points += Px(px);
          points += ',';
          points += Px(py);
        }
        lines += fmt::format(
            "<polyline class=\"series\" data-series=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\" "
            "stroke-linejoin=\"round\"{} points=\"{}\"/>\n",
            k, color, dash, points);
      }
      run.clear();
    };
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (Drawable(options, s.x[i], s.y[i]))
        run.emplace_back(ax.Map(s.x[i]), ay.Map(s.y[i]));
      else
        flush();
    }
    flush();
  }
  return lines;
}

// Reference lines: dashed grey (clipped with the series), label at the right end above the line.
void DrawReferenceLines(const PlotOptions& options, const Axis& ay, const PlotArea& a, std::string& refs,
                        std::string& labels) {
  for (const auto& [y, label] : options.h_lines) {
    if (!Drawable(options, 0, y) || y < ay.lo || y > ay.hi) continue;
    const double py = ay.Map(y);
    refs += fmt::format(
        "<line class=\"h-line\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#555\" stroke-width=\"1.2\" "
        "stroke-dasharray=\"5 4\"/>\n",
        Px(a.left), Px(py), Px(a.right), Px(py));
    if (!label.empty())
      labels += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#555\" font-size=\"11\">{}</text>\n",
                            Px(a.right - 4), Px(py - 4), EscapeXml(label));
  }
}

// Grid, ticks and their labels, and the plot area's frame.
std::string DrawAxes(const std::vector<Tick>& x_ticks, const std::vector<Tick>& y_ticks, const Axis& ax,
                     const Axis& ay, const PlotArea& a) {
  std::string svg;
  for (const auto& t : x_ticks) {
    const double px = ax.Map(t.value);
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#e3e3e3\"/>\n", Px(px), Px(a.top), Px(a.bottom));
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#333\"/>\n", Px(px), Px(a.bottom), Px(a.bottom + 5));
    svg += fmt::format("<text class=\"x-tick\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", Px(px), Px(a.bottom + 18),
                       EscapeXml(t.label));
  }
  for (const auto& t : y_ticks) {
    const double py = ay.Map(t.value);
    svg += fmt::format("<line x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" y2=\"{2}\" stroke=\"{3}\"/>\n", Px(a.left), Px(a.right), Px(py),
                       t.label.empty() ? "#f2f2f2" : "#e3e3e3");
    if (t.label.empty()) continue;
    svg += fmt::format("<line x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" y2=\"{2}\" stroke=\"#333\"/>\n", Px(a.left - 5), Px(a.left), Px(py));
    svg += fmt::format("<text class=\"y-tick\" x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n", Px(a.left - 8), Px(py + 4),
                       EscapeXml(t.label));
  }
  svg += fmt::format(
      "<rect class=\"plot-area\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>\n",
      Px(a.left), Px(a.top), Px(a.right - a.left), Px(a.bottom - a.top));
  return svg;
}

// Legend inside the plot area (about 6.5 px per character of 12 px sans-serif), in the corner that covers
// the fewest drawn points: top right, top left, bottom right, bottom left. "" without labelled series.
std::string DrawLegend(const std::vector<PlotSeries>& series, const std::vector<std::pair<double, double>>& drawn,
                       const PlotArea& a) {
  size_t longest = 0, entries = 0;
  for (const auto& s : series)
    if (!s.label.empty()) longest = std::max(longest, s.label.size()), ++entries;
  if (entries == 0) return "";
  const double lw = 44 + 6.5 * double(longest), lh = 8 + 18.0 * double(entries);
  double lx = a.right - lw - 8, ly = a.top + 8;
  size_t fewest = std::numeric_limits<size_t>::max();
  for (const auto& corner : {std::pair{a.right - lw - 8, a.top + 8}, std::pair{a.left + 8, a.top + 8},
                             std::pair{a.right - lw - 8, a.bottom - lh - 8}, std::pair{a.left + 8, a.bottom - lh - 8}}) {
    const double cx = corner.first, cy = corner.second;  // not a structured binding: clang 14 cannot capture one
    const size_t covered = size_t(std::count_if(drawn.begin(), drawn.end(), [&](const auto& p) {
      return p.first >= cx - 4 && p.first <= cx + lw + 4 && p.second >= cy - 4 && p.second <= cy + lh + 4;
    }));
    if (covered < fewest) fewest = covered, lx = cx, ly = cy;
  }
  std::string svg = fmt::format(
      "<g class=\"legend\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" fill-opacity=\"0.85\" "
      "stroke=\"#bbb\"/>\n",
      Px(lx), Px(ly), Px(lw), Px(lh));
  double row = ly + 4 + 9;
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    if (s.label.empty()) continue;
    svg += fmt::format("<line x1=\"{0}\" y1=\"{2}\" x2=\"{1}\" y2=\"{2}\" stroke=\"{3}\" stroke-width=\"2\"{4}/>\n",
                       Px(lx + 6), Px(lx + 30), Px(row), SeriesColor(s, k), s.dashed ? " stroke-dasharray=\"7 4\"" : "");
    svg += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", Px(lx + 36), Px(row + 4), EscapeXml(s.label));
    row += 18;
  }
  return svg + "</g>\n";
}

// Axis labels and the title.
std::string DrawTitles(const PlotOptions& options, const PlotArea& a) {
  std::string svg;
  if (!options.x_label.empty())
    svg += fmt::format("<text class=\"x-label\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                       Px((a.left + a.right) / 2), Px(options.height - 10), EscapeXml(options.x_label));
  if (!options.y_label.empty())
    svg += fmt::format(
        "<text class=\"y-label\" x=\"{0}\" y=\"{1}\" text-anchor=\"middle\" transform=\"rotate(-90 {0} {1})\">{2}</text>\n",
        Px(16), Px((a.top + a.bottom) / 2), EscapeXml(options.y_label));
  if (!options.title.empty())
    svg += fmt::format("<text class=\"title\" x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"14\" "
                       "font-weight=\"bold\">{}</text>\n",
                       Px(options.width / 2.0), Px(22), EscapeXml(options.title));
  return svg;
}

}  // namespace

std::string LinePlotSvg(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  CheckChartInput(series, options);
  DataRange r = FindDataRange(series, options);

  // Ticks (rounding the free ends out to whole ticks) and the plot area.
  const std::vector<Tick> x_ticks = LinearTicks(r.x_lo, r.x_hi, true, true);
  const std::vector<Tick> y_ticks = options.log_y ? LogTicks(r.y_lo, r.y_hi, !options.y_min, !options.y_max)
                                                  : LinearTicks(r.y_lo, r.y_hi, !options.y_min, !options.y_max);
  const PlotArea area{70, options.width - 20.0, options.title.empty() ? 16.0 : 36.0, options.height - 48.0};
  const Axis ax{r.x_lo, r.x_hi, false, area.left, area.right};
  const Axis ay{r.y_lo, r.y_hi, options.log_y, area.bottom, area.top};

  std::vector<std::pair<double, double>> drawn;
  const std::string lines = DrawSeries(series, options, ax, ay, drawn);
  std::string refs, ref_labels;
  DrawReferenceLines(options, ay, area, refs, ref_labels);

  // The clip-path id is a hash of the whole chart (filled in at the end): ids are global in an HTML page.
  const std::string clip_id = "@CLIP_ID@";
  std::string svg;
  svg += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\" role=\"img\">\n",
      options.width, options.height);
  if (!options.title.empty()) svg += fmt::format("<title>{}</title>\n", EscapeXml(options.title));
  svg += fmt::format("<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n", options.width, options.height);
  svg += fmt::format("<defs><clipPath id=\"{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n",
                     clip_id, Px(area.left), Px(area.top), Px(area.right - area.left), Px(area.bottom - area.top));
  svg += DrawAxes(x_ticks, y_ticks, ax, ay, area);
  svg += fmt::format("<g clip-path=\"url(#{})\">\n{}{}</g>\n", clip_id, refs, lines);
  svg += ref_labels;
  svg += DrawLegend(series, drawn, area);
  svg += DrawTitles(options, area);
  svg += "</svg>\n";
  const std::string id = fmt::format("vsrrt-plot-{:016x}", Hash(svg));
  for (size_t pos = svg.find(clip_id); pos != std::string::npos; pos = svg.find(clip_id, pos))
    svg.replace(pos, clip_id.size(), id);
  return svg;
}

}  // namespace vsrrt
