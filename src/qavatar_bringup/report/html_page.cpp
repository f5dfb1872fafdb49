#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "report/svg_plot.hpp"
#include "report/writers.hpp"

namespace qavatar_bringup::report {

std::string format_number(double v, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, v);
  return buf;
}

std::string format_time(const ThresholdTime& t) {
  return (t.reached ? "" : "> ") + std::to_string(t.step);
}

std::string format_summary(const ThresholdSummary& s) {
  return (s.lower_bound() ? "> " : "") + format_number(s.mean_steps, 0) + " (" +
         std::to_string(s.reached) + "/" + std::to_string(s.runs) + " reached)";
}

namespace {

std::string esc(const std::string& s) { return escape_xml(s); }

std::string task_title(const TaskResult& t) { return t.task + " / " + t.robot; }

// Which of a run's curves a chart draws: the in-training evaluations or the snapshots'.
enum class CurveKind { kEvaluation, kSnapshots };

const Series& run_curve(const RunData& run, CurveKind kind) {
  return kind == CurveKind::kEvaluation ? run.curve() : run.snapshots;
}

// A group's runs (thin), its mean (thick) and band, each value minus `offset`.
void add_group_curves(PlotSpec& p, const GroupResult& g, CurveKind kind, const std::string& color,
                      const std::string& label, double offset) {
  for (const auto& r : g.runs) {
    const Series& c = run_curve(*r.run, kind);
    if (c.steps.empty()) continue;
    PlotSeries s;
    s.color = color;
    s.width_px = 1.0;
    s.opacity = 0.35;
    for (size_t i = 0; i < c.steps.size(); ++i) {
      s.x.push_back(static_cast<double>(c.steps[i]));
      s.y.push_back(c.values[i] - offset);
    }
    p.series.push_back(s);
  }
  const auto& curve = kind == CurveKind::kEvaluation ? g.curve : g.snapshot_curve;
  const int runs =
      kind == CurveKind::kEvaluation ? static_cast<int>(g.runs.size()) : g.snapshot_runs;
  PlotSeries m;
  m.label = label + " mean (" + std::to_string(runs) + " runs)";
  m.color = color;
  m.width_px = 2.5;
  PlotBand b;
  b.label = label + " band (>= 2 runs)";
  b.color = color;
  for (const auto& c : curve) {
    m.x.push_back(static_cast<double>(c.step));
    m.y.push_back(c.mean - offset);
    b.x.push_back(static_cast<double>(c.step));
    b.lo.push_back(c.has_interval ? c.interval.lo - offset : std::nan(""));
    b.hi.push_back(c.has_interval ? c.interval.hi - offset : std::nan(""));
  }
  p.series.push_back(m);
  p.bands.push_back(b);
}

// What the scored curve is, in the charts' titles.
std::string curve_name(const Analysis& a) {
  return a.options.curve == "eval/mean_reward" ? "evaluation return" : a.options.curve;
}

bool has_snapshots(const Analysis& a, const TaskResult& t) {
  for (size_t gi : t.groups) {
    if (a.groups[gi].snapshot_runs > 0) return true;
  }
  return false;
}

std::string learning_curve_svg(const Analysis& a, const TaskResult& t, CurveKind kind) {
  PlotSpec p;
  const std::string band =
      ", mean over runs, " + format_number(a.options.level * 100, 0) + " % bootstrap band)";
  p.x_label = "target-domain steps";
  if (kind == CurveKind::kEvaluation) {
    p.title = "Learning curves: " + task_title(t) + " (" + curve_name(a) + band;
    p.y_label = a.options.curve;
  } else {
    int episodes = 0;
    for (size_t gi : t.groups) episodes = std::max(episodes, a.groups[gi].snapshot_episodes);
    p.title = "Snapshots: " + task_title(t) + " (each saved agent over " +
              std::to_string(episodes) + " deterministic episodes" + band;
    p.y_label = "snapshot mean return";
  }
  for (size_t gi : t.groups) {
    const GroupResult& g = a.groups[gi];
    if (kind == CurveKind::kSnapshots && g.snapshot_runs == 0) continue;
    add_group_curves(p, g, kind, g.color, g.method, 0.0);
  }
  if (t.motionless)
    p.references.push_back(
        {"motionless " + format_number(*t.motionless), "#666666", *t.motionless, "6,4"});
  if (t.random)
    p.references.push_back({"random " + format_number(*t.random), "#a0522d", *t.random, "2,3"});
  if (t.paper)
    p.references.push_back({"paper threshold " + format_number(t.paper->threshold, 0), "#000000",
                            t.paper->threshold, "10,3,2,3"});
  if (t.relative_threshold)
    p.references.push_back({"relative threshold " + format_number(*t.relative_threshold), "#9467bd",
                            *t.relative_threshold, "1,3"});
  return render_svg(p);
}

// The QAvatar-family runs of a task: those that logged train/alpha.
std::vector<const RunResult*> alpha_runs(const Analysis& a, const TaskResult& t) {
  std::vector<const RunResult*> out;
  for (size_t gi : t.groups) {
    for (const auto& r : a.groups[gi].runs) {
      if (r.run->has_alpha()) out.push_back(&r);
    }
  }
  return out;
}

PlotSeries column_series(const RunData& run, const std::string& column, const std::string& label,
                         const std::string& color, const std::string& dash) {
  PlotSeries s;
  s.label = label;
  s.color = color;
  s.dash = dash;
  if (const Series* c = run.column(column)) {
    for (size_t i = 0; i < c->steps.size(); ++i) {
      s.x.push_back(static_cast<double>(c->steps[i]));
      s.y.push_back(c->values[i]);
    }
  }
  return s;
}

// Per run: how long the actor followed the source critic almost alone, from the estimates
// themselves (the plot's progress rows average them over each log interval).
std::string alpha_phase_table(const std::vector<const RunResult*>& runs) {
  std::ostringstream o;
  o << "<table><tr><th class=l>run</th><th>α estimates</th><th>first estimate below "
    << format_number(kAlphaPhaseLevel, 1) << " at step</th></tr>\n";
  for (const RunResult* r : runs) {
    o << "<tr><td class=l>" << esc(r->run->name) << " (seed " << r->run->seed << ")</td><td>";
    if (r->alpha_estimates == 0) {
      o << "—</td><td>— (no alpha.csv)</td></tr>\n";
      continue;
    }
    o << r->alpha_estimates << "</td><td>"
      << (r->alpha_phase_end ? std::to_string(*r->alpha_phase_end)
                             : "not below by step " + std::to_string(r->last_step))
      << "</td></tr>\n";
  }
  o << "</table>\n";
  return o.str();
}

std::string alpha_svgs(const Analysis& a, const TaskResult& t) {
  const auto runs = alpha_runs(a, t);
  if (runs.empty()) return "";
  PlotSpec alpha, eps;
  alpha.title = "α(t), weight of the source critic: " + task_title(t);
  alpha.x_label = eps.x_label = "target-domain steps";
  alpha.y_label = "train/alpha";
  eps.title = "Bellman errors ε_td (solid) and ε_cd (dashed), log scale: " + task_title(t);
  eps.y_label = "mean |TD error|";
  eps.log_y = true;
  alpha.height_px = eps.height_px = 320;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunData& run = *runs[i]->run;
    const std::string color = palette_color(i);
    alpha.series.push_back(column_series(run, "train/alpha", run.name, color, ""));
    eps.series.push_back(column_series(run, "train/eps_td", run.name + " ε_td", color, ""));
    eps.series.push_back(column_series(run, "train/eps_cd", run.name + " ε_cd", color, "6,3"));
  }
  return "<figure>" + render_svg(alpha) + "</figure>\n<figure>" + render_svg(eps) + "</figure>\n" +
         alpha_phase_table(runs);
}

}  // namespace

