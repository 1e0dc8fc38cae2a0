#include "vsrrt/pipeline/batch_summary.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/test/expect_error.h"

namespace vsrrt {
namespace {

// ---- run records ----
TEST(RunOutcomeTest, ReadsEveryFieldAndNullsAsAbsent) {
  const nlohmann::json record = {
      {"status", "success"}, {"seed", 7}, {"scene", "tabletop"}, {"obstacles_detected", 4},
      {"planner", "RRTConnect"}, {"planning_time_s", 1.25}, {"path_length_rad", 3.5}, {"execution_time_s", 6.0},
      {"open_loop_position_error_mm", 18.5}, {"open_loop_orientation_error_deg", 1.75}, {"servo_status", "converged"},
      {"servo_iterations", 42}, {"final_position_error_mm", 0.4}, {"final_orientation_error_deg", 0.06},
      {"collisions", 0}, {"wall_time_s", 31.0}, {"servo_time_s", 2.1}, {"parameters", {{"a", 1}}},
      {"stages", nlohmann::json::array()}, {"something_new", "ignored"}};
  const RunOutcome o = RunOutcomeFromJson(7, record, "run.json");
  EXPECT_TRUE(o.has_record);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.status, "success");
  EXPECT_EQ(o.stage(), "success");
  EXPECT_EQ(*o.scene, "tabletop");
  EXPECT_EQ(*o.planner, "RRTConnect");
  EXPECT_EQ(*o.servo_status, "converged");
  EXPECT_EQ(*o.obstacles_detected, 4);
  EXPECT_EQ(*o.servo_iterations, 42);
  EXPECT_EQ(*o.collisions, 0);
  EXPECT_DOUBLE_EQ(*o.planning_time_s, 1.25);
  EXPECT_DOUBLE_EQ(*o.path_length_rad, 3.5);
  EXPECT_DOUBLE_EQ(*o.execution_time_s, 6.0);
  EXPECT_DOUBLE_EQ(*o.open_loop_position_error_mm, 18.5);
  EXPECT_DOUBLE_EQ(*o.open_loop_orientation_error_deg, 1.75);
  EXPECT_DOUBLE_EQ(*o.final_position_error_mm, 0.4);
  EXPECT_DOUBLE_EQ(*o.final_orientation_error_deg, 0.06);
  EXPECT_DOUBLE_EQ(*o.servo_time_s, 2.1);
  EXPECT_DOUBLE_EQ(*o.wall_time_s, 31.0);

