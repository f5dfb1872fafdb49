#include "transition_sender.hpp"

#include <deque>

namespace qm = qavatar_msgs;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace qavatar_sim {

size_t transition_bytes(const qm::msg::Transition& t) {
  return sizeof(t) +
         sizeof(float) * (t.obs().capacity() + t.action().capacity() + t.next_obs().capacity());
}

size_t transition_bytes(size_t obs_dim, size_t act_dim) {
  qm::msg::Transition sample;
  sample.obs(std::vector<float>(obs_dim));
  sample.next_obs(std::vector<float>(obs_dim));
  sample.action(std::vector<float>(act_dim));
  return transition_bytes(sample);
}

TransitionSender::TransitionSender(qm::Publisher<qm::msg::Transition>& writer, size_t queue_bytes,
                                   bool learner_protocol, const qm::Logger& log)
    : writer_(writer),
      queue_(queue_bytes, [](const qm::msg::Transition& t) { return transition_bytes(t); }),
      learner_protocol_(learner_protocol),
      log_(log) {}

void TransitionSender::start(std::function<bool()> may_send, std::function<void()> every_second) {
  may_send_ = std::move(may_send);
  every_second_ = std::move(every_second);
  thread_ = std::thread([this] { run(); });
}

void TransitionSender::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void TransitionSender::drain(std::chrono::duration<double> limit) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(limit);
  // Under the learner protocol only a checkpoint releases what was sent, and none comes once
  // the run is over: wait for the sending alone. (Waiting for the release kept a sim whose
  // learner had been SIGKILLed and respawned for the whole limit: the dead learner's reader
  // stays matched until its lease ends, and the launcher's grace is as long.)
  auto pending = [this] { return learner_protocol_ ? queue_.unsent() : queue_.size(); };
  while (pending() > 0 && writer_.matched() > 0 && Clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
}

bool TransitionSender::has_room(size_t bytes, const char* pausing) {
  if (!queue_.full_for(bytes)) return true;
  ++full_pauses_;
  log_.warn_throttled(full_throttle_, "transition queue full (", queue_.size(), " transitions, ",
                      queue_.bytes() / 1024, " of ", queue_.capacity_bytes() / 1024,
                      " KiB): ", pausing, " until a reader drains it (", full_pauses_, " periods)");
  return false;
}

void TransitionSender::finish(std::chrono::duration<double> limit) {
  drain(limit);
  stop();
  if (queue_.size() > 0) {
    log_.warn(queue_.size(), " transition(s) still queued at exit (",
              learner_protocol_ ? "no learner checkpoint holds them" : "no reader took them", ")");
  }
}

size_t TransitionSender::requeue_in_flight() {
  const size_t n = queue_.requeue_in_flight();
  resent_ += n;
  return n;
}

size_t TransitionSender::requeue_from(uint64_t seq) {
  const size_t n = queue_.requeue_from(seq);
  resent_ += n;
  return n;
}

void TransitionSender::requeue_unconfirmed() {
  const size_t n = requeue_in_flight();
  if (n > 0) {
    log_.warn_throttled(requeue_throttle_, "a transition reader went away: ", n,
                        " unconfirmed transition(s) will be re-sent");
  }
}

// Publishes queued transitions; without the learner protocol releases them once every matched
// reader acknowledged them and re-queues them when a reader went away first. It alone may block
// on DDS. An acknowledgement is trusted only after kConfirmGrace without a reader leaving: Fast
// DDS drops a departing reader from the acknowledgement wait slightly before its matched status
// counts it as lost, so a sample that reader never confirmed could otherwise be released.
void TransitionSender::run() {
  constexpr auto kConfirmGrace = 250ms;
  struct Confirmed {
    uint64_t seq;           // everything up to here was acknowledged...
    uint64_t readers_lost;  // ...with this many readers lost so far...
    Clock::time_point at;   // ...at this time
  };
  std::deque<Confirmed> confirmed;
  auto last_poll = Clock::now();
  while (!stop_) {
    if (Clock::now() - last_poll > 1s) {
      last_poll = Clock::now();
      if (every_second_) every_second_();
    }
    const uint64_t lost = writer_.stats().readers_lost;
    if (!confirmed.empty() && confirmed.back().readers_lost != lost) {
      requeue_unconfirmed();
      confirmed.clear();
    }
    while (!confirmed.empty() && Clock::now() - confirmed.front().at >= kConfirmGrace) {
      // With the learner protocol only the learner's checkpoint releases (LearnerLink).
      if (!learner_protocol_) queue_.release_through(confirmed.front().seq);
      confirmed.pop_front();
    }
    // nobody to deliver to, or (learner protocol) no learner has admitted us yet: keep them
    if (writer_.matched() == 0 || (may_send_ && !may_send_())) {
      std::this_thread::sleep_for(20ms);
      continue;
    }
    auto batch = queue_.take_for_sending(256, 50ms);
    if (batch.empty()) continue;
    bool interrupted = !publish_batch(batch, lost);
    // With the learner protocol, delivery is the learner's business: what its checkpoint
    // holds is released and the rest is re-sent to a restarted learner, so the sender does not
    // wait for DDS acknowledgements (a round trip per batch would pace the whole graph once the
    // credit keeps the batches small).
    if (learner_protocol_) {
      if (interrupted) requeue_unconfirmed();
      continue;
    }
    if (!interrupted) interrupted = !acknowledged(lost);
    if (!interrupted && !stop_ && writer_.stats().readers_lost == lost && writer_.matched() > 0) {
      confirmed.push_back({batch.back().first, lost, Clock::now()});
    } else if (!stop_) {
      requeue_unconfirmed();
      confirmed.clear();
    }
  }
}

bool TransitionSender::publish_batch(
    const std::vector<std::pair<uint64_t, qm::msg::Transition>>& batch, uint64_t lost) {
  for (const auto& entry : batch) {
    while (!writer_.publish(entry.second)) {  // history full: the readers are slow
      ++retries_;
      log_.warn_throttled(history_throttle_, "transition history full, the sender waits (queue ",
                          queue_.bytes() / 1024, " KiB of ", queue_.capacity_bytes() / 1024,
                          " KiB)");
      if (stop_ || writer_.stats().readers_lost != lost) return false;
    }
    ++sent_;
  }
  return true;
}

// Delivered when every matched reader acknowledged, and none of them left meanwhile.
bool TransitionSender::acknowledged(uint64_t lost) {
  while (!stop_) {
    if (writer_.wait_for_acknowledgments(100ms)) return true;
    if (writer_.stats().readers_lost != lost) return false;
  }
  return true;  // stopping: the caller checks stop_ itself
}

}  // namespace qavatar_sim
