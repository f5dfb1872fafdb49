// sim_node: one simulated environment per process, over DDS (ARCHITECTURE.md, "The node graph").
//
// Arm face:  /<ns>/robot_state (sensor_data) at the control rate; /<ns>/action (reliable) in.
//            Watchdog (realtime): no valid action for 2 control periods -> zero-velocity hold.
//            An action with the wrong size or a NaN/Inf -> rejected, the step holds.
//            Finite actions are clipped to [-1, 1] by the env.
//            The reason of every rejection is logged (throttled) and each class is counted.
//            interface:=ros2_control (realtime only) takes the UR ROS 2 driver's topics instead
//            of /<ns>/action (docs/real_arm.md): sensor_msgs/JointState on [/<ns>]/joint_states
//            beside robot_state, std_msgs/Float64MultiArray in rad/s on
//            [/<ns>]/forward_velocity_controller/commands, each turned into an Action of the
//            current step (rad/s / 0.5, gripper 0 = held) on the same path: watchdog, clamping
//            and rejection as for an Action. Prefixed only when `namespace` is set explicitly.
// Task face: /<ns>/observation (reliable), /<ns>/episode (reliable) summaries, and
//            /<ns>/transition (reliable, keep all), never dropped and never waited for: the
//            control loop pushes each transition into a bounded queue (transition_queue_mib)
//            that a sender thread publishes; an entry leaves the queue once every matched
//            reader acknowledged it, and is re-sent when a reader goes away first. With no
//            reader, transitions wait in the queue. When the queue is full the task pauses
//            (lockstep: the episode waits; realtime: the arm holds) while robot_state goes on
//            at the control rate, until readers drain it.
// Hostile peers: samples that do not decode, writers announcing another layout, incompatible
//            QoS, actions for another env_id or with stale ids, and another publisher on this
//            namespace are each counted and warned about; exclusive:=true refuses to start
//            (exit 1) when another node already publishes on the namespace.
// Modes:     lockstep  waits for the action answering (env_id, episode, step) of the last
//                      observation (re-sent every observation_resend_s while waiting);
//            realtime  steps every control period whatever arrives, like hardware.
// Learner:  learner_protocol:=true (the node graph, docs/node_graph.md): every transition
//            carries this process's random session and a sequence number; it leaves the queue
//            only when the learner's feedback says a checkpoint holds it, everything still
//            held is re-sent to a restarted learner, and in lockstep a step waits for the
//            learner's credit. The transition writer then keeps only its newest samples
//            (reliable_stream), so no reader that never takes can block it; a hole the
//            learner reports (resend_from) is sent again from the queue. The sim binds to one
//            learner (docs/node_graph.md, "Admission"): the first of its `run` whose feedback lists
//            this sim's session (it admitted our env_spec); transitions are sent only when bound,
//            feedback of other runs or other learner sessions is counted and ignored while the
//            bound learner is heard (a restarted learner re-binds once it has been silent
//            learner_timeout_s), and credit or acknowledgements beyond what this sim produced are
//            counted and ignored. role:=evaluation publishes no transitions and runs the learner's
//            evaluation requests (episodes flagged evaluation, given seeds, weights of at least the
//            requested version). /<ns>/env_spec (latched) says what runs here.
// Stops on SIGINT/SIGTERM (exit 0), after `episodes` episodes when > 0 (exit 0), and exits 2 on
// bad parameters. Prints "sim_node ready" and, at the end, one "sim_node stats ..." line on stdout.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/learner_protocol.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_sim/arm_face.hpp"
#include "qavatar_sim/driver_contract.hpp"
#include "qavatar_sim/registry.hpp"
#include "transition_queue.hpp"

namespace qm = qavatar_msgs;
namespace qs = qavatar_sim;
namespace dc = qavatar_sim::driver_contract;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

struct Counters {
  uint64_t steps = 0;
  uint64_t episodes = 0;
  uint64_t watchdog_holds = 0;     // realtime: steps held because no valid action came in time
  uint64_t stale_actions = 0;      // ids that do not match the pending observation
  uint64_t wrong_env_actions = 0;  // env_id of another environment
  uint64_t queue_full_pauses = 0;  // control periods paused/held because the queue was full
  uint64_t overruns = 0;           // realtime: a step that took longer than the period
  uint64_t credit_waits = 0;       // lockstep periods waited for the learner's credit
  uint64_t learner_restarts = 0;   // re-bindings to a new learner session (everything held re-sent)
  uint64_t evaluations = 0;        // evaluation requests completed
};

uint64_t random_session() {
  std::random_device rd;
  uint64_t s = 0;
  while (s == 0) s = (static_cast<uint64_t>(rd()) << 32) ^ rd();
  return s;
}

size_t transition_bytes(const qm::msg::Transition& t) {
  return sizeof(t) +
         sizeof(float) * (t.obs().capacity() + t.action().capacity() + t.next_obs().capacity());
}

