// The statistics of `qavatar report` against values computed by hand on small inputs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/testing/config_error.hpp"
#include "report/analysis.hpp"
#include "report/run_data.hpp"
#include "report/stats.hpp"
#include "report/writers.hpp"

namespace qr = qavatar_bringup::report;

TEST(ReportStats, TrailingMovingAverageUsesWhatExistsAtTheStart) {
  const auto m = qr::trailing_moving_average({1, 2, 3, 4, 5}, 3);
  const std::vector<double> expected{1.0, 1.5, 2.0, 3.0, 4.0};
  ASSERT_EQ(m.size(), expected.size());
  for (size_t i = 0; i < m.size(); ++i) EXPECT_DOUBLE_EQ(m[i], expected[i]) << i;
}

TEST(ReportStats, TimeToThresholdWithACrossing) {
  // Smoothed over 3: 0, 50, 33.3, 66.7, so 60 is first reached at the 4th evaluation.
  const auto t = qr::time_to_threshold({2000, 4000, 6000, 8000}, {0, 100, 0, 100}, 60.0);
  EXPECT_TRUE(t.reached);
  EXPECT_EQ(t.step, 8000);
  // A single spike of 300 is smoothed to 150 at its own step, so 100 is reached there.
  const auto spike = qr::time_to_threshold({2000, 4000, 6000}, {0, 300, 0}, 100.0);
  EXPECT_TRUE(spike.reached);
  EXPECT_EQ(spike.step, 4000);
}

TEST(ReportStats, TimeToThresholdWithoutACrossingGivesTheBudget) {
  // The raw curve touches 100 once, the smoothed one peaks at 66.7: not reached.
  const auto t = qr::time_to_threshold({2000, 4000, 6000, 8000}, {0, 100, 0, 100}, 90.0);
  EXPECT_FALSE(t.reached);
  EXPECT_EQ(t.step, 8000);
  const auto spike = qr::time_to_threshold({2000, 4000, 6000}, {0, 300, 0}, 200.0);
  EXPECT_FALSE(spike.reached);
  EXPECT_EQ(spike.step, 6000);
}

TEST(ReportStats, InterquartileMeanTrimsWholeValuesLikeScipy) {
  // n = 8: drop 2 from each end, mean of 3, 4, 5, 6.
  EXPECT_DOUBLE_EQ(qr::interquartile_mean({8, 1, 7, 2, 6, 3, 5, 4}), 4.5);
  // n = 5: floor(5/4) = 1 from each end: mean of 2, 3, 10 (a fractional-weight IQM gives 4.8).
  EXPECT_DOUBLE_EQ(qr::interquartile_mean({10, 1, 3, 2, 100}), 5.0);
  // n = 20 (0..19): drop 5 from each end, mean of 5..14.
  std::vector<double> x;
  for (int i = 0; i < 20; ++i) x.push_back(i);
  EXPECT_DOUBLE_EQ(qr::interquartile_mean(x), 9.5);
  // n < 4: nothing is trimmed.
  EXPECT_DOUBLE_EQ(qr::interquartile_mean({1, 2, 9}), 4.0);
}

