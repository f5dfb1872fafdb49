#include "qavatar_core/rl/trainer.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <optional>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/io/atomic_file.hpp"
#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/io/progress_log.hpp"
#include "qavatar_core/io/state_list.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_msgs/config_table.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"

namespace qavatar_core {

namespace {

constexpr size_t kRolloutWindow = 100;  // SB3's ep_info_buffer
constexpr uint64_t kTrainStream = 0;
constexpr uint64_t kEvalStreamBase = 1000;

namespace fs = std::filesystem;

std::string checkpoint_name(int64_t steps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "ckpt_%08lld", static_cast<long long>(steps));
  return buf;
}

std::vector<std::string> log_columns(const std::vector<std::string>& extra_metrics) {
  std::vector<std::string> columns = {
      "time/total_timesteps", "time/time_elapsed",   "time/fps",
      "time/episodes",        "rollout/ep_rew_mean", "rollout/ep_len_mean",
      "rollout/success_rate", "eval/mean_reward",    "eval/std_reward",
      "eval/mean_ep_length",  "eval/success_rate",   "train/n_updates",
      "train/n_skipped",      "train/critic_loss",   "train/actor_loss",
      "train/ent_coef",       "train/ent_coef_loss", "train/entropy",
      "train/q_mean"};
  for (const std::string& key : extra_metrics) columns.push_back("train/" + key);
  return columns;
}

}  // namespace

namespace {

// The train section: one table for declare, read and validate.
const qavatar_msgs::ConfigTable<TrainerConfig>& trainer_table() {
  using C = TrainerConfig;
  static const auto table =
      qavatar_msgs::ConfigTable<C>("trainer config")
          .range("total_steps", &C::total_steps, 1, 1e10, "environment steps to train")
          .range("eval_interval", &C::eval_interval, 0, 1e9, "steps between evaluations (0: never)")
          .range("eval_episodes", &C::eval_episodes, 1, 1000,
                 "deterministic episodes per evaluation")
          .range("log_interval", &C::log_interval, 1, 1e9, "steps between progress.csv rows")
          .range("checkpoint_interval", &C::checkpoint_interval, 0, 1e9,
                 "steps between checkpoints (0: only at the end)")
          .flag("concurrent_evaluation", &C::concurrent_evaluation,
                "evaluate on a second thread while training goes on (same results)")
          .flag("checkpoint_replay_buffer", &C::checkpoint_replay_buffer,
                "store the replay buffer in checkpoints (needed for exact resume)")
          .range("keep_checkpoints", &C::keep_checkpoints, 1, 1000,
                 "checkpoints kept; older ones are deleted")
          .range("snapshot_interval", &C::snapshot_interval, 0, 1e9,
                 "steps between kept snapshots of the agent without its replay buffer, "
                 "snapshots/step_<steps>/sac.ckpt (0: none)");
  return table;
}

}  // namespace

void validate(const TrainerConfig& c) { trainer_table().validate(c); }

struct Trainer::Background {
  bool checkpoints = false;   // save_checkpoint() hands the files to `writing`
  std::future<void> writing;  // the checkpoint being written
  std::future<EvaluationResult> evaluation;
  int64_t evaluation_step = 0;
  // While it runs the evaluation has a core of its own: the BLAS stays at one thread (two
  // BLAS threads beside it made SAC 6 % slower than one thread, measured end to end).
  std::optional<BlasThreadsScope> evaluation_core;
  std::deque<std::map<std::string, double>> rows;  // held until the evaluation is in
};

void declare_trainer_parameters(qavatar_msgs::Parameters& p, const std::string& prefix) {
  trainer_table().declare(p, prefix);
}

TrainerConfig trainer_config_from_parameters(const qavatar_msgs::Parameters& p,
                                             const std::string& prefix) {
  return trainer_table().read(p, prefix);
}

Trainer::Trainer(const TrainerConfig& config, Sac& agent, Env& train_env, Env& eval_env,
                 std::string run_dir)
    : config_(config),
      agent_(agent),
      train_env_(&train_env),
      eval_env_(&eval_env),
      run_dir_(std::move(run_dir)),
      background_(std::make_unique<Background>()) {
  fs::create_directories(checkpoint_dir());
  fs::create_directories(run_dir_ + "/best");
}

