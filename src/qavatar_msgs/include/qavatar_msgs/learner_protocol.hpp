#pragma once

// The numbers of the learner protocol (docs/node_graph.md), in one place for both of its
// sides, sim_node and learner_node, so that they cannot disagree. No DDS here.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <random>

namespace qavatar_msgs::learner_protocol {

// Transitions a lockstep sim may run ahead of what the learner processed (the default of
// both nodes' credit_window parameters; a sim ignores credit beyond produced + its window).
constexpr int64_t kDefaultCreditWindow = 8;
// The learner publishes feedback and status at least this often, evaluations included: the
// heartbeat a sim checks its binding by.
constexpr std::chrono::seconds kHeartbeat{1};
// A sim bound to a learner silent this long re-binds to another of its run (a restart).
constexpr double kDefaultLearnerTimeoutS = 5.0;
// Sessions admitted per namespace: a restarted sim brings a new session while its old one may
// still have transitions in flight; beyond this the oldest admission is withdrawn, so no peer
// can grow the feedback without bound.
constexpr size_t kMaxSessionsPerNamespace = 4;
// Gap repair: a sim sends a hole again when asked, and again after kResendRetry while it is
// still asked for; the learner accepts a hole not filled within kHoleTimeout as a gap.
constexpr std::chrono::seconds kResendRetry{2};
constexpr std::chrono::seconds kHoleTimeout{10};

// A process's session id (a sim's stream, a learner's run): random, never 0 (0 means none).
inline uint64_t random_session() {
  std::random_device rd;
  uint64_t s = 0;
  while (s == 0) s = (static_cast<uint64_t>(rd()) << 32) ^ rd();
  return s;
}

}  // namespace qavatar_msgs::learner_protocol
