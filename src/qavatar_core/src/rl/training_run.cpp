#include "qavatar_core/rl/training_run.hpp"

#include <filesystem>

#include "qavatar_core/rl/sac.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/text.hpp"

namespace qavatar_core {

namespace {

using qavatar_msgs::ConfigError;

bool has_checkpoint(const std::string& out) {
  return std::filesystem::exists(out + "/checkpoints/latest");
}

}  // namespace

void declare_training_run_parameters(qavatar_msgs::Parameters& p, bool with_method) {
  p.declare_range("seed", int64_t{0}, 0, 1e15, "seed of the agent and the episodes");
  p.declare("resume", false, "continue from the newest checkpoint in the run directory");
  p.declare_range("threads", int64_t{1}, 1, 64, "LibTorch and BLAS threads");
  if (with_method) {
    p.declare("source", std::string(),
              "source directory with manifest.yaml (several: comma-separated)");
  }
  declare_sac_parameters(p, "sac.");
  declare_trainer_parameters(p, "train.");
  if (with_method) declare_qavatar_parameters(p, "qavatar.");
}

TrainingRunConfig training_run_config_from_parameters(const qavatar_msgs::Parameters& p) {
  TrainingRunConfig c;
  c.seed = static_cast<uint64_t>(p.get<int64_t>("seed"));
  c.out = p.get<std::string>("out");
  c.resume = p.get<bool>("resume");
  c.sac = sac_config_from_parameters(p, "sac.");
  c.trainer = trainer_config_from_parameters(p, "train.");
  if (p.has("qavatar.method")) {
    c.method = qavatar_config_from_parameters(p, "qavatar.");
  } else {
    c.method.method = "sac";
  }
  if (p.has("source")) c.sources = qavatar_msgs::split_list(p.get<std::string>("source"));
  c.sac.seed = c.trainer.seed = c.method.seed = c.seed;
  return c;
}

void validate(const TrainingRunConfig& c) {
  const RunFlagNames& f = c.flags;
  if (c.out.empty()) throw ConfigError("the run directory (" + f.out + ") is empty");
  if (!c.resume && has_checkpoint(c.out)) {
    throw ConfigError("run directory '" + c.out + "' already has checkpoints: pass " + f.resume +
                      " to continue it, or " + f.out + " for a new run");
  }
  if (c.resume && !has_checkpoint(c.out))
    throw ConfigError(f.resume + ": no checkpoint in '" + c.out + "'");
  if (find_method(c.method.method).uses_source && c.sources.empty())
    throw ConfigError("method '" + c.method.method + "' needs " + f.source);
}

TrainingRun::TrainingRun(const TrainingRunConfig& config, const SacDims& dims, Env* train_env,
                         Env* eval_env)
    : config_(config) {
  validate(config_);
  sac_ = std::make_unique<Sac>(config_.sac, dims);
  method_ = attach_method(config_.method, *sac_, config_.sources);
  config_.trainer.extra_metrics = method_->metric_keys();
  config_.trainer.event_log = method_->event_log();
  if (train_env && eval_env) {
    trainer_ =
        std::make_unique<Trainer>(config_.trainer, *sac_, *train_env, *eval_env, config_.out);
  } else {
    trainer_ = std::make_unique<Trainer>(config_.trainer, *sac_, config_.out);
  }
}

TrainingRun::~TrainingRun() = default;

bool TrainingRun::resume_if_requested() {
  if (!config_.resume) return false;
  if (!trainer_->resume())
    throw ConfigError(config_.flags.resume + ": no checkpoint in '" + config_.out + "'");
  return true;
}

}  // namespace qavatar_core
