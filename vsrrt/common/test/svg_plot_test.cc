#include "vsrrt/common/svg_plot.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The start of every element `<tag ... class="cls"`, in order.
std::vector<std::string> Elements(const std::string& svg, const std::string& tag, const std::string& cls) {
  std::vector<std::string> out;
  for (size_t pos = svg.find("<" + tag + " "); pos != std::string::npos; pos = svg.find("<" + tag + " ", pos + 1)) {
    const std::string element = svg.substr(pos, svg.find('>', pos) - pos + 1);
    if (element.find("class=\"" + cls + "\"") != std::string::npos) out.push_back(element);
  }
  return out;
}

// The value of attribute `name` in one element's text.
std::string Attr(const std::string& element, const std::string& name) {
  const size_t pos = element.find(" " + name + "=\"");
  if (pos == std::string::npos) return "";
  const size_t begin = pos + name.size() + 3;
  return element.substr(begin, element.find('"', begin) - begin);
}

struct Point {
  double x, y;
};

std::vector<Point> Points(const std::string& polyline) {
  std::vector<Point> out;
  std::istringstream in(Attr(polyline, "points"));
  std::string pair;
  while (in >> pair) {
    const size_t comma = pair.find(',');
    out.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
  }
  return out;
}

// The plot area rectangle: left, top, width, height [px].
struct Area {
  double x, y, w, h;
};

Area PlotArea(const std::string& svg) {
  const auto rects = Elements(svg, "rect", "plot-area");
  EXPECT_EQ(rects.size(), 1u);
  if (rects.empty()) return {0, 0, 1, 1};
  return {std::stod(Attr(rects[0], "x")), std::stod(Attr(rects[0], "y")), std::stod(Attr(rects[0], "width")),
          std::stod(Attr(rects[0], "height"))};
}

std::vector<std::string> TickLabels(const std::string& svg, const std::string& cls) {
  std::vector<std::string> out;
  for (size_t pos = svg.find("class=\"" + cls + "\""); pos != std::string::npos;
       pos = svg.find("class=\"" + cls + "\"", pos + 1)) {
    const size_t begin = svg.find('>', pos) + 1;
    out.push_back(svg.substr(begin, svg.find('<', begin) - begin));
  }
  return out;
}

TEST(SvgPlotTest, PointsMapLinearlyOntoThePlotArea) {
  // x in [0, 10] and y in [0, 100] are whole ticks already: the axes span exactly the data.
  const std::string svg = LinePlotSvg({{"a", {0, 5, 10}, {0, 50, 100}, "", false}}, {});
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"360\"", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  const Area a = PlotArea(svg);
  EXPECT_GT(a.w, 400);
  EXPECT_GT(a.h, 200);
  const auto lines = Elements(svg, "polyline", "series");
  ASSERT_EQ(lines.size(), 1u);
  const auto p = Points(lines[0]);
  ASSERT_EQ(p.size(), 3u);
  const Point expected[] = {{a.x, a.y + a.h}, {a.x + a.w / 2, a.y + a.h / 2}, {a.x + a.w, a.y}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p[i].x, expected[i].x, 0.011) << i;
    EXPECT_NEAR(p[i].y, expected[i].y, 0.011) << i;
  }
  EXPECT_EQ(TickLabels(svg, "x-tick"), (std::vector<std::string>{"0", "2", "4", "6", "8", "10"}));
  EXPECT_EQ(TickLabels(svg, "y-tick"), (std::vector<std::string>{"0", "20", "40", "60", "80", "100"}));
}

TEST(SvgPlotTest, FreeAxisEndsAreRoundedOutToNiceTicks) {
  // Data in [0.3, 9.7] x [0.012, 0.049]: axes [0, 10] x [0.01, 0.05], steps 2 and 0.01.
  const std::string svg = LinePlotSvg({{"a", {0.3, 9.7}, {0.012, 0.049}, "", false}}, {});
  EXPECT_EQ(TickLabels(svg, "x-tick"), (std::vector<std::string>{"0", "2", "4", "6", "8", "10"}));
  EXPECT_EQ(TickLabels(svg, "y-tick"), (std::vector<std::string>{"0.01", "0.02", "0.03", "0.04", "0.05"}));
  const Area a = PlotArea(svg);
  const auto p = Points(Elements(svg, "polyline", "series").at(0));
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].x, a.x + 0.03 * a.w, 0.011);
  EXPECT_NEAR(p[0].y, a.y + a.h - (0.012 - 0.01) / 0.04 * a.h, 0.011);
  EXPECT_NEAR(p[1].x, a.x + 0.97 * a.w, 0.011);
  EXPECT_NEAR(p[1].y, a.y + a.h - (0.049 - 0.01) / 0.04 * a.h, 0.011);
}

