// qavatar transfer: target-domain training (e.g. the UR5e) with any method of rl/method.hpp —
// QAvatar with a frozen Panda source critic, its ablations, fine-tuning or SAC from scratch — on
// the same trainer as `qavatar train` (evaluation, best model, progress.csv, checkpoints,
// --resume). α, ε_td, ε_cd and the mapping loss go into progress.csv and the progress line.
#include <iostream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/rl/source_manifest.hpp"
#include "qavatar_core/rl/training_run.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/registry.hpp"
#include "verb_support.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using qavatar_bringup::Flag;

namespace {

const std::vector<Flag> kFlags = [] {
  std::vector<Flag> f = qavatar_bringup::training_flags();
  f.push_back({"--source", "source", true, "source directory (several: comma-separated)"});
  std::string methods;
  for (const std::string& m : qc::method_names()) methods += (methods.empty() ? "" : " | ") + m;
  f.push_back({"--method", "qavatar.method", true, methods});
  return f;
}();

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar transfer", [&] {
    qm::Parameters params("transfer");
    qavatar_bringup::declare_training_parameters(params, "door", "ur5e", true);
    if (qavatar_bringup::parse_verb_args(params, kFlags, argc, argv)) {
      std::cout << "usage: qavatar transfer --config F --source DIR [--method M] [--steps N] "
                   "[--seed S] [--out DIR] [--resume]\n\n"
                << qavatar_bringup::flags_help(kFlags) << "\n"
                << params.help();
      return 0;
    }
    const auto task = params.get<std::string>("task");
    const auto robot = params.get<std::string>("robot");
    qc::TrainingRunConfig config = qc::training_run_config_from_parameters(params);
    if (config.out.empty()) {
      config.out = "runs/transfer_" + task + "_" + robot + "_" + config.method.method + "_s" +
                   std::to_string(config.seed);
    }

    // Everything that can be wrong with the configuration or the sources fails here.
    const auto env_config = qavatar_sim::task_config_from_parameters(params, "env.");
    auto train_env = qavatar_sim::make_env(task, robot, env_config);
    auto eval_env = qavatar_sim::make_env(task, robot, env_config);
    qc::validate(config);
    for (const std::string& dir : config.sources) {
      // The source must fit its own task as this build defines it (dims, task version).
      const qc::SourceManifest m = qc::read_source_manifest(dir);
      qc::require_source_fits(m, qavatar_sim::make_env(m.task, m.robot)->spec());
    }

    qc::set_compute_threads(static_cast<int>(params.get<int64_t>("threads")));
    qavatar_bringup::report_blas("qavatar transfer");

    qc::TrainingRun run(config, qc::sac_dims_from_spec(train_env->spec()), train_env.get(),
                        eval_env.get());
    if (run.resume_if_requested())
      std::cerr << "qavatar transfer: resumed " << config.out << " at step "
                << run.trainer().steps() << "\n";
    qavatar_bringup::record_run(config.out, params, argc, argv);
    std::cerr << "qavatar transfer: " << config.method.method << " on " << task << "/" << robot
              << " (obs " << train_env->spec().observation_space.dim() << ", act "
              << train_env->spec().action_space.dim() << ")"
              << (config.sources.empty() ? std::string()
                                         : ", source " + params.get<std::string>("source"))
              << ", " << config.trainer.total_steps << " steps, seed " << config.seed
              << ", run directory " << config.out << "\n";
    qavatar_bringup::run_with_progress("qavatar transfer", run);
    return 0;
  });
}
