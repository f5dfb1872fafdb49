// sim_node: one simulated environment per process, over DDS (ARCHITECTURE.md, "The node graph";
// topics, modes and counters in src/qavatar_sim/README.md, the learner protocol in
// docs/node_graph.md). A composition: the MuJoCo env steps the task; the arm face publishes the
// arm and takes its commands (validation, watchdog); the action admission says which commands
// answer this env now; the task face publishes observations, episodes and the env_spec; the
// transition sender publishes the queued transitions off the control loop; the learner link
// obeys the bound learner's feedback. This file is the control loop: lockstep (each step waits
// for the action answering the last observation) or realtime (a step every control period, like
// hardware), and the evaluation role. Stops on SIGINT/SIGTERM (exit 0), after `episodes`
// episodes when > 0 (exit 0); exits 2 on bad parameters. Prints "sim_node ready" and, at the
// end, one "sim_node stats ..." line.
#include <algorithm>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "action_admission.hpp"
#include "learner_link.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/learner_protocol.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/node_main.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_msgs/topics.hpp"
#include "qavatar_sim/arm_face.hpp"
#include "qavatar_sim/registry.hpp"
#include "sim_node_config.hpp"
#include "sim_node_stats.hpp"
#include "task_face.hpp"
#include "transition_sender.hpp"

namespace qm = qavatar_msgs;
namespace qs = qavatar_sim;
namespace dc = qavatar_sim::driver_contract;
using Clock = std::chrono::steady_clock;
using Decision = qs::CommandGate::Decision;
using namespace std::chrono_literals;

namespace {

// The env, then the node and its faces: every parameter is checked before any DDS entity.
class SimNode {
 public:
  SimNode(qm::ShutdownSignal& shutdown, qs::SimNodeConfig config)
      : shutdown_(shutdown),
        c_(std::move(config)),
        session_(qm::learner_protocol::random_session()),
        env_(qs::make_env(c_.task, c_.robot, c_.task_config)),
        arm_joints_(env_->arm().joint_names().size()),
        action_dim_(env_->spec().action_space.dim()),
        admission_(c_.env_id, c_.lockstep) {
    if (c_.interface == dc::Interface::kRos2Control) {
      if (env_->robot().ros2_joints.size() != arm_joints_)
        throw qm::ConfigError("robot '" + env_->robot().name + "' has no ROS 2 joint names");
      // Our action layout: the arm joints, then one gripper command when a gripper is mounted.
      if (action_dim_ != arm_joints_ + (env_->arm().has_gripper() ? 1 : 0))
        throw std::logic_error("action layout is not the arm joints + gripper");
    }
    node_ = std::make_unique<qm::Node>("sim_node", qm::NodeOptions{-1, c_.qos_profiles_file});
    task_ = std::make_unique<qs::TaskFace>(*node_, c_.ns, c_.learner_protocol, c_.env_id, session_);
    sender_ = std::make_unique<qs::TransitionSender>(
        task_->transition_writer(), c_.transition_queue_bytes(), c_.learner_protocol, log());
    if (c_.learner_protocol || c_.evaluation_role()) {
      learner_ = std::make_unique<qs::LearnerLink>(
          qs::LearnerLink::Options{c_.env_id, session_, c_.run,
                                   std::chrono::duration<double>(c_.learner_timeout_s),
                                   c_.credit_window, c_.evaluation_role()},
          *sender_, log());
      learner_->listen(*node_, [this] { wake(); });
    }
    arm_ = std::make_unique<qs::ArmFace>(*node_, env_->robot(), env_->arm().has_gripper(),
                                         arm_face_options());
    log().info(qs::start_summary(c_, env_->spec(), arm_joints_, node_->domain_id(),
                                 sender_->queue().capacity_bytes(), transition_size_));
    if (c_.exclusive) qs::refuse_if_others_publish(*arm_, *task_, c_.prefix(), shutdown_);
    task_->publish_env_spec(env_->spec(), c_.role, c_.run);
  }

  ~SimNode() {
    if (sender_) sender_->stop();  // its thread reads the faces' writers
  }

