#include "learner_link.hpp"

#include <algorithm>

#include "qavatar_msgs/learner_protocol.hpp"
#include "qavatar_msgs/topics.hpp"

namespace qm = qavatar_msgs;

namespace qavatar_sim {

LearnerLink::LearnerLink(Options o, TransitionSender& sender, const qm::Logger& log)
    : o_(std::move(o)), sender_(sender), log_(log), credit_through_(o_.credit_window) {}

void LearnerLink::listen(qm::Node& node, std::function<void()> changed) {
  changed_ = std::move(changed);
  using qm::topics::Topic;
  feedback_ = node.create_subscription<qm::msg::LearnerFeedback>(
      qm::topics::name(Topic::kLearnerFeedback), qm::topics::qos(Topic::kLearnerFeedback),
      [this](const qm::msg::LearnerFeedback& f) { on_feedback(f); });
}

void LearnerLink::on_feedback(const qm::msg::LearnerFeedback& f) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    if (f.run() != o_.run) {
      ++stats_.foreign;
      log_.warn_throttled(throttle_, "ignored learner feedback of run '", f.run(),
                          "' (this sim's run is '", o_.run, "'; ", stats_.foreign, " so far)");
      return;
    }
    const size_t n = std::min({f.env_ids().size(), f.sessions().size(), f.credit_through().size(),
                               f.checkpointed_through().size()});
    size_t ours = n;
    for (size_t i = 0; i < n && ours == n; ++i)
      if (f.env_ids()[i] == o_.env_id && f.sessions()[i] == o_.session) ours = i;
    // A training sim binds to a learner that admitted it; the evaluation sim to the run's.
    const bool admits_us = o_.evaluation_role || ours < n;
    if (f.learner_session() != learner_session_) {
      const bool bound_is_heard =
          learner_session_ != 0 && now - learner_heard_ < o_.learner_timeout;
      if (bound_is_heard || !admits_us || f.learner_session() == 0) {
        if (learner_session_ != 0) {
          ++stats_.other_learner;
          log_.warn_throttled(throttle_, "ignored feedback of learner session ",
                              f.learner_session(), " (bound to ", learner_session_, "; ",
                              stats_.other_learner, " so far)");
        }
        return;
      }
      if (learner_session_ != 0) {  // a restarted learner: re-send everything still held
        ++learner_restarts_;
        sender_.requeue_in_flight();
      }
      learner_session_ = f.learner_session();
      eval_request_seen_ = 0;  // the new learner's requests, whatever its counter says
    }
    learner_heard_ = now;
    if (ours < n) {
      const uint64_t credit = f.credit_through()[ours], held = f.checkpointed_through()[ours];
      if (plausible(credit, held)) {
        credit_through_ = std::max(credit_through_, credit);
        learner_has_weights_ = f.policy_version() > 0;
        sender_.queue().release_through(held);
        if (ours < f.resend_from().size()) resend_on_request(f.resend_from()[ours], now);
      }
    }
    if (o_.evaluation_role && f.eval_request() > eval_request_seen_) take_evaluation_request_of(f);
  }
  if (changed_) changed_();
}

// Credit beyond what was produced plus our window, or an acknowledgement of what was never
// produced, is nothing our learner sends: a forged or broken sample (mutex_ held).
bool LearnerLink::plausible(uint64_t credit, uint64_t held) {
  if (credit <= produced_ + o_.credit_window && held <= produced_) return true;
  ++stats_.implausible;
  log_.warn_throttled(throttle_, "ignored implausible feedback (credit ", credit, ", checkpointed ",
                      held, " after ", produced_, " produced; ", stats_.implausible, " so far)");
  return false;
}

// Gap repair (mutex_ held): our learner missed transition `from` (the transition writer keeps
// only its newest samples, so that no reader that never takes can stall it; the queue still
// holds everything no checkpoint has): send again from there. Once per hole, and again if the
// hole is still open after kResendRetry (what was re-sent was lost as well).
void LearnerLink::resend_on_request(uint64_t from, Clock::time_point now) {
  if (from == 0 || from > produced_) return;
  if (from == resend_from_ && now - resend_at_ < qm::learner_protocol::kResendRetry) return;
  resend_from_ = from;
  resend_at_ = now;
  ++stats_.resend_requests;
  const size_t n = sender_.requeue_from(from);
  log_.warn_throttled(resend_throttle_, "the learner missed transition ", from, ": re-sending ", n,
                      " (", stats_.resend_requests, " request(s) so far)");
}

void LearnerLink::take_evaluation_request_of(const qm::msg::LearnerFeedback& f) {
  if (f.eval_seeds().empty() || f.eval_seeds().size() > kMaxEvalEpisodes) {
    ++stats_.implausible;
    log_.warn_throttled(throttle_, "ignored evaluation request ", f.eval_request(), " with ",
                        f.eval_seeds().size(), " episodes (expected 1..", kMaxEvalEpisodes, "; ",
                        stats_.implausible, " so far)");
    return;
  }
  eval_request_seen_ = f.eval_request();
  eval_request_ = EvaluationRequest{
      f.eval_request(), {f.eval_seeds().begin(), f.eval_seeds().end()}, f.eval_policy_version()};
}

uint64_t LearnerLink::next_seq() {
  std::lock_guard<std::mutex> lock(mutex_);
  return ++produced_;
}

bool LearnerLink::has_credit() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return produced_ + 1 <= credit_through_;
}

bool LearnerLink::bound() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return learner_session_ != 0;
}

bool LearnerLink::learner_has_weights() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return learner_has_weights_;
}

std::optional<LearnerLink::EvaluationRequest> LearnerLink::take_evaluation_request() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<EvaluationRequest> r;
  r.swap(eval_request_);
  return r;
}

uint64_t LearnerLink::take_learner_restarts() {
  std::lock_guard<std::mutex> lock(mutex_);
  const uint64_t n = learner_restarts_;
  learner_restarts_ = 0;
  return n;
}

LearnerLink::Stats LearnerLink::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace qavatar_sim
