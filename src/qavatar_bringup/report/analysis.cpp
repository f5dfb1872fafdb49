#include "report/analysis.hpp"

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>

#include "report/svg_plot.hpp"

namespace qavatar_bringup::report {

namespace {

// Parameters that differ between the runs of one group by design.
const std::set<std::string> kPerRunParameters = {"seed", "out", "resume", "threads", "source"};

// One generator per purpose and index, so a band does not change when another group is added.
std::mt19937_64 generator(uint64_t seed, uint64_t purpose, uint64_t index) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                    static_cast<uint32_t>(purpose), static_cast<uint32_t>(index)};
  return std::mt19937_64(seq);
}

std::string method_label(const RunData& run, const AnalysisOptions& options) {
  std::string label = run.method;
  for (const auto& key : options.split_by) {
    // A run without the key (SAC has no flow profile) keeps its plain method name.
    const auto it = run.parameters.find(key);
    if (it != run.parameters.end()) label += " " + key + "=" + it->second;
  }
  return label;
}

RunResult run_result(const RunData& run, const AnalysisOptions& options) {
  RunResult r;
  r.run = &run;
  const Series& eval = run.curve();
  const size_t n = eval.values.size();
  const size_t k = std::min<size_t>(n, options.final_window);
  r.final_evaluations = static_cast<int>(k);
  r.final_return = mean(std::vector<double>(eval.values.end() - k, eval.values.end()));
  r.last_step = eval.steps.back();
  if (const auto it = run.alpha_estimates.find("alpha"); it != run.alpha_estimates.end()) {
    const Series& alpha = it->second;
    r.alpha_estimates = static_cast<int64_t>(alpha.values.size());
    for (size_t i = 0; i < alpha.values.size() && !r.alpha_phase_end; ++i) {
      if (alpha.values[i] < kAlphaPhaseLevel) r.alpha_phase_end = alpha.steps[i];
    }
  }
  if (!run.snapshots.steps.empty()) {
    r.snapshot_final = run.snapshots.values.back();
    r.snapshot_final_step = run.snapshots.steps.back();
  }
  return r;
}

ThresholdSummary summarise(const std::vector<ThresholdTime>& times) {
  ThresholdSummary s;
  std::vector<double> steps;
  for (const auto& t : times) {
    ++s.runs;
    s.reached += t.reached ? 1 : 0;
    steps.push_back(static_cast<double>(t.step));
  }
  s.mean_steps = mean(steps);
  return s;
}

void describe_group(GroupResult& g) {
  std::map<int64_t, int> seeds;
  std::set<int64_t> lengths;
  for (const auto& r : g.runs) {
    ++seeds[r.run->seed];
    lengths.insert(r.last_step);
  }
  for (const auto& [seed, count] : seeds) {
    if (count > 1) {
      g.notes.push_back("seed " + std::to_string(seed) + " appears in " + std::to_string(count) +
                        " runs: they are averaged as separate runs");
    }
  }
  if (lengths.size() > 1) {
    std::ostringstream o;
    o << "runs end at different steps (";
    for (const auto& r : g.runs)
      o << r.run->name << ": " << r.last_step << (&r == &g.runs.back() ? "" : ", ");
    o << "); at each step the mean and band use the runs that have it";
    g.notes.push_back(o.str());
  }
  std::map<std::string, std::set<std::string>> values;
  std::set<std::string> keys;
  for (const auto& r : g.runs) {
    for (const auto& [k, v] : r.run->parameters) keys.insert(k);
  }
  for (const auto& k : keys) {
    if (kPerRunParameters.count(k)) continue;
    for (const auto& r : g.runs) {
      const auto it = r.run->parameters.find(k);
      values[k].insert(it == r.run->parameters.end() ? "(unset)" : it->second);
    }
  }
  for (const auto& [k, vs] : values) {
    if (vs.size() < 2) continue;
    std::string list;
    for (const auto& v : vs) list += (list.empty() ? "" : ", ") + v;
    g.notes.push_back("runs differ in " + k + " (" + list + "); use --split-by " + k +
                      " to separate them");
  }
}