TEST(ReportStats, QuantileInterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(qr::quantile({4, 1, 3, 2}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(qr::quantile({4, 1, 3, 2}, 0.975), 3.925);
  EXPECT_DOUBLE_EQ(qr::quantile({4, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(qr::quantile({4, 1, 3, 2}, 1.0), 4.0);
}

TEST(ReportStats, DrawIndexIsInRangeAndUniform) {
  std::mt19937_64 rng(7);
  std::vector<int> counts(3);
  for (int i = 0; i < 30000; ++i) ++counts[qr::draw_index(rng, 3)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(qr::draw_index(rng, 1), 0u);
  // The standard fixes mt19937_64's first output for the default seed 5489:
  // 14514284786278117030, which is 30 mod 1000 (far below the rejection limit).
  std::mt19937_64 standard(5489);
  EXPECT_EQ(qr::draw_index(standard, 1000), 30u);
}

TEST(ReportStats, BootstrapOfTwoValuesHasTheHandComputedInterval) {
  // Resample means of {0, 10} are 0, 5, 10 with probabilities 1/4, 1/2, 1/4: the 2.5 % and
  // 97.5 % quantiles of 4000 of them are 0 and 10.
  std::mt19937_64 rng(1);
  const auto ci = qr::bootstrap_mean_ci({0, 10}, 4000, 0.95, rng);
  EXPECT_DOUBLE_EQ(ci.lo, 0.0);
  EXPECT_DOUBLE_EQ(ci.hi, 10.0);
  std::mt19937_64 rng2(1);
  const auto constant = qr::bootstrap_mean_ci({5, 5, 5}, 2000, 0.95, rng2);
  EXPECT_DOUBLE_EQ(constant.lo, 5.0);
  EXPECT_DOUBLE_EQ(constant.hi, 5.0);
}

TEST(ReportStats, BootstrapIsReproducibleUnderASeed) {
  const std::vector<double> v{1, 2, 4, 8, 16};
  std::mt19937_64 a(42), b(42), c(43);
  const auto ia = qr::bootstrap_mean_ci(v, 2000, 0.95, a);
  const auto ib = qr::bootstrap_mean_ci(v, 2000, 0.95, b);
  const auto ic = qr::bootstrap_mean_ci(v, 2000, 0.95, c);
  EXPECT_EQ(ia.lo, ib.lo);
  EXPECT_EQ(ia.hi, ib.hi);
  EXPECT_TRUE(ia.lo != ic.lo || ia.hi != ic.hi);
  // Pinned (not hand-computed): a change of generator, index drawing or order shows here.
  EXPECT_NEAR(ia.lo, 2.0, 1e-9);
  EXPECT_NEAR(ia.hi, 11.2, 1e-9);
  // The sample mean 6.2 lies inside; the extremes of the data bound the interval.
  EXPECT_LT(ia.lo, 6.2);
  EXPECT_GT(ia.hi, 6.2);
  EXPECT_GE(ia.lo, 1.0);
  EXPECT_LE(ia.hi, 16.0);
}

TEST(ReportStats, StratifiedBootstrapResamplesWithinEachTask) {
  // One run per task: every stratified resample is the data itself, IQM of {0, 10} = 5. (An
  // unstratified resample of the pool would also draw {0, 0} and {10, 10}.)
  std::mt19937_64 rng(3);
  const auto one = qr::stratified_bootstrap_iqm_ci({{0}, {10}}, 2000, 0.95, rng);
  EXPECT_DOUBLE_EQ(one.lo, 5.0);
  EXPECT_DOUBLE_EQ(one.hi, 5.0);
  // Constant strata of unequal size: pooled {1, 1, 1, 3, 3}, IQM = mean(1, 1, 3) = 5/3.
  const auto constant = qr::stratified_bootstrap_iqm_ci({{1, 1, 1}, {3, 3}}, 2000, 0.95, rng);
  EXPECT_DOUBLE_EQ(constant.lo, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(constant.hi, 5.0 / 3.0);
  std::mt19937_64 a(9), b(9);
  const std::vector<std::vector<double>> strata{{0.1, 0.5, 0.9}, {0.2, 1.0}};
  const auto ia = qr::stratified_bootstrap_iqm_ci(strata, 2000, 0.95, a);
  const auto ib = qr::stratified_bootstrap_iqm_ci(strata, 2000, 0.95, b);
  EXPECT_EQ(ia.lo, ib.lo);
  EXPECT_EQ(ia.hi, ib.hi);
  EXPECT_LT(ia.lo, ia.hi);
  EXPECT_NEAR(ia.lo, 0.4 / 3.0, 1e-9);  // pinned, as above
  EXPECT_NEAR(ia.hi, 2.8 / 3.0, 1e-9);
}

TEST(ReportStats, ProbabilityOfImprovementIsRliablesPairwiseStatistic) {
  // Task 1: x {1, 2, 3} against y {2, 2}: pairs won 0, 0, 1/2, 1/2, 1, 1 of 6 -> 1/2.
  EXPECT_DOUBLE_EQ(qr::probability_of_improvement({{1, 2, 3}}, {{2, 2}}), 0.5);
  // Task 2: x {5} beats y {1, 4} -> 1; the tasks averaged (not the pooled pairs): 3/4.
  EXPECT_DOUBLE_EQ(qr::probability_of_improvement({{1, 2, 3}, {5}}, {{2, 2}, {1, 4}}), 0.75);
  EXPECT_DOUBLE_EQ(qr::probability_of_improvement({{0}}, {{1}}), 0.0);
  EXPECT_THROW(qr::probability_of_improvement({{1}}, {{1}, {2}}), std::invalid_argument);
  EXPECT_THROW(qr::probability_of_improvement({{1}, {}}, {{1}, {2}}), std::invalid_argument);
}

TEST(ReportStats, ProbabilityOfImprovementIntervalResamplesEachMethodWithinEachTask) {
  std::mt19937_64 rng(4);
  // Every x above every y: every resample gives 1.
  const auto all =
      qr::stratified_bootstrap_poi_ci({{5, 6}, {9}}, {{1, 2}, {3, 4}}, 2000, 0.95, rng);
  EXPECT_DOUBLE_EQ(all.lo, 1.0);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  // One score each per task: resamples are the data, 1/2 for the two tasks.
  const auto one = qr::stratified_bootstrap_poi_ci({{1}, {3}}, {{2}, {2}}, 2000, 0.95, rng);
  EXPECT_DOUBLE_EQ(one.lo, 0.5);
  EXPECT_DOUBLE_EQ(one.hi, 0.5);
  // Overlapping scores: an interval around the point estimate, inside [0, 1], reproducible.
  const std::vector<std::vector<double>> x{{0.2, 0.6, 0.9}}, y{{0.1, 0.5, 0.7}};
  std::mt19937_64 a(9), b(9);
  const auto ia = qr::stratified_bootstrap_poi_ci(x, y, 2000, 0.95, a);
  const auto ib = qr::stratified_bootstrap_poi_ci(x, y, 2000, 0.95, b);
  EXPECT_EQ(ia.lo, ib.lo);
  EXPECT_EQ(ia.hi, ib.hi);
  const double p = qr::probability_of_improvement(x, y);  // 6 of 9 pairs
  EXPECT_DOUBLE_EQ(p, 6.0 / 9.0);
  EXPECT_LT(ia.lo, p);
  EXPECT_GT(ia.hi, p);
  EXPECT_GE(ia.lo, 0.0);
  EXPECT_LE(ia.hi, 1.0);
}

TEST(ReportStats, MeanCurveOfUnequalLengthsUsesTheRunsThatHaveEachStep) {
  const std::vector<qr::Curve> runs{{{2000, 4000, 6000}, {1, 2, 3}}, {{2000, 4000}, {3, 4}}};
  std::mt19937_64 rng(0);
  const auto c = qr::mean_curve(runs, 2000, 0.95, rng);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].step, 2000);
  EXPECT_DOUBLE_EQ(c[0].mean, 2.0);
  EXPECT_EQ(c[0].runs, 2);
  EXPECT_TRUE(c[0].has_interval);
  // Two values 1 and 3: the interval spans them, as in the {0, 10} case.
  EXPECT_DOUBLE_EQ(c[0].interval.lo, 1.0);
  EXPECT_DOUBLE_EQ(c[0].interval.hi, 3.0);
  EXPECT_DOUBLE_EQ(c[1].mean, 3.0);
  EXPECT_EQ(c[2].step, 6000);
  EXPECT_DOUBLE_EQ(c[2].mean, 3.0);
  EXPECT_EQ(c[2].runs, 1);
  EXPECT_FALSE(c[2].has_interval);  // no band from one run
}

TEST(ReportStats, ProgressCsvSkipsEmptyCellsAndRejectsDisorder) {
  const auto cols = qr::parse_progress_csv(
      "time/total_timesteps,eval/mean_reward,train/alpha\n1000,,0.5\n2000,7.5,0.4\n", "t.csv");
  EXPECT_EQ(cols.at("eval/mean_reward").steps, std::vector<int64_t>{2000});
  EXPECT_EQ(cols.at("eval/mean_reward").values, std::vector<double>{7.5});
  EXPECT_EQ(cols.at("train/alpha").steps, (std::vector<int64_t>{1000, 2000}));
  EXPECT_ANY_THROW(qr::parse_progress_csv("s,v\n2000,1\n1000,2\n", "t.csv"));
  EXPECT_ANY_THROW(qr::parse_progress_csv("s,v\n2000\n", "t.csv"));
  for (const char* step : {"-2000", "1500.5", "1e30"}) {
    try {
      qr::parse_progress_csv(std::string("s,v\n") + step + ",1\n", "t.csv");
      ADD_FAILURE() << "step " << step << " accepted";
    } catch (const qavatar_msgs::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("line 2: step '" + std::string(step) +
                                           "' is not a whole number of steps"),
                std::string::npos)
          << e.what();
    }
  }
}

namespace {

std::filesystem::path scratch_root() {
  return std::filesystem::temp_directory_path() / ("report_stats_" + std::to_string(::getpid()));
}

// A run directory of `method` on Door/UR5e with a flat curve and the extra files given.
std::string run_dir(const std::string& name, const std::string& method,
                    const std::map<std::string, std::string>& files) {
  const auto dir = scratch_root() / name;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "config.yaml")
      << "transfer:\n  ros__parameters:\n    task: door\n    robot: ur5e\n    seed: 1\n"
         "    qavatar.method: "
      << method << "\n";
  std::ofstream(dir / "progress.csv") << "time/total_timesteps,eval/mean_reward,train/alpha\n"
                                         "2000,5,0.99\n4000,6,0.95\n6000,7,0.93\n";
  for (const auto& [file, text] : files) {
    if (!text.empty()) std::ofstream(dir / file) << text;
  }
  return dir.string();
}

// A QAvatar run, its progress rows' train/alpha all above 0.9 (their averages hide the
// estimate below it) and alpha.csv's estimates as given.
std::string alpha_run(const std::string& name, const std::string& alpha_csv,
                      const std::string& task_yaml) {
  return run_dir(name, "qavatar", {{"alpha.csv", alpha_csv}, {"task.yaml", task_yaml}});
}

using qavatar_msgs::testing::config_error;

}  // namespace

TEST(ReportStats, TheAlphaPhaseEndsAtTheFirstEstimateBelowNinetyPercent) {
  const std::string header = "time/total_timesteps,alpha_estimates,alpha,eps_td,eps_cd\n";
  const qr::RunData ends = qr::load_run(alpha_run(
      "ends",
      header + "1000,1,0.99,1,0.01\n3000,2,0.95,1,0.05\n5000,3,0.89,1,0.12\n5000,4,0.97,1,0.03\n",
      "task: door\nrobot: ur5e\ntask_version: 3\n"));
  const qr::RunData stays = qr::load_run(
      alpha_run("stays", header + "1000,1,0.99,1,0.01\n3000,2,0.95,1,0.05\n", "task_version: 3\n"));
  const qr::RunData none = qr::load_run(alpha_run("none", "", "task_version: 3\n"));
  EXPECT_EQ(ends.task_version, std::optional<int>(3));
  const qr::Analysis a = qr::analyse({ends, stays, none}, {}, qr::AnalysisOptions{});
  ASSERT_EQ(a.groups.size(), 1u);
  const auto& runs = a.groups[0].runs;
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].alpha_estimates, 4);  // a repeated step (two updates, one transition) kept
  EXPECT_EQ(runs[0].alpha_phase_end, std::optional<int64_t>(5000));
  EXPECT_EQ(runs[1].alpha_estimates, 2);
  EXPECT_FALSE(runs[1].alpha_phase_end.has_value());
  EXPECT_EQ(runs[2].alpha_estimates, 0);
  EXPECT_FALSE(runs[2].alpha_phase_end.has_value());
  EXPECT_THROW(qr::load_run(alpha_run("bad", "", "task_version: three\n")),
               qavatar_msgs::ConfigError);
  std::filesystem::remove_all(scratch_root());
}

TEST(ReportStats, EachTaskVersionIsATaskScoredByItsOwnBaselines) {
  const qr::RunData v2 = qr::load_run(alpha_run("v2", "", "task_version: 2\n"));
  const qr::RunData v3 = qr::load_run(alpha_run("v3", "", "task_version: 3\n"));
  const qr::RunData unknown = qr::load_run(alpha_run("unknown", "", ""));
  qr::Baselines both;
  both[{"door", "ur5e", 2}].motionless = 5.8;
  both[{"door", "ur5e", 3}].motionless = 4.9;
  const qr::Analysis a = qr::analyse({v2, v3, unknown}, both, qr::AnalysisOptions{});
  ASSERT_EQ(a.tasks.size(), 3u);
  EXPECT_EQ(a.tasks[0].task, "door v2");
  EXPECT_EQ(a.tasks[0].motionless, std::optional<double>(5.8));
  EXPECT_EQ(a.tasks[1].task, "door v3");
  EXPECT_EQ(a.tasks[1].motionless, std::optional<double>(4.9));
  EXPECT_EQ(a.tasks[2].task, "door");
  EXPECT_FALSE(a.tasks[2].motionless.has_value()) << "two versions given: which one is unknown";
  // One version given: a run without task.yaml is scored by it, and the report says so.
  qr::Baselines one;
  one[{"door", "ur5e", 2}].motionless = 5.8;
  const qr::Analysis b = qr::analyse({unknown}, one, qr::AnalysisOptions{});
  EXPECT_EQ(b.tasks[0].motionless, std::optional<double>(5.8));
  bool said = false;
  for (const auto& n : b.notes) said = said || n.find("scored against version 2") != n.npos;
  EXPECT_TRUE(said);
  std::filesystem::remove_all(scratch_root());
}

TEST(ReportStats, SnapshotEvaluationsAreACurveOfTheirOwn) {
  auto line = [](int steps, double mean_return, int episodes = 20) {
    return "{\"steps\":" + std::to_string(steps) +
           ",\"policy\":\"p\",\"episodes\":" + std::to_string(episodes) +
           ",\"mean_return\":" + std::to_string(mean_return) + "}\n";
  };
  const qr::RunData a = qr::load_run(
      run_dir("snap_a", "sac", {{"snapshot_evals.jsonl", line(2000, 10) + line(4000, 30)}}));
  const qr::RunData b = qr::load_run(
      run_dir("snap_b", "sac", {{"snapshot_evals.jsonl", line(2000, 20) + "\n" + line(4000, 50)}}));
  const qr::RunData none = qr::load_run(run_dir("snap_none", "sac", {}));
  EXPECT_EQ(a.snapshots.steps, (std::vector<int64_t>{2000, 4000}));
  EXPECT_EQ(a.snapshot_episodes, 20);
  EXPECT_TRUE(none.snapshots.steps.empty());
  const std::vector<qr::RunData> runs = {a, b, none};  // the analysis points into them
  const qr::Analysis an = qr::analyse(runs, {}, qr::AnalysisOptions{});
  ASSERT_EQ(an.groups.size(), 1u);
  const auto& g = an.groups[0];
  EXPECT_EQ(g.snapshot_runs, 2) << "the run without snapshots is not in their curve";
  ASSERT_EQ(g.snapshot_curve.size(), 2u);
  EXPECT_DOUBLE_EQ(g.snapshot_curve[0].mean, 15.0);
  EXPECT_DOUBLE_EQ(g.snapshot_curve[1].mean, 40.0);
  EXPECT_EQ(g.snapshot_curve[1].runs, 2);
  EXPECT_DOUBLE_EQ(g.curve[0].mean, 5.0) << "the evaluation curve is unchanged by them";
  EXPECT_EQ(g.runs[0].snapshot_final, std::optional<double>(30.0));
  EXPECT_EQ(g.runs[0].snapshot_final_step, 4000);
  EXPECT_FALSE(g.runs[2].snapshot_final.has_value());
  const std::string html = qr::render_html(an, {});
  EXPECT_NE(html.find("Snapshots: door / ur5e (each saved agent over 20 deterministic"),
            std::string::npos);
  EXPECT_NE(html.find("<th>last snapshot</th>"), std::string::npos);
  EXPECT_NE(html.find("40.0 ± 14.1 (2 runs)"), std::string::npos) << "the group's last snapshots";
  EXPECT_NE(qr::render_csv(an).find("snapshot_curve,door,ur5e,sac,,,4000,mean,40,2 runs"),
            std::string::npos);

  qr::RunData r;
  EXPECT_NE(config_error([&] {
              qr::parse_snapshot_evals(line(2000, 1) + "{\"steps\":4000}\n", "s.jsonl", r);
            }).find("'s.jsonl' line 2: expected a JSON object with integer \"steps\""),
            std::string::npos);
  EXPECT_NE(config_error([&] {
              qr::parse_snapshot_evals("not json\n", "s.jsonl", r);
            }).find("line 1: expected a JSON object"),
            std::string::npos);
  EXPECT_NE(config_error([&] {
              qr::parse_snapshot_evals(line(4000, 1) + line(2000, 1), "s.jsonl", r);
            }).find("line 2: step 2000 does not follow step 4000"),
            std::string::npos);
  EXPECT_NE(config_error([&] {
              qr::parse_snapshot_evals(line(2000, 1) + line(4000, 1, 5), "s.jsonl", r);
            }).find("line 2: 5 episodes where the lines before have 20"),
            std::string::npos);
  std::filesystem::remove_all(scratch_root());
}

TEST(ReportStats, AMethodOnTwoTaskVersionsIsComparedAboveEachVersionsMotionlessScore) {
  const qr::RunData v2 =
      qr::load_run(run_dir("sac_v2", "sac", {{"task.yaml", "task_version: 2\n"}}));
  const qr::RunData v3 =
      qr::load_run(run_dir("sac_v3", "sac", {{"task.yaml", "task_version: 3\n"}}));
  const qr::RunData q3 = qr::load_run(alpha_run("qavatar_v3", "", "task_version: 3\n"));
  const qr::RunData unversioned = qr::load_run(run_dir("sac_unversioned", "sac", {}));
  qr::Baselines both;
  both[{"door", "ur5e", 2}].motionless = 1.0;
  both[{"door", "ur5e", 3}].motionless = 4.0;
  const std::vector<qr::RunData> runs = {v3, q3, v2, unversioned};  // the analysis points into them
  const qr::Analysis a = qr::analyse(runs, both, qr::AnalysisOptions{});
  ASSERT_EQ(a.versions.size(), 1u) << "QAvatar ran on one version, and an unversioned run is none";
  const auto& c = a.versions[0];
  EXPECT_EQ(c.method, "sac");
  EXPECT_EQ(c.base_task, "door");
  ASSERT_EQ(c.groups.size(), 2u);
  EXPECT_EQ(a.groups[c.groups[0]].task, "door v2") << "by version";
  EXPECT_EQ(a.groups[c.groups[1]].task, "door v3");
  const std::string html = qr::render_html(a, {});
  EXPECT_NE(html.find("sac on door / ur5e by task version"), std::string::npos);
  // Final return 6 (the last three evaluations' mean) above motionless 1 and 4.
  EXPECT_NE(html.find("<td class=l>version 2</td><td>1.0</td><td>1</td><td>> 6000 (0/1 "
                      "reached)</td><td>6.0 ± 0.0</td><td>5.0</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td class=l>version 3</td><td>4.0</td><td>1</td><td>> 6000 (0/1 "
                      "reached)</td><td>6.0 ± 0.0</td><td>2.0</td>"),
            std::string::npos);
  EXPECT_NE(qr::render_json(a, {}).find("\"versions_compared\""), std::string::npos);
  // Without baselines the table stays and the chart is left out, said so.
  const std::vector<qr::RunData> two = {v2, v3};
  const qr::Analysis bare = qr::analyse(two, {}, qr::AnalysisOptions{});
  EXPECT_NE(qr::render_html(bare, {}).find("No chart: no version of it has a motionless score"),
            std::string::npos);
  std::filesystem::remove_all(scratch_root());
}

TEST(ReportStats, AnotherColumnCanBeTheScoredCurve) {
  // The evaluations never reach 90; the training episodes' returns do from the first row.
  const std::string dir = run_dir("rollout", "sac", {});
  std::ofstream(std::filesystem::path(dir) / "progress.csv")
      << "time/total_timesteps,eval/mean_reward,rollout/ep_rew_mean\n"
         "2000,5,100\n4000,6,110\n6000,7,120\n";
  const std::vector<qr::RunData> by_eval = {qr::load_run(dir)};
  const std::vector<qr::RunData> by_rollout = {qr::load_run(dir, "rollout/ep_rew_mean")};
  qr::AnalysisOptions options;
  const qr::Analysis e = qr::analyse(by_eval, {}, options);
  options.curve = "rollout/ep_rew_mean";
  const qr::Analysis r = qr::analyse(by_rollout, {}, options);
  ASSERT_TRUE(e.groups[0].runs[0].paper_time.has_value());
  EXPECT_FALSE(e.groups[0].runs[0].paper_time->reached);
  ASSERT_TRUE(r.groups[0].runs[0].paper_time.has_value());
  EXPECT_TRUE(r.groups[0].runs[0].paper_time->reached);
  EXPECT_EQ(r.groups[0].runs[0].paper_time->step, 2000);
  EXPECT_DOUBLE_EQ(r.groups[0].runs[0].final_return, 110.0);
  EXPECT_NE(qr::render_html(r, {}).find("Learning curves: door / ur5e (rollout/ep_rew_mean"),
            std::string::npos);
  EXPECT_NE(config_error([&] {
              qr::load_run(dir, "train/nope");
            }).find("progress.csv' has no train/nope values"),
            std::string::npos);
  std::filesystem::remove_all(scratch_root());
}