  const nlohmann::json failed = {{"status", "planning: no solution within 10 s"}, {"seed", 3},
                                 {"final_position_error_mm", nullptr}, {"collisions", nullptr}};
  const RunOutcome f = RunOutcomeFromJson(3, failed, "run.json");
  EXPECT_EQ(f.stage(), "planning");
  EXPECT_FALSE(f.final_position_error_mm.has_value());
  EXPECT_FALSE(f.collisions.has_value());
  EXPECT_FALSE(f.servo_time_s.has_value());  // absent
  EXPECT_EQ(RunOutcomeFromJson(3, {{"status", "servo"}}, "x").stage(), "servo");
}

TEST(RunOutcomeTest, BadRecordsNameTheFileAndField) {
  EXPECT_THROW_WITH(RunOutcomeFromJson(0, {{"seed", 0}}, "out/seed_0000/run.json"),
                    "out/seed_0000/run.json: missing field 'status'");
  EXPECT_THROW_WITH(RunOutcomeFromJson(0, {{"status", 3}}, "r.json"), "field 'status' is 3");
  EXPECT_THROW_WITH(RunOutcomeFromJson(0, {{"status", ""}}, "r.json"), "field 'status'");
  EXPECT_THROW_WITH(RunOutcomeFromJson(0, {{"status", "success"}, {"collisions", "two"}}, "r.json"),
                    "r.json: field 'collisions' is \"two\", expected an integer");
  EXPECT_THROW_WITH(RunOutcomeFromJson(0, {{"status", "success"}, {"collisions", 1.5}}, "r.json"), "'collisions'");
  EXPECT_THROW_WITH(RunOutcomeFromJson(0, {{"status", "success"}, {"collisions", -1}}, "r.json"), "non-negative");
  EXPECT_THROW_WITH(RunOutcomeFromJson(0, {{"status", "success"}, {"final_position_error_mm", "1"}}, "r.json"),
                    "'final_position_error_mm'");
  EXPECT_THROW_WITH(RunOutcomeFromJson(0, {{"status", "success"}, {"planner", 4}}, "r.json"), "'planner'");
  EXPECT_THROW_WITH(RunOutcomeFromJson(4, {{"status", "success"}, {"seed", 5}}, "r.json"), "seed 4");
  EXPECT_THROW_WITH(RunOutcomeFromJson(4, nlohmann::json::array(), "r.json"), "expected a JSON object");
  EXPECT_EQ(*RunOutcomeFromJson(0, {{"status", "success"}, {"collisions", 2.0}}, "r.json").collisions, 2);
}

TEST(RunOutcomeTest, LoadsAFileAndNamesItWhenBroken) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "batch_summary_test";
  fs::create_directories(dir);
  const std::string good = (dir / "good.json").string(), bad = (dir / "bad.json").string();
  std::ofstream(good) << R"({"status": "servo: too few matches", "seed": 9, "servo_iterations": 3})";
  std::ofstream(bad) << R"({"status": "succ)";
  const RunOutcome o = LoadRunOutcome(9, good);
  EXPECT_EQ(o.stage(), "servo");
  EXPECT_EQ(*o.servo_iterations, 3);
  EXPECT_THROW_WITH(LoadRunOutcome(9, bad), bad);
  EXPECT_THROW_WITH(LoadRunOutcome(9, (dir / "missing.json").string()), "missing.json");
}

// ---- percentiles ----
TEST(DistributionTest, LinearInterpolationBetweenOrderStatistics) {
  // Quantile itself: vsrrt/common/test/statistics_test.cc. NaN runs are skipped here.
  const Distribution d = Distribution::Of({3, NAN, 1, 2});
  EXPECT_EQ(d.count, 3);
  EXPECT_DOUBLE_EQ(d.p10, 1.2);
  EXPECT_DOUBLE_EQ(d.p50, 2);
  EXPECT_DOUBLE_EQ(d.p90, 2.8);
  EXPECT_DOUBLE_EQ(d.max, 3);

  const Distribution empty = Distribution::Of({});
  EXPECT_EQ(empty.count, 0);
  EXPECT_TRUE(std::isnan(empty.p50));
  EXPECT_TRUE(empty.ToJson()["p50"].is_null());
  EXPECT_EQ(empty.ToJson()["count"], 0);
}

// ---- the summary ----
RunOutcome Record(std::uint64_t seed, const std::string& status, std::optional<double> open_mm,
               std::optional<double> open_deg, std::optional<double> final_mm, std::optional<double> final_deg,
               std::optional<int> collisions, std::optional<double> planning_s, std::optional<int> iterations,
               std::optional<double> servo_s, std::optional<double> wall_s) {
  RunOutcome o;
  o.seed = seed;
  o.has_record = true;
  o.status = status;
  o.open_loop_position_error_mm = open_mm;
  o.open_loop_orientation_error_deg = open_deg;
  o.final_position_error_mm = final_mm;
  o.final_orientation_error_deg = final_deg;
  o.collisions = collisions;
  o.planning_time_s = planning_s;
  o.servo_iterations = iterations;
  o.servo_time_s = servo_s;
  o.wall_time_s = wall_s;
  return o;
}

RunOutcome Crashed(std::uint64_t seed, int signal) {
  RunOutcome o;
  o.seed = seed;
  o.status = fmt::format("crashed: signal {}", signal);
  o.exit_code = -1;
  o.signal = signal;
  o.detail = "see log.txt";
  return o;
}