// The runs grouped by (task, robot, method), each task listing its groups; colours by method.
void group_runs(const std::vector<RunData>& runs, const Baselines& baselines,
                const AnalysisOptions& options, Analysis& a) {
  std::map<std::tuple<std::string, std::string, std::string>, size_t> group_index;
  std::map<std::pair<std::string, std::string>, size_t> task_index;
  std::map<std::string, std::string> colors;
  for (const auto& run : runs) {
    const std::string method = method_label(run, options);
    const std::string task = task_name(run);
    const auto task_key = std::make_pair(task, run.robot);
    if (!task_index.count(task_key)) {
      task_index[task_key] = a.tasks.size();
      TaskResult t;
      t.task = task;
      t.robot = run.robot;
      t.paper = paper_result(run.task, run.robot);
      int assumed = -1;
      if (const Baseline* b = find_baseline(baselines, run, &assumed)) {
        t.motionless = b->motionless;
        t.random = b->random;
        if (assumed >= 0) {
          a.notes.push_back(task + "/" + run.robot +
                            ": its runs did not record a task version "
                            "(no task.yaml); scored against version " +
                            std::to_string(assumed) + "'s baselines, the only version given");
        }
      }
      a.tasks.push_back(t);
    }
    const auto key = std::make_tuple(task, run.robot, method);
    if (!group_index.count(key)) {
      group_index[key] = a.groups.size();
      GroupResult g;
      g.task = task;
      g.robot = run.robot;
      g.method = method;
      g.base_task = run.task;
      g.task_version = run.task_version;
      if (!colors.count(method)) {
        colors[method] = palette_color(colors.size());
      }
      g.color = colors[method];
      a.tasks[task_index[task_key]].groups.push_back(a.groups.size());
      a.groups.push_back(g);
    }
    a.groups[group_index[key]].runs.push_back(run_result(run, options));
  }
}

// Each group's mean curve with its interval, and its final return.
void summarise_groups(const AnalysisOptions& options, Analysis& a) {
  for (size_t gi = 0; gi < a.groups.size(); ++gi) {
    GroupResult& g = a.groups[gi];
    std::vector<Curve> curves, snapshots;
    std::vector<double> finals;
    for (const auto& r : g.runs) {
      curves.push_back({r.run->curve().steps, r.run->curve().values});
      finals.push_back(r.final_return);
      if (r.run->snapshots.steps.empty()) continue;
      snapshots.push_back({r.run->snapshots.steps, r.run->snapshots.values});
      if (g.snapshot_episodes == 0) g.snapshot_episodes = r.run->snapshot_episodes;
    }
    auto rng = generator(options.seed, 1, gi);
    g.curve = mean_curve(curves, options.resamples, options.level, rng);
    g.snapshot_runs = static_cast<int>(snapshots.size());
    if (!snapshots.empty()) {
      auto snapshot_rng = generator(options.seed, 4, gi);
      g.snapshot_curve = mean_curve(snapshots, options.resamples, options.level, snapshot_rng);
    }
    g.final_mean = mean(finals);
    g.final_std = sample_std(finals);
    describe_group(g);
  }
}

// A task's best method, its relative threshold, and each run's times to both thresholds and
// normalised score.
void score_task(const AnalysisOptions& options, TaskResult& t, Analysis& a) {
  bool first = true;
  for (size_t gi : t.groups) {
    if (first || a.groups[gi].final_mean > t.best_final) {
      t.best_final = a.groups[gi].final_mean;
      t.best_method = a.groups[gi].method;
      first = false;
    }
  }
  if (t.motionless && t.best_final > *t.motionless) {
    t.relative_threshold =
        *t.motionless + options.relative_fraction * (t.best_final - *t.motionless);
  }
  for (size_t gi : t.groups) {
    GroupResult& g = a.groups[gi];
    std::vector<ThresholdTime> paper_times, relative_times;
    for (auto& r : g.runs) {
      const Series& e = r.run->curve();
      if (t.paper) {
        r.paper_time =
            time_to_threshold(e.steps, e.values, t.paper->threshold, options.smoothing_window);
        paper_times.push_back(*r.paper_time);
      }
      if (t.relative_threshold) {
        r.relative_time =
            time_to_threshold(e.steps, e.values, *t.relative_threshold, options.smoothing_window);
        relative_times.push_back(*r.relative_time);
        r.normalized_final = (r.final_return - *t.motionless) / (t.best_final - *t.motionless);
      }
    }
    if (!paper_times.empty()) g.paper_time = summarise(paper_times);
    if (!relative_times.empty()) g.relative_time = summarise(relative_times);
  }
  if (!t.motionless) {
    a.notes.push_back(t.task + "/" + t.robot +
                      ": no motionless score (--baselines), so no relative threshold, no "
                      "normalised score and no IQM for it");
  } else if (!t.relative_threshold) {
    a.notes.push_back(t.task + "/" + t.robot +
                      ": no method's final return is above the motionless score, so it "
                      "cannot be normalised and is left out of the IQM");
  }
}

