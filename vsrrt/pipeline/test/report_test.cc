#include "vsrrt/pipeline/report.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kSections[] = {"summary", "numbers", "scene",  "segmentation", "path",
                                 "servo",   "errors",  "stages", "parameters"};

// ---- fixtures: synthetic images and run records ----

// A w x h RGB pattern that differs per `seed` (so that each embedded image can be told apart).
ImageU8 Pattern(int w, int h, int seed) {
  ImageU8 image(w, h, 3);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      image.at(u, v, 0) = std::uint8_t((u * 255) / w);
      image.at(u, v, 1) = std::uint8_t((v * 255) / h);
      image.at(u, v, 2) = std::uint8_t(seed * 40 + ((u / 8 + v / 8) % 2) * 60);
    }
  return image;
}

ReportFigures FullFigures() {
  ReportFigures f;
  f.overview = Pattern(160, 90, 1);
  f.pedestal_rgb = Pattern(128, 96, 2);
  f.segmentation = Pattern(120, 80, 3);
  f.path = Pattern(100, 70, 4);
  f.servo_frames = Pattern(200, 100, 5);
  f.wrist_reference = Pattern(64, 48, 6);
  f.wrist_open_loop = Pattern(66, 48, 7);
  f.wrist_final = Pattern(68, 48, 8);
  return f;
}

json FullRun() {
  return json::parse(R"({
    "status": "success", "seed": 7, "scene": "seed 7 <b>cluttered</b> & co",
    "obstacles_detected": 4, "planner": "RRTConnect", "planning_time_s": 0.8123, "path_length_rad": 2.3456,
    "execution_time_s": 4.5, "open_loop_position_error_mm": 23.456, "open_loop_orientation_error_deg": 3.21,
    "servo_status": "converged", "servo_iterations": 42, "final_position_error_mm": 1.234,
    "final_orientation_error_deg": 0.456, "collisions": 0, "wall_time_s": 61.5,
    "parameters": {"planning": {"planner": "RRTConnect", "range": 0.3},
                   "servo": {"convergence_threshold_px": 0.5, "gain": 0.4, "note": "<script>alert(1)</script>"}},
    "stages": [
      {"name": "perception", "status": "ok", "time_s": 1.25, "message": "4 obstacles"},
      {"name": "planning", "status": "ok", "time_s": 0.8123, "message": "exact solution"},
      {"name": "execution", "status": "ok", "time_s": 4.5, "message": ""},
      {"name": "servo", "status": "ok", "time_s": 50.0, "message": "converged"}],
    "servo_history": {
      "iteration": [0, 1, 2, 3, 4, 5, 6, 7],
      "mean_error_px": [40.0, 25.0, null, 9.0, 4.0, 1.8, 0.9, 0.4],
      "normalized_error": [1600, 625, null, 81, 16, 3.2, 0.8, 0.16],
      "position_error_mm": [23.4, 18.0, null, 9.0, 5.0, 2.5, 1.6, 1.2],
      "orientation_error_deg": [3.2, 2.6, null, 1.5, 1.0, 0.7, 0.5, 0.46],
      "matches": [120, 130, 0, 150, 160, 170, 175, 180],
      "inliers": [90, 100, 0, 130, 140, 150, 160, 170]}
  })");
}

// Failed at planning: the scene and the segmentation exist, nothing later.
json FailedRun() {
  return json::parse(R"({
    "status": "planning: no collision-free path within 5 s", "seed": null, "scene": "scenes/tabletop.yaml",
    "obstacles_detected": 3, "planner": "RRTstar", "planning_time_s": 5.0,
    "parameters": {"planning": {"planner": "RRTstar", "time_limit_s": 5}},
    "stages": [
      {"name": "perception", "status": "ok", "time_s": 1.0, "message": "3 obstacles"},
      {"name": "planning", "status": "failed", "time_s": 5.0, "message": "no collision-free path within 5 s"},
      {"name": "execution", "status": "skipped", "time_s": null, "message": ""},
      {"name": "servo", "status": "skipped", "time_s": null, "message": ""}]
  })");
}

