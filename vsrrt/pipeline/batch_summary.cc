#include "vsrrt/pipeline/batch_summary.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/statistics.h"

namespace vsrrt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// ---- run.json fields ----
std::string TypeName(const nlohmann::json& v) { return v.dump(); }

std::optional<double> OptionalNumber(const nlohmann::json& r, const char* key, const std::string& context) {
  if (!r.contains(key) || r[key].is_null()) return std::nullopt;
  if (!r[key].is_number()) Throw("{}: field '{}' is {}, expected a number or null", context, key, TypeName(r[key]));
  return r[key].get<double>();
}

std::optional<int> OptionalInt(const nlohmann::json& r, const char* key, const std::string& context) {
  if (!r.contains(key) || r[key].is_null()) return std::nullopt;
  const nlohmann::json& v = r[key];
  const bool integral = v.is_number_integer() || (v.is_number_float() && std::isfinite(v.get<double>()) &&
                                                  v.get<double>() == std::floor(v.get<double>()));
  if (!integral) Throw("{}: field '{}' is {}, expected an integer or null", context, key, TypeName(v));
  const double d = v.get<double>();
  if (d < 0 || d > std::numeric_limits<int>::max())
    Throw("{}: field '{}' is {}, expected a non-negative integer", context, key, TypeName(v));
  return static_cast<int>(d);
}

std::optional<std::string> OptionalString(const nlohmann::json& r, const char* key, const std::string& context) {
  if (!r.contains(key) || r[key].is_null()) return std::nullopt;
  if (!r[key].is_string()) Throw("{}: field '{}' is {}, expected a string or null", context, key, TypeName(r[key]));
  return r[key].get<std::string>();
}

template <typename T>
nlohmann::json OrNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
}

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// ---- formatting for people ----
std::string Format(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  return fmt::format("{:.{}f}", v, decimals);
}

// Three significant digits without an exponent: 0.000305, 0.438, 25.7, 1234.
std::string FormatSignificant(double v) {
  if (!std::isfinite(v)) return "–";
  if (v == 0) return "0";
  const int magnitude = static_cast<int>(std::floor(std::log10(std::abs(v))));
  return Format(v, std::clamp(2 - magnitude, 0, 9));
}

// decimals < 0: three significant digits.
std::string FormatValue(double v, int decimals) { return decimals < 0 ? FormatSignificant(v) : Format(v, decimals); }

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "–";
  const long s = std::lround(seconds);
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

// Markdown table cells must not contain '|' or line breaks.
std::string Cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

// Keeps the number short in prose: 2 -> "2", 0.5 -> "0.5".
std::string Short(double v) { return fmt::format("{}", v); }

// The quantities summarized, in the order of the tables: member, JSON key, label, decimals (-1: three
// significant digits).
struct Quantity {
  Distribution BatchSummary::*member;
  const char* key;
  const char* label;
  int decimals;
};
const Quantity kQuantities[] = {
    {&BatchSummary::open_loop_position_error_mm, "open_loop_position_error_mm", "open-loop position error [mm]", -1},
    {&BatchSummary::open_loop_orientation_error_deg, "open_loop_orientation_error_deg",
     "open-loop orientation error [deg]", -1},
    {&BatchSummary::final_position_error_mm, "final_position_error_mm", "final position error [mm]", -1},
    {&BatchSummary::final_orientation_error_deg, "final_orientation_error_deg", "final orientation error [deg]", -1},
    {&BatchSummary::planning_time_s, "planning_time_s", "planning time [s]", -1},
    {&BatchSummary::servo_iterations, "servo_iterations", "servo iterations", 0},
    {&BatchSummary::servo_time_s, "servo_time_s", "servo time (simulated) [s]", -1},
    {&BatchSummary::wall_time_s, "wall_time_s", "run wall time [s]", -1},
    {&BatchSummary::peak_rss_mb, "peak_rss_mb", "run peak memory [MB]", 0},
};

}  // namespace

// ---------------------------------------------------------------------------------------------------
std::string RunOutcome::stage() const {
  const std::size_t colon = status.find(':');
  return Trim(colon == std::string::npos ? status : status.substr(0, colon));
}

