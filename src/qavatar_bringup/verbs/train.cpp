// qavatar train: SAC on one task/robot pair in-process, with evaluation, best model,
// progress.csv, periodic checkpoints and --resume.
#include <iostream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/rl/training_run.hpp"
#include "qavatar_msgs/errors.hpp"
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
    qavatar_bringup::declare_training_parameters(params, "door", "panda", false);
    if (qavatar_bringup::parse_verb_args(params, kFlags, argc, argv)) {
      std::cout
          << "usage: qavatar train --config F [--steps N] [--seed S] [--out DIR] [--resume]\n\n"
          << qavatar_bringup::flags_help(kFlags) << "\n"
          << params.help();
      return 0;
    }
    const auto task = params.get<std::string>("task");
    const auto robot = params.get<std::string>("robot");
    qc::TrainingRunConfig config = qc::training_run_config_from_parameters(params);
    if (config.out.empty())
      config.out = "runs/" + task + "_" + robot + "_s" + std::to_string(config.seed);

    // Everything that can be wrong with the configuration fails here, before any work.
    const auto env_config = qavatar_sim::task_config_from_parameters(params, "env.");
    auto train_env = qavatar_sim::make_env(task, robot, env_config);
    auto eval_env = qavatar_sim::make_env(task, robot, env_config);
    qc::validate(config);

    qc::set_compute_threads(static_cast<int>(params.get<int64_t>("threads")));
    qavatar_bringup::report_blas("qavatar train");

    qc::TrainingRun run(config, qc::sac_dims_from_spec(train_env->spec()), train_env.get(),
                        eval_env.get());
    if (run.resume_if_requested())
      std::cerr << "qavatar train: resumed " << config.out << " at step " << run.trainer().steps()
                << "\n";
    qavatar_bringup::record_run(config.out, params, argc, argv);
    std::cerr << "qavatar train: " << task << "/" << robot << " obs "
              << train_env->spec().observation_space.dim() << " act "
              << train_env->spec().action_space.dim() << ", " << config.trainer.total_steps
              << " steps, seed " << config.seed << ", run directory " << config.out << "\n";

    qavatar_bringup::run_with_progress("qavatar train", run);
    return 0;
  });
}
