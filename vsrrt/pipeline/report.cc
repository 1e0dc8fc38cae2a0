#include "vsrrt/pipeline/report.h"

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/svg_plot.h"

namespace vsrrt {
namespace {

using nlohmann::json;

std::string Esc(const std::string& text) { return EscapeXml(text); }

// ---- JSON access that tolerates missing fields and other types ----

const json* Field(const json& j, const std::string& key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

std::optional<std::string> String(const json& j, const std::string& key) {
  const json* f = Field(j, key);
  if (!f || !f->is_string()) return std::nullopt;
  return f->get<std::string>();
}

std::optional<double> Number(const json& j, const std::string& key) {
  const json* f = Field(j, key);
  if (!f || !f->is_number()) return std::nullopt;
  const double v = f->get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

std::string Dump(const json& j, int indent = -1) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

// A JSON value for people: strings as they are, numbers with `decimals` (integers whole), "—" for none.
std::string Display(const json* j, int decimals = 3) {
  if (!j || j->is_null()) return "—";
  if (j->is_string()) return j->get<std::string>();
  if (j->is_boolean()) return j->get<bool>() ? "yes" : "no";
  if (j->is_number_integer()) return Dump(*j);
  if (j->is_number()) {
    const double v = j->get<double>();
    return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "—";
  }
  return Dump(*j);
}

// A number array of servo_history: null (or anything not a finite number) becomes NaN.
std::optional<std::vector<double>> Series(const json& history, const std::string& key) {
  const json* f = Field(history, key);
  if (!f || !f->is_array() || f->empty()) return std::nullopt;
  std::vector<double> out;
  for (const auto& v : *f)
    out.push_back(v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN());
  return out;
}

// The first value named `key` anywhere in the parameters (e.g. servo.convergence_threshold_px).
std::optional<double> FindNumber(const json& j, const std::string& key) {
  if (j.is_object()) {
    if (const auto v = Number(j, key)) return v;
    for (const auto& [k, child] : j.items())
      if (const auto v = FindNumber(child, key)) return v;
  }
  return std::nullopt;
}

// ---- where the run stopped ----

struct ReportedOutcome {
  bool success = false;
  bool known = false;  // a status was recorded
  std::string status;  // as recorded
  std::string stage;   // the stage that failed ("" when unknown or success)
  std::string reason;
};

ReportedOutcome Outcome(const json& run) {
  ReportedOutcome o;
  if (const auto status = String(run, "status")) {
    o.known = true;
    o.status = *status;
    o.success = *status == "success";
    if (!o.success) {
      const size_t colon = status->find(": ");
      if (colon != std::string::npos)
        o.stage = status->substr(0, colon), o.reason = status->substr(colon + 2);
      else
        o.reason = *status;
    }
  }
  // The first failed stage names the stage when the status does not.
  if (const json* stages = Field(run, "stages"); stages && stages->is_array() && !o.success)
    for (const auto& s : *stages)
      if (String(s, "status").value_or("") == "failed") {
        if (o.stage.empty()) o.stage = String(s, "name").value_or("");
        if (o.reason.empty()) o.reason = String(s, "message").value_or("");
        break;
      }
  return o;
}

// The status of stage `name` in run["stages"], "" when not listed.
std::string StageStatus(const json& run, const std::string& name) {
  if (const json* stages = Field(run, "stages"); stages && stages->is_array())
    for (const auto& s : *stages)
      if (String(s, "name").value_or("") == name) return String(s, "status").value_or("");
  return "";
}

std::string StageMessage(const json& run, const std::string& name) {
  if (const json* stages = Field(run, "stages"); stages && stages->is_array())
    for (const auto& s : *stages)
      if (String(s, "name").value_or("") == name) return String(s, "message").value_or("");
  return "";
}

// Why a section of stage `stage` has nothing to show, as escaped HTML.
std::string MissingNote(const json& run, const std::string& stage, const std::string& what) {
  const ReportedOutcome o = Outcome(run);
  const std::string status = StageStatus(run, stage);
  std::string text;
  if (status == "failed" || (!o.success && o.stage == stage)) {
    const std::string message = StageMessage(run, stage).empty() ? o.reason : StageMessage(run, stage);
    text = fmt::format("Not reached: stage '{}' failed{}{}", stage, message.empty() ? "" : ": ", message);
  } else if (status == "ok") {
    text = fmt::format("Not recorded: stage '{}' ran but left no {}.", stage, what);
  } else if (o.known && !o.success) {
    text = fmt::format("Not reached: the run stopped at stage '{}'{}{}", o.stage.empty() ? "?" : o.stage,
                       o.reason.empty() ? "" : ": ", o.reason);
  } else if (status == "skipped") {
    text = fmt::format("Not reached: stage '{}' was skipped.", stage);
  } else {
    text = fmt::format("Not recorded: no {}.", what);
  }
  return "<p class=\"missing\">" + Esc(text) + "</p>\n";
}

// ---- images ----

std::string Base64(const std::vector<uchar>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0, b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const unsigned triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

// A PNG data URI of an 8-bit grey / RGB / RGBA image.
std::string PngDataUri(const ImageU8& image) {
  if (image.width <= 0 || image.height <= 0 || !(image.channels == 1 || image.channels == 3 || image.channels == 4) ||
      image.data.size() != size_t(image.width) * image.height * image.channels)
    Throw("image {} x {} x {} ({} bytes) is not an 8-bit grey, RGB or RGBA image", image.width, image.height,
          image.channels, image.data.size());
  cv::Mat mat(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  if (image.channels == 3)
    cv::cvtColor(mat, bgr, cv::COLOR_RGB2BGR);
  else if (image.channels == 4)
    cv::cvtColor(mat, bgr, cv::COLOR_RGBA2BGRA);
  else
    bgr = mat;
  std::vector<uchar> png;
  if (!cv::imencode(".png", bgr, png)) Throw("cannot encode a {} x {} image as PNG", image.width, image.height);
  return "data:image/png;base64," + Base64(png);
}

// A figure with a caption, or the reason it is missing (stage `stage`).
std::string Figure(const json& run, const ImageU8& image, const std::string& caption, const std::string& stage) {
  std::string html = "<figure>\n";
  if (image.empty()) {
    html += MissingNote(run, stage, "image");
  } else {
    try {
      html += fmt::format("<img src=\"{}\" width=\"{}\" height=\"{}\" alt=\"{}\">\n", PngDataUri(image), image.width,
                          image.height, Esc(caption));
    } catch (const Error& e) {
      html += "<p class=\"missing\">Could not embed the image: " + Esc(e.what()) + "</p>\n";
    }
  }
  return html + "<figcaption>" + Esc(caption) + "</figcaption>\n</figure>\n";
}

std::string Section(const std::string& id, const std::string& heading, const std::string& body) {
  return fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n{}</section>\n", id, Esc(heading), body);
}

// ---- sections ----

std::string SummarySection(const json& run) {
  const ReportedOutcome o = Outcome(run);
  const std::string cls = !o.known ? "unknown" : o.success ? "ok" : "failed";
  const std::string badge = !o.known     ? "status not recorded"
                            : o.success   ? "success"
                            : o.stage.empty() ? "failed"
                                              : "failed at " + o.stage;

  // The one-line result.
  std::string line;
  const auto num = [&](const std::string& key, int decimals) -> std::optional<std::string> {
    if (const auto v = Number(run, key)) return fmt::format("{:.{}f}", *v, decimals);
    return std::nullopt;
  };
  if (o.success) {
    line = "The run succeeded";
    const auto pos = num("final_position_error_mm", 2), ori = num("final_orientation_error_deg", 2);
    if (pos || ori)
      line += fmt::format(": the hand ends {}{}{} from the goal", pos ? *pos + " mm" : "", pos && ori ? " / " : "",
                          ori ? *ori + " deg" : "");
    if (const auto it = num("servo_iterations", 0)) line += " after " + *it + " servo iterations";
    if (const auto ol = num("open_loop_position_error_mm", 2)) line += " (open loop: " + *ol + " mm)";
    if (const auto c = num("collisions", 0)) line += ", " + *c + " collisions";
    line += ".";
  } else if (o.known) {
    line = fmt::format("The run stopped at stage '{}'{}{}.", o.stage.empty() ? "?" : o.stage,
                       o.reason.empty() ? "" : ": ", o.reason);
  } else {
    line = "The run record has no status.";
  }

  std::string meta;
  if (const json* scene = Field(run, "scene")) meta += "scene " + Display(scene);
  if (const json* seed = Field(run, "seed"); seed && !seed->is_null()) meta += (meta.empty() ? "" : ", ") + ("seed " + Display(seed));
  if (const auto wall = num("wall_time_s", 1)) meta += (meta.empty() ? "" : ", ") + ("wall time " + *wall + " s");

  std::string body = fmt::format("<div class=\"status {}\">{}</div>\n<p class=\"result\">{}</p>\n", cls, Esc(badge), Esc(line));
  if (!meta.empty()) body += "<p class=\"meta\">" + Esc(meta) + "</p>\n";
  return "<section id=\"summary\">\n<h1>vsrrt run report</h1>\n" + body + "</section>\n";
}

std::string NumbersSection(const json& run) {
  struct Row {
    const char* key;
    const char* label;
    const char* unit;
    int decimals;
  };
  static const Row kRows[] = {
      {"scene", "scene", "", 0},
      {"seed", "seed", "", 0},
      {"obstacles_detected", "obstacles detected", "", 0},
      {"planner", "planner", "", 0},
      {"planning_time_s", "planning time", "s", 5},
      {"path_length_rad", "path length (joint space)", "rad", 3},
      {"execution_time_s", "execution time", "s", 2},
      {"open_loop_position_error_mm", "open-loop position error", "mm", 2},
      {"open_loop_orientation_error_deg", "open-loop orientation error", "deg", 2},
      {"servo_status", "servo status", "", 0},
      {"servo_iterations", "servo iterations", "", 0},
      {"final_position_error_mm", "final position error", "mm", 2},
      {"final_orientation_error_deg", "final orientation error", "deg", 2},
      {"collisions", "collisions", "", 0},
      {"wall_time_s", "wall time", "s", 2},
  };
  std::string rows;
  for (const Row& r : kRows) {
    const json* v = Field(run, r.key);
    const bool have = v && !v->is_null();
    rows += fmt::format("<tr data-key=\"{}\"><th>{}</th><td class=\"value{}\">{}</td><td>{}</td><td><code>{}</code></td></tr>\n",
                        r.key, r.label, have ? "" : " none", Esc(Display(v, r.decimals)), have ? r.unit : "", r.key);
  }
  return Section("numbers", "Numbers",
                 "<table class=\"numbers\">\n<tr><th>quantity</th><th>value</th><th>unit</th><th>run.json field</th></tr>\n" +
                     rows + "</table>\n");
}

std::string ErrorsSection(const json& run) {
  const json* history = Field(run, "servo_history");
  if (!history || !history->is_object() || history->empty())
    return Section("errors", "Servo error curves", MissingNote(run, "servo", "error history"));

  // The x axis: the iterations when they match a series' length, else the index.
  const auto iterations = Series(*history, "iteration");
  const auto x_for = [&](size_t n) {
    std::vector<double> x(n);
    for (size_t i = 0; i < n; ++i) x[i] = iterations && iterations->size() == n ? (*iterations)[i] : double(i);
    return x;
  };
  const auto chart = [&](const std::string& title, const std::string& y_label, bool log,
                         const std::vector<std::pair<std::string, std::string>>& keys,
                         const std::function<void(PlotOptions&)>& adjust = nullptr) {
    std::vector<PlotSeries> series;
    for (const auto& [key, label] : keys)
      if (auto y = Series(*history, key)) series.push_back({label, x_for(y->size()), std::move(*y), "", false});
    if (series.empty()) return "<p class=\"missing\">" + Esc("No data for " + title + ".") + "</p>\n";
    PlotOptions options;
    options.title = title;
    options.x_label = "servo iteration";
    options.y_label = y_label;
    options.log_y = log;
    options.width = 540;
    options.height = 320;
    if (adjust) adjust(options);
    try {
      return "<div class=\"chart\">" + LinePlotSvg(series, options) + "</div>\n";
    } catch (const Error& e) {
      return "<p class=\"missing\">" + Esc("No data for " + title + ": " + e.what()) + "</p>\n";
    }
  };
  const auto from_zero = [](PlotOptions& o) { o.y_min = 0; };
  std::string body = "<div class=\"charts\">\n";
  body += chart("Mean image error", "mean feature error [px]", true, {{"mean_error_px", "mean error"}}, [&](PlotOptions& o) {
    const json* parameters = Field(run, "parameters");
    if (const auto t = parameters ? FindNumber(*parameters, "convergence_threshold_px") : std::nullopt)
      o.h_lines.push_back({*t, fmt::format("convergence {} px", *t)});
  });
  body += chart("Hand position error", "position error [mm]", false, {{"position_error_mm", "position"}}, from_zero);
  body += chart("Hand orientation error", "orientation error [deg]", false, {{"orientation_error_deg", "orientation"}},
                from_zero);
  body += chart("Feature matches", "matches", false, {{"matches", "matches"}, {"inliers", "inliers"}}, from_zero);
  body += "</div>\n";
  return Section("errors", "Servo error curves", body);
}

std::string StagesSection(const json& run) {
  const json* stages = Field(run, "stages");
  if (!stages || !stages->is_array() || stages->empty())
    return Section("stages", "Stages", "<p class=\"missing\">Not recorded: the run record lists no stages.</p>\n");
  std::string rows;
  for (const auto& s : *stages) {
    const std::string status = String(s, "status").value_or("");
    const std::string cls = status == "ok" ? "ok" : status == "failed" ? "failed" : status == "skipped" ? "skipped" : "";
    const json* time = Field(s, "time_s");
    rows += fmt::format("<tr><td>{}</td><td class=\"stage-status {}\">{}</td><td>{}</td><td>{}</td></tr>\n",
                        Esc(Display(Field(s, "name"))), cls, Esc(Display(Field(s, "status"))),
                        Esc(time && !time->is_null() ? Display(time, 3) + " s" : "—"), Esc(Display(Field(s, "message"))));
  }
  return Section("stages", "Stages",
                 "<table class=\"stages\">\n<tr><th>stage</th><th>status</th><th>time</th><th>message</th></tr>\n" + rows +
                     "</table>\n");
}

constexpr const char* kStyle = R"(
body { font-family: "DejaVu Sans", Arial, sans-serif; color: #1f2328; background: #f6f8fa; margin: 0; }
main { max-width: 1180px; margin: 0 auto; padding: 8px 16px 32px; }
nav { position: sticky; top: 0; background: #24292f; padding: 6px 16px; z-index: 1; }
nav a { color: #f0f0f0; margin-right: 14px; text-decoration: none; font-size: 14px; }
section { background: white; border: 1px solid #d0d7de; border-radius: 6px; padding: 8px 16px 16px; margin: 14px 0; }
h1 { margin: 8px 0 12px; font-size: 24px; }
h2 { font-size: 19px; border-bottom: 1px solid #eaeef2; padding-bottom: 4px; }
.status { display: inline-block; font-size: 30px; font-weight: bold; padding: 8px 20px; border-radius: 6px; color: white; }
.status.ok { background: #1a7f37; }
.status.failed { background: #cf222e; }
.status.unknown { background: #6e7781; }
.result { font-size: 18px; }
.meta { color: #57606a; }
.missing { color: #9a6700; background: #fff8c5; border: 1px solid #d4a72c; border-radius: 4px; padding: 6px 10px; }
table { border-collapse: collapse; }
th, td { text-align: left; padding: 3px 12px 3px 4px; border-bottom: 1px solid #eaeef2; vertical-align: top; }
td.none { color: #8c959f; }
.stage-status.ok { color: #1a7f37; font-weight: bold; }
.stage-status.failed { color: #cf222e; font-weight: bold; }
.stage-status.skipped { color: #6e7781; }
figure { display: inline-block; margin: 6px 12px 6px 0; vertical-align: top; max-width: 100%; }
figure img { max-width: 100%; height: auto; border: 1px solid #d0d7de; }
figcaption { color: #57606a; font-size: 14px; }
.charts { display: flex; flex-wrap: wrap; gap: 12px; }
.chart svg { max-width: 100%; height: auto; border: 1px solid #d0d7de; }
pre { background: #f6f8fa; padding: 10px; overflow-x: auto; font-size: 13px; }
)";

}  // namespace

std::string RenderReportHtml(const json& run, const ReportFigures& figures) {
  const ReportedOutcome o = Outcome(run);
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + Esc("vsrrt run: " + (o.known ? o.status : std::string("status not recorded"))) + "</title>\n";
  html += std::string("<style>") + kStyle + "</style>\n</head>\n<body>\n<nav>";
  for (const char* id : {"summary", "numbers", "scene", "segmentation", "path", "servo", "errors", "stages", "parameters"})
    html += fmt::format("<a href=\"#{0}\">{0}</a>", id);
  html += "</nav>\n<main>\n";

  html += SummarySection(run);
  html += NumbersSection(run);
  // A section whose pictures are all missing says why once.
  const auto figures_or_note = [&](const std::vector<const ImageU8*>& images, const std::string& stage,
                                   const std::string& what, const std::function<std::string()>& render) {
    for (const ImageU8* image : images)
      if (!image->empty()) return render();
    return MissingNote(run, stage, what);
  };
  html += Section("scene", "Scene", figures_or_note({&figures.overview, &figures.pedestal_rgb}, "perception", "scene images", [&] {
                    return Figure(run, figures.overview, "The scene from the overview camera", "perception") +
                           Figure(run, figures.pedestal_rgb, "What the pedestal RGB-D camera saw", "perception");
                  }));
  html += Section("segmentation", "Segmentation",
                  Figure(run, figures.segmentation, "Segmented point cloud with the obstacle boxes", "perception"));
  html += Section("path", "Planned path",
                  Figure(run, figures.path, "The planned end-effector path over the pedestal view", "planning"));
  html += Section(
      "servo", "Visual servo",
      figures_or_note(
          {&figures.servo_frames, &figures.wrist_reference, &figures.wrist_open_loop, &figures.wrist_final}, "servo",
          "servo images", [&] {
            return Figure(run, figures.servo_frames, "Live wrist images (start, middle, end) with their matches", "servo") +
                   "<div>\n" + Figure(run, figures.wrist_reference, "Wrist camera: the reference (goal) image", "servo") +
                   Figure(run, figures.wrist_open_loop, "Wrist camera after the open-loop execution", "execution") +
                   Figure(run, figures.wrist_final, "Wrist camera after the servo", "servo") + "</div>\n";
          }));
  html += ErrorsSection(run);
  html += StagesSection(run);
  const json* parameters = Field(run, "parameters");
  html += Section("parameters", "Parameters",
                  parameters && !parameters->is_null()
                      ? "<pre>" + Esc(Dump(*parameters, 2)) + "</pre>\n"
                      : std::string("<p class=\"missing\">Not recorded: the run record has no parameters.</p>\n"));
  html += "</main>\n</body>\n</html>\n";
  return html;
}

void WriteReport(const std::string& path, const json& run, const ReportFigures& figures) {
  WriteFileAtomic(path, RenderReportHtml(run, figures));
}

}  // namespace vsrrt