const char* const kPageStyle =
    R"(body{font-family:sans-serif;max-width:1140px;margin:16px auto;color:#222}
table{border-collapse:collapse;margin:8px 0 16px}td,th{border:1px solid #ccc;padding:3px 8px;
text-align:right}th{background:#f2f2f2}td.l,th.l{text-align:left}figure{margin:8px 0}
.note{color:#8a4b00}code{background:#f4f4f4;padding:0 3px}dt{font-weight:bold;margin-top:6px})";

namespace {

void runs_table(std::ostringstream& o, const Analysis& a) {
  o << "<h2>Runs</h2>\n<table><tr><th class=l>run directory</th><th class=l>task</th>"
       "<th class=l>robot</th><th class=l>method</th><th>seed</th><th>evaluations</th>"
       "<th>last step</th></tr>\n";
  for (const auto& g : a.groups) {
    for (const auto& r : g.runs) {
      o << "<tr><td class=l>" << esc(r.run->dir) << "</td><td class=l>" << esc(g.task)
        << "</td><td class=l>" << esc(g.robot) << "</td><td class=l>" << esc(g.method)
        << "</td><td>" << r.run->seed << "</td><td>" << r.run->curve().steps.size() << "</td><td>"
        << r.last_step << "</td></tr>\n";
    }
  }
  o << "</table>\n";
  for (const auto& g : a.groups) {
    for (const auto& n : g.notes) {
      o << "<p class=note>" << esc(g.task + "/" + g.robot + " " + g.method) << ": " << esc(n)
        << ".</p>\n";
    }
  }
  for (const auto& n : a.notes) o << "<p class=note>" << esc(n) << ".</p>\n";
}

// The runs' last snapshot evaluations, as "mean ± std (n runs)", or "—".
std::string snapshot_summary(const GroupResult& g) {
  std::vector<double> finals;
  for (const auto& r : g.runs) {
    if (r.snapshot_final) finals.push_back(*r.snapshot_final);
  }
  if (finals.empty()) return "—";
  return format_number(mean(finals)) + " ± " + format_number(sample_std(finals)) + " (" +
         std::to_string(finals.size()) + " runs)";
}

void threshold_table(std::ostringstream& o, const Analysis& a, const TaskResult& t) {
  const bool snapshots = has_snapshots(a, t);
  o << "<table><tr><th class=l>method</th><th class=l>run</th><th>paper threshold";
  if (t.paper) o << " " << format_number(t.paper->threshold, 0);
  o << "</th><th>relative threshold";
  if (t.relative_threshold) o << " " << format_number(*t.relative_threshold);
  o << "</th><th>final return (last " << a.options.final_window << " evals)</th>";
  if (snapshots) o << "<th>last snapshot</th>";
  o << "<th>normalised final</th></tr>\n";
  for (size_t gi : t.groups) {
    const GroupResult& g = a.groups[gi];
    for (const auto& r : g.runs) {
      o << "<tr><td class=l>" << esc(g.method) << "</td><td class=l>" << esc(r.run->name)
        << " (seed " << r.run->seed << ")</td><td>"
        << (r.paper_time ? format_time(*r.paper_time) : "—") << "</td><td>"
        << (r.relative_time ? format_time(*r.relative_time) : "—") << "</td><td>"
        << format_number(r.final_return) << " at " << r.last_step << "</td>";
      if (snapshots) {
        o << "<td>"
          << (r.snapshot_final ? format_number(*r.snapshot_final) + " at " +
                                     std::to_string(r.snapshot_final_step)
                               : "—")
          << "</td>";
      }
      o << "<td>" << (r.normalized_final ? format_number(*r.normalized_final, 3) : "—")
        << "</td></tr>\n";
    }
    o << "<tr><th class=l>" << esc(g.method) << "</th><th class=l>mean of " << g.runs.size()
      << "</th><th>" << (g.paper_time ? format_summary(*g.paper_time) : "—") << "</th><th>"
      << (g.relative_time ? format_summary(*g.relative_time) : "—") << "</th><th>"
      << format_number(g.final_mean) << " ± " << format_number(g.final_std) << "</th>";
    if (snapshots) o << "<th>" << snapshot_summary(g) << "</th>";
    o << "<th></th></tr>\n";
  }
  o << "</table>\n";
}

// A method across task versions: its curves above each version's motionless score, and a row
// per version with the numbers each version's own section gives.
void versions_section(std::ostringstream& o, const Analysis& a) {
  if (a.versions.empty()) return;
  o << "<h2>Task versions compared</h2>\n<p>Runs of one method on two or more versions of a task "
       "(their <code>task.yaml</code>), each curve less its own version's motionless score, "
       "since the versions' scores start from different places.</p>\n";
  for (const auto& c : a.versions) {
    PlotSpec p;
    p.title = c.method + " on " + c.base_task + " / " + c.robot + " by task version (" +
              curve_name(a) + " − the version's motionless score, " +
              format_number(a.options.level * 100, 0) + " % bootstrap band)";
    p.x_label = "target-domain steps";
    p.y_label = "return above motionless";
    o << "<table><tr><th class=l>version</th><th>motionless</th><th>runs</th><th>steps to "
         "paper threshold</th><th>final return</th><th>final above motionless</th></tr>\n";
    bool drawn = false;
    for (size_t i = 0; i < c.groups.size(); ++i) {
      const GroupResult& g = a.groups[c.groups[i]];
      const TaskResult& t = task_of(a, g);
      const std::string version = "version " + std::to_string(g.task_version.value_or(-1));
      o << "<tr><td class=l>" << esc(version) << "</td><td>"
        << (t.motionless ? format_number(*t.motionless) : "— (no --baselines)") << "</td><td>"
        << g.runs.size() << "</td><td>" << (g.paper_time ? format_summary(*g.paper_time) : "—")
        << "</td><td>" << format_number(g.final_mean) << " ± " << format_number(g.final_std)
        << "</td><td>" << (t.motionless ? format_number(g.final_mean - *t.motionless) : "—")
        << "</td></tr>\n";
      if (!t.motionless) continue;
      add_group_curves(p, g, CurveKind::kEvaluation, palette_color(i), c.method + " " + version,
                       *t.motionless);
      drawn = true;
    }
    o << "</table>\n";
    if (drawn) {
      p.references.push_back({"motionless", "#666666", 0.0, "6,4"});
      o << "<figure>" << render_svg(p) << "</figure>\n";
    } else {
      o << "<p class=note>No chart: no version of it has a motionless score "
           "(--baselines).</p>\n";
    }
  }
}

const char* paper_method(const std::string& method) {
  if (method == "qavatar") return "QAvatar";
  if (method == "sac") return "SAC";
  if (method == "ft") return "FT";
  return nullptr;
}

void paper_table(std::ostringstream& o, const Analysis& a, const TaskResult& t) {
  if (!t.paper) return;
  const PaperTaskResult& p = *t.paper;
  o << "<p>Beside the paper (" << kPaperSeeds << " seeds, " << kPaperTargetSteps
    << " target steps; its time to threshold may not smooth as we do):</p>\n"
       "<table><tr><th class=l>method</th><th>our runs</th><th>our last steps</th>"
       "<th>our steps to "
    << format_number(p.threshold, 0) << "</th><th>paper steps to " << format_number(p.threshold, 0)
    << "</th><th>our final</th><th>paper final (100k)</th></tr>\n";
  for (size_t gi : t.groups) {
    const GroupResult& g = a.groups[gi];
    const char* name = paper_method(g.runs.front().run->method);
    std::string paper_steps = "—", paper_final = "—";
    if (name && std::string(name) == "QAvatar") {
      paper_steps = format_number(p.steps_qavatar, 0);
      paper_final =
          format_number(p.final_qavatar.mean) + " ± " + format_number(p.final_qavatar.std);
    } else if (name && std::string(name) == "SAC") {
      paper_steps = format_number(p.steps_sac, 0);
      paper_final = format_number(p.final_sac.mean) + " ± " + format_number(p.final_sac.std);
    } else if (name) {
      paper_final = format_number(p.final_ft.mean) + " ± " + format_number(p.final_ft.std);
    }
    std::string lasts;
    for (const auto& r : g.runs) lasts += (lasts.empty() ? "" : ", ") + std::to_string(r.last_step);
    o << "<tr><td class=l>" << esc(g.method) << "</td><td>" << g.runs.size() << "</td><td>" << lasts
      << "</td><td>" << (g.paper_time ? format_summary(*g.paper_time) : "—") << "</td><td>"
      << paper_steps << "</td><td>" << format_number(g.final_mean) << " ± "
      << format_number(g.final_std) << "</td><td>" << paper_final << "</td></tr>\n";
  }
  o << "</table>\n";
  // The paper's headline: QAvatar's steps over SAC's, when each is one group here.
  const GroupResult *ours_q = nullptr, *ours_s = nullptr;
  int nq = 0, ns = 0;
  for (size_t gi : t.groups) {
    const std::string& m = a.groups[gi].runs.front().run->method;
    if (m == "qavatar") ours_q = &a.groups[gi], ++nq;
    if (m == "sac") ours_s = &a.groups[gi], ++ns;
  }
  if (nq == 1 && ns == 1 && ours_q->paper_time && ours_s->paper_time) {
    o << "<p>Steps to " << format_number(p.threshold, 0) << ", QAvatar / SAC: paper "
      << format_number(p.steps_qavatar / p.steps_sac, 2) << "; ours ";
    if (ours_q->paper_time->lower_bound() || ours_s->paper_time->lower_bound()) {
      o << "not defined (a run did not reach the threshold within its steps).</p>\n";
    } else {
      o << format_number(ours_q->paper_time->mean_steps / ours_s->paper_time->mean_steps, 2)
        << ".</p>\n";
    }
  }
}

void improvement_table(std::ostringstream& o, const Analysis& a) {
  if (a.improvement.empty()) return;
  o << "<h2>Probability of improvement of final returns</h2>\n<table><tr><th class=l>P(X &gt; "
       "Y)</th><th class=l>tasks (strata)</th><th>probability</th><th>"
    << format_number(a.options.level * 100, 0) << " % CI (stratified bootstrap)</th></tr>\n";
  for (const auto& r : a.improvement) {
    std::string tasks;
    for (const auto& t : r.tasks) tasks += (tasks.empty() ? "" : ", ") + t;
    o << "<tr><td class=l>P(" << esc(r.method) << " &gt; " << esc(r.other) << ")</td><td class=l>"
      << esc(tasks) << "</td><td>" << format_number(r.probability, 3) << "</td><td>["
      << format_number(r.interval.lo, 3) << ", " << format_number(r.interval.hi, 3)
      << "]</td></tr>\n";
  }
  o << "</table>\n<p class=note>rliable's definition: per task, the share of (X run, Y run) "
       "pairs in which X's final return is higher (a tie counts half), averaged over the tasks. "
       "0.5: neither is better; the interval resamples each method's runs within each task.</p>\n";
}

void iqm_table(std::ostringstream& o, const Analysis& a) {
  o << "<h2>IQM of normalised final returns across tasks</h2>\n";
  if (a.iqm.empty()) {
    o << "<p class=note>Not computed: it needs the motionless scores (--baselines).</p>\n";
    return;
  }
  o << "<table><tr><th class=l>method</th><th class=l>tasks (strata)</th><th>runs</th>"
       "<th>IQM</th><th>"
    << format_number(a.options.level * 100, 0) << " % CI (stratified bootstrap)</th></tr>\n";
  for (const auto& q : a.iqm) {
    std::string tasks;
    for (const auto& t : q.tasks) tasks += (tasks.empty() ? "" : ", ") + t;
    o << "<tr><td class=l>" << esc(q.method) << "</td><td class=l>" << esc(tasks) << "</td><td>"
      << q.runs << "</td><td>" << format_number(q.iqm, 3) << "</td><td>["
      << format_number(q.interval.lo, 3) << ", " << format_number(q.interval.hi, 3)
      << "]</td></tr>\n";
  }
  o << "</table>\n<p class=note>Methods covering different tasks are not comparable by their "
       "IQM; with one or two runs per task the interval says little.</p>\n";
}

void definitions(std::ostringstream& o, const Analysis& a) {
  const auto& opt = a.options;
  o << "<h2>Definitions</h2>\n<dl>\n"
    << "<dt>Groups</dt><dd>Runs are grouped by (task, robot, method) from each run's "
       "<code>config.yaml</code>: <code>task</code>, <code>robot</code>, "
       "<code>qavatar.method</code> (absent in <code>qavatar train</code> runs: "
       "<code>sac</code>)";
  if (!opt.split_by.empty()) {
    o << ", with the values of";
    for (const auto& k : opt.split_by) o << " <code>" << esc(k) << "</code>";
    o << " appended to the method";
  }
  o << "; the seed is <code>seed</code>.</dd>\n"
    << "<dt>Mean curve and band</dt><dd>At every evaluation step, the mean of "
       "<code>"
    << esc(opt.curve)
    << "</code> over the runs of the group that have a value at "
       "that step (curves of unequal length: later steps average fewer runs). Band: percentile "
       "bootstrap of that mean, "
    << opt.resamples << " resamples of the runs with replacement, the "
    << format_number((1 - opt.level) / 2 * 100, 1) << " and "
    << format_number((1 + opt.level) / 2 * 100, 1) << " % quantiles (linear interpolation), seed "
    << opt.seed << "; drawn only where at least 2 runs have the step.</dd>\n"
    << "<dt>Time to threshold</dt><dd>The first evaluation step at which the trailing moving "
       "average of the last up-to-"
    << opt.smoothing_window
    << " evaluations reaches the threshold. A run that never does is shown as \"&gt; its last "
       "step\". The group mean averages the runs' steps; when a run did not reach it, its last "
       "step stands in and the mean is a lower bound (\"&gt;\").</dd>\n"
    << "<dt>Snapshots</dt><dd>A run's saved agents (<code>train.snapshot_interval</code>), each "
       "evaluated afterwards over more deterministic episodes than the in-training evaluation "
       "(<code>scripts/evaluate-snapshots</code>: <code>snapshot_evals.jsonl</code>); mean curve "
       "and band as above, over the runs that have them. The snapshot of step k is the agent "
       "the in-training evaluation of step k used. Time to threshold and final return use the "
       "in-training evaluations, as the paper does.</dd>\n"
    << "<dt>Thresholds</dt><dd>Paper: Door 90, Wipe 45 (QAvatar, ICLR 2026). Relative: "
       "motionless + "
    << format_number(opt.relative_fraction * 100, 0)
    << " % of (best final mean − motionless), best final mean over all methods of the "
       "task.</dd>\n"
    << "<dt>Final return</dt><dd>Per run, the mean of its last " << opt.final_window
    << " evaluations (fewer if it has fewer), at whatever step the run ended (listed). Group: "
       "mean ± sample standard deviation (n − 1) over runs.</dd>\n"
    << "<dt>Normalised score</dt><dd>(final − motionless) / (best final mean of the task − "
       "motionless): 0 = the motionless policy, 1 = the best method's mean final return on that "
       "task.</dd>\n"
    << "<dt>IQM</dt><dd>As rliable's <code>aggregate_iqm</code> "
       "(<code>scipy.stats.trim_mean(x, 0.25)</code>): the pooled normalised final scores of a "
       "method's runs over all its tasks are sorted, floor(n/4) are dropped from each end and "
       "the rest averaged. No fractional weights at the quartiles (scipy trims whole values "
       "only), so for n &lt; 4 it is the plain mean.</dd>\n"
    << "<dt>IQM interval</dt><dd>Stratified bootstrap (rliable's protocol): each of "
    << opt.resamples
    << " resamples draws, within each task separately, as many runs as the task has, with "
       "replacement; the IQM of the pooled resample; percentile interval at "
    << format_number(opt.level * 100, 0) << " %.</dd>\n"
    << "<dt>Random numbers</dt><dd>std::mt19937_64 seeded per curve and per method from "
       "<code>--seed</code>; indices by rejection sampling, so the numbers are the same on "
       "every platform.</dd>\n</dl>\n";
}

}  // namespace

std::string render_html(const Analysis& a, const ReportContext& c) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       "<title>qavatar report</title>\n<style>"
    << kPageStyle << "</style></head><body>\n<h1>qavatar report</h1>\n<p>" << a.groups.size()
    << " groups from ";
  size_t runs = 0;
  for (const auto& g : a.groups) runs += g.runs.size();
  o << runs << " runs. Command: <code>" << esc(c.command) << "</code>";
  if (!c.baselines.empty()) o << ". Baselines: <code>" << esc(c.baselines) << "</code>";
  o << ".</p>\n";
  runs_table(o, a);
  for (const auto& t : a.tasks) {
    o << "<h2>" << esc(task_title(t)) << "</h2>\n<figure>"
      << learning_curve_svg(a, t, CurveKind::kEvaluation) << "</figure>\n";
    if (has_snapshots(a, t)) {
      o << "<figure>" << learning_curve_svg(a, t, CurveKind::kSnapshots) << "</figure>\n";
    }
    o << alpha_svgs(a, t);
    o << "<h3>Time to threshold and final return</h3>\n";
    if (t.relative_threshold) {
      o << "<p>Relative threshold " << format_number(*t.relative_threshold) << " = motionless "
        << format_number(*t.motionless) << " + "
        << format_number(a.options.relative_fraction * 100, 0) << " % × (best final mean "
        << format_number(t.best_final) << " of " << esc(t.best_method) << " − motionless).</p>\n";
    }
    threshold_table(o, a, t);
    paper_table(o, a, t);
  }
  versions_section(o, a);
  iqm_table(o, a);
  improvement_table(o, a);
  definitions(o, a);
  o << "</body></html>\n";
  return o.str();
}

}  // namespace qavatar_bringup::report