  int run() {
    if (c_.wait_for_subscribers > 0) {
      log().info("waiting for ", c_.wait_for_subscribers, " transition subscriber(s)");
      task_->wait_for_transition_readers(c_.wait_for_subscribers, shutdown_);
    }
    std::cout << "sim_node ready" << std::endl;
    sender_->start([this] { return !c_.learner_protocol || learner_->bound(); },
                   [this] {  // once a second: who else publishes on our topics
                     const size_t others = qs::other_publishers(qs::writer_stats(*arm_, *task_));
                     other_publishers_seen_ = std::max(other_publishers_seen_.load(), others);
                     // Discovery can take longer than the start's window on a loaded host:
                     // an exclusive node that finds another publisher later stops too.
                     if (c_.exclusive && others > 0 && !shared_namespace_.exchange(true))
                       shutdown_.request();
                   });
    if (!c_.evaluation_role()) start_episode();
    if (c_.lockstep) {
      run_lockstep();
    } else {
      run_realtime();
    }
    sender_->finish(5s);
    task_->wait_for_episode_acknowledgments(2s);
    qs::print_sim_node_stats(std::cout, n_, *arm_, *task_, other_publishers_seen_, *sender_,
                             learner_.get(), session_);
    log().info("stopped after ", n_.steps, " steps, ", n_.episodes, " episodes",
               shutdown_.signal_number() ? " (signal)" : "");
    if (shared_namespace_) {
      log().error("exclusive: another participant publishes under ", c_.prefix(),
                  "; stopped (exit 1)");
      return qm::kExitFailure;
    }
    return qm::kExitSuccess;
  }

 private:
  const qm::Logger& log() const { return node_->logger(); }

  void wake() {
    { std::lock_guard<std::mutex> lock(mutex_); }  // a waiter is waiting or sees the change
    wake_.notify_all();
  }

  qs::ArmFaceOptions arm_face_options() {
    qs::ArmFaceOptions arm;
    arm.commands = c_.interface;
    arm.ns = c_.ns;
    arm.ros2_ns = c_.ros2_ns;
    arm.joint_state = c_.interface == dc::Interface::kRos2Control;
    arm.period_s = env_->spec().control_period_s;
    arm.command_size = c_.interface == dc::Interface::kQavatar ? action_dim_ : arm_joints_;
    arm.accept = [this](const qm::msg::Action& a) { return admission_.accept_message(a); };
    arm.on_command = [this] { wake(); };
    return arm;
  }

  // Whether the queue has room for the next transition; when not, robot_state goes on, the
  // pause is counted and reported, and the caller does not step.
  bool queue_has_room() {
    if (sender_->has_room(transition_size_, c_.lockstep ? "episode paused" : "arm held"))
      return true;
    publish_robot_state();
    return false;
  }

  // Whether this step may be taken now; when not, robot_state goes on and the caller waits.
  // Lockstep with the learner protocol: the next transition's seq must be within the credit.
  // Evaluation role: an evaluation episode must be under way (or a request waiting).
  bool may_step() {
    if (c_.evaluation_role()) {
      if (admission_.in_evaluation()) return true;
      std::optional<qs::LearnerLink::EvaluationRequest> r = learner_->take_evaluation_request();
      if (!r) return false;
      admission_.begin_evaluation(r->seeds, r->min_policy_version);
      log().info("evaluation request ", r->id, ": ", r->seeds.size(),
                 " episode(s) with policy version >= ", r->min_policy_version);
      start_episode();  // the first episode of an evaluation request
      return true;
    }
    if (!c_.lockstep || !c_.learner_protocol || learner_->has_credit()) return true;
    ++n_.credit_waits;
    publish_robot_state();
    // The observation again meanwhile, for a reader that matched after it went out.
    if (Clock::now() - observed_at_ > std::chrono::duration<double>(c_.observation_resend_s))
      publish_observation();
    return false;
  }

  void start_episode() {
    obs_ = env_->reset(c_.evaluation_role() ? admission_.take_evaluation_seed()
                                            : c_.seed + admission_.ids().episode);
    episode_return_ = 0.0;
    admission_.start_episode();
    arm_->gate().clear();
    publish_observation();
    publish_robot_state();
  }

  // The answer to the pending observation: an Action of its (episode, step), or nothing
  // within observation_resend_s.
  std::optional<Decision> wait_for_answer() {
    std::unique_lock<std::mutex> lock(mutex_);
    qs::CommandGate& gate = arm_->gate();
    wake_.wait_for(lock, std::chrono::duration<double>(c_.observation_resend_s),
                   [&] { return gate.has_pending() || shutdown_.requested(); });
    log_ignored();
    std::optional<Decision> answer = gate.take();
    // An action that passed the ids check just before the step ended answers no step now.
    const qs::ActionAdmission::Ids ids = admission_.ids();
    if (answer && answer->command &&
        (answer->command->episode != ids.episode || answer->command->step != ids.step)) {
      ++n_.stale_actions;
      answer.reset();
    }
    return answer;
  }

