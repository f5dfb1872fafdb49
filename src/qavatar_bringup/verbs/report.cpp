// qavatar report RUN_DIR... --out DIR: learning curves, time to threshold, final returns and
// the IQM across tasks of a set of run directories, as one self-contained HTML page plus
// report.csv and report.json. Links only yaml-cpp and qavatar_msgs::base.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "qavatar_msgs/errors.hpp"
#include "report/analysis.hpp"
#include "report/writers.hpp"

namespace qm = qavatar_msgs;
namespace qr = qavatar_bringup::report;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    R"(usage: qavatar report RUN_DIR... --out DIR [--baselines FILE] [--split-by KEY]...
                      [--resamples N] [--seed S] [--relative-fraction F]

Groups the runs by (task, robot, method) from each run's config.yaml (qavatar.method; a
`qavatar train` run is "sac") and writes into DIR:
  report.html  learning curves (mean over seeds, bootstrap band), alpha and the Bellman errors
               of QAvatar-family runs, time to threshold, final returns, IQM, the paper's numbers;
               inline SVG, no script, no external files
  report.csv   the same numbers, one per row (section,task,robot,method,run,seed,step,...)
  report.json  the same numbers, structured

  --out DIR              output directory (created)
  --baselines FILE       `qavatar eval --baseline ... --json` lines (docs/results/
                         baselines_task_v2.jsonl): motionless and random reference lines, the
                         relative threshold, the normalised scores and the IQM need it
  --split-by KEY         a config.yaml parameter whose value also separates groups (e.g.
                         qavatar.flow_profile; runs without it keep their method); repeatable
  --resamples N          bootstrap resamples (default 5000)
  --seed S               seed of the bootstrap generators (default 0)
  --relative-fraction F  relative threshold = motionless + F (best final - motionless) (0.1)
  --help                 this text

Exit codes: 0 written, 1 runtime failure, 2 bad usage or an unreadable run directory.
)";

struct Options {
  std::vector<std::string> runs;
  std::string out;
  std::string baselines;
  qr::AnalysisOptions analysis;
  bool help = false;
};

double parse_number(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x)) {
    throw qm::ConfigError(flag + " expects a number, found '" + v + "'");
  }
  return x;
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw qm::ConfigError(a + " needs a value (see qavatar report --help)");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--baselines") {
      o.baselines = value();
    } else if (a == "--split-by") {
      o.analysis.split_by.push_back(value());
    } else if (a == "--resamples") {
      const double n = parse_number(a, value());
      if (n < 1 || n > 1e7 || n != std::floor(n)) {
        throw qm::ConfigError("--resamples expects an integer in [1, 1e7], found " +
                              std::string(argv[i]));
      }
      o.analysis.resamples = static_cast<int>(n);
    } else if (a == "--seed") {
      const double s = parse_number(a, value());
      if (s < 0 || s != std::floor(s)) {
        throw qm::ConfigError("--seed expects an integer >= 0, found " + std::string(argv[i]));
      }
      o.analysis.seed = static_cast<uint64_t>(s);
    } else if (a == "--relative-fraction") {
      o.analysis.relative_fraction = parse_number(a, value());
      if (o.analysis.relative_fraction <= 0 || o.analysis.relative_fraction > 1) {
        throw qm::ConfigError("--relative-fraction expects a value in (0, 1], found " +
                              std::string(argv[i]));
      }
    } else if (a.size() > 1 && a[0] == '-') {
      throw qm::ConfigError("unknown option '" + a + "' (see qavatar report --help)");
    } else {
      o.runs.push_back(a);
    }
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
    if (o.runs.empty()) throw qm::ConfigError("no run directories given (see --help)");
    if (o.out.empty()) throw qm::ConfigError("--out DIR is required");
    std::vector<qr::RunData> runs;
    for (const auto& dir : o.runs) runs.push_back(qr::load_run(dir));
    const qr::Baselines baselines =
        o.baselines.empty() ? qr::Baselines{} : qr::load_baselines(o.baselines);
    const qr::Analysis analysis = qr::analyse(runs, baselines, o.analysis);

    qr::ReportContext context;
    context.baselines = o.baselines;
    context.command = "qavatar report";
    for (int i = 1; i < argc; ++i) context.command += std::string(" ") + argv[i];
    fs::create_directories(o.out);
    write_file(fs::path(o.out) / "report.html", qr::render_html(analysis, context));
    write_file(fs::path(o.out) / "report.csv", qr::render_csv(analysis));
    write_file(fs::path(o.out) / "report.json", qr::render_json(analysis, context));
    std::cout << "qavatar report: " << runs.size() << " runs in " << analysis.groups.size()
              << " groups; wrote " << o.out << "/report.{html,csv,json}\n";
    return qm::kExitSuccess;
  });
}