// Seven runs: three successes, one "success" that misses the position criterion, one planning failure,
// one servo failure with two collisions, one crash.
std::vector<RunOutcome> SevenRuns() {
  return {
      Record(0, "success", 10, 1.0, 0.2, 0.05, 0, 1.0, 40, 2.0, 30),
      Record(1, "success", 20, 2.0, 0.6, 0.10, 0, 2.0, 50, 2.5, 32),
      Record(2, "success", 30, 3.0, 2.5, 0.20, 0, 3.0, 100, 5.0, 40),
      Record(3, "planning: no solution within 10 s", std::nullopt, std::nullopt, std::nullopt, std::nullopt, 0, 10.0,
          std::nullopt, std::nullopt, 12),
      Record(4, "servo: too few matches", 40, 4.0, 15, 1.5, 2, 4.0, 12, 0.6, 25),
      Crashed(5, 11),
      Record(6, "success", 50, 5.0, 1.0, 0.30, 0, 5.0, 60, 3.0, 35),
  };
}

TEST(BatchSummaryTest, AnInternalErrorIsCountedAsSuchNotAsACrashOrAStage) {
  RunOutcome bug;  // what `vsrrt batch` makes of a worker that exited 3 without a run.json
  bug.seed = 7;
  bug.status = "internal_error: exit code 3";
  bug.exit_code = 3;
  bug.detail = "vsrrt run: internal error: vector::_M_range_check";
  const BatchSummary s = SummarizeRuns({bug, Crashed(8, 6), Record(9, "planning: goal_in_collision: x", std::nullopt,
                                                                   std::nullopt, std::nullopt, std::nullopt, 0, 1.0,
                                                                   std::nullopt, std::nullopt, 3)});
  EXPECT_EQ(s.internal_errors, 1);
  EXPECT_EQ(s.crashed, 1);
  EXPECT_EQ(s.failed_by_stage, (std::map<std::string, int>{{"crashed", 1}, {"internal_error", 1}, {"planning", 1}}));
  ASSERT_EQ(s.failures.size(), 3u);
  EXPECT_EQ(s.failures[0].failure, "internal_error");
  EXPECT_EQ(s.failures[0].reason, "internal_error: exit code 3 (vsrrt run: internal error: vector::_M_range_check)");
  EXPECT_EQ(s.ToJson()["internal_errors"], 1);
  EXPECT_NE(s.ToMarkdown().find("| &nbsp;&nbsp;internal error (exit 3: a bug) | 1 |"), std::string::npos)
      << s.ToMarkdown();
}

void ExpectDistribution(const Distribution& d, int count, double p10, double p50, double p90, double max,
                        const char* name) {
  SCOPED_TRACE(name);
  EXPECT_EQ(d.count, count);
  EXPECT_NEAR(d.p10, p10, 1e-12);
  EXPECT_NEAR(d.p50, p50, 1e-12);
  EXPECT_NEAR(d.p90, p90, 1e-12);
  EXPECT_NEAR(d.max, max, 1e-12);
}

TEST(BatchSummaryTest, CountsEveryKindOfRun) {
  const BatchSummary s = SummarizeRuns(SevenRuns());
  EXPECT_EQ(s.runs, 7);
  EXPECT_EQ(s.seeds_requested, 7);
  EXPECT_EQ(s.succeeded, 3);
  EXPECT_EQ(s.failed, 4);
  EXPECT_EQ(s.crashed, 1);
  EXPECT_EQ(s.runs_with_collisions, 1);
  EXPECT_EQ(s.total_collisions, 2);
  EXPECT_EQ(s.runs_collisions_unknown, 1);
  EXPECT_EQ(s.failed_by_stage,
            (std::map<std::string, int>{{"crashed", 1}, {"criteria", 1}, {"planning", 1}, {"servo", 1}}));
  EXPECT_NEAR(s.success_rate(), 3.0 / 7.0, 1e-12);

  ASSERT_EQ(s.failures.size(), 4u);
  EXPECT_EQ(s.failures[0].seed, 2u);
  EXPECT_EQ(s.failures[0].failure, "criteria");
  EXPECT_EQ(s.failures[0].reason, "status success, but final position error 2.50 mm > 2 mm");
  EXPECT_EQ(s.failures[1].seed, 3u);
  EXPECT_EQ(s.failures[1].reason, "planning: no solution within 10 s");
  EXPECT_EQ(s.failures[2].seed, 4u);
  EXPECT_EQ(s.failures[2].failure, "servo");
  EXPECT_EQ(s.failures[3].seed, 5u);
  EXPECT_EQ(s.failures[3].failure, "crashed");
  EXPECT_EQ(s.failures[3].reason, "crashed: signal 11 (see log.txt)");
  ASSERT_EQ(s.verdicts.size(), 7u);
  EXPECT_TRUE(s.verdicts[0].succeeded);
  EXPECT_FALSE(s.verdicts[2].succeeded);
  EXPECT_TRUE(s.verdicts[6].succeeded);
}