class SimNode {
 public:
  SimNode(qm::ShutdownSignal& shutdown, const qm::Parameters& p)
      : shutdown_(shutdown),
        env_id_(static_cast<uint32_t>(p.get<int64_t>("env_id"))),
        lockstep_(p.get<std::string>("mode") == "lockstep"),
        interface_(dc::interface_from_name(p.get<std::string>("interface"))),
        episodes_limit_(p.get<int64_t>("episodes")),
        seed_(static_cast<uint64_t>(p.get<int64_t>("seed"))),
        resend_s_(p.get<double>("observation_resend_s")),
        wait_for_subscribers_(static_cast<size_t>(p.get<int64_t>("wait_for_subscribers"))),
        exclusive_(p.get<bool>("exclusive")),
        learner_protocol_(p.get<bool>("learner_protocol")),
        run_(p.get<std::string>("run")),
        learner_timeout_(p.get<double>("learner_timeout_s")),
        credit_window_(static_cast<uint64_t>(p.get<int64_t>("credit_window"))),
        evaluation_role_(p.get<std::string>("role") == "evaluation"),
        session_(random_session()),
        queue_(static_cast<size_t>(p.get<double>("transition_queue_mib") * 1024 * 1024),
               &transition_bytes) {
    credit_through_ = static_cast<uint64_t>(p.get<int64_t>("credit_window"));
    // ros2_control commands carry no (episode, step) ids, so nothing could say which lockstep
    // step one answers: they only make sense for an arm that steps at the control rate.
    if (interface_ == dc::Interface::kRos2Control && lockstep_)
      throw qm::ConfigError(
          "interface 'ros2_control' needs mode 'realtime' (its commands carry "
          "no step ids to answer a lockstep step with)");
    // An evaluation sim runs the learner's requested episodes one step per action.
    if (evaluation_role_ && !lockstep_)
      throw qm::ConfigError("role 'evaluation' needs mode 'lockstep'");
    const qs::TaskConfig task = qs::task_config_from_parameters(p, "");
    env_ = qs::make_env(p.get<std::string>("task"), p.get<std::string>("robot"), task);
    std::string ns = p.get<std::string>("namespace");
    // The UR driver's topics have no namespace (/joint_states) unless one is asked for.
    const dc::Topics ros2_topics =
        dc::topics(dc::Interface::kRos2Control, p.source("namespace") == "default" ? "" : ns);
    if (ns.empty()) ns = p.get<std::string>("robot");
    const std::string prefix = "/" + ns;
    for (const char* t : {"/robot_state", "/observation", "/transition", "/episode", "/action"}) {
      qm::dds_topic_name(prefix + t);  // ConfigError for a namespace ROS 2 would reject
    }
    arm_joints_ = env_->arm().joint_names().size();
    action_dim_ = env_->spec().action_space.dim();
    if (interface_ == dc::Interface::kRos2Control) {
      qm::dds_topic_name(ros2_topics.state);
      qm::dds_topic_name(ros2_topics.command);
      if (env_->robot().ros2_joints.size() != arm_joints_)
        throw qm::ConfigError("robot '" + env_->robot().name + "' has no ROS 2 joint names");
      // Our action layout: the arm joints, then one gripper command when a gripper is mounted.
      if (action_dim_ != arm_joints_ + (env_->arm().has_gripper() ? 1 : 0))
        throw std::logic_error("action layout is not the arm joints + gripper");
    }
    node_ = std::make_unique<qm::Node>(
        "sim_node", qm::NodeOptions{-1, p.get<std::string>("qos_profiles_file")});
    obs_pub_ =
        node_->create_publisher<qm::msg::Observation>(prefix + "/observation", qm::Qos::reliable());
    // Under the learner protocol the queue is the retransmission buffer and the learner
    // repairs holes, so the writer keeps only its newest samples and no reader that never
    // takes can block it; without it, DDS acknowledgements confirm delivery: keep all.
    transition_pub_ = node_->create_publisher<qm::msg::Transition>(
        prefix + "/transition",
        learner_protocol_ ? qm::Qos::reliable_stream() : qm::Qos::reliable_keep_all());
    episode_pub_ =
        node_->create_publisher<qm::msg::EpisodeSummary>(prefix + "/episode", qm::Qos::reliable());
    spec_pub_ = node_->create_publisher<qm::msg::EnvSpec>(prefix + "/env_spec", qm::Qos::latched());
    if (learner_protocol_ || evaluation_role_) {
      feedback_sub_ = node_->create_subscription<qm::msg::LearnerFeedback>(
          "/qavatar/learner_feedback", qm::Qos::latched(),
          [this](const qm::msg::LearnerFeedback& f) { on_feedback(f); });
    }
    qs::ArmFaceOptions arm;
    arm.commands = interface_;
    arm.ns = ns;
    arm.ros2_ns = p.source("namespace") == "default" ? "" : p.get<std::string>("namespace");
    arm.joint_state = interface_ == dc::Interface::kRos2Control;
    arm.period_s = env_->spec().control_period_s;
    arm.command_size = interface_ == dc::Interface::kQavatar ? action_dim_ : arm_joints_;
    arm.accept = [this](const qm::msg::Action& a) { return accept_action(a); };
    arm.on_command = [this] {
      { std::lock_guard<std::mutex> lock(mutex_); }  // a waiter is waiting or sees the command
      wake_.notify_all();
    };
    arm_face_ = std::make_unique<qs::ArmFace>(*node_, env_->robot(), env_->arm().has_gripper(),
                                              std::move(arm));
    const auto& s = env_->spec();
    // What one transition of this env holds (the queue's unit when deciding to pause).
    qm::msg::Transition sample;
    sample.obs(std::vector<float>(s.observation_space.dim()));
    sample.next_obs(std::vector<float>(s.observation_space.dim()));
    sample.action(std::vector<float>(s.action_space.dim()));
    transition_size_ = transition_bytes(sample);
    log().info(
        "env ", env_id_, ": ", s.task, "/", s.robot, " obs ", s.observation_space.dim(), " act ",
        s.action_space.dim(), ", ", lockstep_ ? "lockstep" : "realtime", ", ",
        qs::arm_controller_name(task.arm_controller), " arm controller", ", topics under ", prefix,
        interface_ == dc::Interface::kRos2Control
            ? ", ros2_control: state on " + ros2_topics.state + ", commands (rad/s, " +
                  std::to_string(arm_joints_) + " values) on " + ros2_topics.command
            : std::string(),
        ", domain ", node_->domain_id(), ", transition queue ", queue_.capacity_bytes() / 1024,
        " KiB (about ", queue_.capacity_bytes() / (transition_size_ + queue_.kEntryOverhead),
        " transitions)");
    if (exclusive_) check_exclusive(prefix);
    publish_env_spec(p);
  }