Trainer::Trainer(const TrainerConfig& config, Sac& agent, std::string run_dir)
    : config_(config),
      agent_(agent),
      train_env_(nullptr),
      eval_env_(nullptr),
      run_dir_(std::move(run_dir)),
      background_(std::make_unique<Background>()) {
  fs::create_directories(checkpoint_dir());
  fs::create_directories(run_dir_ + "/best");
}

uint64_t Trainer::evaluation_stream() const {
  return kEvalStreamBase + static_cast<uint64_t>(evaluations_);
}

Trainer::~Trainer() = default;

int64_t Trainer::steps() const { return agent_.env_steps(); }

std::string Trainer::checkpoint_dir() const { return run_dir_ + "/checkpoints"; }

bool Trainer::resume() {
  const std::string latest_path = checkpoint_dir() + "/latest";
  std::ifstream latest(latest_path);
  std::string name;
  if (!latest || !std::getline(latest, name) || name.empty()) return false;
  const std::string base = checkpoint_dir() + "/" + name;
  agent_.load_checkpoint(base + ".sac");
  int64_t steps = -1;
  const CheckpointReader state(base + ".state");
  if (state.has("trainer_state")) {
    load_legacy_loop_state(state, &steps);
  } else {
    loop_state(&steps).load(state);
  }
  if (steps != agent_.env_steps()) {
    throw CheckpointError(base + ".state: loop state is at step " + std::to_string(steps) +
                          " but the agent checkpoint at step " +
                          std::to_string(agent_.env_steps()));
  }
  progress_.best_eval_mean = best_eval_mean_;
  resumed_at_ = steps;
  return true;
}

// The recent-episode list as both checkpoint layouts store it: a count, then the records.
std::deque<EpisodeRecord> Trainer::read_recent(ByteReader& r) {
  const auto n = r.get<uint64_t>();
  if (n > 1000000) throw CheckpointError("trainer.recent: " + std::to_string(n) + " episodes");
  std::deque<EpisodeRecord> recent(n);
  for (auto& e : recent) {
    e.ret = r.get<double>();
    e.length = r.get<int64_t>();
    e.success = r.get<uint8_t>() != 0;
  }
  return recent;
}

StateList Trainer::loop_state(int64_t* steps) {
  StateList l;
  l.values("trainer.counters", steps, &episodes_, &evaluations_, &best_eval_mean_, &elapsed_s_);
  l.add(
      "trainer.recent",
      [this](ByteWriter& w) {
        w.put<uint64_t>(recent_.size());
        for (const auto& r : recent_) {  // field by field: the struct has padding
          w.put<double>(r.ret);
          w.put<int64_t>(r.length);
          w.put<uint8_t>(r.success ? 1 : 0);
        }
      },
      [this](ByteReader& r) -> std::function<void()> {
        std::deque<EpisodeRecord> staged = read_recent(r);
        return [this, staged] { recent_ = staged; };
      });
  l.values("trainer.eval", &progress_.has_eval, &progress_.last_eval_step,
           &progress_.last_eval_mean, &progress_.last_eval_std);
  if (extra_state_) extra_state_(l);
  return l;
}

// Checkpoints written before the state list (one "trainer_state" section, the same fields in
// order), so that runs started by earlier builds still resume.
void Trainer::load_legacy_loop_state(const CheckpointReader& state, int64_t* steps) {
  ByteReader in(state.section("trainer_state"), state.path());
  *steps = in.get<int64_t>();
  const auto episodes = in.get<int64_t>();
  const auto evaluations = in.get<int64_t>();
  const auto best = in.get<double>();
  const auto elapsed = in.get<double>();
  std::deque<EpisodeRecord> recent = read_recent(in);
  TrainingProgress p = progress_;
  p.has_eval = in.get<uint8_t>() != 0;
  p.last_eval_step = in.get<int64_t>();
  p.last_eval_mean = in.get<double>();
  p.last_eval_std = in.get<double>();
  episodes_ = episodes;
  evaluations_ = evaluations;
  best_eval_mean_ = best;
  elapsed_s_ = elapsed;
  recent_ = std::move(recent);
  progress_ = p;
}