ReportFigures FailedFigures() {
  ReportFigures f;
  f.overview = Pattern(160, 90, 1);
  f.pedestal_rgb = Pattern(128, 96, 2);
  f.segmentation = Pattern(120, 80, 3);
  return f;
}

// ---- helpers: files, Chromium, DOM parsing ----

std::string FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("vsrrt_report_test_{}_{}", ::getpid(), name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// Removes a test's folder, unless VSRRT_KEEP_TEST_OUTPUT is set (to look at report.html and the screenshot).
void RemoveDir(const std::string& dir) {
  if (std::getenv("VSRRT_KEEP_TEST_OUTPUT")) return;
  fs::remove_all(dir);
}

// Single-quotes a path for /bin/sh.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Debian's chromium on the PATH (or /usr/bin/chromium); "" when missing.
std::string FindChromium() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / "chromium").c_str(), X_OK) == 0) return (fs::path(dir) / "chromium").string();
  return ::access("/usr/bin/chromium", X_OK) == 0 ? "/usr/bin/chromium" : "";
}

constexpr const char* kNoChromium =
    "Debian's chromium is not installed (no 'chromium' on the PATH nor /usr/bin/chromium): run "
    "scripts/install-deps.sh";

// Runs headless Chromium with a fresh profile in `dir` on `html`; `action` is --dump-dom or --screenshot=...
// Returns stdout; fails the test (with stderr's tail) when Chromium fails.
std::string RunChromium(const std::string& chromium, const std::string& dir, const std::string& html,
                        const std::string& action, const std::string& name) {
  const std::string out = dir + "/" + name + ".out", err = dir + "/" + name + ".err";
  const std::string command = fmt::format(
      "timeout 60 {} --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --user-data-dir={} {} {} >{} 2>{}",
      Quote(chromium), Quote(dir + "/profile_" + name), action, Quote("file://" + html), Quote(out), Quote(err));
  const int rc = std::system(command.c_str());
  std::string stderr_text;
  try {
    stderr_text = ReadTextFile(err);
  } catch (const Error&) {
  }
  if (stderr_text.size() > 2000) stderr_text = stderr_text.substr(stderr_text.size() - 2000);
  EXPECT_EQ(rc, 0) << command << "\n" << stderr_text;
  return ReadTextFile(out);
}

// The text of the <section id="id"> element in the serialized DOM ("" when absent).
std::string SectionOf(const std::string& dom, const std::string& id) {
  const size_t begin = dom.find("<section id=\"" + id + "\"");
  if (begin == std::string::npos) return "";
  const size_t end = dom.find("</section>", begin);
  return dom.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

std::vector<std::uint8_t> DecodeBase64(const std::string& text) {
  std::vector<std::uint8_t> out;
  unsigned buffer = 0;
  int bits = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else if (c == '=') break;
    else throw Error(fmt::format("bad base64 character '{}'", c));
    buffer = (buffer << 6) | unsigned(v);
    bits += 6;
    if (bits >= 8) out.push_back(std::uint8_t((buffer >> (bits -= 8)) & 0xff));
  }
  return out;
}

// Every <img> of the DOM with a PNG data URI, decoded (through a file and vsrrt::ReadImage).
std::vector<ImageU8> DecodeImages(const std::string& dom, const std::string& dir) {
  std::vector<ImageU8> images;
  const std::string prefix = "src=\"data:image/png;base64,";
  for (size_t pos = dom.find("<img"); pos != std::string::npos; pos = dom.find("<img", pos + 1)) {
    const size_t tag_end = dom.find('>', pos);
    const size_t src = dom.find(prefix, pos);
    EXPECT_TRUE(src != std::string::npos && src < tag_end) << "an <img> without a PNG data URI";
    if (src == std::string::npos || src > tag_end) continue;
    const size_t begin = src + prefix.size();
    const std::vector<std::uint8_t> png = DecodeBase64(dom.substr(begin, dom.find('"', begin) - begin));
    const std::string file = fmt::format("{}/decoded_{}.png", dir, images.size());
    WriteFileAtomic(file, std::string(png.begin(), png.end()));
    images.push_back(ReadImage(file));
  }
  return images;
}

