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

// --- JSON ---------------------------------------------------------------------------------

std::string js(const std::string& s) { return nlohmann::json(s).dump(); }

std::string jn(double v) { return std::isfinite(v) ? g10(v) : "null"; }
std::string jn(const std::optional<double>& v) { return v ? jn(*v) : "null"; }

std::string json_time(const std::optional<ThresholdTime>& t) {
  if (!t) return "null";
  return "{\"step\": " + std::to_string(t->step) +
         ", \"reached\": " + (t->reached ? "true" : "false") + "}";
}

std::string json_summary(const std::optional<ThresholdSummary>& s) {
  if (!s) return "null";
  return "{\"mean_steps\": " + jn(s->mean_steps) + ", \"reached\": " + std::to_string(s->reached) +
         ", \"runs\": " + std::to_string(s->runs) +
         ", \"lower_bound\": " + (s->lower_bound() ? "true" : "false") + "}";
}

std::string json_strings(const std::vector<std::string>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + js(v[i]);
  return out + "]";
}

}  // namespace

std::string render_csv(const Analysis& a) {
  std::ostringstream o;
  o << "section,task,robot,method,run,seed,step,quantity,value,note\n";
  for (const auto& t : a.tasks) {
    auto task_row = [&](const std::string& q, double v, const std::string& note) {
      put(o, {"task", t.task, t.robot, "", "", "", "", q, g10(v), note});
    };
    if (t.motionless) task_row("motionless", *t.motionless, "baseline");
    if (t.random) task_row("random", *t.random, "baseline");
    if (t.paper) task_row("paper_threshold", t.paper->threshold, "QAvatar, ICLR 2026");
    task_row("best_final_mean", t.best_final, t.best_method);
    if (t.relative_threshold) {
      task_row("relative_threshold", *t.relative_threshold,
               "motionless + " + g10(a.options.relative_fraction) + " (best - motionless)");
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
    for (size_t gi : t.groups) {
      const GroupResult& g = a.groups[gi];
      auto group_row = [&](const std::string& q, double v, const std::string& note) {
        put(o, {"group", g.task, g.robot, g.method, "", "", "", q, g10(v), note});
      };
      group_row("runs", static_cast<double>(g.runs.size()), "");
      group_row("final_mean", g.final_mean,
                "mean over runs of the mean of each run's last " +
                    std::to_string(a.options.final_window) + " evaluations");
      group_row("final_std", g.final_std, "sample std (n - 1)");
      if (g.paper_time) {
        group_row("steps_to_paper_threshold", g.paper_time->mean_steps,
                  summary_note(*g.paper_time));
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
      }
      for (const auto& c : g.curve) {
        auto curve_row = [&](const std::string& q, double v) {
          put(o, {"curve", g.task, g.robot, g.method, "", "", std::to_string(c.step), q, g10(v),
                  std::to_string(c.runs) + " runs"});
        };
        curve_row("mean", c.mean);
        if (c.has_interval) {
          curve_row("ci_lo", c.interval.lo);
          curve_row("ci_hi", c.interval.hi);
        }
      }
    }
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
  return o.str();
}

std::string render_json(const Analysis& a, const ReportContext& c) {
  const auto& opt = a.options;
  std::ostringstream o;
  o << "{\n  \"command\": " << js(c.command)
    << ",\n  \"baselines\": " << (c.baselines.empty() ? "null" : js(c.baselines))
    << ",\n  \"options\": {\"resamples\": " << opt.resamples << ", \"level\": " << jn(opt.level)
    << ", \"seed\": " << opt.seed << ", \"smoothing_window\": " << opt.smoothing_window
    << ", \"final_window\": " << opt.final_window
    << ", \"relative_fraction\": " << jn(opt.relative_fraction)
    << ", \"split_by\": " << json_strings(opt.split_by) << "},\n  \"tasks\": [";
  for (size_t ti = 0; ti < a.tasks.size(); ++ti) {
    const auto& t = a.tasks[ti];
    o << (ti ? "," : "") << "\n    {\"task\": " << js(t.task) << ", \"robot\": " << js(t.robot)
      << ", \"motionless\": " << jn(t.motionless) << ", \"random\": " << jn(t.random)
      << ", \"paper_threshold\": " << (t.paper ? jn(t.paper->threshold) : "null")
      << ", \"relative_threshold\": " << jn(t.relative_threshold)
      << ", \"best_final_mean\": " << jn(t.best_final) << ", \"best_method\": " << js(t.best_method)
      << ",\n     \"paper\": ";
    if (t.paper) {
      const auto& p = *t.paper;
      o << "{\"seeds\": " << kPaperSeeds << ", \"steps\": " << kPaperTargetSteps
        << ", \"steps_to_threshold\": {\"qavatar\": " << jn(p.steps_qavatar)
        << ", \"sac\": " << jn(p.steps_sac) << "}, \"final\": {\"qavatar\": ["
        << jn(p.final_qavatar.mean) << ", " << jn(p.final_qavatar.std) << "], \"sac\": ["
        << jn(p.final_sac.mean) << ", " << jn(p.final_sac.std) << "], \"ft\": ["
        << jn(p.final_ft.mean) << ", " << jn(p.final_ft.std) << "]}}";
    } else {
      o << "null";
    }
    o << ",\n     \"groups\": [";
    for (size_t k = 0; k < t.groups.size(); ++k) {
      const GroupResult& g = a.groups[t.groups[k]];
      o << (k ? "," : "") << "\n      {\"method\": " << js(g.method)
        << ", \"final_mean\": " << jn(g.final_mean) << ", \"final_std\": " << jn(g.final_std)
        << ", \"steps_to_paper_threshold\": " << json_summary(g.paper_time)
        << ", \"steps_to_relative_threshold\": " << json_summary(g.relative_time)
        << ", \"notes\": " << json_strings(g.notes) << ",\n       \"runs\": [";
      for (size_t i = 0; i < g.runs.size(); ++i) {
        const auto& r = g.runs[i];
        o << (i ? "," : "") << "\n        {\"dir\": " << js(r.run->dir)
          << ", \"name\": " << js(r.run->name) << ", \"seed\": " << r.run->seed
          << ", \"final_return\": " << jn(r.final_return)
          << ", \"final_evaluations\": " << r.final_evaluations
          << ", \"last_step\": " << r.last_step
          << ", \"steps_to_paper_threshold\": " << json_time(r.paper_time)
          << ", \"steps_to_relative_threshold\": " << json_time(r.relative_time)
          << ", \"normalized_final\": " << jn(r.normalized_final) << "}";
      }
      o << "],\n       \"curve\": [";
      for (size_t i = 0; i < g.curve.size(); ++i) {
        const auto& p = g.curve[i];
        o << (i ? ", " : "") << "{\"step\": " << p.step << ", \"mean\": " << jn(p.mean)
          << ", \"runs\": " << p.runs << ", \"ci\": "
          << (p.has_interval ? "[" + jn(p.interval.lo) + ", " + jn(p.interval.hi) + "]" : "null")
          << "}";
      }
      o << "]}";
    }
    o << "]}";
  }
  o << "],\n  \"iqm\": [";
  for (size_t i = 0; i < a.iqm.size(); ++i) {
    const auto& q = a.iqm[i];
    o << (i ? "," : "") << "\n    {\"method\": " << js(q.method) << ", \"iqm\": " << jn(q.iqm)
      << ", \"ci\": [" << jn(q.interval.lo) << ", " << jn(q.interval.hi)
      << "], \"runs\": " << q.runs << ", \"tasks\": " << json_strings(q.tasks) << "}";
  }
  o << "],\n  \"notes\": " << json_strings(a.notes) << "\n}\n";
  return o.str();
}

}  // namespace qavatar_bringup::report