TEST(BatchSummaryTest, PercentilesMatchHandComputedValues) {
  const BatchSummary s = SummarizeRuns(SevenRuns());
  // Open loop 10 20 30 40 50 (n = 5, q (n-1) = 0.4, 2, 3.6).
  ExpectDistribution(s.open_loop_position_error_mm, 5, 14, 30, 46, 50, "open-loop mm");
  ExpectDistribution(s.open_loop_orientation_error_deg, 5, 1.4, 3, 4.6, 5, "open-loop deg");
  // Final 0.2 0.6 1.0 2.5 15.
  ExpectDistribution(s.final_position_error_mm, 5, 0.36, 1.0, 10.0, 15, "final mm");
  // Final 0.05 0.10 0.20 0.30 1.5.
  ExpectDistribution(s.final_orientation_error_deg, 5, 0.07, 0.2, 1.02, 1.5, "final deg");
  // Planning 1 2 3 4 5 10 (n = 6, q (n-1) = 0.5, 2.5, 4.5).
  ExpectDistribution(s.planning_time_s, 6, 1.5, 3.5, 7.5, 10, "planning s");
  // Iterations 12 40 50 60 100.
  ExpectDistribution(s.servo_iterations, 5, 23.2, 50, 84, 100, "iterations");
  // Servo time 0.6 2.0 2.5 3.0 5.0.
  ExpectDistribution(s.servo_time_s, 5, 1.16, 2.5, 4.2, 5, "servo s");
  // Wall 12 25 30 32 35 40.
  ExpectDistribution(s.wall_time_s, 6, 18.5, 31, 37.5, 40, "wall s");
}

TEST(BatchSummaryTest, TargetsAreMetOrNotWithTheirValues) {
  const BatchSummary s = SummarizeRuns(SevenRuns());
  ASSERT_EQ(s.targets.size(), 3u);
  EXPECT_EQ(s.targets[0].name, "success rate");
  EXPECT_EQ(s.targets[0].requirement, ">= 95%");
  EXPECT_EQ(s.targets[0].value, "42.9% (3/7)");
  EXPECT_FALSE(s.targets[0].met);
  EXPECT_EQ(s.targets[1].name, "collisions");
  EXPECT_EQ(s.targets[1].value, "2 in total, in 1 run(s), 1 run(s) unknown");
  EXPECT_FALSE(s.targets[1].met);
  EXPECT_EQ(s.targets[2].name, "median final position error");
  EXPECT_EQ(s.targets[2].value, "1.000 mm over 5 run(s)");
  EXPECT_TRUE(s.targets[2].met);  // 1.0 <= 1 mm: the bound is inclusive
  EXPECT_FALSE(s.targets_met());
}

TEST(BatchSummaryTest, NinetyFiveOfAHundredMeetsTheSuccessTarget) {
  std::vector<RunOutcome> runs;
  for (int i = 0; i < 100; ++i) runs.push_back(Record(i, "success", 20, 2, 0.5, 0.1, 0, 1, 40, 2, 30));
  for (int i = 0; i < 5; ++i) runs[i].final_orientation_error_deg = 0.6;  // misses 0.5 deg
  BatchSummary s = SummarizeRuns(runs);
  EXPECT_EQ(s.succeeded, 95);
  EXPECT_EQ(s.failed_by_stage.at("criteria"), 5);
  EXPECT_EQ(s.failures[0].reason, "status success, but final orientation error 0.600 deg > 0.5 deg");
  EXPECT_TRUE(s.targets[0].met);
  EXPECT_TRUE(s.targets[1].met);
  EXPECT_TRUE(s.targets[2].met);
  EXPECT_TRUE(s.targets_met());
  s.interrupted = true;  // an interrupted batch never meets its targets
  EXPECT_FALSE(s.targets_met());

  runs[5].final_orientation_error_deg = 0.6;
  const BatchSummary s94 = SummarizeRuns(runs);
  EXPECT_EQ(s94.succeeded, 94);
  EXPECT_FALSE(s94.targets[0].met);
  EXPECT_FALSE(s94.targets_met());
}