  void run_lockstep() {
    const auto period = std::chrono::duration<double>(env_->spec().control_period_s);
    while (!shutdown_.requested()) {
      if (!may_step()) {  // waiting for credit or for an evaluation request
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait_for(lock, period);
        log_ignored();
        continue;
      }
      if (!c_.evaluation_role() && !queue_has_room()) {  // paused: the answer stays pending
        shutdown_.wait_for(std::chrono::duration_cast<Clock::duration>(period));
        log_ignored();
        continue;
      }
      const std::optional<Decision> answer = wait_for_answer();
      if (shutdown_.requested()) break;
      if (!answer) {
        const qs::ActionAdmission::Ids ids = admission_.ids();
        log().info_throttled(wait_throttle_, "waiting for the action of episode ", ids.episode,
                             " step ", ids.step, "; re-sending the observation");
        publish_observation();
        continue;
      }
      if (!do_step(*answer)) break;
    }
  }

  void run_realtime() {
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(env_->spec().control_period_s));
    auto next = Clock::now() + period;
    while (!shutdown_.requested()) {
      log_ignored();
      if (queue_has_room()) {  // else held: the sim does not advance, robot_state goes on
        Decision in_force = arm_->gate().in_force(Clock::now());
        if (in_force.command && c_.interface == dc::Interface::kRos2Control)
          in_force.command->values = qs::action_from_rad_s(in_force.command->values, action_dim_);
        if (!do_step(in_force)) break;
        if (Clock::now() > next) {
          ++n_.overruns;
          next = Clock::now();
        }
      }
      shutdown_.wait_for(next - Clock::now());
      next += period;
    }
  }

  // What the admission refused since the last call, and a new learner session: counted, logged.
  void log_ignored() {
    if (learner_) {
      if (const uint64_t restarts = learner_->take_learner_restarts()) {
        n_.learner_restarts += restarts;
        log().warn("a new learner session: re-sending the ", sender_->queue().size(),
                   " transition(s) no checkpoint holds yet");
      }
    }
    const qs::ActionAdmission::Ignored ignored = admission_.take_ignored();
    if (ignored.wrong_env > 0) {
      n_.wrong_env_actions += ignored.wrong_env;
      log().warn_throttled(wrong_env_throttle_, "ignored ", ignored.wrong_env,
                           " action(s) for env_id ", ignored.last_wrong_env, " (this node is env ",
                           c_.env_id, "; ", n_.wrong_env_actions, " so far)");
    }
    if (ignored.stale > 0) {
      n_.stale_actions += ignored.stale;
      const qs::ActionAdmission::Ids ids = admission_.ids();
      log().warn_throttled(stale_throttle_, "ignored ", ignored.stale,
                           " action(s) with ids not matching env ", c_.env_id, " episode ",
                           ids.episode, c_.lockstep ? " step " + std::to_string(ids.step) : "");
    }
  }

  // One control step with the command in force (none: watchdog hold; a rejection: the step
  // holds and the reason is logged, the arm face counted it). False when the run is over.
  bool do_step(const Decision& d) {
    const std::vector<double> obs_before = obs_;
    const qavatar_core::StepResult r = apply(d);
    ++n_.steps;
    episode_return_ += r.reward;
    obs_ = r.observation;
    if (!c_.evaluation_role()) queue_transition(obs_before, r);
    publish_robot_state();
    admission_.next_step();
    if (c_.lockstep) arm_->gate().clear();  // lockstep: each action answers exactly one step
    if (!r.terminated && !r.truncated) {
      publish_observation();
      return true;
    }
    return end_episode(r);
  }

  qavatar_core::StepResult apply(const Decision& d) {
    if (!d.rejected.empty()) {
      log().warn_throttled(
          reject_throttle_,
          c_.interface == dc::Interface::kQavatar ? "rejected action (" : "rejected command (",
          d.rejected, "): holding (", arm_->rejected(), " rejected)");
      return env_->hold();
    }
    if (!d.command) {
      ++n_.watchdog_holds;
      if (!commanded_) ++n_.startup_holds;  // told apart: a late start is not a slow policy
      log().warn_throttled(watchdog_throttle_, "watchdog: no valid action for ",
                           dc::kWatchdogPeriods, " control periods, holding (", n_.watchdog_holds,
                           " holds)");
      return env_->hold();
    }
    commanded_ = true;
    last_policy_version_ = d.command->policy_version;
    return env_->step(d.command->values);
  }

