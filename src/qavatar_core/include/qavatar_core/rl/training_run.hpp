#pragma once

// One training run, built the same way by every training process (`qavatar train`, `qavatar
// transfer`, learner_node): the target SAC, its method (rl/method.hpp) with the sources, and the
// trainer on the run directory, all seeded from the run's seed, fresh or resumed. No LibTorch.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "qavatar_core/rl/method.hpp"
#include "qavatar_core/rl/sac_config.hpp"
#include "qavatar_core/rl/trainer.hpp"

namespace qavatar_msgs {
class Parameters;
}

namespace qavatar_core {

class Sac;

// How the process's user names the settings in errors: the verbs' flags (the defaults) or the
// node's parameters ("-p resume:=true").
struct RunFlagNames {
  std::string resume = "--resume";
  std::string out = "--out";
  std::string source = "--source DIR";
};

struct TrainingRunConfig {
  SacConfig sac;
  TrainerConfig trainer;
  QAvatarConfig method;              // method.method "sac": no source
  std::vector<std::string> sources;  // source directories
  std::string out;                   // run directory
  bool resume = false;
  uint64_t seed = 0;  // of the agent, the method and the episodes
  RunFlagNames flags;
};

// The parameters a training process declares besides its own: seed, resume, threads, and the
// sac. and train. sections; with `with_method` also source and the qavatar. section.
void declare_training_run_parameters(qavatar_msgs::Parameters& params, bool with_method);
// Reads them back (out included, as declared by the caller); without the qavatar. section the
// method is plain SAC. The seed is applied to every part.
TrainingRunConfig training_run_config_from_parameters(const qavatar_msgs::Parameters& params);

// ConfigError, naming the user's flag, when out is empty, when `out` has checkpoints and resume
// was not asked for or resume was asked for and it has none, or when the method needs sources
// it was not given. What a process checks before any work.
void validate(const TrainingRunConfig& config);

class TrainingRun {
 public:
  // Builds the SAC for `dims`, attaches the method and opens the trainer: with environments
  // (in-process; they must outlive the run) or without (the learner node brings transitions).
  // Validates first (ConfigError).
  TrainingRun(const TrainingRunConfig& config, const SacDims& dims, Env* train_env = nullptr,
              Env* eval_env = nullptr);
  ~TrainingRun();
  TrainingRun(const TrainingRun&) = delete;
  TrainingRun& operator=(const TrainingRun&) = delete;

  // Loads the newest checkpoint when the config asks to resume (after any
  // Trainer::set_extra_state); true when it did. ConfigError when there is none.
  bool resume_if_requested();

  const TrainingRunConfig& config() const { return config_; }
  Sac& sac() { return *sac_; }
  Trainer& trainer() { return *trainer_; }
  const TrainingMethod& method() const { return *method_; }

 private:
  TrainingRunConfig config_;
  std::unique_ptr<Sac> sac_;
  std::unique_ptr<TrainingMethod> method_;
  std::unique_ptr<Trainer> trainer_;
};

}  // namespace qavatar_core
