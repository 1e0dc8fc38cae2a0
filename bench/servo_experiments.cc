// servo_experiments: the paper's visual-servo experiments (Figs. 8-10) and its future work, run on the
// simulated Baxter, with data (CSV / JSON) and figures (SVG / PNG) for docs/EXPERIMENTS.md.
//
//   servo_experiments servo --out=DIR [--seeds=0-9] --setting=LABEL:key=value,... [--setting=...]
//                     [--per-seed] [--plot=NAME:LABEL,LABEL,...]
//       One RunServoInSimulation per seed and setting. Keys: ratio, max_matches, depth_source
//       (constant | reference_depth), interaction (desired | current | mean), desired_depth [m],
//       reject_outliers (0 | 1), gain [1/s], max_iterations, detector, kinematic_scale (the scene's drawn
//       kinematic error times this: same directions, scaled magnitude). Writes DIR/LABEL/summary.csv (one
//       row per seed), DIR/LABEL/history.csv (one row per seed and iteration), DIR/summary.json, the
//       median-curve plots DIR/median_normalized_error.svg and DIR/median_mean_error_px.svg, per-setting
//       plots DIR/LABEL/normalized_error.svg (one curve per seed), and prints a markdown table (one row per
//       setting; with --per-seed also one row per seed). --plot draws the median curves of a subset of
//       the settings into DIR/NAME_normalized_error.svg and DIR/NAME_mean_error_px.svg.
//   servo_experiments fig8 --out=DIR [--seeds=0-9] [--ratios=1,0.9,...] [--kinematic-scale=1]
//       Lowe ratio vs matches and correct matches on wrist images: the live image at the open-loop landing
//       against the reference (the detector and mask of the servo). A match is correct when the true camera
//       motion maps it within --tolerance (3 px; see MatchError). Writes DIR/fig8.csv (per seed and ratio),
//       DIR/fig8_matches.csv (every nearest-neighbour match: its Lowe ratio and ground-truth error),
//       DIR/fig8.json, DIR/fig8_precision.svg and DIR/fig8_matches.svg.
//   servo_experiments frames --out=DIR [--seed=0] [--setting=LABEL:...] [--scale=2]
//       One run's start, middle and end frames (the paper's Fig. 10) as DIR/frames.png (downscaled by
//       --scale, each channel rounded to steps of --levels-step to keep the PNG small) and its error curves
//       DIR/error.png; prints the frames' iterations, matches and errors.
//
// Exit codes: 0 ok, 1 a run failed to produce a result, 2 bad arguments, 3 internal error.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/image.h"
#include "vsrrt/common/seed_list.h"
#include "vsrrt/common/statistics.h"
#include "vsrrt/pipeline/robot_pixels.h"
#include "vsrrt/pipeline/servo_figures.h"
#include "vsrrt/pipeline/servo_simulation.h"
#include "vsrrt/servo/masked_feature_extractor.h"
#include "vsrrt/servo/matcher.h"
#include "vsrrt/sim/scene.h"
#include "vsrrt/sim/scene_generator.h"
#include "vsrrt/sim/simulator.h"

#if __has_include("vsrrt/common/svg_plot.h")
#include "vsrrt/common/svg_plot.h"
#define VSRRT_HAVE_SVG_PLOT 1
#else
#define VSRRT_HAVE_SVG_PLOT 0
#endif

namespace vsrrt {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// ---- arguments -----------------------------------------------------------------------------------

// "--key=value" arguments after the subcommand; repeated keys keep every value.
struct Args {
  std::multimap<std::string, std::string> values;
  std::string Get(const std::string& key, const std::string& fallback) const {
    auto it = values.find(key);
    return it == values.end() ? fallback : it->second;
  }
  std::vector<std::string> All(const std::string& key) const {
    std::vector<std::string> out;
    for (auto [a, b] = values.equal_range(key); a != b; ++a) out.push_back(a->second);
    return out;
  }
  bool Has(const std::string& key) const { return values.count(key) > 0; }
};

struct BadArgument : Error {
  using Error::Error;
};

Args ParseArgs(int argc, char** argv, int first, const std::vector<std::string>& known) {
  Args args;
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0) throw BadArgument(fmt::format("unexpected argument '{}' (want --key=value)", a));
    const auto eq = a.find('=');
    const std::string key = a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw BadArgument(fmt::format("unknown option '--{}' (known: --{})", key, fmt::join(known, ", --")));
    args.values.emplace(key, eq == std::string::npos ? "1" : a.substr(eq + 1));
  }
  return args;
}

double ParseDouble(const std::string& what, const std::string& s) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || !std::isfinite(v)) throw BadArgument(fmt::format("{}: '{}' is not a number", what, s));
  return v;
}

