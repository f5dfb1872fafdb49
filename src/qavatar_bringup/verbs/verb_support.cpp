#include "verb_support.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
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
  // Translate into the runtime's own grammar: files first, then overrides in order.
  std::vector<std::string> args = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--config") {
      if (i + 1 >= argc) throw qavatar_msgs::ConfigError("--config needs a file");
      args.push_back("--params-file");
      args.push_back(argv[++i]);
      continue;
    }
    bool matched = false;
    for (const auto& f : flags) {
      if (arg != f.name) continue;
      matched = true;
      if (f.takes_value) {
        if (i + 1 >= argc) throw qavatar_msgs::ConfigError(f.name + " needs a value");
        args.push_back("-p");
        args.push_back(f.parameter + ":=" + argv[++i]);
      } else {
        args.push_back("-p");
        args.push_back(f.parameter + ":=true");
      }
    }
    if (!matched) args.push_back(arg);
  }
  std::vector<const char*> c_args;
  for (const auto& a : args) c_args.push_back(a.c_str());
  return params.parse_command_line(static_cast<int>(c_args.size()), c_args.data());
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
  std::cerr << program << ": blas: " << backend << " (" << qavatar_core::blas_library_path()
            << ")\n";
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
      {"--threads", "threads", true, "LibTorch and BLAS threads"},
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
