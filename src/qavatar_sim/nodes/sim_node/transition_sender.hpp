#pragma once

// sim_node's transition sender: a thread that publishes what the control loop queued and
// releases it once delivered, so that the loop never waits on DDS and nothing is dropped.
// Without the learner protocol an entry is delivered when every matched reader acknowledged it
// (and is re-sent when a reader went away first); under it the learner's checkpoint releases
// entries (LearnerLink) and the sender only sends.
#include <atomic>
#include <functional>
#include <thread>

#include "qavatar_msgs/logging.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "transition_queue.hpp"

namespace qavatar_sim {

using TransitionOutbox = TransitionQueue<qavatar_msgs::msg::Transition>;

// The memory one transition holds (the queue's unit).
size_t transition_bytes(const qavatar_msgs::msg::Transition& t);
// ... of one transition of an env with these sizes.
size_t transition_bytes(size_t obs_dim, size_t act_dim);

class TransitionSender {
 public:
  TransitionSender(qavatar_msgs::Publisher<qavatar_msgs::msg::Transition>& writer,
                   size_t queue_bytes, bool learner_protocol, const qavatar_msgs::Logger& log);
  ~TransitionSender() { stop(); }

  // `may_send`: false while transitions must wait (no learner has admitted us yet);
  // `every_second`: called from the sender thread about once a second.
  void start(std::function<bool()> may_send, std::function<void()> every_second);
  void stop();
  // Lets the readers take what is queued before the process goes away (at most `limit`);
  // under the learner protocol, until everything queued was sent.
  void drain(std::chrono::duration<double> limit);
  // Whether the queue has room for one more transition of `bytes`; when not, the control period
  // is counted as a pause and reported (throttled) as `pausing`, e.g. "episode paused".
  bool has_room(size_t bytes, const char* pausing);
  uint64_t full_pauses() const { return full_pauses_; }
  // At exit: drain (at most `limit`), stop, and warn about what is still queued.
  void finish(std::chrono::duration<double> limit);

  TransitionOutbox& queue() { return queue_; }
  const TransitionOutbox& queue() const { return queue_; }
  // Everything sent but not released is sent again (counted as re-sent); how many.
  size_t requeue_in_flight();
  // Everything from `seq` on is sent again (a hole the learner reported); how many.
  size_t requeue_from(uint64_t seq);

  uint64_t sent() const { return sent_.load(); }
  uint64_t resent() const { return resent_.load(); }
  uint64_t retries() const { return retries_.load(); }

 private:
  void run();
  // Publishes a batch, waiting while the history is full; false when interrupted (a reader
  // left, `lost` being the readers lost before, or a stop).
  bool publish_batch(const std::vector<std::pair<uint64_t, qavatar_msgs::msg::Transition>>& batch,
                     uint64_t lost);
  // Without the learner protocol: whether every matched reader acknowledged, none leaving.
  bool acknowledged(uint64_t lost);
  void requeue_unconfirmed();

  qavatar_msgs::Publisher<qavatar_msgs::msg::Transition>& writer_;
  TransitionOutbox queue_;
  const bool learner_protocol_;
  const qavatar_msgs::Logger& log_;
  uint64_t full_pauses_ = 0;  // control periods paused/held because the queue was full
  qavatar_msgs::Throttle full_throttle_{2.0};
  std::function<bool()> may_send_;
  std::function<void()> every_second_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> sent_{0}, resent_{0}, retries_{0};
  qavatar_msgs::Throttle history_throttle_{2.0}, requeue_throttle_{2.0};
};

}  // namespace qavatar_sim