TEST(SvgPlotTest, LogAxisMapsDecadesEvenlyAndLabelsThem) {
  PlotOptions options;
  options.log_y = true;
  const std::string svg = LinePlotSvg({{"e", {0, 1, 2}, {1, 10, 100}, "", false}}, options);
  const Area a = PlotArea(svg);
  const auto p = Points(Elements(svg, "polyline", "series").at(0));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].y, a.y + a.h, 0.011);
  EXPECT_NEAR(p[1].y, a.y + a.h / 2, 0.011);
  EXPECT_NEAR(p[2].y, a.y, 0.011);
  EXPECT_EQ(TickLabels(svg, "y-tick"), (std::vector<std::string>{"1", "10", "100"}));
  // Free log ends round out to decades: [0.3, 40] spans [0.1, 100].
  const std::string svg2 = LinePlotSvg({{"e", {0, 1}, {0.3, 40}, "", false}}, options);
  EXPECT_EQ(TickLabels(svg2, "y-tick"), (std::vector<std::string>{"0.1", "1", "10", "100"}));
}

TEST(SvgPlotTest, MissingValuesLeaveGapsAndLonePointsBecomeDots) {
  const std::string svg = LinePlotSvg({{"a", {0, 1, 2, 3, 4, 5, 6}, {1, kNaN, 2, 3, kInf, 4, 5}, "", false}}, {});
  const auto lines = Elements(svg, "polyline", "series");
  ASSERT_EQ(lines.size(), 2u);  // [2, 3] and [5, 6]
  EXPECT_EQ(Points(lines[0]).size(), 2u);
  EXPECT_EQ(Points(lines[1]).size(), 2u);
  EXPECT_EQ(Elements(svg, "circle", "series-dot").size(), 1u);  // x = 0 alone
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);

  // On a log axis zero and negative values are gaps too; a NaN x is a gap.
  PlotOptions log;
  log.log_y = true;
  const std::string svg2 = LinePlotSvg({{"a", {0, 1, 2, 3, 4, kNaN, 6}, {1, 0, -1, 10, 100, 5, 50}, "", false}}, log);
  const auto lines2 = Elements(svg2, "polyline", "series");
  ASSERT_EQ(lines2.size(), 1u);
  EXPECT_EQ(Points(lines2[0]).size(), 2u);
  EXPECT_EQ(Elements(svg2, "circle", "series-dot").size(), 2u);  // x = 0 and x = 6
}