  ~SimNode() { stop_sender(); }

  int run() {
    if (wait_for_subscribers_ > 0) {
      log().info("waiting for ", wait_for_subscribers_, " transition subscriber(s)");
      while (!shutdown_.requested() && transition_pub_->matched() < wait_for_subscribers_)
        shutdown_.wait_for(20ms);
    }
    std::cout << "sim_node ready" << std::endl;
    sender_ = std::thread([this] { send_transitions(); });
    if (!evaluation_role_) start_episode();
    if (lockstep_) {
      run_lockstep();
    } else {
      run_realtime();
    }
    // Let the readers take what is queued before the process goes away (bounded).
    const auto drain_deadline = Clock::now() + 5s;
    while (queue_.size() > 0 && transition_pub_->matched() > 0 && Clock::now() < drain_deadline)
      std::this_thread::sleep_for(10ms);
    stop_sender();
    episode_pub_->wait_for_acknowledgments(2s);
    const bool actions = interface_ == dc::Interface::kQavatar;
    const qm::ReaderStats a = actions ? arm_face_->command_stats() : qm::ReaderStats{};
    const qm::ReaderStats cmd = actions ? qm::ReaderStats{} : arm_face_->command_stats();
    uint64_t offered_incompatible = 0;
    size_t other_publishers = other_publishers_seen_;
    for (const qm::WriterStats& w : writer_stats()) {
      offered_incompatible += w.incompatible_qos;
      other_publishers = std::max(other_publishers, w.other_writers);
    }
    if (queue_.size() > 0) {
      log().warn(queue_.size(), " transition(s) still queued at exit (",
                 learner_protocol_ ? "no learner checkpoint holds them" : "no reader took them",
                 ")");
    }
    std::cout << "sim_node stats steps=" << c_.steps << " episodes=" << c_.episodes
              << " watchdog_holds=" << c_.watchdog_holds
              << " rejected_actions=" << arm_face_->rejected()
              << " stale_actions=" << c_.stale_actions
              << " wrong_env_actions=" << c_.wrong_env_actions
              << " decode_failures=" << a.decode_failures
              << " type_mismatches=" << a.type_mismatches
              << " incompatible_qos_requested=" << a.incompatible_qos
              << " commands_received=" << cmd.received
              << " command_decode_failures=" << cmd.decode_failures
              << " command_type_mismatches=" << cmd.type_mismatches
              << " command_incompatible_qos=" << cmd.incompatible_qos
              << " incompatible_qos_offered=" << offered_incompatible
              << " other_publishers=" << other_publishers
              << " queue_full_pauses=" << c_.queue_full_pauses
              << " queue_peak_bytes=" << queue_.peak_bytes()
              << " queue_capacity_bytes=" << queue_.capacity_bytes()
              << " transitions_sent=" << transitions_sent_.load()
              << " transitions_resent=" << transitions_resent_.load()
              << " transition_retries=" << transition_retries_.load()
              << " transitions_unsent=" << queue_.size() << " overruns=" << c_.overruns
              << " credit_waits=" << c_.credit_waits << " learner_restarts=" << c_.learner_restarts
              << " feedback_foreign=" << feedback_foreign_
              << " feedback_other_learner=" << feedback_other_learner_
              << " feedback_implausible=" << feedback_implausible_
              << " resend_requests=" << resend_requests_ << " evaluations=" << c_.evaluations
              << " session=" << session_ << std::endl;
    log().info("stopped after ", c_.steps, " steps, ", c_.episodes, " episodes",
               shutdown_.signal_number() ? " (signal)" : "");
    return qm::kExitSuccess;
  }

 private:
  const qm::Logger& log() const { return node_->logger(); }

  std::vector<qm::WriterStats> writer_stats() const {
    std::vector<qm::WriterStats> w = arm_face_->writer_stats();
    for (const qm::WriterStats& t :
         {obs_pub_->stats(), transition_pub_->stats(), episode_pub_->stats()})
      w.push_back(t);
    return w;
  }