  // False when the run is over.
  bool end_episode(const qavatar_core::StepResult& last) {
    publish_episode(last);
    ++n_.episodes;
    admission_.next_episode();
    if (c_.episodes > 0 && n_.episodes >= static_cast<uint64_t>(c_.episodes)) return false;
    if (c_.evaluation_role() && admission_.finish_evaluation_episode()) {
      ++n_.evaluations;  // request done: idle until the next one
      return true;
    }
    start_episode();
    return true;
  }

  void publish_observation() {
    const uint64_t min_version =
        admission_.min_policy_version(learner_ && learner_->learner_has_weights());
    const qs::ActionAdmission::Ids ids = admission_.ids();
    observed_at_ = Clock::now();
    if (!task_->publish_observation({ids.episode, ids.step}, obs_, admission_.in_evaluation(),
                                    min_version))
      log().warn_throttled(obs_throttle_, "observation publish timed out");
  }

  void queue_transition(const std::vector<double>& obs, const qavatar_core::StepResult& r) {
    const uint64_t seq = learner_ ? learner_->next_seq() : ++produced_;
    const qs::ActionAdmission::Ids ids = admission_.ids();
    qm::msg::Transition t =
        task_->transition({ids.episode, ids.step}, seq, obs, env_->applied_action(), r);
    // Never dropped, never waited for: queue_has_room() was checked before this step.
    while (sender_->queue().push(std::move(t)) == 0) std::this_thread::sleep_for(1ms);
  }

  void publish_robot_state() {
    qs::ArmState s;
    env_->arm().read(&s);
    arm_->publish_state(s);
  }

  void publish_episode(const qavatar_core::StepResult& last) {
    const qs::ActionAdmission::Ids ids = admission_.ids();
    const bool success = env_->success_seen() || last.info.success;
    if (!task_->publish_episode({ids.episode, ids.step}, episode_return_, success,
                                c_.evaluation_role(), last_policy_version_))
      log().warn("episode summary publish timed out (episode ", ids.episode, ")");
    log().info("episode ", ids.episode, ": return ", episode_return_, ", length ", ids.step,
               success ? ", success" : "");
  }

  qm::ShutdownSignal& shutdown_;
  const qs::SimNodeConfig c_;
  const uint64_t session_;
  std::unique_ptr<qs::SimEnv> env_;
  const size_t arm_joints_;  // the arm's joints: the first values of an action
  const size_t action_dim_;  // the arm's joints, then the gripper command (Door)
  // What one transition of this env holds (the queue's unit when deciding to pause).
  const size_t transition_size_ =
      qs::transition_bytes(env_->spec().observation_space.dim(), action_dim_);

  qs::ActionAdmission admission_;  // the (episode, step) ids and the evaluation under way
  std::mutex mutex_;  // with wake_: the control loop waits for a command or a learner change
  std::condition_variable wake_;

  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qs::TaskFace> task_;
  std::unique_ptr<qs::TransitionSender> sender_;
  std::unique_ptr<qs::LearnerLink> learner_;  // learner protocol or evaluation role, else null
  std::unique_ptr<qs::ArmFace> arm_;          // robot_state (and joint_states), commands in
  std::atomic<size_t> other_publishers_seen_{0};
  std::atomic<bool> shared_namespace_{false};  // exclusive, and another publisher was seen

  // control loop only
  uint64_t produced_ = 0;  // transitions produced without the learner protocol (the last seq)
  uint64_t last_policy_version_ = 0;
  std::vector<double> obs_;        // [obs_dim] the observation last published
  Clock::time_point observed_at_;  // when it was
  double episode_return_ = 0.0;
  bool commanded_ = false;  // a valid action has been applied
  qs::SimNodeCounters n_;
  qm::Throttle wait_throttle_{2.0}, stale_throttle_{2.0}, watchdog_throttle_{2.0},
      reject_throttle_{2.0}, obs_throttle_{2.0}, wrong_env_throttle_{2.0};
};

}  // namespace

int main(int argc, char** argv) {
  return qm::node_main(
      "sim_node", argc, argv, [](qm::Parameters& p) { qs::declare_sim_node_parameters(p); },
      [&](qm::ShutdownSignal& shutdown, const qm::Parameters& p) {
        SimNode node(shutdown, qs::sim_node_config(p));
        return node.run();
      });
}
