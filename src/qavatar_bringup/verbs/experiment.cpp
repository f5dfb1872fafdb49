// qavatar experiment --config F [--jobs N] [--only PATTERNS] [--dry-run]: runs a grid of
// (task, method, seed) transfer runs, one run directory each, at most N at a time (default: the
// file's jobs, else 2 — one per core here), printing a progress table. --only keeps the runs
// whose names match one of its comma-separated shell patterns (`'*_s2'`, `door_sac_s1`): a
// part of the grid on this machine, the rest elsewhere or later. Resumable: a finished run
// (final/sac.ckpt) is skipped, an interrupted one (checkpoints/latest) continues with --resume.
// Ctrl-C stops the runs (each writes its checkpoint) and the next call continues them. Exit 0 when
// every run finished, 1 when one failed, 2 for a bad grid file.
//
// Grid file (YAML):
//   experiment:
//     out: runs/experiment_ur5e        # run directories: <out>/<task>_<method>_s<seed>
//     jobs: 2
//     steps: 100000                    # optional: overrides the configs' train.total_steps
//     runs:
//     - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml],
//        source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft],
//        seeds: [0, 1, 2]}
//     - {task: door, launch: config/launch/transfer_door_ur5e.launch.yaml, methods: [qavatar],
//        seeds: [0], name: graph}     # through the node graph instead of in-process
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <fnmatch.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_msgs/text.hpp"

extern char** environ;

namespace fs = std::filesystem;
namespace qm = qavatar_msgs;
using namespace std::chrono_literals;

namespace {

struct Run {
  std::string name;  // <task>_<method>[_<label>]_s<seed>
  std::string dir;
  std::vector<std::string> argv;  // without --resume
  int64_t total_steps = 0;        // 0: the config's (read from the run's config.yaml)
  pid_t pid = 0;
  enum State { kQueued, kRunning, kDone, kFailed } state = kQueued;
  int exit_code = 0;
};

std::pair<int64_t, double> progress_of(const Run& r);
int64_t configured_steps(const Run& r);

// Finished: the final model is written and, when the grid sets the steps, at least that many
// were trained (a grid that raises `steps` continues its runs).
bool finished(const Run& r) {
  if (!fs::exists(r.dir + "/final/sac.ckpt")) return false;
  return r.total_steps == 0 || progress_of(r).first >= r.total_steps;
}
bool interrupted(const Run& r) { return fs::exists(r.dir + "/checkpoints/latest"); }

// The last progress.csv row's steps and rate ({0, 0} when there is none yet).
std::pair<int64_t, double> progress_of(const Run& r) {
  std::ifstream in(r.dir + "/progress.csv");
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() != ',' && std::isdigit(static_cast<unsigned char>(line[0])))
      last = line;
  }
  if (last.empty()) return {0, 0.0};
  std::stringstream row(last);
  std::string steps, elapsed, fps;
  std::getline(row, steps, ',');
  std::getline(row, elapsed, ',');
  std::getline(row, fps, ',');
  try {
    return {std::stoll(steps), std::stod(fps)};
  } catch (const std::exception&) {
    return {0, 0.0};
  }
}

std::string find_qavatar(const char* argv0) {
  // Next to this verb: <prefix>/lib/qavatar/verbs/experiment -> <prefix>/bin/qavatar.
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const fs::path beside = self.parent_path() / "../../../bin/qavatar";
  if (fs::exists(beside)) return fs::canonical(beside).string();
  (void)argv0;
  return "qavatar";  // on PATH
}

// An entry's `config`: one params file or a list of them.
std::vector<std::string> config_files(const YAML::Node& config, const std::string& where) {
  if (config.IsScalar()) return {config.as<std::string>()};
  std::vector<std::string> files;
  if (config.IsSequence())
    for (const YAML::Node& f : config) files.push_back(f.as<std::string>());
  if (files.empty())
    throw qm::ConfigError(where + ": 'config' must be a params file or a non-empty list of them");
  return files;
}