  // exclusive:=true: discovery gets a moment to find a node already publishing here.
  void check_exclusive(const std::string& prefix) {
    const auto deadline = Clock::now() + 2s;
    while (Clock::now() < deadline && !shutdown_.requested()) {
      for (const qm::WriterStats& w : writer_stats()) {
        if (w.other_writers > 0) {
          throw std::runtime_error("exclusive: another participant already publishes under " +
                                   prefix + "; refusing to start");
        }
      }
      std::this_thread::sleep_for(50ms);
    }
  }

  // Sender thread: publishes queued transitions, releases them once every matched reader
  // acknowledged them, re-queues them when a reader went away first. It alone may block on DDS.
  // An acknowledgement is trusted only after kConfirmGrace without a reader leaving: Fast DDS
  // drops a departing reader from the acknowledgement wait slightly before its matched status
  // counts it as lost, so a sample that reader never confirmed could otherwise be released.
  void send_transitions() {
    constexpr auto kConfirmGrace = 250ms;
    struct Confirmed {
      uint64_t seq;           // everything up to here was acknowledged...
      uint64_t readers_lost;  // ...with this many readers lost so far...
      Clock::time_point at;   // ...at this time
    };
    std::deque<Confirmed> confirmed;
    auto last_poll = Clock::now();
    while (!sender_stop_) {
      if (Clock::now() - last_poll > 1s) {  // who else publishes on our topics
        last_poll = Clock::now();
        for (const qm::WriterStats& w : writer_stats())
          other_publishers_seen_ = std::max<size_t>(other_publishers_seen_, w.other_writers);
      }
      const uint64_t lost = transition_pub_->stats().readers_lost;
      if (!confirmed.empty() && confirmed.back().readers_lost != lost) {
        requeue_unconfirmed();
        confirmed.clear();
      }
      while (!confirmed.empty() && Clock::now() - confirmed.front().at >= kConfirmGrace) {
        // With the learner protocol only the learner's checkpoint releases (on_feedback).
        if (!learner_protocol_) queue_.release_through(confirmed.front().seq);
        confirmed.pop_front();
      }
      // nobody to deliver to, or (learner protocol) no learner has admitted us yet: keep them
      if (transition_pub_->matched() == 0 || (learner_protocol_ && !bound_.load())) {
        std::this_thread::sleep_for(20ms);
        continue;
      }
      auto batch = queue_.take_for_sending(256, 50ms);
      if (batch.empty()) continue;
      bool interrupted = false;
      for (const auto& entry : batch) {
        while (!transition_pub_->publish(entry.second)) {  // history full: the readers are slow
          ++transition_retries_;
          log().warn_throttled(
              transition_throttle_, "transition history full, the sender waits (queue ",
              queue_.bytes() / 1024, " KiB of ", queue_.capacity_bytes() / 1024, " KiB)");
          if (sender_stop_ || transition_pub_->stats().readers_lost != lost) {
            interrupted = true;
            break;
          }
        }
        if (interrupted) break;
        ++transitions_sent_;
      }
      // With the learner protocol, delivery is the learner's business: what its checkpoint
      // holds is released (on_feedback) and the rest is re-sent to a restarted learner, so the
      // sender does not wait for DDS acknowledgements (a round trip per batch would pace the
      // whole graph once the credit keeps the batches small).
      if (learner_protocol_) {
        if (interrupted) requeue_unconfirmed();
        continue;
      }
      // Delivered when every matched reader acknowledged, and none of them left meanwhile.
      while (!interrupted && !sender_stop_) {
        if (transition_pub_->wait_for_acknowledgments(100ms)) break;
        if (transition_pub_->stats().readers_lost != lost) interrupted = true;
      }
      if (!interrupted && !sender_stop_ && transition_pub_->stats().readers_lost == lost &&
          transition_pub_->matched() > 0) {
        confirmed.push_back({batch.back().first, lost, Clock::now()});
      } else if (!sender_stop_) {
        requeue_unconfirmed();
        confirmed.clear();
      }
    }
  }

  void requeue_unconfirmed() {
    const size_t n = queue_.requeue_in_flight();
    transitions_resent_ += n;
    if (n > 0) {
      log().warn_throttled(requeue_throttle_, "a transition reader went away: ", n,
                           " unconfirmed transition(s) will be re-sent");
    }
  }

  void stop_sender() {
    sender_stop_ = true;
    if (sender_.joinable()) sender_.join();
  }

  // Whether the queue has room for the next transition; when not, robot_state goes on, the
  // pause is counted and reported, and the caller does not step.
  bool queue_has_room() {
    if (!queue_.full_for(transition_size_)) return true;
    ++c_.queue_full_pauses;
    log().warn_throttled(queue_throttle_, "transition queue full (", queue_.size(),
                         " transitions, ", queue_.bytes() / 1024, " of ",
                         queue_.capacity_bytes() / 1024,
                         " KiB): ", lockstep_ ? "episode paused" : "arm held",
                         " until a reader drains it (", c_.queue_full_pauses, " periods)");
    publish_robot_state();
    return false;
  }

