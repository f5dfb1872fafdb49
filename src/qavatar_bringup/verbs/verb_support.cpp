#include "verb_support.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/io/atomic_file.hpp"
#include "qavatar_core/io/run_directory.hpp"
#include "qavatar_core/rl/progress_line.hpp"
#include "qavatar_core/rl/training_run.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_sim/tasks/task_config.hpp"

namespace qavatar_bringup {

bool parse_verb_args(qavatar_msgs::Parameters& params, const std::vector<Flag>& flags, int argc,
                     const char* const* argv) {
  // CLI11 reads the flags; they become the runtime's own grammar, files first, then the
  // overrides in the order given (a later one wins), as ROS 2 applies them.
  CLI::App app("", argv[0]);
  app.set_help_flag();  // our --help also prints the parameters
  bool help = false, ros_args = false;
  app.add_flag("-h,--help", help);
  app.add_flag("--ros-args", ros_args);  // accepted for ROS 2 familiarity
  std::vector<std::string> unused;
  auto many = [&](const std::string& name) {
    return app.add_option(name, unused)
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false);
  };
  const CLI::Option* config = many("--config,--params-file");
  const CLI::Option* param = many("-p,--param");
  std::vector<std::pair<const CLI::Option*, const Flag*>> flag_options;
  for (const Flag& f : flags) {
    CLI::Option* o = f.takes_value ? many(f.name) : app.add_flag(f.name);
    flag_options.push_back({o, &f});
  }
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    std::reverse(args.begin(), args.end());  // CLI11 takes them back to front
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw qavatar_msgs::ConfigError(e.what());
  }
  std::vector<std::string> files, overrides;
  std::map<const CLI::Option*, size_t> taken;  // values of each option used so far
  for (const CLI::Option* o : app.parse_order()) {
    const size_t i = taken[o]++;
    if (o == config) {
      files.push_back(o->results().at(i));
    } else if (o == param) {
      overrides.push_back(o->results().at(i));
    } else {
      for (const auto& [option, f] : flag_options) {
        if (option != o) continue;
        overrides.push_back(f->parameter + ":=" + (f->takes_value ? o->results().at(i) : "true"));
      }
    }
  }
  if (help) return true;
  for (const std::string& f : files) params.load_file(f);
  for (const std::string& a : overrides) params.set_override(a);
  return false;
}

std::string flags_help(const std::vector<Flag>& flags) {
  std::ostringstream out;
  out << "  --config F              ROS 2 params file ("
      << "section named after the verb, or /**)\n";
  for (const auto& f : flags) {
    std::string left = f.name + (f.takes_value ? " V" : "");
    left.resize(24, ' ');
    out << "  " << left << f.help << " (= -p " << f.parameter << ":=...)\n";
  }
  out << "  -p name:=value          override any parameter below\n";
  return out.str();
}

void report_blas(const std::string& program) {
  const std::string backend = qavatar_core::blas_backend();
  const std::string core = qavatar_core::blas_core();
  std::cerr << program << ": blas: " << backend << " (" << qavatar_core::blas_library_path()
            << (core.empty() ? "" : ", kernel " + core) << "), compute threads "
            << qavatar_core::compute_threads() << " (LibTorch intra-op "
            << qavatar_core::intra_op_threads() << ")\n";
  if (backend == "reference" || backend == "none") {
    std::cerr << program << ": warning: LibTorch is using the reference BLAS: training will be "
              << "~15x slower. Install libopenblas0-pthread (scripts/install-deps).\n";
  }
}

std::vector<Flag> training_flags() {
  return {
      {"--task", "task", true, "task name"},
      {"--robot", "robot", true, "robot name"},
      {"--steps", "train.total_steps", true, "environment steps to train"},
      {"--seed", "seed", true, "seed of the agent and the env episodes"},
      {"--out", "out", true, "run directory"},
      {"--resume", "resume", false, "continue from the run directory's newest checkpoint"},
      {"--threads", "threads", true, "cores for this run's matmuls and parallel passes"},
  };
}

void declare_training_parameters(qavatar_msgs::Parameters& params, const std::string& task,
                                 const std::string& robot, bool with_method) {
  params.declare("task", task, "task: door | wipe");
  params.declare("robot", robot, "robot: panda | ur5e");
  params.declare("out", std::string(), "run directory (a default under runs/ when empty)");
  qavatar_sim::declare_task_parameters(params, "env.");
  qavatar_core::declare_training_run_parameters(params, with_method);
}

void record_run(const std::string& out, const qavatar_msgs::Parameters& params, int argc,
                const char* const* argv) {
  qavatar_core::record_run(out, params.to_yaml(), argc, argv);
}

void run_with_progress(const std::string& program, qavatar_core::TrainingRun& run) {
  qavatar_msgs::ShutdownSignal shutdown;
  qavatar_core::ProgressLine line([&](const qavatar_core::TrainingProgress& p) {
    return run.method().progress_text(p.metrics);
  });
  auto progress = [&](const qavatar_core::TrainingProgress& p) { line.report(p); };
  qavatar_core::Trainer& trainer = run.trainer();
  trainer.run([&] { return shutdown.requested(); }, progress);
  line.finish();
  const std::string& out = run.config().out;
  if (shutdown.requested()) {
    std::cerr << program << ": stopped at step " << trainer.steps()
              << "; checkpoint written, continue with --resume --out " << out << "\n";
  } else {
    std::cerr << program << ": done, " << trainer.steps() << " steps; best model in " << out
              << "/best\n";
  }
}

}  // namespace qavatar_bringup