TEST(BatchSummaryTest, CriteriaAreConfigurable) {
  SuccessCriteria loose;
  loose.max_final_position_error_mm = 3;
  loose.max_collisions = 5;
  loose.max_total_collisions = 2;
  const BatchSummary s = SummarizeRuns(SevenRuns(), loose);
  EXPECT_EQ(s.succeeded, 4);                       // seed 2 (2.5 mm) now succeeds
  EXPECT_EQ(s.failed_by_stage.count("criteria"), 0u);
  EXPECT_TRUE(s.targets[1].met);                   // 2 collisions <= 2

  // A "success" with collisions or null errors is still a failure of the criteria.
  RunOutcome hit = Record(0, "success", 20, 2, 0.5, 0.1, 1, 1, 40, 2, 30);
  EXPECT_EQ(JudgeRun(hit, {}).reason, "status success, but 1 collision(s) > 0");
  RunOutcome nulls = Record(0, "success", 20, 2, std::nullopt, 0.1, std::nullopt, 1, 40, 2, 30);
  EXPECT_EQ(JudgeRun(nulls, {}).reason, "status success, but final_position_error_mm is null; collisions is null");

  SuccessCriteria bad;
  bad.min_success_rate = 1.5;
  EXPECT_THROW_WITH(SummarizeRuns(SevenRuns(), bad), "min_success_rate");
  bad = {};
  bad.max_final_position_error_mm = -1;
  EXPECT_THROW_WITH(bad.Validate(), "max_final_position_error_mm");

  const SuccessCriteria from_yaml =
      SuccessCriteria::FromYaml(YAML::Load("{max_final_position_error_mm: 3, min_success_rate: 0.9}"), "c.yaml");
  EXPECT_DOUBLE_EQ(from_yaml.max_final_position_error_mm, 3);
  EXPECT_DOUBLE_EQ(from_yaml.min_success_rate, 0.9);
  EXPECT_DOUBLE_EQ(from_yaml.max_final_orientation_error_deg, 0.5);
  EXPECT_THROW_WITH(SuccessCriteria::FromYaml(YAML::Load("{max_final_mm: 3}"), "c.yaml"), "unknown field 'max_final_mm'");
  EXPECT_THROW_WITH(SuccessCriteria::FromYaml(YAML::Load("{min_success_rate: high}"), "c.yaml"), "min_success_rate");
}

TEST(BatchSummaryTest, AnEmptyBatchMeetsNothingAndDoesNotCrash) {
  const BatchSummary s = SummarizeRuns({});
  EXPECT_EQ(s.runs, 0);
  EXPECT_EQ(s.success_rate(), 0);
  EXPECT_FALSE(s.targets_met());
  EXPECT_EQ(s.targets[2].value, "no run reported it");
  EXPECT_TRUE(s.ToJson()["distributions"]["final_position_error_mm"]["p50"].is_null());
  EXPECT_NE(s.ToMarkdown().find("0/0 runs succeeded"), std::string::npos);
}