  // DDS listener thread (the arm face asks): whether an Action answers this env now. What does
  // not is counted here and never reaches the arm.
  bool accept_action(const qm::msg::Action& a) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (a.env_id() != env_id_) {  // another env's action on a shared namespace
      ++wrong_env_in_callback_;
      last_wrong_env_ = a.env_id();
      return false;
    }
    const bool stale = (lockstep_ && (a.episode() != episode_ || a.step() != step_)) ||
                       (in_evaluation_ && a.policy_version() < eval_min_version_) ||
                       (!lockstep_ && a.episode() != episode_);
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

  // DDS listener thread. The learner's feedback, from the learner this sim is bound to: our
  // entry's credit and what a checkpoint holds, and the evaluation request. Each kind of
  // feedback this sim cannot verify is counted and ignored, and stalls nothing.
  void on_feedback(const qm::msg::LearnerFeedback& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = Clock::now();
    if (f.run() != run_) {
      ++feedback_foreign_;
      log().warn_throttled(feedback_throttle_, "ignored learner feedback of run '", f.run(),
                           "' (this sim's run is '", run_, "'; ", feedback_foreign_, " so far)");
      return;
    }
    const size_t n = std::min({f.env_ids().size(), f.sessions().size(), f.credit_through().size(),
                               f.checkpointed_through().size()});
    size_t ours = n;
    for (size_t i = 0; i < n && ours == n; ++i)
      if (f.env_ids()[i] == env_id_ && f.sessions()[i] == session_) ours = i;
    // A training sim binds to a learner that admitted it; the evaluation sim to the run's.
    const bool admits_us = evaluation_role_ || ours < n;
    if (f.learner_session() != learner_session_) {
      const bool bound_is_heard = learner_session_ != 0 && now - learner_heard_ < learner_timeout_;
      if (bound_is_heard || !admits_us || f.learner_session() == 0) {
        if (learner_session_ != 0) {
          ++feedback_other_learner_;
          log().warn_throttled(feedback_throttle_, "ignored feedback of learner session ",
                               f.learner_session(), " (bound to ", learner_session_, "; ",
                               feedback_other_learner_, " so far)");
        }
        return;
      }
      if (learner_session_ != 0) {  // a restarted learner: re-send everything still held
        ++learner_restarts_in_callback_;
        transitions_resent_ += queue_.requeue_in_flight();
      }
      learner_session_ = f.learner_session();
      bound_.store(true);
      eval_request_seen_ = 0;  // the new learner's requests, whatever its counter says
    }
    learner_heard_ = now;
    if (ours < n) {
      // Credit beyond what was produced plus our window, or an acknowledgement of what was
      // never produced, is nothing our learner sends: ignore it (a forged or broken sample).
      const uint64_t credit = f.credit_through()[ours], held = f.checkpointed_through()[ours];
      if (credit > produced_ + credit_window_ || held > produced_) {
        ++feedback_implausible_;
        log().warn_throttled(feedback_throttle_, "ignored implausible feedback (credit ", credit,
                             ", checkpointed ", held, " after ", produced_, " produced; ",
                             feedback_implausible_, " so far)");
      } else {
        credit_through_ = std::max(credit_through_, credit);
        learner_has_weights_ = f.policy_version() > 0;
        queue_.release_through(held);
        if (ours < f.resend_from().size()) resend_on_request(f.resend_from()[ours], now);
      }
    }
    if (evaluation_role_ && f.eval_request() > eval_request_seen_) {
      if (f.eval_seeds().empty() || f.eval_seeds().size() > kMaxEvalEpisodes) {
        ++feedback_implausible_;
        log().warn_throttled(feedback_throttle_, "ignored evaluation request ", f.eval_request(),
                             " with ", f.eval_seeds().size(), " episodes (expected 1..",
                             kMaxEvalEpisodes, "; ", feedback_implausible_, " so far)");
      } else {
        eval_request_seen_ = f.eval_request();
        eval_seeds_.assign(f.eval_seeds().begin(), f.eval_seeds().end());
        eval_version_ = f.eval_policy_version();
      }
    }
    wake_.notify_all();
  }

  // Gap repair (mutex_ held): our learner missed transition `from` (the transition writer
  // keeps only its newest samples, so that no reader that never takes can stall it; the queue
  // still holds everything no checkpoint has): send again from there. Once per hole, and
  // again if the hole is still open after kResendRetry (what was re-sent was lost as well).
  void resend_on_request(uint64_t from, Clock::time_point now) {
    if (from == 0 || from > produced_) return;
    if (from == resend_from_ && now - resend_at_ < qm::learner_protocol::kResendRetry) return;
    resend_from_ = from;
    resend_at_ = now;
    ++resend_requests_;
    const size_t n = queue_.requeue_from(from);
    transitions_resent_ += n;
    log().warn_throttled(resend_throttle_, "the learner missed transition ", from, ": re-sending ",
                         n, " (", resend_requests_, " request(s) so far)");
  }

