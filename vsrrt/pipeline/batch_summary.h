#pragma once
// The summary of a batch of pipeline runs (`vsrrt batch`): what each run's run.json said, which runs met
// the success criteria, counts by failing stage, percentiles of the errors and times, and whether the
// batch met its targets. Plain data: no processes, no files except LoadRunOutcome.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/seed_list.h"   // ParseSeedList, for the batch's --seeds
#include "vsrrt/common/statistics.h"  // Quantile, the percentiles of Distribution

namespace vsrrt {

/// What one run left behind: its run.json (when there is one) or how its process ended.
struct RunOutcome {
  std::uint64_t seed = 0;
  /// False when the worker left no readable run.json (it crashed, was killed, or exited early).
  bool has_record = false;
  /// run.json's status ("success" or "<stage>: <reason>"); without a record "internal_error: exit code 3"
  /// (the worker met a bug: `vsrrt run`'s exit 3), "crashed: exit code N" or "crashed: signal S",
  /// possibly followed by more detail.
  std::string status;
  int exit_code = 0;  ///< The worker's exit code (0..255); -1 when it ended by a signal.
  int signal = 0;     ///< The signal that ended the worker, 0 if none.
  std::string detail; ///< Extra words for a crash (e.g. the last line of the worker's log); may be empty.

  // Fields of run.json; std::nullopt when null or absent (the stage was not reached).
  std::optional<std::string> scene, planner, servo_status;
  std::optional<int> obstacles_detected, servo_iterations, collisions;
  std::optional<double> planning_time_s;               ///< [s]
  std::optional<double> path_length_rad;               ///< [rad]
  std::optional<double> execution_time_s;             ///< [s] simulated
  std::optional<double> open_loop_position_error_mm;  ///< [mm]
  std::optional<double> open_loop_orientation_error_deg;  ///< [deg]
  std::optional<double> final_position_error_mm;      ///< [mm]
  std::optional<double> final_orientation_error_deg;  ///< [deg]
  std::optional<double> servo_time_s;                 ///< [s] simulated seconds of servoing
  std::optional<double> wall_time_s;                  ///< [s] wall clock of the whole run
  /// [MB] the worker process's peak resident memory (getrusage's ru_maxrss), measured by the batch.
  std::optional<double> peak_rss_mb;

  /// The stage that failed: the part of `status` before ':' ("success" for a successful status).
  std::string stage() const;
};

/// Reads a run record (the parsed run.json of `vsrrt run`) into an outcome with has_record = true.
/// Unknown fields are ignored; absent or null numeric fields become std::nullopt.
/// @throws vsrrt::Error naming `context` and the field when `status` is missing or a field has the
///   wrong type (e.g. "run.json: field 'collisions' is \"two\", expected an integer").
RunOutcome RunOutcomeFromJson(std::uint64_t seed, const nlohmann::json& record, const std::string& context);

/// Reads `path` (a run.json) with RunOutcomeFromJson. @throws vsrrt::Error naming the file.
RunOutcome LoadRunOutcome(std::uint64_t seed, const std::string& path);

/// What makes a run a success, and what the batch as a whole aims for; defaults are the issue's.
struct SuccessCriteria {
  // A run succeeds when its status is "success" and all of these hold:
  double max_final_position_error_mm = 2.0;      ///< [mm]; @pre >= 0.
  double max_final_orientation_error_deg = 0.5;  ///< [deg]; @pre >= 0.
  int max_collisions = 0;                        ///< Contacts allowed in one run; @pre >= 0.
  // The batch meets its targets when all of these hold:
  double min_success_rate = 0.95;                ///< Fraction of the runs that succeed, in [0, 1].
  int max_total_collisions = 0;                  ///< Collisions summed over all runs; @pre >= 0.
  double max_median_final_position_error_mm = 1.0;  ///< Median over the runs that report it [mm]; @pre >= 0.

