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

const std::vector<Flag> kFlags = qavatar_bringup::training_flags();

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar train", [&] {
    qm::Parameters params("train");
    qavatar_bringup::declare_training_parameters(params, "door", "panda");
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
    qavatar_bringup::require_fresh_or_resumed(out, resume);

    const int threads = static_cast<int>(params.get<int64_t>("threads"));
    qc::set_compute_threads(threads);
    qavatar_bringup::report_blas("qavatar train");

    qc::Sac sac(sac_config, qc::sac_dims_from_spec(train_env->spec()));
    qc::Trainer trainer(trainer_config, sac, *train_env, *eval_env, out);
    if (resume) {
      if (!trainer.resume()) throw qm::ConfigError("--resume: no checkpoint in '" + out + "'");
      std::cerr << "qavatar train: resumed " << out << " at step " << trainer.steps() << "\n";
    }
    qavatar_bringup::record_run(out, params, argc, argv);
    std::cerr << "qavatar train: " << task << "/" << robot << " obs "
              << train_env->spec().observation_space.dim() << " act "
              << train_env->spec().action_space.dim() << ", " << trainer_config.total_steps
              << " steps, seed " << seed << ", run directory " << out << "\n";

    qavatar_bringup::run_with_progress("qavatar train", trainer, out);
    return 0;
  });
}