TEST(SvgPlotTest, FixedRangeReferenceLinesLegendAndStyles) {
  PlotOptions options;
  options.title = "Errors";
  options.x_label = "iteration";
  options.y_label = "error [px]";
  options.y_min = 0;
  options.y_max = 8;
  options.h_lines = {{2, "threshold"}, {100, "outside"}};
  const std::string svg = LinePlotSvg({{"first", {0, 10}, {1, 20}, "", false}, {"second", {0, 10}, {3, 4}, "#123456", true}},
                                      options);
  const Area a = PlotArea(svg);
  const auto refs = Elements(svg, "line", "h-line");
  ASSERT_EQ(refs.size(), 1u);  // 100 is outside [0, 8]
  EXPECT_NEAR(std::stod(Attr(refs[0], "y1")), a.y + a.h * (1 - 2.0 / 8), 0.011);
  EXPECT_NE(svg.find(">threshold<"), std::string::npos);
  // The fixed y range is kept (not rounded), points above it are clipped, not moved.
  const auto lines = Elements(svg, "polyline", "series");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NEAR(Points(lines[0])[1].y, a.y + a.h * (1 - 20.0 / 8), 0.011);
  EXPECT_NE(svg.find("clip-path=\"url(#"), std::string::npos);
  EXPECT_NE(lines[0].find("stroke=\"#1f77b4\""), std::string::npos);  // palette
  EXPECT_EQ(lines[0].find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(lines[1].find("stroke=\"#123456\""), std::string::npos);
  EXPECT_NE(lines[1].find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(svg.find(">first<"), std::string::npos);
  EXPECT_NE(svg.find(">second<"), std::string::npos);
  EXPECT_NE(svg.find("<title>Errors</title>"), std::string::npos);
  EXPECT_NE(svg.find(">iteration<"), std::string::npos);
  EXPECT_NE(svg.find(">error [px]<"), std::string::npos);
}

TEST(SvgPlotTest, LegendTakesTheEmptiestCorner) {
  const auto legend_x = [](const std::string& svg) {
    const size_t pos = svg.find("<g class=\"legend\"><rect");
    EXPECT_NE(pos, std::string::npos);
    return std::stod(Attr(svg.substr(pos + 19, svg.find('>', pos + 19) - pos - 19), "x"));
  };
  // Falling: the top right is free. Rising: the top right holds the line's end, the top left is free.
  const std::string falling = LinePlotSvg({{"falling", {0, 10}, {10, 0}, "", false}}, {});
  const std::string rising = LinePlotSvg({{"rising", {0, 10}, {0, 10}, "", false}}, {});
  EXPECT_GT(legend_x(falling), PlotArea(falling).x + PlotArea(falling).w / 2);
  EXPECT_NEAR(legend_x(rising), PlotArea(rising).x + 8, 0.011);
  // Unlabelled series make no legend.
  EXPECT_EQ(LinePlotSvg({{"", {0, 1}, {0, 1}, "", false}}, {}).find("class=\"legend\""), std::string::npos);
}

TEST(SvgPlotTest, TextIsEscaped) {
  PlotOptions options;
  options.title = "a<b & 'c'";
  options.x_label = "\"x\"";
  options.h_lines = {{1, "<t>"}};
  const std::string svg = LinePlotSvg({{"</svg><script>", {0, 1}, {0, 2}, "red\"/><x", false}}, options);
  EXPECT_NE(svg.find("a&lt;b &amp; &#39;c&#39;"), std::string::npos);
  EXPECT_NE(svg.find("&quot;x&quot;"), std::string::npos);
  EXPECT_NE(svg.find("&lt;t&gt;"), std::string::npos);
  EXPECT_NE(svg.find("&lt;/svg&gt;&lt;script&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_EQ(svg.find("<x"), std::string::npos);
  EXPECT_EQ(EscapeXml("a<b>&'\""), "a&lt;b&gt;&amp;&#39;&quot;");
}

TEST(SvgPlotTest, DistinctChartsGetDistinctClipIds) {
  const std::string a = LinePlotSvg({{"a", {0, 1}, {0, 1}, "", false}}, {});
  const std::string b = LinePlotSvg({{"a", {0, 1}, {0, 2}, "", false}}, {});
  const auto id = [](const std::string& svg) {
    const size_t pos = svg.find("clipPath id=\"") + 13;
    return svg.substr(pos, svg.find('"', pos) - pos);
  };
  EXPECT_NE(id(a), id(b));
  EXPECT_EQ(id(a), id(LinePlotSvg({{"a", {0, 1}, {0, 1}, "", false}}, {})));  // deterministic
}

TEST(SvgPlotTest, FlatAndSinglePointDataStillPlot) {
  EXPECT_NO_THROW(LinePlotSvg({{"flat", {0, 1, 2}, {3, 3, 3}, "", false}}, {}));
  EXPECT_NO_THROW(LinePlotSvg({{"one", {5}, {0}, "", false}}, {}));
  PlotOptions log;
  log.log_y = true;
  EXPECT_NO_THROW(LinePlotSvg({{"one", {5}, {7}, "", false}}, log));
  log.y_min = 2;
  log.y_max = 8;  // within one decade: the ends are labelled
  EXPECT_EQ(TickLabels(LinePlotSvg({{"a", {0, 1}, {3, 4}, "", false}}, log), "y-tick"),
            (std::vector<std::string>{"2", "8"}));
}

TEST(SvgPlotTest, BadInputThrows) {
  EXPECT_THROW(LinePlotSvg({}, {}), Error);
  EXPECT_THROW(LinePlotSvg({{"a", {0, 1, 2}, {0, 1}, "", false}}, {}), Error);
  EXPECT_THROW(LinePlotSvg({{"a", {}, {}, "", false}}, {}), Error);
  EXPECT_THROW(LinePlotSvg({{"a", {0, 1}, {kNaN, kInf}, "", false}}, {}), Error);
  PlotOptions log;
  log.log_y = true;
  EXPECT_THROW(LinePlotSvg({{"a", {0, 1}, {0, -1}, "", false}}, log), Error);
  log.y_min = 0;
  EXPECT_THROW(LinePlotSvg({{"a", {0, 1}, {1, 2}, "", false}}, log), Error);
  PlotOptions range;
  range.y_min = 3;
  range.y_max = 3;
  EXPECT_THROW(LinePlotSvg({{"a", {0, 1}, {1, 2}, "", false}}, range), Error);
  range.y_max = kNaN;
  EXPECT_THROW(LinePlotSvg({{"a", {0, 1}, {1, 2}, "", false}}, range), Error);
  PlotOptions tiny;
  tiny.width = 100;
  EXPECT_THROW(LinePlotSvg({{"a", {0, 1}, {1, 2}, "", false}}, tiny), Error);
  try {
    LinePlotSvg({{"mine", {0, 1, 2}, {0, 1}, "", false}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'mine' has 3 x values but 2 y values"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsrrt
