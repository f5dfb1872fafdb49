#include <cmath>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "report/writers.hpp"

namespace qavatar_bringup::report {

namespace {

std::string g10(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

// --- CSV: one number per row ---------------------------------------------------------------

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

struct CsvRow {
  std::string section, task, robot, method, run, seed, step, quantity, value, note;
};

void put(std::ostringstream& o, const CsvRow& r) {
  o << csv_cell(r.section) << ',' << csv_cell(r.task) << ',' << csv_cell(r.robot) << ','
    << csv_cell(r.method) << ',' << csv_cell(r.run) << ',' << csv_cell(r.seed) << ','
    << csv_cell(r.step) << ',' << csv_cell(r.quantity) << ',' << csv_cell(r.value) << ','
    << csv_cell(r.note) << '\n';
}

std::string reached_note(const ThresholdTime& t) {
  return t.reached ? "reached" : "not reached by its last step";
}

std::string summary_note(const ThresholdSummary& s) {
  return std::to_string(s.reached) + "/" + std::to_string(s.runs) + " reached" +
         (s.lower_bound() ? "; lower bound" : "");
}

// --- JSON (nlohmann, keys in the order written) ----------------------------------------------

using Json = nlohmann::ordered_json;

// A number with 10 significant digits, as in the CSV; null when not finite or absent.
Json jn(double v) { return std::isfinite(v) ? Json(std::stod(g10(v))) : Json(nullptr); }
Json jn(const std::optional<double>& v) { return v ? jn(*v) : Json(nullptr); }

Json json_time(const std::optional<ThresholdTime>& t) {
  if (!t) return nullptr;
  return {{"step", t->step}, {"reached", t->reached}};
}

Json json_summary(const std::optional<ThresholdSummary>& s) {
  if (!s) return nullptr;
  return {{"mean_steps", jn(s->mean_steps)},
          {"reached", s->reached},
          {"runs", s->runs},
          {"lower_bound", s->lower_bound()}};
}

Json json_paper(const PaperTaskResult& p) {
  return {{"seeds", kPaperSeeds},
          {"steps", kPaperTargetSteps},
          {"steps_to_threshold", {{"qavatar", jn(p.steps_qavatar)}, {"sac", jn(p.steps_sac)}}},
          {"final",
           {{"qavatar", {jn(p.final_qavatar.mean), jn(p.final_qavatar.std)}},
            {"sac", {jn(p.final_sac.mean), jn(p.final_sac.std)}},
            {"ft", {jn(p.final_ft.mean), jn(p.final_ft.std)}}}}};
}

Json json_run(const RunResult& r) {
  return {{"dir", r.run->dir},
          {"name", r.run->name},
          {"seed", r.run->seed},
          {"final_return", jn(r.final_return)},
          {"final_evaluations", r.final_evaluations},
          {"last_step", r.last_step},
          {"steps_to_paper_threshold", json_time(r.paper_time)},
          {"steps_to_relative_threshold", json_time(r.relative_time)},
          {"normalized_final", jn(r.normalized_final)},
          {"alpha_estimates", r.alpha_estimates},
          {"alpha_phase_end", r.alpha_phase_end ? Json(*r.alpha_phase_end) : Json(nullptr)},
          {"snapshot_final", r.snapshot_final ? Json{{"step", r.snapshot_final_step},
                                                     {"mean_return", jn(*r.snapshot_final)},
                                                     {"episodes", r.run->snapshot_episodes}}
                                              : Json(nullptr)}};
}

Json json_curve(const std::vector<CurvePoint>& curve) {
  Json out = Json::array();
  for (const auto& p : curve) {
    out.push_back(
        {{"step", p.step},
         {"mean", jn(p.mean)},
         {"runs", p.runs},
         {"ci", p.has_interval ? Json{jn(p.interval.lo), jn(p.interval.hi)} : Json(nullptr)}});
  }
  return out;
}

Json json_group(const GroupResult& g) {
  Json runs = Json::array();
  for (const auto& r : g.runs) runs.push_back(json_run(r));
  return {{"method", g.method},
          {"task_version", g.task_version ? Json(*g.task_version) : Json(nullptr)},
          {"final_mean", jn(g.final_mean)},
          {"final_std", jn(g.final_std)},
          {"steps_to_paper_threshold", json_summary(g.paper_time)},
          {"steps_to_relative_threshold", json_summary(g.relative_time)},
          {"notes", g.notes},
          {"runs", runs},
          {"curve", json_curve(g.curve)},
          {"snapshot_curve", json_curve(g.snapshot_curve)}};
}

Json json_task(const TaskResult& t, const Analysis& a) {
  Json groups = Json::array();
  for (size_t gi : t.groups) groups.push_back(json_group(a.groups[gi]));
  return {{"task", t.task},
          {"robot", t.robot},
          {"motionless", jn(t.motionless)},
          {"random", jn(t.random)},
          {"paper_threshold", t.paper ? jn(t.paper->threshold) : Json(nullptr)},
          {"relative_threshold", jn(t.relative_threshold)},
          {"best_final_mean", jn(t.best_final)},
          {"best_method", t.best_method},
          {"paper", t.paper ? json_paper(*t.paper) : Json(nullptr)},
          {"groups", groups}};
}

// A task's rows: its baselines, thresholds and best method, and the paper's numbers.
void task_csv(std::ostringstream& o, const TaskResult& t, const AnalysisOptions& options) {
  auto task_row = [&](const std::string& q, double v, const std::string& note) {
    put(o, {"task", t.task, t.robot, "", "", "", "", q, g10(v), note});
  };
  if (t.motionless) task_row("motionless", *t.motionless, "baseline");
  if (t.random) task_row("random", *t.random, "baseline");
  if (t.paper) task_row("paper_threshold", t.paper->threshold, "QAvatar, ICLR 2026");
  task_row("best_final_mean", t.best_final, t.best_method);
  if (t.relative_threshold) {
    task_row("relative_threshold", *t.relative_threshold,
             "motionless + " + g10(options.relative_fraction) + " (best - motionless)");
  }
  if (t.paper) {
    const auto& p = *t.paper;
    auto paper_row = [&](const std::string& m, const std::string& q, double v) {
      put(o, {"paper", t.task, t.robot, m, "", "", "", q, g10(v),
              std::to_string(kPaperSeeds) + " seeds, " + std::to_string(kPaperTargetSteps) +
                  " steps"});
    };
    paper_row("qavatar", "steps_to_paper_threshold", p.steps_qavatar);
    paper_row("sac", "steps_to_paper_threshold", p.steps_sac);
    paper_row("qavatar", "final_mean", p.final_qavatar.mean);
    paper_row("qavatar", "final_std", p.final_qavatar.std);
    paper_row("sac", "final_mean", p.final_sac.mean);
    paper_row("sac", "final_std", p.final_sac.std);
    paper_row("ft", "final_mean", p.final_ft.mean);
    paper_row("ft", "final_std", p.final_ft.std);
  }
}

// A mean curve's rows: its mean and interval at each step.
void curve_csv(std::ostringstream& o, const std::string& section, const GroupResult& g,
               const std::vector<CurvePoint>& curve) {
  for (const auto& c : curve) {
    auto curve_row = [&](const std::string& q, double v) {
      put(o, {section, g.task, g.robot, g.method, "", "", std::to_string(c.step), q, g10(v),
              std::to_string(c.runs) + " runs"});
    };
    curve_row("mean", c.mean);
    if (c.has_interval) {
      curve_row("ci_lo", c.interval.lo);
      curve_row("ci_hi", c.interval.hi);
    }
  }
}

// A group's rows, its runs' and its mean curves'.
void group_csv(std::ostringstream& o, const GroupResult& g, const AnalysisOptions& options) {
  auto group_row = [&](const std::string& q, double v, const std::string& note) {
    put(o, {"group", g.task, g.robot, g.method, "", "", "", q, g10(v), note});
  };
  group_row("runs", static_cast<double>(g.runs.size()), "");
  group_row("final_mean", g.final_mean,
            "mean over runs of the mean of each run's last " +
                std::to_string(options.final_window) + " evaluations");
  group_row("final_std", g.final_std, "sample std (n - 1)");
  if (g.paper_time) {
    group_row("steps_to_paper_threshold", g.paper_time->mean_steps, summary_note(*g.paper_time));
  }
  if (g.relative_time) {
    group_row("steps_to_relative_threshold", g.relative_time->mean_steps,
              summary_note(*g.relative_time));
  }
  for (const auto& r : g.runs) {
    auto run_row = [&](const std::string& q, double v, const std::string& note) {
      put(o, {"run", g.task, g.robot, g.method, r.run->name, std::to_string(r.run->seed), "", q,
              g10(v), note});
    };
    run_row("final_return", r.final_return,
            "mean of the last " + std::to_string(r.final_evaluations) + " evaluations");
    run_row("last_step", static_cast<double>(r.last_step), "");
    if (r.paper_time) {
      run_row("steps_to_paper_threshold", static_cast<double>(r.paper_time->step),
              reached_note(*r.paper_time));
    }
    if (r.relative_time) {
      run_row("steps_to_relative_threshold", static_cast<double>(r.relative_time->step),
              reached_note(*r.relative_time));
    }
    if (r.normalized_final) run_row("normalized_final", *r.normalized_final, "");
    if (r.alpha_estimates > 0) {
      run_row("alpha_phase_end",
              static_cast<double>(r.alpha_phase_end ? *r.alpha_phase_end : r.last_step),
              r.alpha_phase_end ? "first of " + std::to_string(r.alpha_estimates) +
                                      " alpha estimates below " + g10(kAlphaPhaseLevel)
                                : "not reached: no alpha estimate below " + g10(kAlphaPhaseLevel));
    }
  }
  for (const auto& r : g.runs) {
    if (!r.snapshot_final) continue;
    put(o, {"run", g.task, g.robot, g.method, r.run->name, std::to_string(r.run->seed),
            std::to_string(r.snapshot_final_step), "snapshot_final", g10(*r.snapshot_final),
            "last snapshot over " + std::to_string(r.run->snapshot_episodes) + " episodes"});
  }
  curve_csv(o, "curve", g, g.curve);
  curve_csv(o, "snapshot_curve", g, g.snapshot_curve);
}

}  // namespace

std::string render_csv(const Analysis& a) {
  std::ostringstream o;
  o << "section,task,robot,method,run,seed,step,quantity,value,note\n";
  for (const auto& t : a.tasks) {
    task_csv(o, t, a.options);
    for (size_t gi : t.groups) group_csv(o, a.groups[gi], a.options);
  }
  for (const auto& q : a.iqm) {
    std::string tasks;
    for (const auto& t : q.tasks) tasks += (tasks.empty() ? "" : " ") + t;
    auto iqm_row = [&](const std::string& name, double v) {
      put(o, {"iqm", "", "", q.method, "", "", "", name, g10(v), "tasks: " + tasks});
    };
    iqm_row("iqm", q.iqm);
    iqm_row("ci_lo", q.interval.lo);
    iqm_row("ci_hi", q.interval.hi);
    iqm_row("runs", q.runs);
  }
  for (const auto& r : a.improvement) {
    std::string tasks;
    for (const auto& t : r.tasks) tasks += (tasks.empty() ? "" : " ") + t;
    auto poi_row = [&](const std::string& name, double v) {
      put(o, {"improvement", "", "", r.method, "", "", "", name, g10(v),
              "P(" + r.method + " > " + r.other + "); tasks: " + tasks});
    };
    poi_row("probability", r.probability);
    poi_row("ci_lo", r.interval.lo);
    poi_row("ci_hi", r.interval.hi);
  }
  return o.str();
}

std::string render_json(const Analysis& a, const ReportContext& c) {
  const auto& opt = a.options;
  Json tasks = Json::array(), iqm = Json::array();
  for (const auto& t : a.tasks) tasks.push_back(json_task(t, a));
  for (const auto& q : a.iqm) {
    iqm.push_back({{"method", q.method},
                   {"iqm", jn(q.iqm)},
                   {"ci", {jn(q.interval.lo), jn(q.interval.hi)}},
                   {"runs", q.runs},
                   {"tasks", q.tasks}});
  }
  Json improvement = Json::array();
  for (const auto& r : a.improvement) {
    improvement.push_back({{"method", r.method},
                           {"other", r.other},
                           {"probability", jn(r.probability)},
                           {"ci", {jn(r.interval.lo), jn(r.interval.hi)}},
                           {"tasks", r.tasks}});
  }
  Json versions = Json::array();
  for (const auto& v : a.versions) {
    Json tasks_of_versions = Json::array();
    for (size_t gi : v.groups) tasks_of_versions.push_back(a.groups[gi].task);
    versions.push_back({{"task", v.base_task},
                        {"robot", v.robot},
                        {"method", v.method},
                        {"tasks", tasks_of_versions}});
  }
  const Json report = {{"command", c.command},
                       {"baselines", c.baselines.empty() ? Json(nullptr) : Json(c.baselines)},
                       {"options",
                        {{"curve", opt.curve},
                         {"resamples", opt.resamples},
                         {"level", jn(opt.level)},
                         {"seed", opt.seed},
                         {"smoothing_window", opt.smoothing_window},
                         {"final_window", opt.final_window},
                         {"relative_fraction", jn(opt.relative_fraction)},
                         {"split_by", opt.split_by}}},
                       {"tasks", tasks},
                       {"iqm", iqm},
                       {"improvement", improvement},
                       {"versions_compared", versions},
                       {"notes", a.notes}};
  return report.dump(2) + "\n";
}

}  // namespace qavatar_bringup::report
