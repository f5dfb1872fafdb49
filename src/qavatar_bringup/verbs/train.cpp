// qavatar train: SAC on one task/robot pair in-process, with evaluation, best model,
// progress.csv, periodic checkpoints and --resume.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/io/atomic_file.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_core/rl/sac_config.hpp"
#include "qavatar_core/rl/trainer.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_sim/registry.hpp"
#include "verb_support.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using qavatar_bringup::Flag;

namespace {

const std::vector<Flag> kFlags = {
    {"--steps", "train.total_steps", true, "environment steps to train"},
    {"--seed", "seed", true, "seed of the agent and the env episodes"},
    {"--out", "out", true, "run directory (default runs/<task>_<robot>_s<seed>)"},
    {"--resume", "resume", false, "continue from the run directory's newest checkpoint"},
    {"--threads", "threads", true, "LibTorch and BLAS threads"},
    {"--task", "task", true, "task name"},
    {"--robot", "robot", true, "robot name"},
};

std::string format_duration(double s) {
  if (!std::isfinite(s) || s <= 0) return "-";
  const long total = static_cast<long>(s);
  char buf[32];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, (total % 3600) / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  }
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar train", [&] {
    qm::ShutdownSignal shutdown;
    qm::Parameters params("train");
    params.declare("task", std::string("door"), "task: door | wipe");
    params.declare("robot", std::string("panda"), "robot: panda | ur5e");
    params.declare_range("seed", int64_t{0}, 0, 1e15, "seed of the agent and the env episodes");
    params.declare("out", std::string(), "run directory (default runs/<task>_<robot>_s<seed>)");
    params.declare("resume", false, "continue from the newest checkpoint in the run directory");
    params.declare_range("threads", int64_t{1}, 1, 64, "LibTorch and BLAS threads");
    qavatar_sim::declare_task_parameters(params, "env.");
    qc::declare_sac_parameters(params, "sac.");
    qc::declare_trainer_parameters(params, "train.");
    if (qavatar_bringup::parse_verb_args(params, kFlags, argc, argv)) {
      std::cout
          << "usage: qavatar train --config F [--steps N] [--seed S] [--out DIR] [--resume]\n\n"
          << qavatar_bringup::flags_help(kFlags) << "\n"
          << params.help();
      return 0;
    }
    const auto task = params.get<std::string>("task");
    const auto robot = params.get<std::string>("robot");
    const auto seed = static_cast<uint64_t>(params.get<int64_t>("seed"));
    std::string out = params.get<std::string>("out");
    if (out.empty()) out = "runs/" + task + "_" + robot + "_s" + std::to_string(seed);
    const bool resume = params.get<bool>("resume");

    // Everything that can be wrong with the configuration fails here, before any work.
    const auto env_config = qavatar_sim::task_config_from_parameters(params, "env.");
    auto train_env = qavatar_sim::make_env(task, robot, env_config);
    auto eval_env = qavatar_sim::make_env(task, robot, env_config);
    qc::SacConfig sac_config = qc::sac_config_from_parameters(params, "sac.");
    sac_config.seed = seed;
    qc::TrainerConfig trainer_config = qc::trainer_config_from_parameters(params, "train.");
    trainer_config.seed = seed;
    if (!resume && std::filesystem::exists(out + "/checkpoints/latest")) {
      throw qm::ConfigError("run directory '" + out +
                            "' already has checkpoints: pass --resume to continue it, or --out "
                            "for a new run");
    }

    const int threads = static_cast<int>(params.get<int64_t>("threads"));
    qc::set_compute_threads(threads);
    qavatar_bringup::report_blas("qavatar train");

    qc::Sac sac(sac_config, qc::sac_dims_from_spec(train_env->spec()));
    qc::Trainer trainer(trainer_config, sac, *train_env, *eval_env, out);
    if (resume) {
      if (!trainer.resume()) throw qm::ConfigError("--resume: no checkpoint in '" + out + "'");
      std::cerr << "qavatar train: resumed " << out << " at step " << trainer.steps() << "\n";
    }
    qc::write_file_atomically(
        out + "/config.yaml",
        "# resolved parameters of this run (source after '#')\n" + params.to_yaml());
    std::string command;  // one line per invocation (a resumed run adds one)
    for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
    qc::AppendFile(out + "/command.txt").append(command + "\n");
    std::cerr << "qavatar train: " << task << "/" << robot << " obs "
              << train_env->spec().observation_space.dim() << " act "
              << train_env->spec().action_space.dim() << ", " << trainer_config.total_steps
              << " steps, seed " << seed << ", run directory " << out << "\n";

    const bool tty = ::isatty(STDERR_FILENO);
    auto last_line = std::chrono::steady_clock::now() - std::chrono::hours(1);
    auto progress = [&](const qc::TrainingProgress& p) {
      char buf[256];
      std::string eval = "-";
      if (p.has_eval) {
        char e[96];
        std::snprintf(e, sizeof e, "%.1f ± %.1f @%lld (best %.1f)", p.last_eval_mean,
                      p.last_eval_std, static_cast<long long>(p.last_eval_step), p.best_eval_mean);
        eval = e;
      }
      std::snprintf(buf, sizeof buf, "step %lld/%lld (%.1f%%)  %.1f steps/s  ETA %s  eval %s",
                    static_cast<long long>(p.steps), static_cast<long long>(p.total_steps),
                    100.0 * p.steps / std::max<int64_t>(p.total_steps, 1), p.steps_per_s,
                    format_duration(p.eta_s).c_str(), eval.c_str());
      if (tty) {
        std::fprintf(stderr, "\r\033[K%s", buf);
      } else {
        // Log files get a line every 30 s instead of a redrawn one.
        const auto now = std::chrono::steady_clock::now();
        if (now - last_line < std::chrono::seconds(30) && p.steps < p.total_steps) return;
        last_line = now;
        std::fprintf(stderr, "%s\n", buf);
      }
    };
    trainer.run([&] { return shutdown.requested(); }, progress);
    if (tty) std::fprintf(stderr, "\n");
    if (shutdown.requested()) {
      std::cerr << "qavatar train: stopped at step " << trainer.steps()
                << "; checkpoint written, continue with --resume --out " << out << "\n";
    } else {
      std::cerr << "qavatar train: done, " << trainer.steps() << " steps; best model in " << out
                << "/best\n";
    }
    return 0;
  });
}
