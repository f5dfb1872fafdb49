// sim_node: one simulated environment per process, over DDS (ARCHITECTURE.md, "The node graph";
// the topics, modes and counters in src/qavatar_sim/README.md, the learner protocol in
// docs/node_graph.md). A composition: the MuJoCo env steps the task; the arm face
// (qavatar_sim::ArmFace) publishes the arm and takes its commands (validation, watchdog); the
// task face publishes observations, episodes and the env_spec; the transition sender publishes
// the queued transitions off the control loop; the learner link obeys the bound learner's
// feedback (credit, checkpoint releases, holes, evaluation requests). This file holds the
// control loop: lockstep (each step waits for the action answering the last observation) or
// realtime (a step every control period, like hardware), and the evaluation role.
// Stops on SIGINT/SIGTERM (exit 0), after `episodes` episodes when > 0 (exit 0), and exits 2 on
// bad parameters. Prints "sim_node ready" and, at the end, one "sim_node stats ..." line.
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "learner_link.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/node.hpp"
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

uint64_t random_session() {
  std::random_device rd;
  uint64_t s = 0;
  while (s == 0) s = (static_cast<uint64_t>(rd()) << 32) ^ rd();
  return s;
}

// The env, then the node and its faces: every parameter is checked before any DDS entity.
class SimNode {
 public:
  SimNode(qm::ShutdownSignal& shutdown, qs::SimNodeConfig config)
      : shutdown_(shutdown),
        c_(std::move(config)),
        session_(random_session()),
        env_(qs::make_env(c_.task, c_.robot, c_.task_config)),
        arm_joints_(env_->arm().joint_names().size()),
        action_dim_(env_->spec().action_space.dim()) {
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
        task_->transition_writer(), c_.transition_queue_bytes, c_.learner_protocol, log());
    if (c_.learner_protocol || c_.evaluation_role()) {
      learner_ = std::make_unique<qs::LearnerLink>(
          qs::LearnerLink::Options{c_.env_id, session_, c_.run,
                                   std::chrono::duration<double>(c_.learner_timeout_s),
                                   c_.credit_window, c_.evaluation_role()},
          *sender_, log());
      learner_->set_on_change([this] { wake(); });
      feedback_sub_ = node_->create_subscription<qm::msg::LearnerFeedback>(
          qm::topics::name(qm::topics::Topic::kLearnerFeedback),
          qm::topics::qos(qm::topics::Topic::kLearnerFeedback),
          [this](const qm::msg::LearnerFeedback& f) { learner_->on_feedback(f); });
    }
    arm_ = std::make_unique<qs::ArmFace>(*node_, env_->robot(), env_->arm().has_gripper(),
                                         arm_face_options());
    log_start();
    if (c_.exclusive) check_exclusive();
    task_->publish_env_spec(env_->spec(), c_.role, c_.run);
  }

  ~SimNode() {
    if (sender_) sender_->stop();  // its thread reads the faces' writers
  }

  int run() {
    if (c_.wait_for_subscribers > 0) {
      log().info("waiting for ", c_.wait_for_subscribers, " transition subscriber(s)");
      while (!shutdown_.requested() &&
             task_->transition_writer().matched() < c_.wait_for_subscribers)
        shutdown_.wait_for(20ms);
    }
    std::cout << "sim_node ready" << std::endl;
    sender_->start([this] { return !c_.learner_protocol || learner_->bound(); },
                   [this] { poll_other_publishers(); });
    if (!c_.evaluation_role()) start_episode();
    if (c_.lockstep) {
      run_lockstep();
    } else {
      run_realtime();
    }
    sender_->drain(5s);
    sender_->stop();
    task_->wait_for_episode_acknowledgments(2s);
    if (sender_->queue().size() > 0) {
      log().warn(sender_->queue().size(), " transition(s) still queued at exit (",
                 c_.learner_protocol ? "no learner checkpoint holds them" : "no reader took them",
                 ")");
    }
    print_stats();
    log().info("stopped after ", n_.steps, " steps, ", n_.episodes, " episodes",
               shutdown_.signal_number() ? " (signal)" : "");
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
    arm.accept = [this](const qm::msg::Action& a) { return accept_action(a); };
    arm.on_command = [this] { wake(); };
    return arm;
  }

  void log_start() {
    const auto& s = env_->spec();
    const dc::Topics ros2 = dc::topics(dc::Interface::kRos2Control, c_.ros2_ns);
    const qs::TransitionOutbox& q = sender_->queue();
    log().info("env ", c_.env_id, ": ", s.task, "/", s.robot, " obs ", s.observation_space.dim(),
               " act ", s.action_space.dim(), ", ", c_.lockstep ? "lockstep" : "realtime", ", ",
               qs::arm_controller_name(c_.task_config.arm_controller), " arm controller",
               ", topics under ", c_.prefix(),
               c_.interface == dc::Interface::kRos2Control
                   ? ", ros2_control: state on " + ros2.state + ", commands (rad/s, " +
                         std::to_string(arm_joints_) + " values) on " + ros2.command
                   : std::string(),
               ", domain ", node_->domain_id(), ", transition queue ", q.capacity_bytes() / 1024,
               " KiB (about ", q.capacity_bytes() / (transition_size_ + q.kEntryOverhead),
               " transitions)");
  }

  // What one transition of this env holds (the queue's unit when deciding to pause).
  size_t transition_size() const {
    qm::msg::Transition sample;
    sample.obs(std::vector<float>(env_->spec().observation_space.dim()));
    sample.next_obs(std::vector<float>(env_->spec().observation_space.dim()));
    sample.action(std::vector<float>(action_dim_));
    return qs::transition_bytes(sample);
  }

  std::vector<qm::WriterStats> writer_stats() const {
    std::vector<qm::WriterStats> w = arm_->writer_stats();
    for (const qm::WriterStats& t : task_->writer_stats()) w.push_back(t);
    return w;
  }

  void poll_other_publishers() {  // sender thread: who else publishes on our topics
    for (const qm::WriterStats& w : writer_stats())
      other_publishers_seen_ = std::max<size_t>(other_publishers_seen_, w.other_writers);
  }

  // exclusive:=true: discovery gets a moment to find a node already publishing here.
  void check_exclusive() {
    const auto deadline = Clock::now() + 2s;
    while (Clock::now() < deadline && !shutdown_.requested()) {
      for (const qm::WriterStats& w : writer_stats()) {
        if (w.other_writers > 0) {
          throw std::runtime_error("exclusive: another participant already publishes under " +
                                   c_.prefix() + "; refusing to start");
        }
      }
      std::this_thread::sleep_for(50ms);
    }
  }

  // DDS listener thread (the arm face asks): whether an Action answers this env now. What does
  // not is counted here and never reaches the arm.
  bool accept_action(const qm::msg::Action& a) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (a.env_id() != c_.env_id) {  // another env's action on a shared namespace
      ++wrong_env_in_callback_;
      last_wrong_env_ = a.env_id();
      return false;
    }
    const bool stale = (c_.lockstep && (a.episode() != episode_ || a.step() != step_)) ||
                       (in_evaluation_ && a.policy_version() < eval_min_version_) ||
                       (!c_.lockstep && a.episode() != episode_);
    if (stale) ++stale_in_callback_;  // other ids, or older weights than an evaluation asked for
    return !stale;
  }

  // A ros2_control command (rad/s, the arm joints) as this env's normalised action: clipped as
  // the env would clip it, so that a huge finite rad/s cannot overflow a float to Inf; the
  // gripper component (Door) stays 0: its controller holds the gripper where it is.
  std::vector<double> action_from_rad_s(const std::vector<double>& rad_s) const {
    std::vector<double> values(action_dim_, 0.0);
    for (size_t i = 0; i < arm_joints_; ++i)
      values[i] = std::clamp(rad_s[i] / qs::kActionVelocityScale, -1.0, 1.0);
    return values;
  }

  // Whether the queue has room for the next transition; when not, robot_state goes on, the
  // pause is counted and reported, and the caller does not step.
  bool queue_has_room() {
    const qs::TransitionOutbox& q = sender_->queue();
    if (!q.full_for(transition_size_)) return true;
    ++n_.queue_full_pauses;
    log().warn_throttled(queue_throttle_, "transition queue full (", q.size(), " transitions, ",
                         q.bytes() / 1024, " of ", q.capacity_bytes() / 1024,
                         " KiB): ", c_.lockstep ? "episode paused" : "arm held",
                         " until a reader drains it (", n_.queue_full_pauses, " periods)");
    publish_robot_state();
    return false;
  }

  // Whether this step may be taken now; when not, robot_state goes on and the caller waits.
  // Lockstep with the learner protocol: the next transition's seq must be within the credit.
  // Evaluation role: an evaluation episode must be under way (or a request waiting).
  bool may_step() {
    if (c_.evaluation_role()) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (in_evaluation_) return true;
      }
      std::optional<qs::LearnerLink::EvaluationRequest> r = learner_->take_evaluation_request();
      if (!r) return false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        eval_queue_.assign(r->seeds.begin(), r->seeds.end());
        eval_min_version_ = r->min_policy_version;
        in_evaluation_ = true;
      }
      log().info("evaluation request ", r->id, ": ", r->seeds.size(),
                 " episode(s) with policy version >= ", r->min_policy_version);
      start_episode();  // the first episode of an evaluation request
      return true;
    }
    if (!c_.lockstep || !c_.learner_protocol || learner_->has_credit()) return true;
    ++n_.credit_waits;
    publish_robot_state();
    return false;
  }

  void start_episode() {
    uint64_t seed = c_.seed + episode_;
    if (c_.evaluation_role()) {
      std::lock_guard<std::mutex> lock(mutex_);
      seed = eval_queue_.front();
      eval_queue_.pop_front();
    }
    obs_ = env_->reset(seed);
    episode_return_ = 0.0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      step_ = 0;
    }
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
    collect_stale_locked();
    std::optional<Decision> answer = gate.take();
    // An action that passed the ids check just before the step ended answers no step now.
    if (answer && answer->command &&
        (answer->command->episode != episode_ || answer->command->step != step_)) {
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
        collect_stale_locked();
        continue;
      }
      if (!c_.evaluation_role() && !queue_has_room()) {  // paused: the answer stays pending
        shutdown_.wait_for(std::chrono::duration_cast<Clock::duration>(period));
        std::lock_guard<std::mutex> lock(mutex_);
        collect_stale_locked();
        continue;
      }
      const std::optional<Decision> answer = wait_for_answer();
      if (shutdown_.requested()) break;
      if (!answer) {
        log().info_throttled(wait_throttle_, "waiting for the action of episode ", episode_,
                             " step ", step_, "; re-sending the observation");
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
      {
        std::lock_guard<std::mutex> lock(mutex_);
        collect_stale_locked();
      }
      if (queue_has_room()) {  // else held: the sim does not advance, robot_state goes on
        Decision in_force = arm_->gate().in_force(Clock::now());
        if (in_force.command && c_.interface == dc::Interface::kRos2Control)
          in_force.command->values = action_from_rad_s(in_force.command->values);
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

  void collect_stale_locked() {
    if (learner_) {
      if (const uint64_t restarts = learner_->take_learner_restarts()) {
        n_.learner_restarts += restarts;
        log().warn("a new learner session: re-sending the ", sender_->queue().size(),
                   " transition(s) no checkpoint holds yet");
      }
    }
    if (wrong_env_in_callback_ > 0) {
      n_.wrong_env_actions += wrong_env_in_callback_;
      log().warn_throttled(wrong_env_throttle_, "ignored ", wrong_env_in_callback_,
                           " action(s) for env_id ", last_wrong_env_, " (this node is env ",
                           c_.env_id, "; ", n_.wrong_env_actions, " so far)");
      wrong_env_in_callback_ = 0;
    }
    if (stale_in_callback_ > 0) {
      n_.stale_actions += stale_in_callback_;
      log().warn_throttled(stale_throttle_, "ignored ", stale_in_callback_,
                           " action(s) with ids not matching env ", c_.env_id, " episode ",
                           episode_, c_.lockstep ? " step " + std::to_string(step_) : "");
      stale_in_callback_ = 0;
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
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++step_;
    }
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
      log().warn_throttled(watchdog_throttle_, "watchdog: no valid action for ",
                           dc::kWatchdogPeriods, " control periods, holding (", n_.watchdog_holds,
                           " holds)");
      return env_->hold();
    }
    last_policy_version_ = d.command->policy_version;
    return env_->step(d.command->values);
  }

  // False when the run is over.
  bool end_episode(const qavatar_core::StepResult& last) {
    publish_episode(last);
    ++n_.episodes;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++episode_;
    }
    if (c_.episodes > 0 && n_.episodes >= static_cast<uint64_t>(c_.episodes)) return false;
    if (c_.evaluation_role()) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (eval_queue_.empty()) {  // request done: idle until the next one
        in_evaluation_ = false;
        ++n_.evaluations;
        return true;
      }
    }
    start_episode();
    return true;
  }

  void publish_observation() {
    bool evaluation;
    uint64_t min_version;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      evaluation = in_evaluation_;
      // Once our learner has published weights, a training step is answered by them, never
      // at random: a policy node that has not received them (discovery under load, a restart)
      // holds the observation until they come, and this sim re-sends it meanwhile.
      min_version = in_evaluation_                                ? eval_min_version_
                    : learner_ && learner_->learner_has_weights() ? 1
                                                                  : 0;
    }
    if (!task_->publish_observation({episode_, step_}, obs_, evaluation, min_version))
      log().warn_throttled(obs_throttle_, "observation publish timed out");
  }

  void queue_transition(const std::vector<double>& obs, const qavatar_core::StepResult& r) {
    const uint64_t seq = learner_ ? learner_->next_seq() : ++produced_;
    qm::msg::Transition t =
        task_->transition({episode_, step_}, seq, obs, env_->applied_action(), r);
    // Never dropped, never waited for: queue_has_room() was checked before this step.
    while (sender_->queue().push(std::move(t)) == 0) std::this_thread::sleep_for(1ms);
  }

  void publish_robot_state() {
    qs::ArmState s;
    env_->arm().read(&s);
    arm_->publish_state(s);
  }

  void publish_episode(const qavatar_core::StepResult& last) {
    qm::msg::EpisodeSummary e;
    e.stamp(qm::now_stamp());
    e.env_id(c_.env_id);
    e.episode(episode_);
    e.episode_return(episode_return_);
    e.length(step_);
    e.success(env_->success_seen() || last.info.success);
    e.evaluation(c_.evaluation_role());
    e.policy_version(last_policy_version_);
    if (!task_->publish_episode(e))
      log().warn("episode summary publish timed out (episode ", episode_, ")");
    log().info("episode ", episode_, ": return ", episode_return_, ", length ", step_,
               e.success() ? ", success" : "");
  }

  void print_stats() const {
    const std::vector<qm::WriterStats> writers = writer_stats();
    size_t other_publishers = other_publishers_seen_;
    for (const qm::WriterStats& w : writers)
      other_publishers = std::max(other_publishers, w.other_writers);
    qs::print_sim_node_stats(std::cout, n_, *arm_, writers, other_publishers, *sender_,
                             learner_.get(), session_);
  }

  qm::ShutdownSignal& shutdown_;
  const qs::SimNodeConfig c_;
  const uint64_t session_;
  std::unique_ptr<qs::SimEnv> env_;
  const size_t arm_joints_;  // the arm's joints: the first values of an action
  const size_t action_dim_;  // the arm's joints, then the gripper command (Door)
  const size_t transition_size_ = transition_size();

  // guards episode_, step_, stale_in_callback_, wrong_env_in_callback_, last_wrong_env_, and
  // the evaluation under way (in_evaluation_, eval_min_version_, eval_queue_)
  std::mutex mutex_;
  std::condition_variable wake_;
  uint32_t episode_ = 0;
  uint32_t step_ = 0;
  uint64_t stale_in_callback_ = 0;
  uint64_t wrong_env_in_callback_ = 0;
  uint32_t last_wrong_env_ = 0;
  bool in_evaluation_ = false;
  uint64_t eval_min_version_ = 0;
  std::deque<uint64_t> eval_queue_;  // seeds of the request under way

  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qs::TaskFace> task_;
  std::unique_ptr<qs::TransitionSender> sender_;
  std::unique_ptr<qs::LearnerLink> learner_;  // learner protocol or evaluation role, else null
  std::unique_ptr<qm::Subscription<qm::msg::LearnerFeedback>> feedback_sub_;
  std::unique_ptr<qs::ArmFace> arm_;  // robot_state (and joint_states), commands in
  std::atomic<size_t> other_publishers_seen_{0};

  // control loop only
  uint64_t produced_ = 0;  // transitions produced without the learner protocol (the last seq)
  uint64_t last_policy_version_ = 0;
  std::vector<double> obs_;  // [obs_dim] the observation last published
  double episode_return_ = 0.0;
  qs::SimNodeCounters n_;
  qm::Throttle wait_throttle_{2.0}, stale_throttle_{2.0}, watchdog_throttle_{2.0},
      reject_throttle_{2.0}, obs_throttle_{2.0}, queue_throttle_{2.0}, wrong_env_throttle_{2.0};
};

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("sim_node", [&] {
    qm::ShutdownSignal shutdown;  // first, before any DDS thread starts
    qm::Parameters p("sim_node");
    qs::declare_sim_node_parameters(p);
    if (p.parse_command_line(argc, argv)) {
      std::cout << p.help();
      return 0;
    }
    SimNode node(shutdown, qs::sim_node_config(p));
    return node.run();
  });
}