RunOutcome RunOutcomeFromJson(std::uint64_t seed, const nlohmann::json& r, const std::string& context) {
  if (!r.is_object()) Throw("{}: expected a JSON object, got {}", context, r.dump().substr(0, 80));
  RunOutcome o;
  o.seed = seed;
  o.has_record = true;
  if (!r.contains("status")) Throw("{}: missing field 'status'", context);
  if (!r["status"].is_string() || r["status"].get<std::string>().empty())
    Throw("{}: field 'status' is {}, expected a non-empty string", context, TypeName(r["status"]));
  o.status = r["status"].get<std::string>();
  if (r.contains("seed") && !r["seed"].is_null()) {
    if (!r["seed"].is_number_unsigned() && !(r["seed"].is_number_integer() && r["seed"].get<long long>() >= 0))
      Throw("{}: field 'seed' is {}, expected a non-negative integer or null", context, TypeName(r["seed"]));
    if (r["seed"].get<std::uint64_t>() != seed)
      Throw("{}: field 'seed' is {}, but this is the run of seed {}", context, r["seed"].dump(), seed);
  }
  o.scene = OptionalString(r, "scene", context);
  o.planner = OptionalString(r, "planner", context);
  o.servo_status = OptionalString(r, "servo_status", context);
  o.obstacles_detected = OptionalInt(r, "obstacles_detected", context);
  o.servo_iterations = OptionalInt(r, "servo_iterations", context);
  o.collisions = OptionalInt(r, "collisions", context);
  o.planning_time_s = OptionalNumber(r, "planning_time_s", context);
  o.path_length_rad = OptionalNumber(r, "path_length_rad", context);
  o.execution_time_s = OptionalNumber(r, "execution_time_s", context);
  o.open_loop_position_error_mm = OptionalNumber(r, "open_loop_position_error_mm", context);
  o.open_loop_orientation_error_deg = OptionalNumber(r, "open_loop_orientation_error_deg", context);
  o.final_position_error_mm = OptionalNumber(r, "final_position_error_mm", context);
  o.final_orientation_error_deg = OptionalNumber(r, "final_orientation_error_deg", context);
  o.servo_time_s = OptionalNumber(r, "servo_time_s", context);
  o.wall_time_s = OptionalNumber(r, "wall_time_s", context);
  return o;
}

RunOutcome LoadRunOutcome(std::uint64_t seed, const std::string& path) {
  return RunOutcomeFromJson(seed, LoadJsonFile(path), path);
}

// ---------------------------------------------------------------------------------------------------
void SuccessCriteria::Validate() const {
  auto non_negative = [](double v, const char* name) {
    if (!(v >= 0) || !std::isfinite(v)) Throw("success criteria: {} = {} must be a finite number >= 0", name, v);
  };
  non_negative(max_final_position_error_mm, "max_final_position_error_mm");
  non_negative(max_final_orientation_error_deg, "max_final_orientation_error_deg");
  non_negative(max_collisions, "max_collisions");
  non_negative(max_total_collisions, "max_total_collisions");
  non_negative(max_median_final_position_error_mm, "max_median_final_position_error_mm");
  if (!(min_success_rate >= 0 && min_success_rate <= 1))
    Throw("success criteria: min_success_rate = {} must be in [0, 1]", min_success_rate);
}

SuccessCriteria SuccessCriteria::FromYaml(const YAML::Node& node, const std::string& context) {
  SuccessCriteria c;
  if (!node) return c;
  CheckFields(node,
              {"max_final_position_error_mm", "max_final_orientation_error_deg", "max_collisions", "min_success_rate",
               "max_total_collisions", "max_median_final_position_error_mm"},
              context);
  c.max_final_position_error_mm = ReadFieldOr(node, "max_final_position_error_mm", context, c.max_final_position_error_mm);
  c.max_final_orientation_error_deg =
      ReadFieldOr(node, "max_final_orientation_error_deg", context, c.max_final_orientation_error_deg);
  c.max_collisions = ReadFieldOr(node, "max_collisions", context, c.max_collisions);
  c.min_success_rate = ReadFieldOr(node, "min_success_rate", context, c.min_success_rate);
  c.max_total_collisions = ReadFieldOr(node, "max_total_collisions", context, c.max_total_collisions);
  c.max_median_final_position_error_mm =
      ReadFieldOr(node, "max_median_final_position_error_mm", context, c.max_median_final_position_error_mm);
  WithErrorContext(context, [&] { c.Validate(); });
  return c;
}