int ParseInt(const std::string& what, const std::string& s) {
  const double v = ParseDouble(what, s);
  if (v != std::floor(v) || std::fabs(v) > 1e9) throw BadArgument(fmt::format("{}: '{}' is not an integer", what, s));
  return int(v);
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

// "0-9" or "0,3,5" or "7" (ParseSeedList: duplicates and bad items are rejected, the flag named).
std::vector<std::uint64_t> ParseSeeds(const std::string& flag, const std::string& s) {
  try {
    return ParseSeedList(s);
  } catch (const Error& e) {
    throw BadArgument(fmt::format("{}: {}", flag, e.what()));
  }
}

// ---- settings ------------------------------------------------------------------------------------

// One experimental condition: servo parameters and the kinematic-error scale.
struct Setting {
  std::string label;
  ServoSimulationParams params;
  double kinematic_scale = 1;
  std::string spec;  // as given
};

Setting ParseSetting(const std::string& spec) {
  Setting s;
  s.spec = spec;
  const auto colon = spec.find(':');
  s.label = spec.substr(0, colon);
  if (s.label.empty() || s.label.find_first_of("/ \t") != std::string::npos)
    throw BadArgument(fmt::format("--setting '{}': the label (before ':') must be non-empty, without '/' or spaces", spec));
  ServoParams& p = s.params.servo;
  if (colon != std::string::npos) {
    for (const std::string& kv : Split(spec.substr(colon + 1), ',')) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw BadArgument(fmt::format("--setting '{}': '{}' is not key=value", spec, kv));
      const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1), what = fmt::format("--setting {}: {}", s.label, k);
      try {
        if (k == "ratio") p.matching.ratio = ParseDouble(what, v);
        else if (k == "max_matches") p.matching.max_matches = ParseInt(what, v);
        else if (k == "depth_source") p.depth_source = ParseDepthSource(v);
        else if (k == "interaction") p.interaction = ParseInteractionMatrixType(v);
        else if (k == "desired_depth") p.desired_depth = ParseDouble(what, v);
        else if (k == "reject_outliers") p.reject_outliers = ParseInt(what, v) != 0;
        else if (k == "gain") p.gain = ParseDouble(what, v);
        else if (k == "max_iterations") p.max_iterations = ParseInt(what, v);
        else if (k == "detector") p.features.detector = v;
        else if (k == "kinematic_scale") s.kinematic_scale = ParseDouble(what, v);
        else
          throw BadArgument(fmt::format("--setting '{}': unknown key '{}' (known: ratio, max_matches, depth_source, "
                                        "interaction, desired_depth, reject_outliers, gain, max_iterations, detector, "
                                        "kinematic_scale)", spec, k));
      } catch (const BadArgument&) {
        throw;
      } catch (const Error& e) {
        throw BadArgument(fmt::format("{}: {}", what, e.what()));
      }
    }
  }
  if (!(s.kinematic_scale >= 0)) throw BadArgument(fmt::format("--setting {}: kinematic_scale must be >= 0", s.label));
  try {
    s.params.Validate();
  } catch (const Error& e) {
    throw BadArgument(fmt::format("--setting {}: {}", s.label, e.what()));
  }
  return s;
}

// The seeded tabletop with the kinematic error scaled (the draws are std x N(0,1), so the same seed gives
// the same directions).
Scene MakeScene(std::uint64_t seed, double kinematic_scale) {
  Scene scene = GenerateScene(seed, LoadScene(DefaultScenePath()));
  KinematicErrorParams& e = scene.robot.kinematic_error;
  e.joint_offset_std *= kinematic_scale;
  e.link_length_std *= kinematic_scale;
  for (auto& [joint, value] : e.joint_offsets) value *= kinematic_scale;
  for (auto& [joint, value] : e.link_length_changes) value *= kinematic_scale;
  if (kinematic_scale == 0) e.enabled = false;
  return scene;
}

// ---- statistics ----------------------------------------------------------------------------------

// Medians skip what did not run (NaN, inf): FiniteMedian, one definition with the batch summary.
double Median(std::vector<double> v) { return FiniteMedian(std::move(v)); }

double Max(const std::vector<double>& v) {
  double m = NAN;
  for (double x : v)
    if (std::isfinite(x) && !(x <= m)) m = x;
  return m;
}

double Min(const std::vector<double>& v) {
  double m = NAN;
  for (double x : v)
    if (std::isfinite(x) && !(x >= m)) m = x;
  return m;
}

std::string Num(double v, int digits = 2) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
}

// ---- plots ---------------------------------------------------------------------------------------

struct Curve {
  std::string label;
  std::vector<double> x, y;
  bool dashed = false;
};

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

// Writes an SVG line plot when vsrrt/common/svg_plot.h exists; returns false (and writes nothing) otherwise.
// A plot that cannot be drawn (no finite point) is reported on stderr and skipped.
bool WritePlot(const std::string& path, const std::vector<Curve>& curves, const std::string& title,
               const std::string& x_label, const std::string& y_label, bool log_y,
               std::vector<std::pair<double, std::string>> h_lines = {}, std::optional<double> y_min = {},
               std::optional<double> y_max = {}) {
#if VSRRT_HAVE_SVG_PLOT
  std::vector<PlotSeries> series;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    PlotSeries s;
    s.label = curves[i].label;
    s.x = curves[i].x;
    s.y = curves[i].y;
    s.color = kColors[i % (sizeof(kColors) / sizeof(kColors[0]))];
    s.dashed = curves[i].dashed;
    series.push_back(std::move(s));
  }
  PlotOptions options;
  options.title = title;
  options.x_label = x_label;
  options.y_label = y_label;
  options.log_y = log_y;
  options.h_lines = std::move(h_lines);
  options.y_min = y_min;
  options.y_max = y_max;
  try {
    WriteFileAtomic(path, LinePlotSvg(series, options));
  } catch (const Error& e) {
    std::fprintf(stderr, "plot %s not written: %s\n", path.c_str(), e.what());
    return false;
  }
  return true;
