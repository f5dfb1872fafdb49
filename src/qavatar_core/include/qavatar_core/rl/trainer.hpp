#pragma once

// The in-process training loop: an Env and an off-policy agent (SAC), evaluation every
// eval_interval steps with deterministic actions, the best model kept, progress.csv, periodic
// atomic checkpoints and exact resume. No LibTorch in this header.
//
// Run directory:
//   progress.csv                     one row per log interval (SB3-like keys)
//   task.yaml                        what the run trains on: task, robot, task version
//   <event log>                      a method's own rows, one per event (QAvatar: alpha.csv)
//   checkpoints/latest               name of the newest complete checkpoint ("ckpt_00012000")
//   checkpoints/ckpt_<steps>.sac     agent (networks, optimisers, RNG, counters, replay buffer)
//   checkpoints/ckpt_<steps>.state   loop state (episode counter, best eval, rollout window)
//   best/sac.ckpt, best/eval.yaml    agent with the best evaluation so far (no replay buffer)
//   snapshots/step_<steps>/sac.ckpt  the agent every snapshot_interval steps (no replay buffer)
//   final/sac.ckpt                   agent at the end of training (no replay buffer)
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "qavatar_core/env.hpp"
#include "qavatar_core/rl/evaluation.hpp"

namespace qavatar_msgs {
class Parameters;
}

namespace qavatar_core {

class StateList;
class CheckpointReader;
class ByteReader;

class Sac;
class ProgressLog;

// A log beside progress.csv with a row per event of the method rather than per log interval
// (QAvatar: alpha.csv, a row per α estimate): the run directory's `file`, written at each step
// whose update metrics have `flag` == 1, its columns time/total_timesteps then `keys`.
struct EventLogSpec {
  std::string file;  // "" for none
  std::string flag;
  std::vector<std::string> keys;
};

struct TrainerConfig {
  int64_t total_steps = 500000;          // environment steps
  int64_t eval_interval = 2000;          // steps between evaluations (0: never)
  int64_t eval_episodes = 5;             // deterministic episodes per evaluation
  int64_t log_interval = 2000;           // steps between progress.csv rows
  int64_t checkpoint_interval = 20000;   // steps between checkpoints (0: only at the end)
  bool checkpoint_replay_buffer = true;  // exact resume needs it; costs disk
  int64_t keep_checkpoints = 2;          // older ones are deleted
  // Steps between snapshots of the agent without its replay buffer, all kept, in
  // snapshots/step_<steps>/sac.ckpt (0: none): the policy at that step, to evaluate afterwards
  // with more episodes than the in-training evaluation (scripts/evaluate-snapshots).
  int64_t snapshot_interval = 0;
  uint64_t seed = 0;  // env episode seeds; the agent has its own
  // run(): evaluate on another thread, on a copy of the actor taken at the evaluation's step,
  // while training goes on (the same episodes and results, in the same progress.csv row and
  // best/ as a serial evaluation); false evaluates on the training thread.
  bool concurrent_evaluation = true;
  // Further keys of the agent's update metrics (e.g. QAvatar's alpha) logged as train/<key>
  // columns and reported in TrainingProgress::metrics. Not a parameter: set by the caller.
  std::vector<std::string> extra_metrics = {};
  EventLogSpec event_log = {};  // not a parameter either: the method's
};

// ConfigError naming the first field out of its range.
void validate(const TrainerConfig& config);
void declare_trainer_parameters(qavatar_msgs::Parameters& params,
                                const std::string& prefix = "train.");
TrainerConfig trainer_config_from_parameters(const qavatar_msgs::Parameters& params,
                                             const std::string& prefix = "train.");

struct TrainingProgress {
  int64_t steps = 0;
  int64_t total_steps = 0;
  double steps_per_s = 0.0;  // over the recent window
  double eta_s = 0.0;
  int64_t episodes = 0;
  bool has_eval = false;
  int64_t last_eval_step = 0;
  double last_eval_mean = 0.0;
  double last_eval_std = 0.0;
  double best_eval_mean = 0.0;
  std::map<std::string, double> metrics;  // latest values of TrainerConfig::extra_metrics
};

// The record of one finished episode (training rollouts and the rollout/ columns).
struct EpisodeRecord {
  double ret = 0.0;
  int64_t length = 0;
  bool success = false;
};

class Trainer {
 public:
  // `train_env` and `eval_env` are two instances of the same task (evaluation never disturbs
  // the training episode). The agent, envs and directory must outlive the trainer.
  Trainer(const TrainerConfig& config, Sac& agent, Env& train_env, Env& eval_env,
          std::string run_dir);
  // Without environments: the caller brings the transitions and the evaluations (the learner
  // node) and drives the step-level API below; run() is not available.
  Trainer(const TrainerConfig& config, Sac& agent, std::string run_dir);
  ~Trainer();