  /// @throws vsrrt::Error naming the field and value.
  void Validate() const;
  /// Reads the fields above by name (all optional). @throws vsrrt::Error naming `context` and the field.
  static SuccessCriteria FromYaml(const YAML::Node& node, const std::string& context);
  /// All fields.
  nlohmann::json ToJson() const;
};

/// Whether one run met the criteria, and if not, why.
struct RunVerdict {
  bool succeeded = false;
  /// Key of the failure in BatchSummary::failed_by_stage: the failing stage, "internal_error" for a
  /// worker that exited 3 (a bug, whatever stage it was in), "crashed" for another end without a
  /// record, or "criteria" when the status was "success" but an error or the collisions were too large.
  std::string failure;
  std::string reason;  ///< For a failure: the status, or which criterion missed and by how much.
};

/// Judges one run. @pre criteria are valid.
RunVerdict JudgeRun(const RunOutcome& run, const SuccessCriteria& criteria);

/// Percentiles of a quantity over the runs that report it (Quantile of vsrrt/common/statistics.h: linear
/// interpolation between order statistics, as numpy's default).
struct Distribution {
  int count = 0;      ///< Runs that reported the quantity; the percentiles are NaN when 0.
  double p10 = 0, p50 = 0, p90 = 0, max = 0;

  /// The distribution of `values` (NaN entries are skipped).
  static Distribution Of(std::vector<double> values);
  /// {"count", "p10", "p50", "p90", "max"}; NaN as null.
  nlohmann::json ToJson() const;
};

/// One batch target and whether it was met.
struct BatchTarget {
  std::string name;         ///< e.g. "success rate".
  std::string requirement;  ///< e.g. ">= 95%".
  std::string value;        ///< What the batch reached, formatted, e.g. "97% (97/100)".
  bool met = false;
};

/// A run that did not meet the criteria.
struct FailedRun {
  std::uint64_t seed = 0;
  std::string failure;  ///< As RunVerdict::failure.
  std::string reason;   ///< As RunVerdict::reason.
};

/// The summary of a batch.
struct BatchSummary {
  SuccessCriteria criteria;
  int runs = 0;            ///< Runs summarized (finished, with or without a record).
  int succeeded = 0;       ///< Met the criteria.
  int failed = 0;          ///< runs - succeeded (crashed runs included).
  int crashed = 0;         ///< Without a readable run.json, internal errors aside.
  int internal_errors = 0; ///< Workers that exited 3 (an internal error: a bug, not the stage's failure).
  int runs_with_collisions = 0;
  long total_collisions = 0;
  int runs_collisions_unknown = 0;  ///< Runs without a collisions value (null, or no record).
  std::map<std::string, int> failed_by_stage;  ///< Failure key (RunVerdict::failure) -> runs.

  Distribution open_loop_position_error_mm, open_loop_orientation_error_deg;
  Distribution final_position_error_mm, final_orientation_error_deg;
  Distribution planning_time_s, servo_iterations, servo_time_s, wall_time_s, peak_rss_mb;

  std::vector<FailedRun> failures;   ///< In the order of the outcomes.
  std::vector<BatchTarget> targets;  ///< success rate, collisions, median final position error.
  std::vector<RunOutcome> outcomes;  ///< The runs, as given.
  std::vector<RunVerdict> verdicts;  ///< One per outcome.

  // Context filled in by the caller (the command); printed into both outputs.
  std::string command_line;     ///< The command that made the batch.
  int seeds_requested = 0;      ///< Seeds in the list; more than `runs` when interrupted.
  bool interrupted = false;     ///< Stopped early (Ctrl-C): only the finished runs are summarized.
  double batch_wall_time_s = 0; ///< [s] wall clock of the whole batch.
  int jobs = 0;                 ///< Worker processes at a time.

  /// succeeded / runs (0 when there are no runs).
  double success_rate() const;
  /// True when every target was met (false for an empty or interrupted batch).
  bool targets_met() const;
  /// summary.json: counts, distributions, targets, failures, one row per run, the criteria and context.
  nlohmann::json ToJson() const;
  /// summary.md: the counts and percentiles as tables, the targets met / not met, the failures, the
  /// command line.
  std::string ToMarkdown() const;
  /// One line for the console, e.g. "97/100 succeeded (97.0%), 3 failed (planning 2, crashed 1), ...".
  std::string OneLine() const;
};

/// Summarizes finished runs against the criteria; seeds_requested is set to the number of outcomes.
/// @throws vsrrt::Error when the criteria are invalid.
BatchSummary SummarizeRuns(const std::vector<RunOutcome>& outcomes, const SuccessCriteria& criteria = {});

}  // namespace vsrrt
