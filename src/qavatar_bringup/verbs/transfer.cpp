// qavatar transfer: target-domain training (e.g. the UR5e) with any method of rl/qavatar.hpp —
// QAvatar with a frozen Panda source critic, its ablations, fine-tuning or SAC from scratch — on
// the same trainer as `qavatar train` (evaluation, best model, progress.csv, checkpoints,
// --resume). α, ε_td, ε_cd and the mapping loss go into progress.csv and the progress line.
#include <cstdio>
#include <iostream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/rl/qavatar.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_core/rl/sac_config.hpp"
#include "qavatar_core/rl/trainer.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/text.hpp"
#include "qavatar_sim/registry.hpp"
#include "verb_support.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using qavatar_bringup::Flag;

namespace {

const std::vector<Flag> kFlags = [] {
  std::vector<Flag> f = qavatar_bringup::training_flags();
  f.push_back({"--source", "source", true, "source directory (several: comma-separated)"});
  f.push_back({"--method", "qavatar.method", true,
               "sac | qavatar | dqt | fixed_alpha | identity_mapping | ft"});
  return f;
}();

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar transfer", [&] {
    qm::Parameters params("transfer");
    qavatar_bringup::declare_training_parameters(params, "door", "ur5e");
    params.declare("source", std::string(),
                   "source directory with manifest.yaml (several: comma-separated)");
    qc::declare_qavatar_parameters(params, "qavatar.");
    if (qavatar_bringup::parse_verb_args(params, kFlags, argc, argv)) {
      std::cout << "usage: qavatar transfer --config F --source DIR [--method M] [--steps N] "
                   "[--seed S] [--out DIR] [--resume]\n\n"
                << qavatar_bringup::flags_help(kFlags) << "\n"
                << params.help();
      return 0;
    }
    const auto task = params.get<std::string>("task");
    const auto robot = params.get<std::string>("robot");
    const auto seed = static_cast<uint64_t>(params.get<int64_t>("seed"));
    qc::QAvatarConfig qconfig = qc::qavatar_config_from_parameters(params, "qavatar.");
    qconfig.seed = seed;
    std::string out = params.get<std::string>("out");
    if (out.empty()) {
      out = "runs/transfer_" + task + "_" + robot + "_" + qconfig.method + "_s" +
            std::to_string(seed);
    }
    const bool resume = params.get<bool>("resume");

    // Everything that can be wrong with the configuration or the sources fails here.
    const auto env_config = qavatar_sim::task_config_from_parameters(params, "env.");
    auto train_env = qavatar_sim::make_env(task, robot, env_config);
    auto eval_env = qavatar_sim::make_env(task, robot, env_config);
    const std::vector<std::string> dirs = qm::split_list(params.get<std::string>("source"));
    if (qc::method_uses_source(qconfig.method) && dirs.empty())
      throw qm::ConfigError("method '" + qconfig.method + "' needs --source DIR");
    for (const std::string& dir : dirs) {
      // The source must fit its own task as this build defines it (dims, task version).
      const qc::SourceManifest m = qc::read_source_manifest(dir);
      auto source_env = qavatar_sim::make_env(m.task, m.robot, qavatar_sim::TaskConfig{});
      qc::require_compatible(qc::SacDims{m.obs_dim, m.act_dim, source_env->spec().gamma, m.task,
                                         m.robot, m.task_version},
                             source_env->spec(), m.manifest_path);
    }
    qc::SacConfig sac_config = qc::sac_config_from_parameters(params, "sac.");
    sac_config.seed = seed;
    qc::TrainerConfig trainer_config = qc::trainer_config_from_parameters(params, "train.");
    trainer_config.seed = seed;
    qavatar_bringup::require_fresh_or_resumed(out, resume);

    qc::set_compute_threads(static_cast<int>(params.get<int64_t>("threads")));
    qavatar_bringup::report_blas("qavatar transfer");

    qc::Sac sac(sac_config, qc::sac_dims_from_spec(train_env->spec()));
    std::unique_ptr<qc::QAvatar> qavatar =
        qc::attach_method(qconfig, sac, dirs, &trainer_config.extra_metrics);
    qc::Trainer trainer(trainer_config, sac, *train_env, *eval_env, out);
    if (resume) {
      if (!trainer.resume()) throw qm::ConfigError("--resume: no checkpoint in '" + out + "'");
      std::cerr << "qavatar transfer: resumed " << out << " at step " << trainer.steps() << "\n";
    }
    qavatar_bringup::record_run(out, params, argc, argv);
    std::cerr << "qavatar transfer: " << qconfig.method << " on " << task << "/" << robot
              << " (obs " << train_env->spec().observation_space.dim() << ", act "
              << train_env->spec().action_space.dim() << ")"
              << (dirs.empty() ? std::string() : ", source " + params.get<std::string>("source"))
              << ", " << trainer_config.total_steps << " steps, seed " << seed << ", run directory "
              << out << "\n";
    qavatar_bringup::run_with_progress(
        "qavatar transfer", trainer, out, [&](const qc::TrainingProgress& p) -> std::string {
          if (!qavatar) return "";
          auto get = [&](const char* k) {
            auto it = p.metrics.find(k);
            return it == p.metrics.end() ? 0.0 : it->second;
          };
          char buf[128];
          std::snprintf(buf, sizeof buf, "  alpha %.3f  eps_td %.4g  eps_cd %.4g", get("alpha"),
                        get("eps_td"), get("eps_cd"));
          return buf;
        });
    return 0;
  });
}