// A run's command: `qavatar transfer` with the entry's configs layered in order, or `qavatar
// launch` of its launch file.
std::vector<std::string> run_command(const YAML::Node& e, const std::string& where,
                                     const std::string& qavatar, const std::string& method,
                                     const std::string& seed, const std::string& dir,
                                     int64_t steps) {
  std::vector<std::string> argv;
  if (e["config"]) {
    argv = {qavatar, "transfer"};
    for (const std::string& f : config_files(e["config"], where))
      argv.insert(argv.end(), {"--config", f});  // a later file wins
    argv.insert(argv.end(), {"--method", method, "--seed", seed, "--out", dir});
    if (e["source"]) argv.insert(argv.end(), {"--source", e["source"].as<std::string>()});
    if (steps > 0) argv.insert(argv.end(), {"--steps", std::to_string(steps)});
    return argv;
  }
  argv = {qavatar,         "launch",     e["launch"].as<std::string>(), "method:=" + method,
          "seed:=" + seed, "out:=" + dir};
  if (e["source"]) argv.push_back("source:=" + e["source"].as<std::string>());
  if (steps > 0) argv.push_back("steps:=" + std::to_string(steps));
  return argv;
}

// One entry of experiment.runs: its keys checked, one run per (method, seed).
void add_entry_runs(const YAML::Node& e, const std::string& file, const std::string& qavatar,
                    const std::string& out, int64_t steps, std::set<std::string>* names,
                    std::vector<Run>* runs) {
  static const std::set<std::string> entry = {"task",    "config", "source", "launch",
                                              "methods", "seeds",  "name"};
  const std::string where = file + ":" + std::to_string(e.Mark().line + 1);
  for (const auto& kv : e) {
    if (!entry.count(kv.first.as<std::string>()))
      throw qm::ConfigError(where + ": unknown key '" + kv.first.as<std::string>() + "'");
  }
  for (const char* k : {"task", "methods", "seeds"}) {
    if (!e[k]) throw qm::ConfigError(where + ": missing '" + k + "'");
  }
  if (!e["config"] == !e["launch"])
    throw qm::ConfigError(where + ": give either 'config' (in-process) or 'launch' (graph)");
  const std::string task = e["task"].as<std::string>();
  const std::string label = e["name"] ? "_" + e["name"].as<std::string>() : "";
  for (const YAML::Node& m : e["methods"]) {
    for (const YAML::Node& s : e["seeds"]) {
      Run r;
      const std::string method = m.as<std::string>();
      const std::string seed = std::to_string(s.as<int64_t>());
      r.name = task + "_" + method + label + "_s" + seed;
      if (!names->insert(r.name).second)
        throw qm::ConfigError(where + ": run '" + r.name + "' appears twice");
      r.dir = out + "/" + r.name;
      r.total_steps = steps;
      r.argv = run_command(e, where, qavatar, method, seed, r.dir, steps);
      runs->push_back(std::move(r));
    }
  }
}

std::vector<Run> read_grid(const std::string& file, const std::string& qavatar, int* jobs) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw qm::ConfigError(file + ": " + e.what());
  }
  const YAML::Node x = root["experiment"];
  if (!x || !x.IsMap()) throw qm::ConfigError(file + ": no 'experiment:' map");
  static const std::set<std::string> top = {"out", "jobs", "steps", "runs"};
  for (const auto& kv : x) {
    if (!top.count(kv.first.as<std::string>()))
      throw qm::ConfigError(file + ":" + std::to_string(kv.first.Mark().line + 1) +
                            ": unknown key 'experiment." + kv.first.as<std::string>() + "'");
  }
  const std::string out = x["out"] ? x["out"].as<std::string>() : "runs/experiment";
  if (x["jobs"] && *jobs == 0) *jobs = x["jobs"].as<int>();
  const int64_t steps = x["steps"] ? x["steps"].as<int64_t>() : 0;
  if (!x["runs"] || !x["runs"].IsSequence() || x["runs"].size() == 0)
    throw qm::ConfigError(file + ": 'experiment.runs' must be a non-empty list");
  std::vector<Run> runs;
  std::set<std::string> names;
  for (const YAML::Node& e : x["runs"]) add_entry_runs(e, file, qavatar, out, steps, &names, &runs);
  return runs;
}