  // Whether this step may be taken now; when not, robot_state goes on and the caller waits.
  // Lockstep with the learner protocol: the next transition's seq must be within the credit.
  // Evaluation role: an evaluation episode must be under way (or a request waiting).
  bool may_step() {
    if (evaluation_role_) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (in_evaluation_) return true;
      if (eval_seeds_.empty()) return false;
      eval_queue_.assign(eval_seeds_.begin(), eval_seeds_.end());
      eval_seeds_.clear();
      eval_min_version_ = eval_version_;
      in_evaluation_ = true;
      log().info("evaluation request ", eval_request_seen_, ": ", eval_queue_.size(),
                 " episode(s) with policy version >= ", eval_min_version_);
    } else if (lockstep_ && learner_protocol_) {
      bool ok;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ok = produced_ + 1 <= credit_through_;
      }
      if (!ok) {
        ++c_.credit_waits;
        publish_robot_state();
        return false;
      }
      return true;
    } else {
      return true;
    }
    start_episode();  // the first episode of an evaluation request
    return true;
  }

  void start_episode() {
    uint64_t seed = seed_ + episode_;
    if (evaluation_role_) {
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
    arm_face_->gate().clear();
    publish_observation();
    publish_robot_state();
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
      if (!evaluation_role_ && !queue_has_room()) {  // paused: the pending action stays pending
        shutdown_.wait_for(std::chrono::duration_cast<Clock::duration>(period));
        std::lock_guard<std::mutex> lock(mutex_);
        collect_stale_locked();
        continue;
      }
      std::optional<qs::CommandGate::Decision> answer;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const auto deadline = Clock::now() + std::chrono::duration<double>(resend_s_);
        qs::CommandGate& gate = arm_face_->gate();
        wake_.wait_until(lock, deadline,
                         [&] { return gate.has_pending() || shutdown_.requested(); });
        collect_stale_locked();
        answer = gate.take();
        // An action that passed the ids check just before the step ended answers no step now.
        if (answer && answer->command &&
            (answer->command->episode != episode_ || answer->command->step != step_)) {
          ++c_.stale_actions;
          answer.reset();
          continue;
        }
      }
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
      if (!queue_has_room()) {  // held: the sim does not advance, robot_state goes on
        {
          std::lock_guard<std::mutex> lock(mutex_);
          collect_stale_locked();
        }
        shutdown_.wait_for(next - Clock::now());
        next += period;
        continue;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        collect_stale_locked();
      }
      qs::CommandGate::Decision in_force = arm_face_->gate().in_force(Clock::now());
      if (in_force.command && interface_ == dc::Interface::kRos2Control)
        in_force.command->values = action_from_rad_s(in_force.command->values);
      if (!do_step(in_force)) break;
      if (Clock::now() > next) {
        ++c_.overruns;
        next = Clock::now();
      }
      shutdown_.wait_for(next - Clock::now());
      next += period;
    }
  }

  void collect_stale_locked() {
    if (learner_restarts_in_callback_ > 0) {
      c_.learner_restarts += learner_restarts_in_callback_;
      learner_restarts_in_callback_ = 0;
      log().warn("a new learner session: re-sending the ", queue_.size(),
                 " transition(s) no checkpoint holds yet");
    }
    if (wrong_env_in_callback_ > 0) {
      c_.wrong_env_actions += wrong_env_in_callback_;
      log().warn_throttled(wrong_env_throttle_, "ignored ", wrong_env_in_callback_,
                           " action(s) for env_id ", last_wrong_env_, " (this node is env ",
                           env_id_, "; ", c_.wrong_env_actions, " so far)");
      wrong_env_in_callback_ = 0;
    }
    if (stale_in_callback_ > 0) {
      c_.stale_actions += stale_in_callback_;
      log().warn_throttled(stale_throttle_, "ignored ", stale_in_callback_,
                           " action(s) with ids not matching env ", env_id_, " episode ", episode_,
                           lockstep_ ? " step " + std::to_string(step_) : "");
      stale_in_callback_ = 0;
    }
  }

  // One control step with the command in force (none: watchdog hold; a rejection: the step
  // holds and the reason is logged, the arm face counted it). False when the run is over.
  bool do_step(const qs::CommandGate::Decision& d) {
    const std::vector<double> obs_before = obs_;
    qavatar_core::StepResult r;
    if (!d.rejected.empty()) {
      log().warn_throttled(
          reject_throttle_,
          interface_ == dc::Interface::kQavatar ? "rejected action (" : "rejected command (",
          d.rejected, "): holding (", arm_face_->rejected(), " rejected)");
      r = env_->hold();
    } else if (!d.command) {
      ++c_.watchdog_holds;
      log().warn_throttled(watchdog_throttle_, "watchdog: no valid action for ",
                           dc::kWatchdogPeriods, " control periods, holding (", c_.watchdog_holds,
                           " holds)");
      r = env_->hold();
    } else {
      r = env_->step(d.command->values);
      last_policy_version_ = d.command->policy_version;
    }
    ++c_.steps;
    episode_return_ += r.reward;
    const uint32_t step = step_;
    obs_ = r.observation;
    if (!evaluation_role_) publish_transition(obs_before, r, step);
    publish_robot_state();
    const bool done = r.terminated || r.truncated;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++step_;
    }
    if (lockstep_) arm_face_->gate().clear();  // lockstep: each action answers exactly one step
    if (!done) {
      publish_observation();
      return true;
    }
    publish_episode(r);
    ++c_.episodes;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++episode_;
    }
    if (episodes_limit_ > 0 && c_.episodes >= static_cast<uint64_t>(episodes_limit_)) return false;
    if (evaluation_role_) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (eval_queue_.empty()) {  // request done: idle until the next one
        in_evaluation_ = false;
        ++c_.evaluations;
        return true;
      }
    }
    start_episode();
    return true;
  }

  void publish_observation() {
    qm::msg::Observation o;
    o.session(session_);
    o.stamp(qm::now_stamp());
    o.env_id(env_id_);
    o.episode(episode_);
    o.step(step_);
    o.values(std::vector<float>(obs_.begin(), obs_.end()));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      o.evaluation(in_evaluation_);
      // Once our learner has published weights, a training step is answered by them, never
      // at random: a policy node that has not received them (discovery under load, a restart)
      // holds the observation until they come, and this sim re-sends it meanwhile.
      o.min_policy_version(in_evaluation_ ? eval_min_version_ : learner_has_weights_ ? 1 : 0);
    }
    if (!obs_pub_->publish(o)) log().warn_throttled(obs_throttle_, "observation publish timed out");
  }

  void publish_transition(const std::vector<double>& obs, const qavatar_core::StepResult& r,
                          uint32_t step) {
    qm::msg::Transition t;
    t.stamp(qm::now_stamp());
    t.env_id(env_id_);
    t.episode(episode_);
    t.step(step);
    t.session(session_);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      t.seq(++produced_);
    }
    t.obs(std::vector<float>(obs.begin(), obs.end()));
    const auto& applied = env_->applied_action();
    t.action(std::vector<float>(applied.begin(), applied.end()));
    t.reward(static_cast<float>(r.reward));
    t.next_obs(std::vector<float>(r.observation.begin(), r.observation.end()));
    t.terminated(r.terminated);
    t.truncated(r.truncated);
    t.success(r.info.success);
    // Never dropped, never waited for: queue_has_room() was checked before this step.
    while (queue_.push(std::move(t)) == 0) std::this_thread::sleep_for(1ms);
  }

  void publish_robot_state() {
    qs::ArmState s;
    env_->arm().read(&s);
    arm_face_->publish_state(s);
  }

  void publish_env_spec(const qm::Parameters& p) {
    const auto& s = env_->spec();
    qm::msg::EnvSpec m;
    m.stamp(qm::now_stamp());
    m.env_id(env_id_);
    m.session(session_);
    m.role(p.get<std::string>("role"));
    m.task(s.task);
    m.robot(s.robot);
    m.task_version(static_cast<uint32_t>(s.task_version));
    m.obs_dim(static_cast<uint32_t>(s.observation_space.dim()));
    m.act_dim(static_cast<uint32_t>(s.action_space.dim()));
    m.gamma(s.gamma);
    m.control_period_s(s.control_period_s);
    m.run(run_);
    spec_pub_->publish(m);
  }

  void publish_episode(const qavatar_core::StepResult& last) {
    qm::msg::EpisodeSummary e;
    e.stamp(qm::now_stamp());
    e.env_id(env_id_);
    e.episode(episode_);
    e.episode_return(episode_return_);
    e.length(step_);
    e.success(env_->success_seen() || last.info.success);
    e.evaluation(evaluation_role_);
    e.policy_version(last_policy_version_);
    if (!episode_pub_->publish(e))
      log().warn("episode summary publish timed out (episode ", episode_, ")");
    log().info("episode ", episode_, ": return ", episode_return_, ", length ", step_,
               e.success() ? ", success" : "");
  }

  qm::ShutdownSignal& shutdown_;
  const uint32_t env_id_;
  const bool lockstep_;
  const dc::Interface interface_;
  const int64_t episodes_limit_;
  const uint64_t seed_;
  const double resend_s_;
  const size_t wait_for_subscribers_;
  const bool exclusive_;
  const bool learner_protocol_;
  const std::string run_;
  const std::chrono::duration<double> learner_timeout_;
  const uint64_t credit_window_;
  static constexpr size_t kMaxEvalEpisodes = 1000;
  const bool evaluation_role_;
  const uint64_t session_;
  qs::TransitionQueue<qm::msg::Transition> queue_;
  size_t transition_size_ = 0;  // bytes one transition of this env holds
  std::thread sender_;
  std::atomic<bool> sender_stop_{false};
  std::atomic<uint64_t> transitions_sent_{0}, transitions_resent_{0}, transition_retries_{0};
  std::atomic<size_t> other_publishers_seen_{0};
  std::unique_ptr<qs::SimEnv> env_;
  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qm::Publisher<qm::msg::Observation>> obs_pub_;
  std::unique_ptr<qm::Publisher<qm::msg::Transition>> transition_pub_;
  std::unique_ptr<qm::Publisher<qm::msg::EpisodeSummary>> episode_pub_;
  std::unique_ptr<qm::Publisher<qm::msg::EnvSpec>> spec_pub_;
  std::unique_ptr<qm::Subscription<qm::msg::LearnerFeedback>> feedback_sub_;
  std::unique_ptr<qs::ArmFace> arm_face_;  // robot_state (and joint_states), commands in
  size_t arm_joints_ = 0;                  // the arm's joints: the first values of an action
  size_t action_dim_ = 0;                  // the arm's joints, then the gripper command (Door)

  // guards episode_, step_, stale_in_callback_,
  // wrong_env_in_callback_, last_wrong_env_
  std::mutex mutex_;
  std::condition_variable wake_;
  uint32_t episode_ = 0;
  uint32_t step_ = 0;
  uint64_t stale_in_callback_ = 0;
  uint64_t wrong_env_in_callback_ = 0;
  uint32_t last_wrong_env_ = 0;
  // the learner protocol (also guarded by mutex_)
  uint64_t produced_ = 0;         // transitions produced (the last seq)
  uint64_t credit_through_ = 0;   // a lockstep step may produce seq <= this
  uint64_t learner_session_ = 0;  // the learner this sim is bound to (0: none yet)
  std::atomic<bool> bound_{false};
  Clock::time_point learner_heard_;  // its last feedback
  uint64_t feedback_foreign_ = 0, feedback_other_learner_ = 0, feedback_implausible_ = 0;
  uint64_t learner_restarts_in_callback_ = 0;
  uint64_t resend_from_ = 0, resend_requests_ = 0;  // the last hole the learner reported
  bool learner_has_weights_ = false;  // our learner's feedback reports published weights
  Clock::time_point resend_at_;       // when it was handled
  uint64_t eval_request_seen_ = 0, eval_version_ = 0;
  uint64_t eval_min_version_ = 0;
  std::vector<uint64_t> eval_seeds_;  // of a request not started yet
  std::deque<uint64_t> eval_queue_;   // seeds of the request under way
  bool in_evaluation_ = false;
  uint64_t last_policy_version_ = 0;  // control loop only

  std::vector<double> obs_;  // [obs_dim] the observation last published
  double episode_return_ = 0.0;
  Counters c_;
  qm::Throttle wait_throttle_{2.0}, stale_throttle_{2.0}, watchdog_throttle_{2.0},
      reject_throttle_{2.0}, obs_throttle_{2.0}, transition_throttle_{2.0}, queue_throttle_{2.0},
      requeue_throttle_{2.0}, wrong_env_throttle_{2.0}, feedback_throttle_{2.0},
      resend_throttle_{2.0};
};

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("sim_node", [&] {
    qm::ShutdownSignal shutdown;  // first, before any DDS thread starts
    qm::Parameters p("sim_node");
    p.declare_range("env_id", int64_t{0}, 0, 1e6, "environment id carried by every message");
    p.declare_choice("task", "door", qs::task_names(), "task");
    p.declare_choice("robot", "ur5e", qs::robot_names(), "robot arm");
    p.declare_choice("mode", "lockstep", {"lockstep", "realtime"},
                     "lockstep: wait for each step's action; realtime: step at the control rate");
    p.declare("namespace", std::string(),
              "topic namespace (/<namespace>/observation ...); empty: the robot name. The "
              "ros2_control topics carry it only when it is set explicitly");
    p.declare_choice("interface", "qavatar", dc::interface_names(),
                     "arm face: qavatar (Action on /<ns>/action) or ros2_control (realtime only: "
                     "JointState on /joint_states beside robot_state, Float64MultiArray in rad/s "
                     "on /forward_velocity_controller/commands instead of Action)");
    p.declare_range("episodes", int64_t{0}, 0, 1e9,
                    "stop after this many episodes (0: run until stopped)");
    p.declare_range("seed", int64_t{0}, 0, 1e15, "episode k is reset with seed + k");
    qs::declare_task_parameters(p, "");  // horizon, horizon_is_terminal, ..., models_dir
    p.declare_range("observation_resend_s", 1.0, 0.01, 60.0,
                    "lockstep: re-send the pending observation after this");
    p.declare_range("wait_for_subscribers", int64_t{0}, 0, 1000,
                    "wait for this many transition subscribers before the first step");
    p.declare("qos_profiles_file", std::string(), "Fast DDS XML profiles file");
    p.declare_range("transition_queue_mib", 64.0, 0.01, 65536.0,
                    "memory bound of the transitions not yet acknowledged by the readers (MiB); "
                    "when full, the task pauses until they drain");
    p.declare("exclusive", false,
              "refuse to start when another node already publishes under this namespace");
    p.declare("learner_protocol", false,
              "with a learner_node (docs/node_graph.md): transitions are released only once the "
              "learner's checkpoint holds them, re-sent to a restarted learner, and in lockstep "
              "each step waits for the learner's credit");
    p.declare("run", std::string(),
              "learner protocol: the run this sim feeds (the learner's out); only that "
              "learner admits it and only its feedback is obeyed");
    p.declare_range("learner_timeout_s", qm::learner_protocol::kDefaultLearnerTimeoutS, 0.1, 3600.0,
                    "learner protocol: after this long without feedback from the bound learner "
                    "another learner of the run may bind this sim (a restart)");
    p.declare_range("credit_window", qm::learner_protocol::kDefaultCreditWindow, 1, 1e9,
                    "learner protocol: transitions a lockstep sim may produce before any credit");
    p.declare_choice("role", "train", {"train", "evaluation"},
                     "train: publish transitions; evaluation: run the learner's evaluation "
                     "requests (no transitions)");
    if (p.parse_command_line(argc, argv)) {
      std::cout << p.help();
      return 0;
    }
    SimNode node(shutdown, p);
    return node.run();
  });
}