#else
  (void)path, (void)curves, (void)title, (void)x_label, (void)y_label, (void)log_y, (void)h_lines, (void)y_min,
      (void)y_max;
  return false;
#endif
}

// ---- the servo experiment ------------------------------------------------------------------------

struct RunRow {
  std::uint64_t seed = 0;
  bool ran = false;
  std::string status;  // the servo status, or "error: ..." when the run threw
  int iterations = 0;
  double start_mm = NAN, start_deg = NAN, final_mm = NAN, final_deg = NAN;
  int first_matches = 0, first_inliers = 0, min_inliers = 0;
  double first_normalized = NAN;
  std::vector<ServoIterationRecord> history;
};

// Per iteration k = 1..K, the median over runs; a run that stopped before k contributes its last value
// (a converged run stays at its final error). Iterations without inliers are skipped.
Curve MedianCurve(const std::string& label, const std::vector<RunRow>& rows, bool normalized) {
  Curve c;
  c.label = label;
  int k_max = 0;
  for (const RunRow& r : rows) k_max = std::max<int>(k_max, int(r.history.size()));
  for (int k = 0; k < k_max; ++k) {
    std::vector<double> v;
    for (const RunRow& r : rows) {
      if (r.history.empty()) continue;
      // The last record with inliers at or before k.
      for (int j = std::min<int>(k, int(r.history.size()) - 1); j >= 0; --j)
        if (r.history[j].inliers > 0) {
          v.push_back(normalized ? r.history[j].normalized_error : r.history[j].mean_error_px);
          break;
        }
    }
    if (v.empty()) continue;
    c.x.push_back(k + 1);
    c.y.push_back(Median(v));
  }
  return c;
}

RunRow RunOne(const Setting& setting, std::uint64_t seed) {
  RunRow row;
  row.seed = seed;
  try {
    Simulator sim(MakeScene(seed, setting.kinematic_scale));
    const ServoSimulationResult r = RunServoInSimulation(sim, setting.params);
    row.ran = true;
    row.status = to_string(r.status);
    row.iterations = r.iterations;
    row.start_mm = r.initial_position_error_mm;
    row.start_deg = r.initial_orientation_error_deg;
    row.final_mm = r.final_position_error_mm;
    row.final_deg = r.final_orientation_error_deg;
    row.history = r.history;
    if (!r.history.empty()) {
      row.first_matches = r.history.front().matches;
      row.first_inliers = r.history.front().inliers;
      row.first_normalized = r.history.front().normalized_error;
      row.min_inliers = r.history.front().inliers;
      for (const auto& h : r.history) row.min_inliers = std::min(row.min_inliers, h.inliers);
    }
  } catch (const Error& e) {
    row.status = fmt::format("error: {}", e.what());
  }
  return row;
}

bool Passing(const RunRow& r) {
  return r.status == "converged" && r.final_mm <= 2.0 && r.final_deg <= 0.5;
}

// Runs one setting over the seeds, printing progress; writes DIR/summary.csv and DIR/history.csv and
// appends a row per seed to `per_seed`.
std::vector<RunRow> RunSettingOverSeeds(const Setting& setting, const std::vector<std::uint64_t>& seeds,
                                        const std::string& dir, std::vector<std::string>& per_seed) {
  MakeDirectories(dir);
  std::vector<RunRow> rows;
  std::string csv = "seed,status,iterations,start_mm,start_deg,final_mm,final_deg,first_matches,first_inliers,"
                    "first_normalized_error_px2,min_inliers\n";
  std::string hist = "seed,iteration,status,matches,inliers,mean_error_px,normalized_error_px2,sum_sq_error_px2,"
                     "position_error_mm,orientation_error_deg\n";
  for (std::uint64_t seed : seeds) {
    const auto t0 = std::chrono::steady_clock::now();
    RunRow row = RunOne(setting, seed);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "%s seed %llu: %s, %d iterations, %.2f mm -> %.3f mm (%.1f s)\n", setting.label.c_str(),
                 static_cast<unsigned long long>(seed), row.status.c_str(), row.iterations, row.start_mm,
                 row.final_mm, s);
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", seed, row.ran ? row.status : "error", row.iterations,
                       row.start_mm, row.start_deg, row.final_mm, row.final_deg, row.first_matches,
                       row.first_inliers, row.first_normalized, row.min_inliers);
    for (const auto& h : row.history)
      hist += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", seed, h.iteration, to_string(h.status), h.matches,
                          h.inliers, h.mean_error_px, h.normalized_error, h.normalized_error * h.inliers,
                          h.position_error_mm, h.orientation_error_deg);
    per_seed.push_back(fmt::format("| {} | {} | {} | {} | {} / {} | {} / {} | {} / {} |", setting.label, seed,
                                   row.status, row.iterations, Num(row.start_mm), Num(row.start_deg),
                                   Num(row.final_mm, 3), Num(row.final_deg, 3), row.first_matches,
                                   row.first_inliers));
    rows.push_back(std::move(row));
  }
  WriteFileAtomic(dir + "/summary.csv", csv);
  WriteFileAtomic(dir + "/history.csv", hist);
  return rows;
}