// The runs whose names match one of the comma-separated shell patterns; a pattern that matches
// none is a usage error (a typo would otherwise run nothing, or silently less).
std::vector<Run> select_runs(std::vector<Run> runs, const std::string& patterns) {
  const std::vector<std::string> globs = qm::split_list(patterns);
  if (globs.empty()) throw qm::ConfigError("--only needs run names or patterns, e.g. '*_s2'");
  std::vector<Run> kept;
  std::set<std::string> used;
  for (Run& r : runs) {
    bool keep = false;
    for (const std::string& g : globs) {
      if (fnmatch(g.c_str(), r.name.c_str(), 0) == 0) {
        keep = true;
        used.insert(g);
      }
    }
    if (keep) kept.push_back(std::move(r));
  }
  for (const std::string& g : globs) {
    if (!used.count(g))
      throw qm::ConfigError("--only: '" + g +
                            "' matches no run of the grid (--dry-run lists them)");
  }
  return kept;
}

pid_t start(Run& r) {
  fs::create_directories(r.dir);
  std::vector<std::string> args = r.argv;
  if (interrupted(r)) args.push_back(args[1] == "launch" ? "resume:=true" : "--resume");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = r.dir + ".log";
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);  // Ctrl-C reaches us; we pass on SIGINT in order
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + " for " + r.name);
  return pid;
}

// train.total_steps from the run's resolved config.yaml (0 when it is not written yet).
int64_t configured_steps(const Run& r) {
  try {
    const YAML::Node root = YAML::LoadFile(r.dir + "/config.yaml");
    for (const auto& node : root) {
      const YAML::Node v = node.second["ros__parameters"]["train.total_steps"];
      if (v) return v.as<int64_t>();
    }
  } catch (const std::exception&) {
  }
  return 0;
}