nlohmann::json SuccessCriteria::ToJson() const {
  return {{"max_final_position_error_mm", max_final_position_error_mm},
          {"max_final_orientation_error_deg", max_final_orientation_error_deg},
          {"max_collisions", max_collisions},
          {"min_success_rate", min_success_rate},
          {"max_total_collisions", max_total_collisions},
          {"max_median_final_position_error_mm", max_median_final_position_error_mm}};
}

RunVerdict JudgeRun(const RunOutcome& run, const SuccessCriteria& c) {
  RunVerdict v;
  if (!run.has_record) {
    v.failure = run.stage() == "internal_error" ? "internal_error" : "crashed";
    v.reason = run.detail.empty() ? run.status : run.status + " (" + run.detail + ")";
    return v;
  }
  if (run.status != "success") {
    v.failure = run.stage();
    v.reason = run.status;
    return v;
  }
  // The run says success: hold it to the criteria.
  std::vector<std::string> missed;
  if (!run.final_position_error_mm)
    missed.push_back("final_position_error_mm is null");
  else if (!(*run.final_position_error_mm <= c.max_final_position_error_mm))
    missed.push_back(fmt::format("final position error {:.2f} mm > {} mm", *run.final_position_error_mm,
                                 Short(c.max_final_position_error_mm)));
  if (!run.final_orientation_error_deg)
    missed.push_back("final_orientation_error_deg is null");
  else if (!(*run.final_orientation_error_deg <= c.max_final_orientation_error_deg))
    missed.push_back(fmt::format("final orientation error {:.3f} deg > {} deg", *run.final_orientation_error_deg,
                                 Short(c.max_final_orientation_error_deg)));
  if (!run.collisions)
    missed.push_back("collisions is null");
  else if (*run.collisions > c.max_collisions)
    missed.push_back(fmt::format("{} collision(s) > {}", *run.collisions, c.max_collisions));
  if (missed.empty()) {
    v.succeeded = true;
    return v;
  }
  v.failure = "criteria";
  v.reason = fmt::format("status success, but {}", fmt::join(missed, "; "));
  return v;
}

// ---------------------------------------------------------------------------------------------------
Distribution Distribution::Of(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }), values.end());
  Distribution d;
  d.count = static_cast<int>(values.size());
  if (values.empty()) {
    d.p10 = d.p50 = d.p90 = d.max = kNaN;
    return d;
  }
  d.p10 = Quantile(values, 0.10);
  d.p50 = Quantile(values, 0.50);
  d.p90 = Quantile(values, 0.90);
  d.max = *std::max_element(values.begin(), values.end());
  return d;
}

nlohmann::json Distribution::ToJson() const {
  return {{"count", count}, {"p10", NumberOrNull(p10)}, {"p50", NumberOrNull(p50)},
          {"p90", NumberOrNull(p90)}, {"max", NumberOrNull(max)}};
}