// The setting's row of the markdown table and its summary.json entry.
std::pair<std::string, nlohmann::json> SummarizeSetting(const Setting& setting, const std::vector<RunRow>& rows) {
  int converged = 0, passing = 0;
  std::vector<double> iters, start_mm, start_deg, final_mm, final_deg, m0, i0, min_inl;
  std::map<std::string, int> others;
  for (const RunRow& r : rows) {
    if (r.status == "converged") {
      ++converged;
      iters.push_back(r.iterations);
    } else {
      ++others[r.ran ? r.status : "error"];
    }
    passing += Passing(r);
    start_mm.push_back(r.start_mm);
    start_deg.push_back(r.start_deg);
    final_mm.push_back(r.final_mm);
    final_deg.push_back(r.final_deg);
    if (r.ran) {
      m0.push_back(r.first_matches);
      i0.push_back(r.first_inliers);
      min_inl.push_back(r.min_inliers);
    }
  }
  std::string not_converged;
  for (const auto& [status, n] : others) not_converged += fmt::format("{}{} {}", not_converged.empty() ? "" : ", ", n, status);
  const int n = int(rows.size());
  const std::string iteration_cell =
      iters.empty() ? std::string("-")
                    : fmt::format("{} ({}-{})", Num(Median(iters), 1), Num(Min(iters), 0), Num(Max(iters), 0));
  std::string row = fmt::format("| {} | {} / {} | {} / {} | {} | {} / {} | {} / {} | {} / {} | {} / {} | {} | {} |",
                                setting.label, converged, n, passing, n, iteration_cell, Num(Median(start_mm), 1),
                                Num(Median(start_deg), 2), Num(Median(final_mm), 2), Num(Max(final_mm), 2),
                                Num(Median(final_deg), 3), Num(Max(final_deg), 3), Num(Median(m0), 0),
                                Num(Median(i0), 0), Num(Median(min_inl), 0), not_converged.empty() ? "-" : not_converged);
  nlohmann::json js = {{"spec", setting.spec},
                       {"kinematic_scale", setting.kinematic_scale},
                       {"params", setting.params.ToJson()},
                       {"runs", n},
                       {"converged", converged},
                       {"passing", passing},
                       {"median_iterations_converged", Median(iters)},
                       {"median_start_mm", Median(start_mm)},
                       {"median_final_mm", Median(final_mm)},
                       {"max_final_mm", Max(final_mm)},
                       {"median_final_deg", Median(final_deg)},
                       {"max_final_deg", Max(final_deg)},
                       {"not_converged", others}};
  return {std::move(row), std::move(js)};
}

// DIR/normalized_error.svg: one curve per seed.
void WriteSeedCurves(const std::string& dir, const std::string& label, const std::vector<RunRow>& rows) {
  std::vector<Curve> curves;
  for (const RunRow& r : rows) {
    Curve c;
    c.label = fmt::format("seed {}", r.seed);
    for (const auto& h : r.history)
      if (h.inliers > 0) {
        c.x.push_back(h.iteration);
        c.y.push_back(h.normalized_error);
      }
    if (!c.x.empty()) curves.push_back(std::move(c));
  }
  WritePlot(dir + "/normalized_error.svg", curves, fmt::format("{}: normalized error per seed", label), "iteration",
            "sum of squared errors / inliers [px^2]", true);
}

// The median curves into OUT/PREFIXnormalized_error.svg and OUT/PREFIXmean_error_px.svg (with the
// convergence threshold); returns whether the first was written.
bool WriteMedianPlots(const std::string& out, const std::string& prefix, const std::vector<Curve>& norm,
                      const std::vector<Curve>& mean, std::size_t num_seeds, double threshold_px) {
  const bool plotted = WritePlot(out + "/" + prefix + "normalized_error.svg", norm,
                                 fmt::format("Normalized error, median over {} seeds", num_seeds), "iteration",
                                 "sum of squared errors / inliers [px^2]", true);
  WritePlot(out + "/" + prefix + "mean_error_px.svg", mean,
            fmt::format("Mean image error, median over {} seeds", num_seeds), "iteration", "mean error [px]", true,
            {{threshold_px, "convergence threshold"}});
  return plotted;
}