void print_table(const std::vector<Run>& runs) {
  static const char* kState[] = {"queued", "running", "done", "failed"};
  std::printf("%-34s %-8s %10s %10s %8s %9s\n", "run", "state", "steps", "total", "steps/s", "ETA");
  for (const Run& r : runs) {
    const auto [steps, fps] = progress_of(r);
    const int64_t total = r.total_steps > 0 ? r.total_steps : configured_steps(r);
    char eta[32] = "-";
    if (r.state == Run::kRunning && fps > 0 && total > steps) {
      const long s = static_cast<long>(static_cast<double>(total - steps) / fps);
      std::snprintf(eta, sizeof eta, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
    }
    std::printf("%-34s %-8s %10lld %10s %8.1f %9s\n", r.name.c_str(), kState[r.state],
                static_cast<long long>(steps), total > 0 ? std::to_string(total).c_str() : "-", fps,
                eta);
  }
  std::fflush(stdout);
}

struct Options {
  std::string config;
  int jobs = 0;
  bool dry_run = false;
  std::optional<std::string> only;  // --only PATTERNS (absent: every run)
};

// The command line; false after --help (printed).
bool parse_options(int argc, char** argv, Options* o) {
  CLI::App app("", "qavatar experiment");
  app.set_help_flag();  // the usage below is ours
  bool help = false;
  app.add_flag("-h,--help", help);
  app.add_option("--config", o->config);
  app.add_option("--jobs", o->jobs)->check(CLI::Range(1, 1000));
  std::string only;
  app.add_option("--only", only);
  app.add_flag("--dry-run", o->dry_run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    throw qm::ConfigError(std::string(e.what()) + " (see --help)");
  }
  if (app.count("--only") > 0) o->only = only;
  if (help) {
    std::cout << "usage: qavatar experiment --config F [--jobs N] [--only PATTERNS] "
                 "[--dry-run]\n\n"
                 "Runs the grid of F (see config/experiments/): finished runs are skipped,\n"
                 "interrupted ones resumed, at most N at a time; a progress table every\n"
                 "60 s; each run's output in <out>/<run>.log. --only keeps the runs whose\n"
                 "names (<task>_<method>[_<name>]_s<seed>) match one of the comma-separated\n"
                 "shell patterns, e.g. --only '*_s2,door_qavatar_graph_s0'.\n";
    return false;
  }
  if (o->config.empty()) throw qm::ConfigError("--config F is required (see --help)");
  return true;
}

// --dry-run: each run's state and command.
void print_plan(const std::vector<Run>& runs) {
  for (const Run& r : runs) {
    std::string cmd;
    for (const auto& a : r.argv) cmd += (cmd.empty() ? "" : " ") + a;
    std::printf("%-8s %s%s\n",
                r.state == Run::kDone ? "done"
                : interrupted(r)      ? "resume"
                                      : "new",
                cmd.c_str(), interrupted(r) && r.state != Run::kDone ? " (resumed)" : "");
  }
}

// The runs that ended since the last call: done, failed, or (when stopping) queued again.
void reap(std::vector<Run>& runs, bool stopping) {
  for (Run& r : runs) {
    if (r.state != Run::kRunning) continue;
    int status = 0;
    if (waitpid(r.pid, &status, WNOHANG) == r.pid) {
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      r.state = finished(r) ? Run::kDone : Run::kFailed;
      if (stopping && !finished(r)) r.state = Run::kQueued;  // stopped, not failed
      std::printf("experiment: %s %s (exit %d; log %s.log)\n", r.name.c_str(),
                  r.state == Run::kDone ? "finished"
                  : stopping            ? "stopped"
                                        : "FAILED",
                  r.exit_code, r.dir.c_str());
    }
  }
}

// Starts queued runs up to `jobs` running; how many run.
int start_queued(std::vector<Run>& runs, int jobs, bool stopping) {
  int running = 0;
  for (const Run& r : runs) running += r.state == Run::kRunning;
  if (!stopping) {
    for (Run& r : runs) {
      if (running >= jobs) break;
      if (r.state != Run::kQueued) continue;
      r.pid = start(r);
      r.state = Run::kRunning;
      ++running;
      std::printf("experiment: started %s (pid %d)%s\n", r.name.c_str(), r.pid,
                  interrupted(r) ? ", resuming" : "");
    }
  }
  return running;
}

// Runs the grid, at most `jobs` at a time, until every run ended or a signal stopped them;
// true when stopped.
bool run_grid(std::vector<Run>& runs, int jobs, qm::ShutdownSignal& shutdown) {
  auto last_table = std::chrono::steady_clock::now() - 1h;
  bool stopping = false;
  for (;;) {
    reap(runs, stopping);
    if (shutdown.requested() && !stopping) {
      stopping = true;
      std::printf("experiment: stopping the runs (each writes its checkpoint)\n");
      for (Run& r : runs) {
        if (r.state == Run::kRunning) ::kill(-r.pid, SIGINT);
      }
    }
    const int running = start_queued(runs, jobs, stopping);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_table >= 60s || running == 0) {
      print_table(runs);
      last_table = now;
    }
    if (running == 0) return stopping;
    std::this_thread::sleep_for(200ms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar experiment", [&] {
    qm::ShutdownSignal shutdown;
    Options o;
    if (!parse_options(argc, argv, &o)) return 0;
    int jobs = o.jobs;
    std::vector<Run> runs = read_grid(o.config, find_qavatar(argv[0]), &jobs);
    if (o.only) runs = select_runs(std::move(runs), *o.only);
    if (jobs <= 0) jobs = 2;
    for (Run& r : runs) {
      if (finished(r)) r.state = Run::kDone;
    }
    if (o.dry_run) {
      print_plan(runs);
      return 0;
    }
    const bool stopping = run_grid(runs, jobs, shutdown);
    size_t failed = 0, done = 0;
    for (const Run& r : runs) {
      failed += r.state == Run::kFailed;
      done += r.state == Run::kDone;
    }
    std::printf("experiment: %zu of %zu runs finished, %zu failed%s\n", done, runs.size(), failed,
                stopping ? "; run again to continue" : "");
    return failed > 0 || (stopping && done < runs.size()) ? 1 : 0;
  });
}