void Trainer::save_checkpoint() {
  wait_for_evaluation();  // the loop state includes every evaluation due so far
  const int64_t steps = agent_.env_steps();
  const std::string name = checkpoint_name(steps);
  int64_t saved_steps = steps;
  CheckpointWriter state;  // in memory: small
  state.add("manifest",
            format_manifest({{"kind", "trainer_state"}, {"steps", std::to_string(steps)}}));
  loop_state(&saved_steps).save(state);
  state.commit();
  Background& b = *background_;
  if (b.writing.valid()) b.writing.get();  // one write at a time; its error surfaces here
  if (b.checkpoints) {
    // Taken now (a copy of the agent and its buffer), written while training goes on.
    b.writing =
        std::async(std::launch::async,
                   [this, name, agent = agent_.checkpoint_image(config_.checkpoint_replay_buffer),
                    loop = state.image()] { write_checkpoint_files(name, &agent, loop); });
  } else {
    write_checkpoint_files(name, nullptr, state.image());
  }
}

// The agent's file (from `agent_bytes`, or streamed from the agent when null), the loop
// state's, then `latest`, then the old checkpoints go. Reads nothing that training changes.
void Trainer::write_checkpoint_files(const std::string& name, const std::string* agent_bytes,
                                     const std::string& state_bytes) {
  const std::string base = checkpoint_dir() + "/" + name;
  if (agent_bytes != nullptr) {
    write_file_atomically(base + ".sac", *agent_bytes);
  } else {
    agent_.save_checkpoint(base + ".sac", config_.checkpoint_replay_buffer);
  }
  write_file_atomically(base + ".state", state_bytes);
  // Only now does `latest` move: a crash before this line leaves the previous one in force.
  write_file_atomically(checkpoint_dir() + "/latest", name + "\n");
  // Keep the newest keep_checkpoints (names sort by step: zero-padded).
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(checkpoint_dir())) {
    const fs::path file = entry.path().filename();
    if (file.extension() == ".state" && file.string().rfind("ckpt_", 0) == 0) {
      names.push_back(file.stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  const auto keep = static_cast<size_t>(config_.keep_checkpoints);
  std::error_code ignored;  // a file that cannot be deleted costs disk, not the run
  for (size_t i = 0; i + keep < names.size(); ++i) {
    if (names[i] == name) continue;
    fs::remove(checkpoint_dir() + "/" + names[i] + ".sac", ignored);
    fs::remove(checkpoint_dir() + "/" + names[i] + ".state", ignored);
  }
}

void Trainer::evaluate_now() {
  record_evaluation(evaluate_policy(
      *eval_env_, [this](const std::vector<double>& obs) { return agent_.act(obs, true); },
      static_cast<int>(config_.eval_episodes), config_.seed, evaluation_stream()));
}

void Trainer::start_evaluation() {
  wait_for_evaluation();  // one at a time
  Background& b = *background_;
  b.evaluation_step = agent_.env_steps();
  b.evaluation_core.emplace(1);
  b.evaluation = std::async(
      std::launch::async, [this, policy = agent_.deterministic_policy_copy(),
                           best = best_eval_mean_, candidate = agent_.checkpoint_image(false),
                           stream = evaluation_stream(), step = b.evaluation_step] {
        EvaluationResult result = evaluate_policy(
            *eval_env_, policy, static_cast<int>(config_.eval_episodes), config_.seed, stream);
        if (result.mean_return() > best) {  // best/ as of the evaluation's step
          write_file_atomically(run_dir_ + "/best/sac.ckpt", candidate);
          write_best_eval_yaml(result, step);
        }
        return result;
      });
}

void Trainer::complete_evaluation_if_done() {
  Background& b = *background_;
  if (b.evaluation.valid() &&
      b.evaluation.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    wait_for_evaluation();
  }
}

void Trainer::wait_for_evaluation() {
  Background& b = *background_;
  if (!b.evaluation.valid()) return;
  const EvaluationResult result = b.evaluation.get();
  b.evaluation_core.reset();
  record_evaluation_at(result, b.evaluation_step);
  // The rows held meanwhile, the first with the evaluation's columns, as a serial run has them.
  while (!b.rows.empty()) {
    std::map<std::string, double> row = std::move(b.rows.front());
    b.rows.pop_front();
    add_eval_columns(row);
    log_->write(row);
  }
}

void Trainer::record_evaluation(const EvaluationResult& result) {
  const int64_t step = agent_.env_steps();
  if (result.mean_return() > best_eval_mean_) {
    agent_.save_checkpoint(run_dir_ + "/best/sac.ckpt", false);
    write_best_eval_yaml(result, step);
  }
  record_evaluation_at(result, step);
}

void Trainer::record_evaluation_at(const EvaluationResult& result, int64_t step) {
  ++evaluations_;
  last_eval_ = result;
  eval_in_row_ = true;
  progress_.has_eval = true;
  progress_.last_eval_step = step;
  progress_.last_eval_mean = last_eval_.mean_return();
  progress_.last_eval_std = last_eval_.std_return();
  best_eval_mean_ = std::max(best_eval_mean_, last_eval_.mean_return());
  progress_.best_eval_mean = best_eval_mean_;
}

// The env's names in-process; the learner node (no env) has them from the sims' spec.
const std::string& Trainer::task_name() const {
  return eval_env_ ? eval_env_->spec().task : agent_.dims().task;
}
const std::string& Trainer::robot_name() const {
  return eval_env_ ? eval_env_->spec().robot : agent_.dims().robot;
}

// The run's task as the report keys its baselines: a task's version changes its scores.
void Trainer::write_task_yaml() const {
  const SacDims& dims = agent_.dims();
  const int version = eval_env_ ? eval_env_->spec().task_version : dims.task_version;
  YAML::Emitter yaml;
  yaml << YAML::BeginMap << YAML::Key << "task" << YAML::Value << task_name() << YAML::Key
       << "robot" << YAML::Value << robot_name() << YAML::Key << "task_version" << YAML::Value
       << version << YAML::EndMap;
  write_file_atomically(run_dir_ + "/task.yaml", std::string(yaml.c_str()) + "\n");
}

void Trainer::write_best_eval_yaml(const EvaluationResult& result, int64_t step) const {
  // The emitter quotes and escapes the env's names as YAML needs (they are free text).
  YAML::Emitter yaml;
  yaml.SetDoublePrecision(10);
  yaml << YAML::BeginMap << YAML::Key << "task" << YAML::Value << task_name() << YAML::Key
       << "robot" << YAML::Value << robot_name() << YAML::Key << "steps" << YAML::Value << step
       << YAML::Key << "eval_episodes" << YAML::Value << config_.eval_episodes << YAML::Key
       << "eval_mean_return" << YAML::Value << result.mean_return() << YAML::Key
       << "eval_std_return" << YAML::Value << result.std_return() << YAML::Key
       << "eval_success_rate" << YAML::Value << result.success_rate() << YAML::EndMap;
  write_file_atomically(run_dir_ + "/best/eval.yaml", std::string(yaml.c_str()) + "\n");
}

std::map<std::string, double> Trainer::log_row() {
  std::map<std::string, double> row;
  row["time/total_timesteps"] = static_cast<double>(agent_.env_steps());
  row["time/time_elapsed"] = elapsed_s_;
  row["time/fps"] = progress_.steps_per_s;
  row["time/episodes"] = static_cast<double>(episodes_);
  if (!recent_.empty()) {
    double ret = 0, len = 0, succ = 0;
    for (const auto& r : recent_) {
      ret += r.ret;
      len += static_cast<double>(r.length);
      succ += r.success ? 1.0 : 0.0;
    }
    const double n = static_cast<double>(recent_.size());
    row["rollout/ep_rew_mean"] = ret / n;
    row["rollout/ep_len_mean"] = len / n;
    row["rollout/success_rate"] = succ / n;
  }
  row["train/n_updates"] = static_cast<double>(agent_.n_updates());
  row["train/n_skipped"] = static_cast<double>(agent_.n_skipped());
  if (metric_count_ > 0) {
    // Means over the interval's gradient steps (SB3 logs the last one; a mean is steadier).
    for (const auto& [key, sum] : metric_sums_) {
      row["train/" + (key == "entropy_coef"        ? std::string("ent_coef")
                      : key == "entropy_coef_loss" ? std::string("ent_coef_loss")
                                                   : key)] =
          sum / static_cast<double>(metric_count_);
    }
  }
  metric_sums_.clear();
  metric_count_ = 0;
  return row;
}

// The last evaluation's columns go in the first row written after it.
void Trainer::add_eval_columns(std::map<std::string, double>& row) {
  if (!eval_in_row_) return;
  row["eval/mean_reward"] = last_eval_.mean_return();
  row["eval/std_reward"] = last_eval_.std_return();
  double len = 0;
  for (int l : last_eval_.lengths) len += l;
  row["eval/mean_ep_length"] = last_eval_.lengths.empty() ? 0 : len / last_eval_.lengths.size();
  row["eval/success_rate"] = last_eval_.success_rate();
  eval_in_row_ = false;
}

void Trainer::write_log_row() {
  std::map<std::string, double> row = log_row();
  if (background_->evaluation.valid()) {  // its columns belong in this row: hold it
    background_->rows.push_back(std::move(row));
    return;
  }
  add_eval_columns(row);
  log_->write(row);
}

void Trainer::begin() {
  log_ = std::make_unique<ProgressLog>(run_dir_ + "/progress.csv",
                                       log_columns(config_.extra_metrics), resumed_at_);
  if (!config_.event_log.file.empty()) {
    std::vector<std::string> columns = {"time/total_timesteps"};
    columns.insert(columns.end(), config_.event_log.keys.begin(), config_.event_log.keys.end());
    event_log_ = std::make_unique<ProgressLog>(run_dir_ + "/" + config_.event_log.file,
                                               std::move(columns), resumed_at_);
  }
  write_task_yaml();
  progress_.total_steps = config_.total_steps;
  progress_.steps = agent_.env_steps();
  start_ = window_start_ = std::chrono::steady_clock::now();
  window_start_steps_ = agent_.env_steps();
  elapsed_before_ = elapsed_s_;
}

void Trainer::record_episode_start() { ++episodes_; }

bool Trainer::record_step(const Metrics& metrics, const EpisodeRecord* finished) {
  static const char* const kLogged[] = {"critic_loss",       "actor_loss", "entropy_coef",
                                        "entropy_coef_loss", "entropy",    "q_mean"};
  if (!metrics.empty() && metrics.count("skipped") && metrics.at("skipped") == 0.0) {
    for (const char* key : kLogged) {
      auto it = metrics.find(key);
      if (it != metrics.end()) metric_sums_[key] += it->second;
    }
    for (const std::string& key : config_.extra_metrics) {
      auto it = metrics.find(key);
      if (it == metrics.end()) continue;
      metric_sums_[key] += it->second;
      progress_.metrics[key] = it->second;
    }
    ++metric_count_;
  }
  const auto flag = event_log_ ? metrics.find(config_.event_log.flag) : metrics.end();
  if (flag != metrics.end() && flag->second == 1.0) {
    std::map<std::string, double> row = {
        {"time/total_timesteps", static_cast<double>(agent_.env_steps())}};
    for (const std::string& key : config_.event_log.keys) {
      auto it = metrics.find(key);
      if (it != metrics.end()) row[key] = it->second;
    }
    event_log_->write(row);
  }
  if (finished != nullptr) {
    recent_.push_back(*finished);
    if (recent_.size() > kRolloutWindow) recent_.pop_front();
  }

  const int64_t steps = agent_.env_steps();
  const auto now = std::chrono::steady_clock::now();
  elapsed_s_ = elapsed_before_ + std::chrono::duration<double>(now - start_).count();
  const double window_s = std::chrono::duration<double>(now - window_start_).count();
  if (window_s >= 10.0) {  // rate over a recent window, not since the start
    progress_.steps_per_s = static_cast<double>(steps - window_start_steps_) / window_s;
    window_start_ = now;
    window_start_steps_ = steps;
  } else if (progress_.steps_per_s == 0.0 && window_s > 0.5) {
    progress_.steps_per_s = static_cast<double>(steps - window_start_steps_) / window_s;
  }
  progress_.steps = steps;
  progress_.episodes = episodes_;
  progress_.eta_s = progress_.steps_per_s > 0
                        ? static_cast<double>(config_.total_steps - steps) / progress_.steps_per_s
                        : 0.0;
  return config_.eval_interval > 0 && steps % config_.eval_interval == 0;
}

// The agent as it is after this step's update: the actor an evaluation due at this step uses.
void Trainer::save_snapshot(int64_t steps) const {
  char name[32];
  std::snprintf(name, sizeof name, "step_%010lld", static_cast<long long>(steps));
  const std::string dir = run_dir_ + "/snapshots/" + name;
  fs::create_directories(dir);
  write_file_atomically(dir + "/sac.ckpt", agent_.checkpoint_image(false));
}

bool Trainer::finish_step() {
  const int64_t steps = agent_.env_steps();
  if (steps % config_.log_interval == 0) write_log_row();
  if (config_.snapshot_interval > 0 && steps % config_.snapshot_interval == 0) {
    save_snapshot(steps);
  }
  if (config_.checkpoint_interval > 0 && steps % config_.checkpoint_interval == 0 &&
      steps < config_.total_steps) {
    save_checkpoint();
    return true;
  }
  return false;
}

void Trainer::end() {
  wait_for_evaluation();
  background_->checkpoints = false;  // the last one is written before end() returns
  save_checkpoint();
  if (agent_.env_steps() >= config_.total_steps) {
    fs::create_directories(run_dir_ + "/final");
    agent_.save_checkpoint(run_dir_ + "/final/sac.ckpt", false);
  }
}

void Trainer::run(const std::function<bool()>& stop,
                  const std::function<void(const TrainingProgress&)>& progress,
                  double progress_period_s) {
  if (train_env_ == nullptr) throw std::logic_error("Trainer::run needs environments");
  begin();
  background_->checkpoints = true;
  // An episode starts at the top of the loop, so a checkpoint taken at an episode boundary
  // resumes exactly where an uninterrupted run would continue.
  std::vector<double> obs;
  bool need_reset = true;
  EpisodeRecord episode;
  auto last_report = std::chrono::steady_clock::now();

  while (agent_.env_steps() < config_.total_steps && !stop()) {
    if (need_reset) {
      obs = train_env_->reset(
          episode_seed(config_.seed, kTrainStream, static_cast<uint64_t>(episodes_)));
      record_episode_start();
      need_reset = false;
      episode = EpisodeRecord{};
    }
    std::vector<double> action = agent_.act(obs);
    StepResult step = train_env_->step(action);
    agent_.observe({obs, action, step.reward, step.observation, step.terminated, step.truncated});
    episode.ret += step.reward;
    ++episode.length;
    episode.success = episode.success || step.info.success;

    const Metrics metrics = agent_.update();
    const bool done = step.terminated || step.truncated;
    if (done) {
      need_reset = true;
    } else {
      obs = std::move(step.observation);
    }
    if (record_step(metrics, done ? &episode : nullptr)) {
      if (config_.concurrent_evaluation) {
        start_evaluation();
      } else {
        evaluate_now();
      }
    }
    finish_step();
    complete_evaluation_if_done();
    const auto now = std::chrono::steady_clock::now();
    if (progress && std::chrono::duration<double>(now - last_report).count() >= progress_period_s) {
      progress(progress_);
      last_report = now;
    }
  }
  end();
  if (progress) progress(progress_);
}

}  // namespace qavatar_core