int RunServoExperiment(const Args& args) {
  const std::string out = args.Get("out", "");
  if (out.empty()) throw BadArgument("servo: --out=DIR is required");
  const auto seeds = ParseSeeds("--seeds", args.Get("seeds", "0-9"));
  std::vector<Setting> settings;
  for (const std::string& spec : args.All("setting")) settings.push_back(ParseSetting(spec));
  if (settings.empty()) throw BadArgument("servo: give at least one --setting=LABEL:key=value,...");
  MakeDirectories(out);

  nlohmann::json summary = nlohmann::json::object();
  summary["seeds"] = seeds;
  std::vector<std::vector<RunRow>> all;
  std::vector<std::string> table, per_seed;
  table.push_back("| setting | converged | passing (2 mm, 0.5 deg) | iterations to converge: median (min-max) | "
                  "start error median (mm / deg) | final error median / max (mm) | final error median / max (deg) | "
                  "matches / inliers at the start (median) | fewest inliers in a run (median) | not converged |");
  table.push_back("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
  per_seed.push_back("| setting | seed | status | iterations | start (mm / deg) | final (mm / deg) | matches / inliers at the start |");
  per_seed.push_back("| --- | --- | --- | --- | --- | --- | --- |");
  int failures = 0;
  for (const Setting& setting : settings) {
    const std::string dir = out + "/" + setting.label;
    std::vector<RunRow> rows = RunSettingOverSeeds(setting, seeds, dir, per_seed);
    failures += int(std::count_if(rows.begin(), rows.end(), [](const RunRow& r) { return !r.ran; }));
    auto [row, js] = SummarizeSetting(setting, rows);
    table.push_back(std::move(row));
    summary[setting.label] = std::move(js);
    WriteSeedCurves(dir, setting.label, rows);
    all.push_back(std::move(rows));
  }
  WriteJson(out + "/summary.json", summary);

  std::vector<Curve> norm, mean;
  for (std::size_t i = 0; i < settings.size(); ++i) {
    norm.push_back(MedianCurve(settings[i].label, all[i], true));
    mean.push_back(MedianCurve(settings[i].label, all[i], false));
  }
  const double threshold_px = settings.front().params.servo.convergence_threshold_px;
  const bool plotted = WriteMedianPlots(out, "median_", norm, mean, seeds.size(), threshold_px);
  // --plot=NAME:LABEL,LABEL,...: the median curves of a subset of the settings, DIR/NAME_normalized_error.svg
  // and DIR/NAME_mean_error_px.svg.
  for (const std::string& spec : args.All("plot")) {
    const auto colon = spec.find(':');
    const std::string name = spec.substr(0, colon);
    if (colon == std::string::npos || name.empty())
      throw BadArgument(fmt::format("--plot '{}': want NAME:LABEL,LABEL,...", spec));
    std::vector<Curve> n2, m2;
    for (const std::string& label : Split(spec.substr(colon + 1), ',')) {
      std::size_t i = 0;
      while (i < settings.size() && settings[i].label != label) ++i;
      if (i == settings.size()) throw BadArgument(fmt::format("--plot '{}': no setting '{}'", spec, label));
      n2.push_back(norm[i]);
      m2.push_back(mean[i]);
    }
    WriteMedianPlots(out, name + "_", n2, m2, seeds.size(), threshold_px);
  }
  if (!plotted) std::fprintf(stderr, "no vsrrt/common/svg_plot.h yet: wrote the CSV data, no SVG plots\n");

  for (const auto& line : table) fmt::print("{}\n", line);
  if (args.Has("per-seed")) {
    fmt::print("\n");
    for (const auto& line : per_seed) fmt::print("{}\n", line);
  }
  return failures ? 1 : 0;
}

// ---- Fig. 8 on wrist images ----------------------------------------------------------------------

// Ground truth of one match live <-> reference from the true camera poses and the rendered depths.
// Forward: the reference keypoint, lifted with the reference depth at its pixel, projected into the live
// camera; backward: the live keypoint lifted with the live depth, projected into the reference camera.
// Returns the smaller of the two reprojection distances [px] (NaN when neither point has a depth); a
// depth edge under one keypoint spoils only its own direction.
double MatchError(const Keypoint& live, const Keypoint& ref, const CameraIntrinsics& K, const Pose& X_W_live,
                  const Pose& X_W_ref, const ImageF& depth_live, const ImageF& depth_ref) {
  auto lift = [&](const Keypoint& kp, const ImageF& depth, const Pose& X_WC) -> std::optional<Vector3> {
    const int u = int(std::lround(kp.x)), v = int(std::lround(kp.y));
    if (u < 0 || v < 0 || u >= depth.width || v >= depth.height) return std::nullopt;
    const float z = depth.at(u, v);
    if (!std::isfinite(z) || z <= 0) return std::nullopt;
    const Eigen::Vector2d xy = K.PixelToNormalized(Eigen::Vector2d(kp.x, kp.y));
    return X_WC * Vector3(z * xy.x(), z * xy.y(), z);
  };
  auto reproject = [&](const Vector3& p_W, const Pose& X_WC, const Keypoint& kp) {
    const auto uv = K.Project(X_WC.inverse() * p_W);
    return uv ? (*uv - Eigen::Vector2d(kp.x, kp.y)).norm() : double(INFINITY);
  };
  double best = NAN;
  if (const auto p = lift(ref, depth_ref, X_W_ref)) best = reproject(*p, X_W_live, live);
  if (const auto p = lift(live, depth_live, X_W_live)) {
    const double e = reproject(*p, X_W_ref, ref);
    best = std::isfinite(best) ? std::min(best, e) : e;
  }
  return best;
}

int RunFig8(const Args& args) {
  const std::string out = args.Get("out", "");
  if (out.empty()) throw BadArgument("fig8: --out=DIR is required");
  const auto seeds = ParseSeeds("--seeds", args.Get("seeds", "0-9"));
  std::vector<double> ratios;
  for (const std::string& r : Split(args.Get("ratios", "1,0.9,0.8,0.7,0.6,0.5,0.4,0.3"), ',')) {
    ratios.push_back(ParseDouble("--ratios", r));
    if (!(ratios.back() > 0 && ratios.back() <= 1)) throw BadArgument(fmt::format("--ratios: {} is not in (0, 1]", r));
  }
  const double scale = ParseDouble("--kinematic-scale", args.Get("kinematic-scale", "1"));
  const double tolerance = ParseDouble("--tolerance", args.Get("tolerance", "3"));
  const double loose = ParseDouble("--loose-tolerance", args.Get("loose-tolerance", "10"));
  if (!(scale >= 0) || !(tolerance > 0) || !(loose >= tolerance))
    throw BadArgument("fig8: --kinematic-scale must be >= 0, --tolerance > 0, --loose-tolerance >= --tolerance");
  MakeDirectories(out);

  ServoSimulationParams params;  // the servo's defaults: SURF at the paper's settings, robot mask
  params.servo.max_iterations = 1;
  params.final_settle_time = 0;
  MatchParams matching = params.servo.matching;
  matching.min_matches = 0;

  // Per ratio: matches, correct, unknown summed over seeds; and per-seed precision.
  std::map<double, std::vector<double>> precision;
  std::map<double, std::vector<double>> kept;
  std::map<double, long> sum_kept, sum_correct, sum_unknown, sum_loose;
  std::string csv = "seed,ratio,live_keypoints,reference_keypoints,reference_depth_median_m,start_mm,start_deg,matches,correct,"
                    "correct_loose,unknown,precision\n";
  std::vector<double> all_depths;  // per seed
  std::string per_match = "seed,live_keypoint,reference_keypoint,lowe_ratio,reference_size_px,error_px\n";
  int failures = 0;
  for (std::uint64_t seed : seeds) {
    try {
      Simulator sim(MakeScene(seed, scale));
      // Calibration and landing; one image, no motion commanded: the sim stays at the open-loop landing.
      const ServoSimulationResult r = RunServoInSimulation(sim, params);
      const ServoReference& ref = r.reference;
      const Pose X_live_optical = sim.TrueCameraPose(SimCamera::kWrist);
      // The optical frame in the chain tip frame (rigid), to get the reference's optical pose.
      const Pose X_tip_optical = sim.TrueEndEffectorPose().inverse() * X_live_optical;
      const Pose X_ref_optical = r.X_reference * X_tip_optical;
      const RgbdImage live = sim.RenderRgbd(SimCamera::kWrist, /*with_noise=*/false);
      const MaskedFeatureExtractor extractor(params.servo.features);
      const Features live_features = extractor.Extract(live.rgb, ref.mask);
      const double start_mm = 1e3 * PositionError(X_live_optical, X_ref_optical);
      const double start_deg = kRadToDeg * OrientationError(X_live_optical, X_ref_optical);
      std::vector<double> ref_depths;  // the goal depth [m] under the reference keypoints
      for (const Keypoint& kp : ref.features.keypoints) {
        const int u = int(std::lround(kp.x)), v = int(std::lround(kp.y));
        if (u >= 0 && v >= 0 && u < ref.depth.width && v < ref.depth.height) ref_depths.push_back(ref.depth.at(u, v));
      }
      const double ref_depth = Median(ref_depths);
      all_depths.push_back(ref_depth);
      {
        // Every nearest-neighbour match (ratio 1) with its Lowe ratio and ground-truth error.
        matching.ratio = 1;
        const MatchResult all = MatchFeatures(live_features, ref.features, matching);
        for (const FeatureMatch& fm : all.matches)
          per_match += fmt::format("{},{},{},{},{},{}\n", seed, fm.query_idx, fm.train_idx, fm.ratio,
                                   ref.features.keypoints[fm.train_idx].size,
                                   MatchError(live_features.keypoints[fm.query_idx],
                                              ref.features.keypoints[fm.train_idx], ref.intrinsics, X_live_optical,
                                              X_ref_optical, live.depth, ref.depth));
      }
      for (double ratio : ratios) {
        matching.ratio = ratio;
        const MatchResult m = MatchFeatures(live_features, ref.features, matching);
        int correct = 0, correct_loose = 0, unknown = 0;
        for (const FeatureMatch& fm : m.matches) {
          const double e = MatchError(live_features.keypoints[fm.query_idx], ref.features.keypoints[fm.train_idx],
                                      ref.intrinsics, X_live_optical, X_ref_optical, live.depth, ref.depth);
          if (std::isnan(e)) ++unknown;
          else {
            correct += e <= tolerance;
            correct_loose += e <= loose;
          }
        }
        const int n = int(m.matches.size());
        const int judged = n - unknown;
        const double p = judged > 0 ? double(correct) / judged : NAN;
        precision[ratio].push_back(p);
        kept[ratio].push_back(n);
        sum_kept[ratio] += n;
        sum_correct[ratio] += correct;
        sum_unknown[ratio] += unknown;
        sum_loose[ratio] += correct_loose;
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", seed, ratio, live_features.keypoints.size(),
                           ref.features.keypoints.size(), ref_depth, start_mm, start_deg, n, correct, correct_loose, unknown, p);
      }
      std::fprintf(stderr,
                   "fig8 seed %llu: %zu live / %zu reference keypoints (median depth %.3f m), landing %.1f mm / %.2f "
                   "deg off\n",
                   static_cast<unsigned long long>(seed), live_features.keypoints.size(),
                   ref.features.keypoints.size(), ref_depth, start_mm, start_deg);
    } catch (const Error& e) {
      ++failures;
      std::fprintf(stderr, "fig8 seed %llu: %s\n", static_cast<unsigned long long>(seed), e.what());
    }
  }
  WriteFileAtomic(out + "/fig8.csv", csv);
  WriteFileAtomic(out + "/fig8_matches.csv", per_match);

  nlohmann::json js = nlohmann::json::array();
  fmt::print("| ratio | matches per image: median (min-max) | correct (<= {0:g} px) / matches, all images | "
             "precision (<= {0:g} px), pooled | precision (<= {0:g} px), worst image | correct per image (median) | "
             "wrong (> {1:g} px), pooled |\n", tolerance, loose);
  fmt::print("| --- | --- | --- | --- | --- | --- | --- |\n");
  Curve c_precision{"pooled precision", {}, {}}, c_worst{"worst image", {}, {}, true};
  Curve c_kept{"matches (median per image)", {}, {}}, c_correct{"correct matches (median per image)", {}, {}, true};
  for (auto it = ratios.rbegin(); it != ratios.rend(); ++it) {
    const double ratio = *it;
    const long judged = sum_kept[ratio] - sum_unknown[ratio];
    const double pooled = judged > 0 ? double(sum_correct[ratio]) / judged : NAN;
    std::vector<double> correct_per;
    for (std::size_t i = 0; i < kept[ratio].size(); ++i)
      correct_per.push_back(std::isfinite(precision[ratio][i]) ? precision[ratio][i] * kept[ratio][i] : 0);
    const double wrong = judged > 0 ? 1 - double(sum_loose[ratio]) / judged : NAN;
    fmt::print("| {} | {} ({}-{}) | {} / {} | {} | {} | {} | {} |\n", ratio, Num(Median(kept[ratio]), 0),
               Num(Min(kept[ratio]), 0), Num(Max(kept[ratio]), 0), sum_correct[ratio], sum_kept[ratio],
               Num(pooled, 3), Num(Min(precision[ratio]), 3), Num(Median(correct_per), 0), Num(wrong, 3));
    js.push_back({{"ratio", ratio},
                  {"matches", sum_kept[ratio]},
                  {"correct", sum_correct[ratio]},
                  {"unknown", sum_unknown[ratio]},
                  {"correct_loose", sum_loose[ratio]},
                  {"wrong_fraction_loose", wrong},
                  {"pooled_precision", pooled},
                  {"worst_precision", Min(precision[ratio])},
                  {"median_matches", Median(kept[ratio])}});
    c_precision.x.push_back(ratio);
    c_precision.y.push_back(pooled);
    c_worst.x.push_back(ratio);
    c_worst.y.push_back(Min(precision[ratio]));
    c_kept.x.push_back(ratio);
    c_kept.y.push_back(Median(kept[ratio]));
    c_correct.x.push_back(ratio);
    c_correct.y.push_back(Median(correct_per));
  }
  fmt::print("\nGoal depth under the reference keypoints, median per image: {} m (min {} m, max {} m)\n",
             Num(Median(all_depths), 3), Num(Min(all_depths), 3), Num(Max(all_depths), 3));
  WriteJson(out + "/fig8.json", {{"seeds", seeds}, {"reference_depth_median_m", all_depths}, {"kinematic_scale", scale}, {"tolerance_px", tolerance},
                                 {"loose_tolerance_px", loose}, {"ratios", js}});
  WritePlot(out + "/fig8_precision.svg", {c_precision, c_worst},
            fmt::format("Correct matches / matches, wrist images, {} seeds", seeds.size()), "Lowe ratio", "precision",
            false, {}, 0.0, 1.0);
  WritePlot(out + "/fig8_matches.svg", {c_kept, c_correct},
            fmt::format("Matches per wrist image, {} seeds", seeds.size()), "Lowe ratio", "matches", true);
  return failures ? 1 : 0;
}

