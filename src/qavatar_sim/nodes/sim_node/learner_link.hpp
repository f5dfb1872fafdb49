#pragma once

// sim_node's side of the learner protocol (docs/node_graph.md): which learner this sim is bound
// to, the credit a lockstep step waits for, what a checkpoint holds (released from the
// transition queue), holes to send again, and the evaluation requests of the evaluation role.
// Feedback this sim cannot verify (another run, another learner while ours is heard, credit or
// acknowledgements beyond what it produced) is counted, logged throttled and ignored.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "qavatar_msgs/logging.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "transition_sender.hpp"

namespace qavatar_sim {

class LearnerLink {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    uint32_t env_id = 0;
    uint64_t session = 0;  // this sim process's
    std::string run;       // the learner's run this sim feeds
    std::chrono::duration<double> learner_timeout{0.0};
    uint64_t credit_window = 0;
    bool evaluation_role = false;
  };
  struct EvaluationRequest {
    uint64_t id = 0;
    std::vector<uint64_t> seeds;
    uint64_t min_policy_version = 0;
  };
  struct Stats {
    uint64_t foreign = 0, other_learner = 0, implausible = 0, resend_requests = 0;
  };

  LearnerLink(Options o, TransitionSender& sender, const qavatar_msgs::Logger& log);
  // The listener thread touches the members below: it stops first.
  ~LearnerLink() { feedback_.reset(); }
  LearnerLink(const LearnerLink&) = delete;
  LearnerLink& operator=(const LearnerLink&) = delete;

  // Subscribes to the learners' feedback on `node`; `changed` runs (on a DDS listener thread)
  // after every feedback that was obeyed. Unsubscribes when destroyed.
  void listen(qavatar_msgs::Node& node, std::function<void()> changed);
  // DDS listener thread.
  void on_feedback(const qavatar_msgs::msg::LearnerFeedback& f);

  // Control loop.
  uint64_t next_seq();      // a transition is produced: its sequence number
  bool has_credit() const;  // the next transition is within the learner's credit
  bool bound() const;       // a learner admitted us: transitions may go out
  bool learner_has_weights() const;
  std::optional<EvaluationRequest> take_evaluation_request();
  uint64_t take_learner_restarts();  // re-bindings to a new learner session since the last call
  Stats stats() const;

 private:
  bool plausible(uint64_t credit, uint64_t held);
  void resend_on_request(uint64_t from, Clock::time_point now);
  void take_evaluation_request_of(const qavatar_msgs::msg::LearnerFeedback& f);

  static constexpr size_t kMaxEvalEpisodes = 1000;
  const Options o_;
  TransitionSender& sender_;
  const qavatar_msgs::Logger& log_;
  std::function<void()> changed_;
  std::unique_ptr<qavatar_msgs::Subscription<qavatar_msgs::msg::LearnerFeedback>> feedback_;

  mutable std::mutex mutex_;
  uint64_t produced_ = 0;         // transitions produced (the last seq)
  uint64_t credit_through_ = 0;   // a lockstep step may produce seq <= this
  uint64_t learner_session_ = 0;  // the learner this sim is bound to (0: none yet)
  Clock::time_point learner_heard_;
  bool learner_has_weights_ = false;
  uint64_t learner_restarts_ = 0;
  uint64_t resend_from_ = 0;     // the last hole the learner reported...
  Clock::time_point resend_at_;  // ...and when it was handled
  uint64_t eval_request_seen_ = 0;
  std::optional<EvaluationRequest> eval_request_;  // not started yet
  Stats stats_;
  qavatar_msgs::Throttle throttle_{2.0}, resend_throttle_{2.0};
};

}  // namespace qavatar_sim