// ---------------------------------------------------------------------------------------------------
BatchSummary SummarizeRuns(const std::vector<RunOutcome>& outcomes, const SuccessCriteria& criteria) {
  criteria.Validate();
  BatchSummary s;
  s.criteria = criteria;
  s.outcomes = outcomes;
  s.runs = static_cast<int>(outcomes.size());
  s.seeds_requested = s.runs;

  // Counts and verdicts.
  for (const RunOutcome& run : outcomes) {
    RunVerdict verdict = JudgeRun(run, criteria);
    if (verdict.succeeded) {
      ++s.succeeded;
    } else {
      ++s.failed;
      ++s.failed_by_stage[verdict.failure];
      s.failures.push_back({run.seed, verdict.failure, verdict.reason});
    }
    if (!run.has_record) ++(verdict.failure == "internal_error" ? s.internal_errors : s.crashed);
    if (!run.collisions) {
      ++s.runs_collisions_unknown;
    } else {
      s.total_collisions += *run.collisions;
      if (*run.collisions > 0) ++s.runs_with_collisions;
    }
    s.verdicts.push_back(std::move(verdict));
  }

  // Distributions over the runs that report each quantity.
  auto collect = [&](auto field) {
    std::vector<double> values;
    for (const RunOutcome& run : outcomes)
      if (const auto& v = run.*field) values.push_back(static_cast<double>(*v));
    return Distribution::Of(std::move(values));
  };
  s.open_loop_position_error_mm = collect(&RunOutcome::open_loop_position_error_mm);
  s.open_loop_orientation_error_deg = collect(&RunOutcome::open_loop_orientation_error_deg);
  s.final_position_error_mm = collect(&RunOutcome::final_position_error_mm);
  s.final_orientation_error_deg = collect(&RunOutcome::final_orientation_error_deg);
  s.planning_time_s = collect(&RunOutcome::planning_time_s);
  s.servo_iterations = collect(&RunOutcome::servo_iterations);
  s.servo_time_s = collect(&RunOutcome::servo_time_s);
  s.wall_time_s = collect(&RunOutcome::wall_time_s);
  s.peak_rss_mb = collect(&RunOutcome::peak_rss_mb);

  // Targets. The success rate is compared in whole runs so that 95 of 100 meets 0.95 exactly.
  const long needed = s.runs == 0 ? 1 : static_cast<long>(std::ceil(criteria.min_success_rate * s.runs - 1e-9));
  s.targets.push_back({"success rate", fmt::format(">= {}%", Short(100 * criteria.min_success_rate)),
                       fmt::format("{:.1f}% ({}/{})", 100 * s.success_rate(), s.succeeded, s.runs),
                       s.runs > 0 && s.succeeded >= needed});
  s.targets.push_back(
      {"collisions", fmt::format("<= {} in total", criteria.max_total_collisions),
       fmt::format("{} in total{}{}", s.total_collisions,
                   s.runs_with_collisions ? fmt::format(", in {} run(s)", s.runs_with_collisions) : "",
                   s.runs_collisions_unknown ? fmt::format(", {} run(s) unknown", s.runs_collisions_unknown) : ""),
       s.runs > 0 && s.total_collisions <= criteria.max_total_collisions});
  const Distribution& final_mm = s.final_position_error_mm;
  s.targets.push_back({"median final position error",
                       fmt::format("<= {} mm", Short(criteria.max_median_final_position_error_mm)),
                       final_mm.count ? fmt::format("{:.3f} mm over {} run(s)", final_mm.p50, final_mm.count)
                                      : std::string("no run reported it"),
                       final_mm.count > 0 && final_mm.p50 <= criteria.max_median_final_position_error_mm});
  return s;
}

double BatchSummary::success_rate() const { return runs == 0 ? 0.0 : static_cast<double>(succeeded) / runs; }

bool BatchSummary::targets_met() const {
  if (runs == 0 || interrupted || targets.empty()) return false;
  return std::all_of(targets.begin(), targets.end(), [](const BatchTarget& t) { return t.met; });
}

