#pragma once

// Which Actions answer this env now, and the evaluation under way. The arm face asks from DDS
// listener threads (accept); the control loop advances the (episode, step) ids and the
// evaluation. An action of another env or with other ids is counted here and never reaches the
// arm; the control loop takes the counts to log them (take_ignored). Thread-safe.
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

namespace qavatar_sim {

class ActionAdmission {
 public:
  struct Ids {
    uint32_t episode = 0, step = 0;
  };
  struct Ignored {
    uint64_t wrong_env = 0;  // env_id of another env (a shared namespace)
    uint32_t last_wrong_env = 0;
    uint64_t stale = 0;  // other ids, or older weights than an evaluation asked for
  };

  // Lockstep: an action must carry the pending (episode, step); realtime: the episode.
  ActionAdmission(uint32_t env_id, bool lockstep) : env_id_(env_id), lockstep_(lockstep) {}

  // Listener thread: whether an action with these fields answers this env now.
  bool accept(uint32_t env_id, uint32_t episode, uint32_t step, uint64_t policy_version) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (env_id != env_id_) {
      ++ignored_.wrong_env;
      ignored_.last_wrong_env = env_id;
      return false;
    }
    const bool stale = (lockstep_ && (episode != ids_.episode || step != ids_.step)) ||
                       (in_evaluation_ && policy_version < eval_min_version_) ||
                       (!lockstep_ && episode != ids_.episode);
    if (stale) ++ignored_.stale;
    return !stale;
  }
  // The same for a message with these fields (qavatar_msgs::msg::Action).
  template <typename Action>
  bool accept_message(const Action& a) {
    return accept(a.env_id(), a.episode(), a.step(), a.policy_version());
  }
  // What accept() refused since the last call.
  Ignored take_ignored() {
    std::lock_guard<std::mutex> lock(mutex_);
    Ignored i = ignored_;
    ignored_ = {};
    return i;
  }

  Ids ids() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return ids_;
  }
  void start_episode() {
    std::lock_guard<std::mutex> lock(mutex_);
    ids_.step = 0;
  }
  void next_step() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++ids_.step;
  }
  void next_episode() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++ids_.episode;
  }

  // Evaluation role: the seeds of a request and the oldest weights that may answer it.
  void begin_evaluation(const std::vector<uint64_t>& seeds, uint64_t min_policy_version) {
    std::lock_guard<std::mutex> lock(mutex_);
    eval_seeds_.assign(seeds.begin(), seeds.end());
    eval_min_version_ = min_policy_version;
    in_evaluation_ = !eval_seeds_.empty();
  }
  bool in_evaluation() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return in_evaluation_;
  }
  // The seed of the evaluation's next episode; 0 when none is left.
  uint64_t take_evaluation_seed() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (eval_seeds_.empty()) return 0;
    const uint64_t seed = eval_seeds_.front();
    eval_seeds_.pop_front();
    return seed;
  }
  // After an evaluation episode: true when it was the request's last (the evaluation ends).
  bool finish_evaluation_episode() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!eval_seeds_.empty()) return false;
    in_evaluation_ = false;
    return true;
  }
  // The oldest policy version that may answer the next observation: the evaluation's, or,
  // once the learner has published weights, 1 (a training step is never answered at random).
  uint64_t min_policy_version(bool learner_has_weights) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return in_evaluation_ ? eval_min_version_ : learner_has_weights ? 1 : 0;
  }

 private:
  const uint32_t env_id_;
  const bool lockstep_;
  mutable std::mutex mutex_;
  Ids ids_;
  Ignored ignored_;
  bool in_evaluation_ = false;
  uint64_t eval_min_version_ = 0;
  std::deque<uint64_t> eval_seeds_;  // of the request under way
};

}  // namespace qavatar_sim