// ---- Fig. 10: frames -----------------------------------------------------------------------------

// Box filter downscale by an integer factor.
ImageU8 Downscale(const ImageU8& in, int f) {
  if (f <= 1) return in;
  ImageU8 out(in.width / f, in.height / f, in.channels);
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u)
      for (int c = 0; c < in.channels; ++c) {
        int sum = 0;
        for (int dv = 0; dv < f; ++dv)
          for (int du = 0; du < f; ++du) sum += in.at(u * f + du, v * f + dv, c);
        out.at(u, v, c) = std::uint8_t((sum + f * f / 2) / (f * f));
      }
  return out;
}

int RunFrames(const Args& args) {
  const std::string out = args.Get("out", "");
  if (out.empty()) throw BadArgument("frames: --out=DIR is required");
  const auto seeds = ParseSeeds("--seed", args.Get("seed", "0"));
  const Setting setting = ParseSetting(args.Get("setting", "default"));
  const int scale = ParseInt("--scale", args.Get("scale", "2"));
  if (scale < 1 || scale > 8) throw BadArgument("frames: --scale must be in 1..8");
  const int levels_step = ParseInt("--levels-step", args.Get("levels-step", "1"));
  if (levels_step < 1 || levels_step > 64) throw BadArgument("frames: --levels-step must be in 1..64");
  MakeDirectories(out);
  Simulator sim(MakeScene(seeds.front(), setting.kinematic_scale));
  const ServoSimulationResult r = RunServoInSimulation(sim, setting.params);
  const auto frames = StartMiddleEnd(r.frames);
  ImageU8 picture = Downscale(DrawServoFrames(frames, r.reference.image), scale);
  // Fewer grey levels per channel (a step of `levels_step`) compress the textured images better.
  if (levels_step > 1)
    for (std::uint8_t& v : picture.data) v = std::uint8_t(std::min(255, v / levels_step * levels_step + levels_step / 2));
  WritePng(out + "/frames.png", picture);
  WritePng(out + "/error.png", DrawServoErrorCurves(r.history, setting.params.servo.convergence_threshold_px));
  nlohmann::json js = r.ToJson();
  js["seed"] = seeds.front();
  js["setting"] = setting.spec;
  WriteJson(out + "/servo.json", js);
  fmt::print("seed {} ({}): {} after {} iterations; {:.2f} mm / {:.3f} deg -> {:.3f} mm / {:.3f} deg\n",
             seeds.front(), setting.label, to_string(r.status), r.iterations, r.initial_position_error_mm,
             r.initial_orientation_error_deg, r.final_position_error_mm, r.final_orientation_error_deg);
  fmt::print("| frame | iteration | matches (inliers) | mean error [px] |\n| --- | --- | --- | --- |\n");
  const char* names[] = {"start", "middle", "end"};
  for (std::size_t i = 0; i < frames.size(); ++i)
    fmt::print("| {} | {} | {} ({}) | {} |\n", frames.size() == 3 ? names[i] : "", frames[i].iteration,
               frames[i].current_px.size(), frames[i].inliers, Num(frames[i].mean_error_px, 2));
  return r.converged() ? 0 : 1;
}

