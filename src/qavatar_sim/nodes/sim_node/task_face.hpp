#pragma once

// sim_node's task face: what the environment says over DDS besides the arm. Observations and
// episode summaries (reliable), transitions (the TransitionSender publishes them), and the
// latched env_spec that says what runs here (docs/node_graph.md).
#include <memory>
#include <string>
#include <vector>

#include "qavatar_core/env.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/shutdown.hpp"

namespace qavatar_sim {

class TaskFace {
 public:
  // `ns`: the arm's namespace (no slashes). Under the learner protocol the transition writer keeps
  // only its newest samples (reliable_stream; the sim's queue is the retransmission buffer and the
  // learner repairs holes), so no reader that never takes can block it; without it, DDS
  // acknowledgements confirm delivery: keep all.
  TaskFace(qavatar_msgs::Node& node, const std::string& ns, bool learner_protocol, uint32_t env_id,
           uint64_t session);

  struct Ids {
    uint32_t episode = 0, step = 0;
  };
  // False when the write timed out.
  bool publish_observation(Ids ids, const std::vector<double>& obs, bool evaluation,
                           uint64_t min_policy_version);
  qavatar_msgs::msg::Transition transition(Ids ids, uint64_t seq, const std::vector<double>& obs,
                                           const std::vector<double>& applied_action,
                                           const qavatar_core::StepResult& r) const;
  // The summary of the episode that ended at `ids` (its step: the episode's length).
  bool publish_episode(Ids ids, double episode_return, bool success, bool evaluation,
                       uint64_t policy_version);
  void publish_env_spec(const qavatar_core::EnvSpec& spec, const std::string& role,
                        const std::string& run);

  // Until `n` transition readers matched, or a shutdown.
  void wait_for_transition_readers(size_t n, qavatar_msgs::ShutdownSignal& shutdown) {
    while (!shutdown.requested() && transition_->matched() < n)
      shutdown.wait_for(std::chrono::milliseconds(20));
  }
  qavatar_msgs::Publisher<qavatar_msgs::msg::Transition>& transition_writer() {
    return *transition_;
  }
  bool wait_for_episode_acknowledgments(std::chrono::duration<double> timeout) {
    return episode_->wait_for_acknowledgments(timeout);
  }
  std::vector<qavatar_msgs::WriterStats> writer_stats() const;
  uint32_t env_id() const { return env_id_; }

 private:
  const uint32_t env_id_;
  const uint64_t session_;
  std::unique_ptr<qavatar_msgs::Publisher<qavatar_msgs::msg::Observation>> observation_;
  std::unique_ptr<qavatar_msgs::Publisher<qavatar_msgs::msg::Transition>> transition_;
  std::unique_ptr<qavatar_msgs::Publisher<qavatar_msgs::msg::EpisodeSummary>> episode_;
  std::unique_ptr<qavatar_msgs::Publisher<qavatar_msgs::msg::EnvSpec>> env_spec_;
};

}  // namespace qavatar_sim