TEST(BatchSummaryTest, JsonHasTheCountsTargetsFailuresAndOneRowPerRun) {
  BatchSummary s = SummarizeRuns(SevenRuns());
  s.command_line = "vsrrt batch --seeds 0-6 --out out/b";
  s.jobs = 2;
  s.batch_wall_time_s = 123;
  const nlohmann::json j = s.ToJson();
  EXPECT_EQ(j["command_line"], "vsrrt batch --seeds 0-6 --out out/b");
  EXPECT_EQ(j["runs"], 7);
  EXPECT_EQ(j["succeeded"], 3);
  EXPECT_EQ(j["failed"], 4);
  EXPECT_EQ(j["crashed"], 1);
  EXPECT_EQ(j["total_collisions"], 2);
  EXPECT_EQ(j["runs_with_collisions"], 1);
  EXPECT_EQ(j["failed_by_stage"]["planning"], 1);
  EXPECT_EQ(j["targets_met"], false);
  EXPECT_EQ(j["targets"].size(), 3u);
  EXPECT_EQ(j["targets"][2]["met"], true);
  EXPECT_DOUBLE_EQ(j["distributions"]["final_position_error_mm"]["p90"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["distributions"]["wall_time_s"]["p50"].get<double>(), 31.0);
  ASSERT_EQ(j["failures"].size(), 4u);
  EXPECT_EQ(j["failures"][1]["seed"], 3);
  EXPECT_EQ(j["failures"][1]["failure"], "planning");
  ASSERT_EQ(j["per_run"].size(), 7u);
  EXPECT_EQ(j["per_run"][5]["has_record"], false);
  EXPECT_EQ(j["per_run"][5]["signal"], 11);
  EXPECT_TRUE(j["per_run"][3]["final_position_error_mm"].is_null());
  EXPECT_EQ(j["per_run"][6]["succeeded"], true);
  EXPECT_DOUBLE_EQ(j["criteria"]["max_final_position_error_mm"].get<double>(), 2.0);
}

TEST(BatchSummaryTest, MarkdownShowsTargetsFailuresAndTheCommandLine) {
  BatchSummary s = SummarizeRuns(SevenRuns());
  s.command_line = "vsrrt batch --seeds 0-6 --out out/b";
  const std::string md = s.ToMarkdown();
  auto has = [&md](const std::string& text) { return md.find(text) != std::string::npos; };
  EXPECT_TRUE(has("# vsrrt batch: 3/7 runs succeeded")) << md;
  EXPECT_TRUE(has("vsrrt batch --seeds 0-6 --out out/b"));
  EXPECT_TRUE(has("| success rate | >= 95% | 42.9% (3/7) | **not met** |")) << md;
  EXPECT_TRUE(has("| median final position error | <= 1 mm | 1.000 mm over 5 run(s) | met |")) << md;
  EXPECT_TRUE(has("| 3 | planning | planning: no solution within 10 s |")) << md;
  EXPECT_TRUE(has("| 5 | crashed | crashed: signal 11 (see log.txt) |")) << md;
  EXPECT_TRUE(has("| final position error [mm] | 5 | 0.360 | 1.00 | 10.0 | 15.0 |")) << md;
  EXPECT_TRUE(has("| planning time [s] | 6 | 1.50 | 3.50 | 7.50 | 10.0 |")) << md;
  EXPECT_TRUE(has("| &nbsp;&nbsp;failed in planning | 1 |")) << md;
  EXPECT_TRUE(has("**Targets not met.**"));

  // A '|' in a status must not break the table; small and large numbers keep three significant digits.
  std::vector<RunOutcome> runs = {Record(0, "perception: a | b", 1, 1, 1, 1, 0, 0.000305, 1, 1, 1234.4)};
  const std::string one = SummarizeRuns(runs).ToMarkdown();
  EXPECT_NE(one.find("perception: a \\| b"), std::string::npos) << one;
  EXPECT_NE(one.find("| planning time [s] | 1 | 0.000305 | 0.000305 | 0.000305 | 0.000305 |"), std::string::npos) << one;
  EXPECT_NE(one.find("| run wall time [s] | 1 | 1234 | 1234 | 1234 | 1234 |"), std::string::npos) << one;
}

TEST(BatchSummaryTest, OneLineSaysWhatFailedAndWhichTargetsMissed) {
  BatchSummary s = SummarizeRuns(SevenRuns());
  EXPECT_EQ(s.OneLine(),
            "3/7 succeeded (42.9%), 4 failed (crashed 1, criteria 1, planning 1, servo 1), 2 collision(s), median "
            "final 1.000 mm; targets not met: success rate, collisions");
  s.interrupted = true;
  s.seeds_requested = 100;
  EXPECT_NE(s.OneLine().find("interrupted after 7 of 100 seeds"), std::string::npos);
}

}  // namespace
}  // namespace vsrrt
