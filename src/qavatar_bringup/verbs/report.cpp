// qavatar report RUN_DIR... --out DIR: learning curves, time to threshold, final returns and
// the IQM across tasks of a set of run directories, as one self-contained HTML page plus
// report.csv and report.json. Links only yaml-cpp and qavatar_msgs::base.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "qavatar_msgs/errors.hpp"
#include "report/analysis.hpp"
#include "report/scaling.hpp"
#include "report/writers.hpp"

namespace qm = qavatar_msgs;
namespace qr = qavatar_bringup::report;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    R"(usage: qavatar report RUN_DIR... --out DIR [--baselines FILE] [--split-by KEY]...
                      [--resamples N] [--seed S] [--relative-fraction F] [--curve COLUMN]
       qavatar report --scaling FILE --out DIR

Groups the runs by (task, robot, method) from each run's config.yaml (qavatar.method; a
`qavatar train` run is "sac") and writes into DIR:
  report.html  learning curves (mean over seeds, bootstrap band), alpha and the Bellman errors
               of QAvatar-family runs, time to threshold, final returns, IQM, the paper's numbers;
               inline SVG, no script, no external files
  report.csv   the same numbers, one per row (section,task,robot,method,run,seed,step,...)
  report.json  the same numbers, structured

  --out DIR              output directory (created)
  --baselines FILE       `qavatar eval --baseline ... --json` lines (docs/results/
                         baselines_task_v3.jsonl): motionless and random reference lines, the
                         relative threshold, the normalised scores and the IQM need it;
                         repeatable (one file per task version: a run that recorded its
                         version in task.yaml is scored against that version's lines, and
                         the runs of each version of a task are a task of their own)
  --split-by KEY         a config.yaml parameter whose value also separates groups (e.g.
                         qavatar.flow_profile; runs without it keep their method); repeatable
  --resamples N          bootstrap resamples (default 5000)
  --seed S               seed of the bootstrap generators (default 0)
  --relative-fraction F  relative threshold = motionless + F (best final - motionless) (0.1)
  --curve COLUMN         the progress.csv column scored: curves, time to threshold and final
                         returns (default eval/mean_reward, the deterministic evaluations;
                         rollout/ep_rew_mean: the training episodes' returns)
  --scaling FILE         instead of runs: `qavatar bench scaling` output, drawn as
                         DIR/scaling.html and DIR/scaling.svg (rates, update-to-data ratio and
                         CPU shares against the number of sims)
  --help                 this text

Exit codes: 0 written, 1 runtime failure, 2 bad usage or an unreadable run directory.
)";

struct Options {
  std::vector<std::string> runs;
  std::string out;
  std::vector<std::string> baselines;
  std::string scaling;
  qr::AnalysisOptions analysis;
  bool help = false;
};

Options parse_options(int argc, char** argv) {
  Options o;
  qr::AnalysisOptions& x = o.analysis;
  CLI::App app("", "qavatar report");
  app.set_help_flag();  // kUsage is ours
  app.add_flag("-h,--help", o.help);
  app.add_option("runs", o.runs, "run directories");
  app.add_option("--out", o.out);
  app.add_option("--baselines", o.baselines)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--scaling", o.scaling);
  app.add_option("--curve", x.curve);
  app.add_option("--split-by", x.split_by)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--resamples", x.resamples)->check(CLI::Range(1, 10000000));
  app.add_option("--seed", x.seed)->check(CLI::NonNegativeNumber);
  app.add_option("--relative-fraction", x.relative_fraction)
      ->check(CLI::Validator(
          [](const std::string& v) {
            const double f = std::stod(v);
            return f > 0 && f <= 1 ? std::string() : "expects a value in (0, 1], found " + v;
          },
          "(0, 1]"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    throw qm::ConfigError(std::string(e.what()) + " (see qavatar report --help)");
  }
  return o;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar report", [&] {
    const Options o = parse_options(argc, argv);
    if (o.help) {
      std::cout << kUsage;
      return qm::kExitSuccess;
    }
    if (o.out.empty()) throw qm::ConfigError("--out DIR is required");
    std::string command = "qavatar report";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    if (!o.scaling.empty()) {
      if (!o.runs.empty()) throw qm::ConfigError("--scaling takes no run directories");
      const auto rows = qr::load_scaling(o.scaling);
      fs::create_directories(o.out);
      write_file(fs::path(o.out) / "scaling.html", qr::scaling_html(rows, command));
      write_file(fs::path(o.out) / "scaling.svg", qr::scaling_svg_file(rows));
      std::cout << "qavatar report: " << rows.size() << " scaling measurements; wrote " << o.out
                << "/scaling.{html,svg}\n";
      return qm::kExitSuccess;
    }
    if (o.runs.empty()) throw qm::ConfigError("no run directories given (see --help)");
    std::vector<qr::RunData> runs;
    for (const auto& dir : o.runs) runs.push_back(qr::load_run(dir, o.analysis.curve));
    qr::Baselines baselines;
    std::map<qr::Baselines::key_type, std::string> source;  // which file gave each key
    for (const std::string& file : o.baselines) {
      for (const auto& [key, baseline] : qr::load_baselines(file)) {
        const auto& [task, robot, version] = key;
        if (!baselines.emplace(key, baseline).second) {
          throw qm::ConfigError(
              "--baselines: " + source[key] + " and " + file + " both score " + task + "/" + robot +
              (version < 0 ? " (no task_version)" : " version " + std::to_string(version)));
        }
        source[key] = file;
      }
    }
    const qr::Analysis analysis = qr::analyse(runs, baselines, o.analysis);

    qr::ReportContext context;
    for (const std::string& file : o.baselines)
      context.baselines += (context.baselines.empty() ? "" : ", ") + file;
    context.command = command;
    fs::create_directories(o.out);
    write_file(fs::path(o.out) / "report.html", qr::render_html(analysis, context));
    write_file(fs::path(o.out) / "report.csv", qr::render_csv(analysis));
    write_file(fs::path(o.out) / "report.json", qr::render_json(analysis, context));
    std::cout << "qavatar report: " << runs.size() << " runs in " << analysis.groups.size()
              << " groups; wrote " << o.out << "/report.{html,csv,json}\n";
    return qm::kExitSuccess;
  });
}