nlohmann::json BatchSummary::ToJson() const {
  nlohmann::json j;
  j["command_line"] = command_line;
  j["seeds_requested"] = seeds_requested;
  j["interrupted"] = interrupted;
  j["jobs"] = jobs;
  j["batch_wall_time_s"] = batch_wall_time_s;
  j["runs"] = runs;
  j["succeeded"] = succeeded;
  j["failed"] = failed;
  j["crashed"] = crashed;
  j["internal_errors"] = internal_errors;
  j["success_rate"] = success_rate();
  j["runs_with_collisions"] = runs_with_collisions;
  j["total_collisions"] = total_collisions;
  j["runs_collisions_unknown"] = runs_collisions_unknown;
  j["failed_by_stage"] = failed_by_stage;
  nlohmann::json distributions = nlohmann::json::object();
  for (const Quantity& q : kQuantities) distributions[q.key] = (this->*q.member).ToJson();
  j["distributions"] = distributions;
  nlohmann::json targets_json = nlohmann::json::array();
  for (const BatchTarget& t : targets)
    targets_json.push_back({{"name", t.name}, {"requirement", t.requirement}, {"value", t.value}, {"met", t.met}});
  j["targets"] = targets_json;
  j["targets_met"] = targets_met();
  nlohmann::json failures_json = nlohmann::json::array();
  for (const FailedRun& f : failures)
    failures_json.push_back({{"seed", f.seed}, {"failure", f.failure}, {"reason", f.reason}});
  j["failures"] = failures_json;
  j["criteria"] = criteria.ToJson();
  nlohmann::json per_run = nlohmann::json::array();
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const RunOutcome& o = outcomes[i];
    const bool ok = i < verdicts.size() && verdicts[i].succeeded;
    per_run.push_back({{"seed", o.seed},
                       {"succeeded", ok},
                       {"status", o.status},
                       {"has_record", o.has_record},
                       {"exit_code", o.exit_code},
                       {"signal", o.signal},
                       {"detail", o.detail},
                       {"scene", OrNull(o.scene)},
                       {"planner", OrNull(o.planner)},
                       {"obstacles_detected", OrNull(o.obstacles_detected)},
                       {"planning_time_s", OrNull(o.planning_time_s)},
                       {"path_length_rad", OrNull(o.path_length_rad)},
                       {"execution_time_s", OrNull(o.execution_time_s)},
                       {"open_loop_position_error_mm", OrNull(o.open_loop_position_error_mm)},
                       {"open_loop_orientation_error_deg", OrNull(o.open_loop_orientation_error_deg)},
                       {"servo_status", OrNull(o.servo_status)},
                       {"servo_iterations", OrNull(o.servo_iterations)},
                       {"servo_time_s", OrNull(o.servo_time_s)},
                       {"final_position_error_mm", OrNull(o.final_position_error_mm)},
                       {"final_orientation_error_deg", OrNull(o.final_orientation_error_deg)},
                       {"collisions", OrNull(o.collisions)},
                       {"wall_time_s", OrNull(o.wall_time_s)},
                       {"peak_rss_mb", OrNull(o.peak_rss_mb)}});
  }
  j["per_run"] = per_run;
  return j;
}