// IQM per method over the tasks it has normalised runs on; each task is a stratum.
void iqm_by_method(const AnalysisOptions& options, Analysis& a) {
  std::map<std::string, std::vector<std::pair<std::string, std::vector<double>>>> strata;
  for (const auto& g : a.groups) {
    std::vector<double> scores;
    for (const auto& r : g.runs) {
      if (r.normalized_final) scores.push_back(*r.normalized_final);
    }
    if (!scores.empty()) strata[g.method].push_back({g.task + "/" + g.robot, scores});
  }
  uint64_t index = 0;
  for (const auto& [method, by_task] : strata) {
    IqmResult q;
    q.method = method;
    std::vector<double> pooled;
    std::vector<std::vector<double>> s;
    for (const auto& [task, scores] : by_task) {
      q.tasks.push_back(task);
      s.push_back(scores);
      pooled.insert(pooled.end(), scores.begin(), scores.end());
    }
    q.runs = static_cast<int>(pooled.size());
    q.iqm = interquartile_mean(pooled);
    auto rng = generator(options.seed, 2, index++);
    q.interval = stratified_bootstrap_iqm_ci(s, options.resamples, options.level, rng);
    a.iqm.push_back(q);
  }
}

// P(X > Y) for each QAvatar-family method X (its name contains "qavatar") against each other
// method Y, on the final returns of the tasks both ran (the comparison is within a task, so
// normalising would not change it and baselines are not needed).
void improvement_by_pair(const AnalysisOptions& options, Analysis& a) {
  std::map<std::string, std::map<std::string, std::vector<double>>> finals;  // method, task
  for (const auto& g : a.groups) {
    auto& scores = finals[g.method][g.task + "/" + g.robot];
    for (const auto& r : g.runs) scores.push_back(r.final_return);
  }
  uint64_t index = 0;
  for (const auto& [method, by_task] : finals) {
    if (method.find("qavatar") == std::string::npos) continue;
    for (const auto& [other, other_by_task] : finals) {
      if (other.find("qavatar") != std::string::npos) continue;
      ImprovementResult r;
      r.method = method;
      r.other = other;
      std::vector<std::vector<double>> x, y;
      for (const auto& [task, scores] : by_task) {
        const auto it = other_by_task.find(task);
        if (it == other_by_task.end() || scores.empty() || it->second.empty()) continue;
        r.tasks.push_back(task);
        x.push_back(scores);
        y.push_back(it->second);
      }
      if (x.empty()) continue;
      r.probability = probability_of_improvement(x, y);
      auto rng = generator(options.seed, 3, index++);
      r.interval = stratified_bootstrap_poi_ci(x, y, options.resamples, options.level, rng);
      a.improvement.push_back(r);
    }
  }
}

// Each method that has groups on two or more recorded versions of one task and robot.
void compare_versions(Analysis& a) {
  std::map<std::tuple<std::string, std::string, std::string>, std::map<int, size_t>> by_version;
  for (size_t gi = 0; gi < a.groups.size(); ++gi) {
    const GroupResult& g = a.groups[gi];
    if (g.task_version) by_version[{g.base_task, g.robot, g.method}][*g.task_version] = gi;
  }
  for (const auto& [key, groups] : by_version) {
    if (groups.size() < 2) continue;
    VersionComparison c{std::get<0>(key), std::get<1>(key), std::get<2>(key), {}};
    for (const auto& [version, gi] : groups) c.groups.push_back(gi);
    a.versions.push_back(c);
  }
}

}  // namespace

const TaskResult& task_of(const Analysis& a, const GroupResult& g) {
  for (const auto& t : a.tasks) {
    if (t.task == g.task && t.robot == g.robot) return t;
  }
  throw std::logic_error("group " + g.task + "/" + g.robot + " has no task");
}

Analysis analyse(const std::vector<RunData>& runs, const Baselines& baselines,
                 const AnalysisOptions& options) {
  Analysis a;
  a.options = options;
  group_runs(runs, baselines, options, a);
  summarise_groups(options, a);
  for (auto& t : a.tasks) score_task(options, t, a);
  iqm_by_method(options, a);
  improvement_by_pair(options, a);
  compare_versions(a);
  return a;
}

}  // namespace qavatar_bringup::report