bool SameImage(const ImageU8& a, const ImageU8& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels && a.data == b.data;
}

// Pixels of a screenshot within `tol` of an RGB colour.
int CountColor(const ImageU8& image, int r, int g, int b, int tol = 8) {
  int n = 0;
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u)
      if (std::abs(image.at(u, v, 0) - r) <= tol && std::abs(image.at(u, v, 1) - g) <= tol &&
          std::abs(image.at(u, v, 2) - b) <= tol)
        ++n;
  return n;
}

size_t DistinctColors(const ImageU8& image) {
  std::set<std::uint32_t> colors;
  for (size_t i = 0; i + 2 < image.data.size(); i += 3)
    colors.insert(std::uint32_t(image.data[i]) << 16 | std::uint32_t(image.data[i + 1]) << 8 | image.data[i + 2]);
  return colors.size();
}

// ---- the HTML itself (no browser) ----

TEST(ReportTest, HtmlHasEverySectionAndIsSelfContained) {
  const std::string html = RenderReportHtml(FullRun(), FullFigures());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  size_t last = 0;
  for (const char* id : kSections) {
    const size_t pos = html.find(fmt::format("<section id=\"{}\">", id));
    ASSERT_NE(pos, std::string::npos) << id;
    EXPECT_GT(pos, last) << id << " out of order";
    last = pos;
  }
  // Nothing to fetch: no scripts, links, external images or fonts.
  for (const char* bad : {"<script", "<link", "src=\"http", "url(http", "@import", "@font-face"})
    EXPECT_EQ(html.find(bad), std::string::npos) << bad;
  // Strings from the record are escaped.
  EXPECT_NE(html.find("seed 7 &lt;b&gt;cluttered&lt;/b&gt; &amp; co"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(html.find("<b>cluttered"), std::string::npos);
}

TEST(ReportTest, OddRecordsStillRenderEverySection) {
  ImageU8 two_channels(4, 4, 2);
  ReportFigures bad;
  bad.overview = two_channels;
  for (const json& run : {json(), json::array({1, 2}), json{{"status", 5}, {"stages", "x"}, {"servo_history", {{"mean_error_px", "abc"}}}},
                          json{{"status", "servo: too few matches"}, {"servo_history", {{"mean_error_px", {nullptr, nullptr}}}}}}) {
    std::string html;
    ASSERT_NO_THROW(html = RenderReportHtml(run, bad)) << run.dump();
    for (const char* id : kSections) EXPECT_NE(html.find(fmt::format("<section id=\"{}\">", id)), std::string::npos) << id;
    EXPECT_NE(html.find("Could not embed the image"), std::string::npos);
  }
  const std::string html = RenderReportHtml(json::object(), {});
  EXPECT_NE(html.find("status not recorded"), std::string::npos);
}

TEST(ReportTest, APictureMissingFromAStageThatRanIsNotRecorded) {
  ReportFigures figures = FullFigures();
  figures.wrist_final = {};
  const std::string html = RenderReportHtml(FullRun(), figures);
  EXPECT_NE(html.find("Not recorded: stage &#39;servo&#39; ran but left no image."), std::string::npos);
  EXPECT_EQ(html.find("Not reached"), std::string::npos);
}

TEST(ReportTest, WriteReportWritesTheWholePageOrThrows) {
  const std::string dir = FreshDir("write");
  WriteReport(dir + "/report.html", FailedRun(), FailedFigures());
  EXPECT_EQ(ReadTextFile(dir + "/report.html"), RenderReportHtml(FailedRun(), FailedFigures()));
  EXPECT_THROW(WriteReport(dir + "/no/such/dir/report.html", FailedRun(), {}), Error);
  RemoveDir(dir);
}

// ---- rendered by Debian's Chromium ----

TEST(ReportTest, FullRunRendersInChromium) {
  const std::string chromium = FindChromium();
  ASSERT_FALSE(chromium.empty()) << kNoChromium;
  const std::string dir = FreshDir("full");
  const std::string html = dir + "/report.html";
  const ReportFigures figures = FullFigures();
  WriteReport(html, FullRun(), figures);
  const std::string dom = RunChromium(chromium, dir, html, "--dump-dom", "dom");
  ASSERT_NE(dom.find("</html>"), std::string::npos) << dom.substr(0, 500);

  for (const char* id : kSections) EXPECT_FALSE(SectionOf(dom, id).empty()) << "section " << id;

  // The summary: success in green, the one-line result.
  const std::string summary = SectionOf(dom, "summary");
  EXPECT_NE(summary.find("class=\"status ok\""), std::string::npos);
  EXPECT_NE(summary.find("1.23 mm / 0.46 deg from the goal after 42 servo iterations"), std::string::npos) << summary;

  // The numbers, rounded per unit.
  const std::string numbers = SectionOf(dom, "numbers");
  const std::map<std::string, std::string> expected = {
      {"obstacles_detected", "4"},      {"planner", "RRTConnect"},        {"planning_time_s", "0.81230"},
      {"path_length_rad", "2.346"},     {"execution_time_s", "4.50"},     {"open_loop_position_error_mm", "23.46"},
      {"open_loop_orientation_error_deg", "3.21"}, {"servo_status", "converged"}, {"servo_iterations", "42"},
      {"final_position_error_mm", "1.23"}, {"final_orientation_error_deg", "0.46"}, {"collisions", "0"},
      {"wall_time_s", "61.50"},          {"seed", "7"}};
  for (const auto& [key, value] : expected) {
    const size_t row = numbers.find("data-key=\"" + key + "\"");
    ASSERT_NE(row, std::string::npos) << key;
    const std::string tr = numbers.substr(row, numbers.find("</tr>", row) - row);
    EXPECT_NE(tr.find(">" + value + "<"), std::string::npos) << key << ": " << tr;
  }
  EXPECT_NE(numbers.find("seed 7 &lt;b&gt;cluttered&lt;/b&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(dom.find("<b>cluttered"), std::string::npos);  // escaped, not an element

  // Every image is a PNG data URI that decodes to the image given.
  const std::vector<ImageU8> images = DecodeImages(dom, dir);
  const std::vector<const ImageU8*> given = {&figures.overview,     &figures.pedestal_rgb,    &figures.segmentation,
                                             &figures.path,         &figures.servo_frames,    &figures.wrist_reference,
                                             &figures.wrist_open_loop, &figures.wrist_final};
  ASSERT_EQ(images.size(), given.size());
  for (size_t i = 0; i < given.size(); ++i) EXPECT_TRUE(SameImage(images[i], *given[i])) << "image " << i;
  EXPECT_NE(SectionOf(dom, "servo").find("<img"), std::string::npos);

  // The error curves: four SVG charts with lines, the threshold line, a gap at the null.
  const std::string errors = SectionOf(dom, "errors");
  size_t charts = 0;
  for (size_t pos = errors.find("<svg"); pos != std::string::npos; pos = errors.find("<svg", pos + 1)) ++charts;
  EXPECT_EQ(charts, 4u);
  EXPECT_NE(errors.find("<polyline"), std::string::npos);
  EXPECT_NE(errors.find("convergence 0.5 px"), std::string::npos);
  EXPECT_NE(errors.find("Mean image error"), std::string::npos);
  EXPECT_NE(errors.find("position error [mm]"), std::string::npos);
  EXPECT_NE(errors.find("orientation error [deg]"), std::string::npos);
  EXPECT_EQ(errors.find("Not reached"), std::string::npos);

  // Stages and parameters.
  const std::string stages = SectionOf(dom, "stages");
  for (const char* s : {"perception", "planning", "execution", "servo", "4 obstacles", "1.250 s"})
    EXPECT_NE(stages.find(s), std::string::npos) << s;
  const std::string parameters = SectionOf(dom, "parameters");
  EXPECT_NE(parameters.find("\"convergence_threshold_px\": 0.5"), std::string::npos) << parameters;
  EXPECT_NE(parameters.find("&lt;script&gt;"), std::string::npos);
  EXPECT_EQ(dom.find("<script"), std::string::npos);
  EXPECT_EQ(dom.find("Not reached"), std::string::npos);

  // A screenshot: many colours, and the green status badge is on screen.
  const std::string png = dir + "/screenshot.png";
  RunChromium(chromium, dir, html, "--screenshot=" + Quote(png) + " --window-size=1200,3000", "screenshot");
  const ImageU8 shot = ReadImage(png);
  EXPECT_EQ(shot.width, 1200);
  EXPECT_GT(DistinctColors(shot), 1000u);
  EXPECT_GT(CountColor(shot, 0x1a, 0x7f, 0x37), 1000) << "the green 'success' badge";
  EXPECT_EQ(CountColor(shot, 0xcf, 0x22, 0x2e, 4), 0) << "no red 'failed' badge";
  RemoveDir(dir);
}

TEST(ReportTest, RunFailedAtPlanningSaysWhatHappenedInChromium) {
  const std::string chromium = FindChromium();
  ASSERT_FALSE(chromium.empty()) << kNoChromium;
  const std::string dir = FreshDir("failed");
  const std::string html = dir + "/report.html";
  const ReportFigures figures = FailedFigures();
  WriteReport(html, FailedRun(), figures);
  const std::string dom = RunChromium(chromium, dir, html, "--dump-dom", "dom");
  ASSERT_NE(dom.find("</html>"), std::string::npos) << dom.substr(0, 500);
  for (const char* id : kSections) EXPECT_FALSE(SectionOf(dom, id).empty()) << "section " << id;

  const std::string summary = SectionOf(dom, "summary");
  EXPECT_NE(summary.find("class=\"status failed\">failed at planning<"), std::string::npos) << summary;
  EXPECT_NE(summary.find("The run stopped at stage 'planning': no collision-free path within 5 s."), std::string::npos)
      << summary;

  // What was reached is shown, the rest says why not.
  EXPECT_EQ(DecodeImages(dom, dir).size(), 3u);
  EXPECT_NE(SectionOf(dom, "scene").find("<img"), std::string::npos);
  EXPECT_NE(SectionOf(dom, "segmentation").find("<img"), std::string::npos);
  EXPECT_NE(SectionOf(dom, "path").find("Not reached: stage 'planning' failed: no collision-free path within 5 s"),
            std::string::npos)
      << SectionOf(dom, "path");
  for (const char* id : {"path", "servo", "errors"}) {
    const std::string section = SectionOf(dom, id);
    EXPECT_EQ(section.find("<img"), std::string::npos) << id;
    EXPECT_EQ(section.find("<svg"), std::string::npos) << id;
    EXPECT_NE(section.find("Not reached"), std::string::npos) << id << ": " << section;
  }
  EXPECT_NE(SectionOf(dom, "servo").find("Not reached: the run stopped at stage 'planning'"), std::string::npos);
  EXPECT_NE(SectionOf(dom, "errors").find("Not reached: the run stopped at stage 'planning'"), std::string::npos);

  // The numbers recorded so far; the others are marked as missing.
  const std::string numbers = SectionOf(dom, "numbers");
  EXPECT_NE(numbers.find(">RRTstar<"), std::string::npos);
  EXPECT_NE(numbers.find(">5.00000<"), std::string::npos);
  const size_t row = numbers.find("data-key=\"final_position_error_mm\"");
  ASSERT_NE(row, std::string::npos);
  EXPECT_NE(numbers.substr(row, numbers.find("</tr>", row) - row).find("none"), std::string::npos);

  const std::string stages = SectionOf(dom, "stages");
  EXPECT_NE(stages.find("failed"), std::string::npos);
  EXPECT_NE(stages.find("skipped"), std::string::npos);
  EXPECT_NE(SectionOf(dom, "parameters").find("\"time_limit_s\": 5"), std::string::npos);

  const std::string png = dir + "/screenshot.png";
  RunChromium(chromium, dir, html, "--screenshot=" + Quote(png) + " --window-size=1200,3000", "screenshot");
  const ImageU8 shot = ReadImage(png);
  EXPECT_GT(DistinctColors(shot), 100u);
  EXPECT_GT(CountColor(shot, 0xcf, 0x22, 0x2e), 1000) << "the red 'failed' badge";
  RemoveDir(dir);
}

}  // namespace
}  // namespace vsrrt
