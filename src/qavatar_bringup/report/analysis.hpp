#pragma once

// What `qavatar report` computes from a set of runs: groups by (task, robot, method), their
// mean curves with bootstrap bands, time to threshold, final returns and the IQM across tasks.
// Rendering (HTML, CSV, JSON) is in writers.hpp; the statistics themselves in stats.hpp.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "report/paper_results.hpp"
#include "report/run_data.hpp"
#include "report/stats.hpp"

namespace qavatar_bringup::report {

struct AnalysisOptions {
  std::string curve = "eval/mean_reward";  // the progress.csv column scored (runs' curve_column)
  int resamples = 5000;                    // bootstrap resamples (curve bands and the IQM interval)
  double level = 0.95;                     // confidence level of every interval
  uint64_t seed = 0;                       // of every bootstrap generator
  int smoothing_window = 3;         // evaluations in the trailing average of time to threshold
  int final_window = 3;             // final return = mean of a run's last this-many evaluations
  double relative_fraction = 0.10;  // relative threshold: motionless + f (best final - motionless)
  // Parameters whose value is appended to the method label (e.g. qavatar.flow_profile), so
  // runs that differ in them are separate groups.
  std::vector<std::string> split_by;
};

struct RunResult {
  const RunData* run = nullptr;
  double final_return = 0.0;  // mean of the last `final_window` evaluations
  int final_evaluations = 0;  // how many were averaged (fewer when the run is shorter)
  int64_t last_step = 0;
  std::optional<ThresholdTime> paper_time;     // at the paper's threshold
  std::optional<ThresholdTime> relative_time;  // at the relative threshold
  std::optional<double> normalized_final;      // (final - motionless) / (best - motionless)
  // The α phase, from alpha.csv: its estimates, and the step of the first one below
  // kAlphaPhaseLevel (unset when none was, or the run has no alpha.csv).
  int64_t alpha_estimates = 0;
  std::optional<int64_t> alpha_phase_end;
  // The last snapshot's evaluation (snapshot_evals.jsonl), unset when the run has none.
  std::optional<double> snapshot_final;
  int64_t snapshot_final_step = 0;
};

// Where the α phase ends: the actor then follows the target's own critic by more than 10 %.
constexpr double kAlphaPhaseLevel = 0.9;

// Time to threshold over a group's runs. When some run never reached it, its last step stands
// in and the mean is a lower bound.
struct ThresholdSummary {
  int runs = 0;
  int reached = 0;
  double mean_steps = 0.0;
  bool lower_bound() const { return reached < runs; }
};

struct GroupResult {
  std::string task, robot, method;  // task_name(); method: qavatar.method plus --split-by values
  std::string base_task;            // the task without its version ("door")
  std::optional<int> task_version;  // its runs' (task.yaml), unset when they recorded none
  std::string color;                // of its curves in every chart
  std::vector<RunResult> runs;
  std::vector<CurvePoint> curve;  // mean over runs at each step, bootstrap band for >= 2
  // The same over the runs' snapshot evaluations (empty when none has snapshot_evals.jsonl).
  std::vector<CurvePoint> snapshot_curve;
  int snapshot_runs = 0;
  int snapshot_episodes = 0;  // of the first run that has them
  double final_mean = 0.0;
  double final_std = 0.0;  // sample std over runs (n - 1); 0 for one run
  std::optional<ThresholdSummary> paper_time, relative_time;
  std::vector<std::string> notes;  // repeated seeds, unequal lengths, differing parameters
};

struct TaskResult {
  std::string task, robot;  // task: task_name(), with the version when the runs recorded it
  std::optional<double> motionless, random;  // from --baselines
  const PaperTaskResult* paper = nullptr;    // the paper's row, when it has one
  double best_final = 0.0;                   // best group final_mean of this task
  std::string best_method;
  std::optional<double> relative_threshold;
  std::vector<size_t> groups;  // indices into Analysis::groups
};

struct IqmResult {
  std::string method;
  double iqm = 0.0;
  Interval interval;
  int runs = 0;
  std::vector<std::string> tasks;  // "door/ur5e", the strata
};

// P(X > Y) of final returns (rliable's probability of improvement) for a QAvatar-family method
// X against another method Y, over the tasks both have runs on (each task a stratum).
struct ImprovementResult {
  std::string method, other;  // X, Y
  double probability = 0.0;
  Interval interval;
  std::vector<std::string> tasks;
};

// One method on one task and robot in two or more task versions: why grids of different
// versions differ. Each group is scored against its own version's motionless score.
struct VersionComparison {
  std::string base_task, robot, method;
  std::vector<size_t> groups;  // indices into Analysis::groups, by version
};

struct Analysis {
  AnalysisOptions options;
  std::vector<TaskResult> tasks;
  std::vector<GroupResult> groups;
  std::vector<IqmResult> iqm;                  // empty without baselines
  std::vector<ImprovementResult> improvement;  // QAvatar-family methods against the others
  std::vector<VersionComparison> versions;     // methods run on several versions of a task
  std::vector<std::string> notes;              // report-wide caveats
};

// The task (of Analysis::tasks) a group belongs to.
const TaskResult& task_of(const Analysis& a, const GroupResult& g);

Analysis analyse(const std::vector<RunData>& runs, const Baselines& baselines,
                 const AnalysisOptions& options);

}  // namespace qavatar_bringup::report