  // Loads the newest complete checkpoint of the run directory. False when there is none.
  // The interrupted episode is not resumed (a simulator state is not checkpointed): its
  // transitions are kept and a new episode starts. CheckpointError/ConfigError on a bad file.
  bool resume();

  // Trains until total_steps or until `stop()` returns true (checked every step); writes a
  // checkpoint when it stops either way. `progress` is called about every `progress_period_s`.
  void run(const std::function<bool()>& stop,
           const std::function<void(const TrainingProgress&)>& progress,
           double progress_period_s = 2.0);

  // Step-level API; run() is this loop around an Env. Per transition, after the agent has
  // observed it and run its update:
  //   [record_episode_start()] record_step(...) [record_evaluation(...) when it returned true]
  //   finish_step()
  // begin() before the first step (after resume()), end() after the last.
  void begin();
  void record_episode_start();
  // Metric, episode and rate bookkeeping of the step just taken; `finished` is the episode
  // that this step ended, if any. True when an evaluation is due at this step.
  bool record_step(const std::map<std::string, double>& update_metrics,
                   const EpisodeRecord* finished);
  void record_evaluation(const EvaluationResult& result);
  // The progress.csv row and the checkpoint due at this step. True when a checkpoint was written.
  bool finish_step();
  // The final checkpoint (and final/ when total_steps were reached).
  void end();
  // Writes a checkpoint now (the learner node on SIGTERM).
  void save_checkpoint();
  // The evaluation stream of the next evaluation: its episode i resets with
  // episode_seed(config.seed, evaluation_stream(), i), in-process or on an evaluation sim.
  uint64_t evaluation_stream() const;
  // Further sections of each checkpoint's loop state (e.g. the learner's per-sim sequence
  // numbers); call before resume().
  void set_extra_state(std::function<void(StateList&)> add) { extra_state_ = std::move(add); }

  int64_t steps() const;
  const TrainerConfig& config() const { return config_; }
  const TrainingProgress& last_progress() const { return progress_; }

 private:
  void evaluate_now();
  // run()'s concurrent evaluation: started at the step it is due, completed (its result
  // recorded as of that step) when it has finished, or at once by wait_for_evaluation().
  void start_evaluation();
  void complete_evaluation_if_done();
  void wait_for_evaluation();
  void record_evaluation_at(const EvaluationResult& result, int64_t step);
  void write_best_eval_yaml(const EvaluationResult& result, int64_t step) const;
  void write_task_yaml() const;
  const std::string& task_name() const;
  const std::string& robot_name() const;
  std::map<std::string, double> log_row();
  void add_eval_columns(std::map<std::string, double>& row);
  void write_log_row();
  void write_checkpoint_files(const std::string& name, const std::string* agent_bytes,
                              const std::string& state_bytes);
  // The checkpointed loop state as one list; `steps` is the loop's step count (checked against
  // the agent's on resume).
  StateList loop_state(int64_t* steps);
  void load_legacy_loop_state(const CheckpointReader& state, int64_t* steps);
  static std::deque<EpisodeRecord> read_recent(ByteReader& r);
  std::string checkpoint_dir() const;
  void save_snapshot(int64_t steps) const;

  TrainerConfig config_;
  Sac& agent_;
  Env* train_env_;  // nullptr: transitions come from elsewhere
  Env* eval_env_;
  std::string run_dir_;
  std::unique_ptr<ProgressLog> log_;
  std::unique_ptr<ProgressLog> event_log_;  // config_.event_log's file, when it names one
  std::function<void(StateList&)> extra_state_;

  // loop state (checkpointed)
  int64_t episodes_ = 0;  // episodes started
  int64_t evaluations_ = 0;
  double best_eval_mean_ = -std::numeric_limits<double>::infinity();
  double elapsed_s_ = 0.0;            // training wall time before this process
  std::deque<EpisodeRecord> recent_;  // last 100 finished training episodes
  int64_t resumed_at_ = -1;

  // interval accumulators (not checkpointed: one log interval's averages)
  std::map<std::string, double> metric_sums_;
  int64_t metric_count_ = 0;
  bool eval_in_row_ = false;
  EvaluationResult last_eval_;
  TrainingProgress progress_;

  // off the training thread (run() only): one evaluation and one checkpoint write at a time
  struct Background;
  std::unique_ptr<Background> background_;

  // rates (this process)
  std::chrono::steady_clock::time_point start_, window_start_;
  int64_t window_start_steps_ = 0;
  double elapsed_before_ = 0.0;
};

}  // namespace qavatar_core