std::string BatchSummary::ToMarkdown() const {
  std::string md;
  auto line = [&md](const std::string& s = "") { md += s + "\n"; };

  line(fmt::format("# vsrrt batch: {}/{} runs succeeded{}", succeeded, runs, interrupted ? " (interrupted)" : ""));
  line();
  if (!command_line.empty()) line(fmt::format("```sh\n{}\n```", command_line));
  line();
  line(fmt::format("{} seed(s) requested, {} run(s) finished{}, {} job(s) at a time, {} in all.", seeds_requested,
                   runs, interrupted ? " before the batch was interrupted (the others did not run or did not finish)" : "",
                   jobs, FormatDuration(batch_wall_time_s)));
  line(fmt::format("A run succeeds when its status is `success`, its final error is at most {} mm and {} deg, and it "
                   "had {}.",
                   Short(criteria.max_final_position_error_mm), Short(criteria.max_final_orientation_error_deg),
                   criteria.max_collisions == 0 ? std::string("no collision")
                                                : fmt::format("at most {} collision(s)", criteria.max_collisions)));
  line();

  line("## Targets");
  line();
  line("| target | required | reached | |");
  line("|---|---|---|---|");
  for (const BatchTarget& t : targets)
    line(fmt::format("| {} | {} | {} | {} |", t.name, Cell(t.requirement), Cell(t.value), t.met ? "met" : "**not met**"));
  line();
  if (interrupted) line("The batch was interrupted: the targets are over the finished runs only, and count as not met.");
  line(fmt::format("**{}**", targets_met() ? "All targets met." : "Targets not met."));
  line();

  line("## Runs");
  line();
  line("| | runs |");
  line("|---|---:|");
  line(fmt::format("| finished | {} |", runs));
  line(fmt::format("| succeeded | {} |", succeeded));
  line(fmt::format("| failed | {} |", failed));
  for (const auto& [stage, count] : failed_by_stage) {
    const std::string label = stage == "crashed"          ? "crashed (no run.json)"
                              : stage == "internal_error" ? "internal error (exit 3: a bug)"
                              : stage == "criteria"       ? "status success, criteria missed"
                                                          : "failed in " + stage;
    line(fmt::format("| &nbsp;&nbsp;{} | {} |", Cell(label), count));
  }
  line(fmt::format("| with collisions | {} |", runs_with_collisions));
  line(fmt::format("| collisions in total | {} |", total_collisions));
  if (runs_collisions_unknown) line(fmt::format("| collisions unknown (no record, or stage not reached) | {} |", runs_collisions_unknown));
  line();

  line("## Percentiles");
  line();
  line("Over the runs that report each quantity (failed runs included when they got that far).");
  line();
  line("| quantity | runs | p10 | p50 | p90 | max |");
  line("|---|---:|---:|---:|---:|---:|");
  for (const Quantity& q : kQuantities) {
    const Distribution& d = this->*q.member;
    line(fmt::format("| {} | {} | {} | {} | {} | {} |", q.label, d.count, FormatValue(d.p10, q.decimals),
                     FormatValue(d.p50, q.decimals), FormatValue(d.p90, q.decimals), FormatValue(d.max, q.decimals)));
  }
  line();

  line("## Failures");
  line();
  if (failures.empty()) {
    line("None.");
  } else {
    line("| seed | failed | why |");
    line("|---:|---|---|");
    for (const FailedRun& f : failures) line(fmt::format("| {} | {} | {} |", f.seed, Cell(f.failure), Cell(f.reason)));
  }
  line();

  line("## Every run");
  line();
  line("| seed | status | open loop [mm] | final [mm] | final [deg] | servo iterations | collisions | wall [s] |");
  line("|---:|---|---:|---:|---:|---:|---:|---:|");
  auto opt = [](const auto& v, int decimals) {
    return v ? FormatValue(static_cast<double>(*v), decimals) : std::string("–");
  };
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const RunOutcome& o = outcomes[i];
    const bool ok = i < verdicts.size() && verdicts[i].succeeded;
    const std::string status = ok ? "success" : (i < verdicts.size() ? verdicts[i].reason : o.status);
    line(fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |", o.seed, Cell(status),
                     opt(o.open_loop_position_error_mm, -1), opt(o.final_position_error_mm, -1),
                     opt(o.final_orientation_error_deg, -1), opt(o.servo_iterations, 0), opt(o.collisions, 0),
                     opt(o.wall_time_s, -1)));
  }
  return md;
}

std::string BatchSummary::OneLine() const {
  std::string s = fmt::format("{}/{} succeeded ({:.1f}%)", succeeded, runs, 100 * success_rate());
  if (failed > 0) {
    std::vector<std::string> parts;
    for (const auto& [stage, count] : failed_by_stage) parts.push_back(fmt::format("{} {}", stage, count));
    s += fmt::format(", {} failed ({})", failed, fmt::join(parts, ", "));
  }
  s += fmt::format(", {} collision(s)", total_collisions);
  if (final_position_error_mm.count > 0) s += fmt::format(", median final {:.3f} mm", final_position_error_mm.p50);
  if (interrupted) s += fmt::format(", interrupted after {} of {} seeds", runs, seeds_requested);
  std::vector<std::string> missed;
  for (const BatchTarget& t : targets)
    if (!t.met) missed.push_back(t.name);
  if (targets_met())
    s += "; targets met";
  else if (!missed.empty())
    s += fmt::format("; targets not met: {}", fmt::join(missed, ", "));
  else
    s += "; targets not met (interrupted)";
  return s;
}

}  // namespace vsrrt