int Usage(FILE* f) {
  std::fprintf(f,
               "usage: servo_experiments servo  --out=DIR [--seeds=0-9] --setting=LABEL:key=value,... [...] [--per-seed]\n"
               "                                [--plot=NAME:LABEL,LABEL,...]\n"
               "       servo_experiments fig8   --out=DIR [--seeds=0-9] [--ratios=1,0.9,...,0.3] [--kinematic-scale=1]\n"
               "                                [--tolerance=3] [--loose-tolerance=10]\n"
               "       servo_experiments frames --out=DIR [--seed=0] [--setting=LABEL:key=value,...] [--scale=2]\n"
               "                                [--levels-step=1]\n"
               "Setting keys: ratio, max_matches, depth_source, interaction, desired_depth, reject_outliers, gain,\n"
               "max_iterations, detector, kinematic_scale. See the comment at the top of bench/servo_experiments.cc.\n");
  return f == stdout ? 0 : 2;
}

}  // namespace
}  // namespace vsrrt

int main(int argc, char** argv) {
  using namespace vsrrt;
  if (argc < 2) return Usage(stderr);
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") return Usage(stdout);
  try {
    if (cmd == "servo") return RunServoExperiment(ParseArgs(argc, argv, 2, {"out", "seeds", "setting", "per-seed", "plot"}));
    if (cmd == "fig8")
      return RunFig8(ParseArgs(argc, argv, 2, {"out", "seeds", "ratios", "kinematic-scale", "tolerance", "loose-tolerance"}));
    if (cmd == "frames") return RunFrames(ParseArgs(argc, argv, 2, {"out", "seed", "setting", "scale", "levels-step"}));
    std::fprintf(stderr, "servo_experiments: unknown experiment '%s'\n", cmd.c_str());
    return Usage(stderr);
  } catch (const BadArgument& e) {
    std::fprintf(stderr, "servo_experiments: %s\n", e.what());
    return 2;
  } catch (const Error& e) {
    std::fprintf(stderr, "servo_experiments: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "servo_experiments: internal error: %s\n", e.what());
    return 3;
  }
}
