#include "sim_node_stats.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace qm = qavatar_msgs;
namespace dc = qavatar_sim::driver_contract;

namespace qavatar_sim {

std::vector<qm::WriterStats> writer_stats(const ArmFace& arm, const TaskFace& task) {
  std::vector<qm::WriterStats> w = arm.writer_stats();
  for (const qm::WriterStats& t : task.writer_stats()) w.push_back(t);
  return w;
}

size_t other_publishers(const std::vector<qm::WriterStats>& writers) {
  size_t n = 0;
  for (const qm::WriterStats& w : writers) n = std::max(n, w.other_writers);
  return n;
}

void refuse_if_others_publish(const ArmFace& arm, const TaskFace& task, const std::string& prefix,
                              qm::ShutdownSignal& shutdown) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < deadline && !shutdown.requested()) {
    if (other_publishers(writer_stats(arm, task)) > 0) {
      throw std::runtime_error("exclusive: another participant already publishes under " + prefix +
                               "; refusing to start");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void print_sim_node_stats(std::ostream& out, const SimNodeCounters& n, const ArmFace& arm,
                          const TaskFace& task, size_t other_publishers_seen,
                          const TransitionSender& sender, const LearnerLink* learner,
                          uint64_t session) {
  const std::vector<qm::WriterStats> writers = writer_stats(arm, task);
  const size_t others = std::max(other_publishers_seen, other_publishers(writers));
  const bool actions = arm.interface() == dc::Interface::kQavatar;
  const qm::ReaderStats a = actions ? arm.command_stats() : qm::ReaderStats{};
  const qm::ReaderStats cmd = actions ? qm::ReaderStats{} : arm.command_stats();
  uint64_t offered_incompatible = 0;
  for (const qm::WriterStats& w : writers) offered_incompatible += w.incompatible_qos;
  const LearnerLink::Stats f = learner ? learner->stats() : LearnerLink::Stats{};
  const TransitionOutbox& q = sender.queue();
  out << "sim_node stats steps=" << n.steps << " episodes=" << n.episodes
      << " watchdog_holds=" << n.watchdog_holds << " startup_holds=" << n.startup_holds
      << " rejected_actions=" << arm.rejected() << " stale_actions=" << n.stale_actions
      << " wrong_env_actions=" << n.wrong_env_actions << " decode_failures=" << a.decode_failures
      << " type_mismatches=" << a.type_mismatches
      << " incompatible_qos_requested=" << a.incompatible_qos
      << " commands_received=" << cmd.received << " command_decode_failures=" << cmd.decode_failures
      << " command_type_mismatches=" << cmd.type_mismatches
      << " command_incompatible_qos=" << cmd.incompatible_qos
      << " incompatible_qos_offered=" << offered_incompatible << " other_publishers=" << others
      << " queue_full_pauses=" << sender.full_pauses() << " queue_peak_bytes=" << q.peak_bytes()
      << " queue_capacity_bytes=" << q.capacity_bytes() << " transitions_sent=" << sender.sent()
      << " transitions_resent=" << sender.resent() << " transition_retries=" << sender.retries()
      << " transitions_unsent=" << q.size() << " overruns=" << n.overruns
      << " credit_waits=" << n.credit_waits << " learner_restarts=" << n.learner_restarts
      << " feedback_foreign=" << f.foreign << " feedback_other_learner=" << f.other_learner
      << " feedback_implausible=" << f.implausible << " resend_requests=" << f.resend_requests
      << " evaluations=" << n.evaluations << " session=" << session << std::endl;
}

}  // namespace qavatar_sim
