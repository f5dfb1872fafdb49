#pragma once

// sim_node's counters, who else publishes on its topics, and its closing "sim_node stats ..." line
// (what tests and operators read; each field in src/qavatar_sim/README.md).
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "learner_link.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_sim/arm_face.hpp"
#include "task_face.hpp"
#include "transition_sender.hpp"

namespace qavatar_sim {

struct SimNodeCounters {
  uint64_t steps = 0;
  uint64_t episodes = 0;
  uint64_t watchdog_holds = 0;     // realtime: steps held because no valid action came in time
  uint64_t startup_holds = 0;      // those of them before the first valid action of the run
  uint64_t stale_actions = 0;      // ids that do not match the pending observation
  uint64_t wrong_env_actions = 0;  // env_id of another environment
  uint64_t overruns = 0;           // realtime: a step that took longer than the period
  uint64_t credit_waits = 0;       // lockstep periods waited for the learner's credit
  uint64_t learner_restarts = 0;   // re-bindings to a new learner session (everything held re-sent)
  uint64_t evaluations = 0;        // evaluation requests completed
};

// The writers of both faces, and how many other participants publish on their topics.
std::vector<qavatar_msgs::WriterStats> writer_stats(const ArmFace& arm, const TaskFace& task);
size_t other_publishers(const std::vector<qavatar_msgs::WriterStats>& writers);
// exclusive:=true: gives discovery a moment (2 s) to find a participant already publishing on
// the faces' topics, and throws naming `prefix` when one does.
void refuse_if_others_publish(const ArmFace& arm, const TaskFace& task, const std::string& prefix,
                              qavatar_msgs::ShutdownSignal& shutdown);

// `learner`: null without the learner protocol. `other_publishers_seen`: the most other
// publishers seen while running (the writers' current count is taken into account too).
void print_sim_node_stats(std::ostream& out, const SimNodeCounters& n, const ArmFace& arm,
                          const TaskFace& task, size_t other_publishers_seen,
                          const TransitionSender& sender, const LearnerLink* learner,
                          uint64_t session);

}  // namespace qavatar_sim
