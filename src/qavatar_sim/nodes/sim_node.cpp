// sim_node: one simulated environment per process, over DDS (ARCHITECTURE.md, "The node graph").
//
// Arm face:  /<ns>/robot_state (sensor_data) at the control rate; /<ns>/action (reliable) in.
//            Watchdog (realtime): no valid action for 2 control periods -> zero-velocity hold.
//            An action with the wrong size or a NaN/Inf -> rejected, the step holds.
//            Finite actions are clipped to [-1, 1] by the env.
// Task face: /<ns>/observation (reliable), /<ns>/transition (reliable, keep all: a publish is
//            retried until accepted, never dropped), /<ns>/episode (reliable) summaries.
// Modes:     lockstep  waits for the action answering (env_id, episode, step) of the last
//                      observation (re-sent every observation_resend_s while waiting);
//            realtime  steps every control period whatever arrives, like hardware.
// Stops on SIGINT/SIGTERM (exit 0), after `episodes` episodes when > 0 (exit 0), and exits 2 on
// bad parameters. Prints "sim_node ready" and, at the end, one "sim_node stats ..." line on stdout.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_sim/registry.hpp"

namespace qm = qavatar_msgs;
namespace qs = qavatar_sim;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

struct Counters {
  uint64_t steps = 0;
  uint64_t episodes = 0;
  uint64_t watchdog_holds = 0;    // realtime: steps held because no valid action came in time
  uint64_t rejected_actions = 0;  // wrong size or non-finite
  uint64_t stale_actions = 0;     // ids that do not match the pending observation
  uint64_t transition_retries = 0;
  uint64_t overruns = 0;  // realtime: a step that took longer than the period
};

class SimNode {
 public:
  SimNode(qm::ShutdownSignal& shutdown, const qm::Parameters& p)
      : shutdown_(shutdown),
        env_id_(static_cast<uint32_t>(p.get<int64_t>("env_id"))),
        lockstep_(p.get<std::string>("mode") == "lockstep"),
        episodes_limit_(p.get<int64_t>("episodes")),
        seed_(static_cast<uint64_t>(p.get<int64_t>("seed"))),
        resend_s_(p.get<double>("observation_resend_s")),
        wait_for_subscribers_(static_cast<size_t>(p.get<int64_t>("wait_for_subscribers"))) {
    env_ = qs::make_env(p.get<std::string>("task"), p.get<std::string>("robot"),
                        qs::task_config_from_parameters(p, ""));
    std::string ns = p.get<std::string>("namespace");
    if (ns.empty()) ns = p.get<std::string>("robot");
    const std::string prefix = "/" + ns;
    for (const char* t : {"/robot_state", "/observation", "/transition", "/episode", "/action"}) {
      qm::dds_topic_name(prefix + t);  // ConfigError for a namespace ROS 2 would reject
    }
    node_ = std::make_unique<qm::Node>(
        "sim_node", qm::NodeOptions{-1, p.get<std::string>("qos_profiles_file")});
    state_pub_ = node_->create_publisher<qm::msg::RobotState>(prefix + "/robot_state",
                                                              qm::Qos::sensor_data());
    obs_pub_ =
        node_->create_publisher<qm::msg::Observation>(prefix + "/observation", qm::Qos::reliable());
    transition_pub_ = node_->create_publisher<qm::msg::Transition>(prefix + "/transition",
                                                                   qm::Qos::reliable_keep_all());
    episode_pub_ =
        node_->create_publisher<qm::msg::EpisodeSummary>(prefix + "/episode", qm::Qos::reliable());
    action_sub_ = node_->create_subscription<qm::msg::Action>(
        prefix + "/action", qm::Qos::reliable(),
        [this](const qm::msg::Action& a) { on_action(a); });
    const auto& s = env_->spec();
    joint_names_ = env_->arm().joint_names();
    if (env_->arm().has_gripper()) {
      for (const auto& j : env_->robot().gripper.joints) joint_names_.push_back(j);
    }
    log().info("env ", env_id_, ": ", s.task, "/", s.robot, " obs ", s.observation_space.dim(),
               " act ", s.action_space.dim(), ", ", lockstep_ ? "lockstep" : "realtime",
               ", topics under ", prefix, ", domain ", node_->domain_id());
  }

  int run() {
    if (wait_for_subscribers_ > 0) {
      log().info("waiting for ", wait_for_subscribers_, " transition subscriber(s)");
      while (!shutdown_.requested() && transition_pub_->matched() < wait_for_subscribers_)
        shutdown_.wait_for(20ms);
    }
    std::cout << "sim_node ready" << std::endl;
    start_episode();
    if (lockstep_) {
      run_lockstep();
    } else {
      run_realtime();
    }
    // Let the learner acknowledge what was sent before the process goes away.
    transition_pub_->wait_for_acknowledgments(5s);
    episode_pub_->wait_for_acknowledgments(2s);
    std::cout << "sim_node stats steps=" << c_.steps << " episodes=" << c_.episodes
              << " watchdog_holds=" << c_.watchdog_holds
              << " rejected_actions=" << c_.rejected_actions
              << " stale_actions=" << c_.stale_actions
              << " transition_retries=" << c_.transition_retries << " overruns=" << c_.overruns
              << std::endl;
    log().info("stopped after ", c_.steps, " steps, ", c_.episodes, " episodes",
               shutdown_.signal_number() ? " (signal)" : "");
    return qm::kExitSuccess;
  }

 private:
  const qm::Logger& log() const { return node_->logger(); }

  // DDS listener thread.
  void on_action(const qm::msg::Action& a) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (a.env_id() != env_id_) return;  // another env's action on a shared namespace
    if (lockstep_ && (a.episode() != episode_ || a.step() != step_)) {
      ++stale_in_callback_;
      return;
    }
    if (!lockstep_ && a.episode() != episode_) {
      ++stale_in_callback_;
      return;
    }
    pending_ = a;
    received_at_ = Clock::now();
    wake_.notify_all();
  }

  void start_episode() {
    obs_ = env_->reset(seed_ + episode_);
    episode_return_ = 0.0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      step_ = 0;
      pending_.reset();
    }
    publish_observation();
    publish_robot_state();
  }

  void run_lockstep() {
    while (!shutdown_.requested()) {
      std::optional<qm::msg::Action> action;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const auto deadline = Clock::now() + std::chrono::duration<double>(resend_s_);
        wake_.wait_until(lock, deadline,
                         [this] { return pending_.has_value() || shutdown_.requested(); });
        collect_stale_locked();
        if (pending_) {
          action = std::move(pending_);
          pending_.reset();
        }
      }
      if (shutdown_.requested()) break;
      if (!action) {
        log().info_throttled(wait_throttle_, "waiting for the action of episode ", episode_,
                             " step ", step_, "; re-sending the observation");
        publish_observation();
        continue;
      }
      if (!do_step(&*action)) break;
    }
  }

  void run_realtime() {
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(env_->spec().control_period_s));
    auto next = Clock::now() + period;
    while (!shutdown_.requested()) {
      std::optional<qm::msg::Action> action;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        collect_stale_locked();
        // Like a drive, the last command stays in force until the watchdog expires.
        if (pending_ && Clock::now() - received_at_ <= 2 * period) {
          action = pending_;
          std::vector<double> v(action->values().begin(), action->values().end());
          if (!env_->valid_action(v)) pending_.reset();  // rejected once, not every period
        }
      }
      if (!do_step(action ? &*action : nullptr)) break;
      if (Clock::now() > next) {
        ++c_.overruns;
        next = Clock::now();
      }
      shutdown_.wait_for(next - Clock::now());
      next += period;
    }
  }

  void collect_stale_locked() {
    if (stale_in_callback_ > 0) {
      c_.stale_actions += stale_in_callback_;
      log().warn_throttled(stale_throttle_, "ignored ", stale_in_callback_,
                           " action(s) with ids not matching env ", env_id_, " episode ", episode_,
                           lockstep_ ? " step " + std::to_string(step_) : "");
      stale_in_callback_ = 0;
    }
  }

  // One control step with `action` (nullptr: watchdog hold). False when the run is over.
  bool do_step(const qm::msg::Action* action) {
    const std::vector<double> obs_before = obs_;
    qavatar_core::StepResult r;
    if (action == nullptr) {
      ++c_.watchdog_holds;
      log().warn_throttled(watchdog_throttle_,
                           "watchdog: no valid action for 2 control periods, holding (",
                           c_.watchdog_holds, " holds)");
      r = env_->hold();
    } else {
      const std::vector<double> values(action->values().begin(), action->values().end());
      if (!env_->valid_action(values)) {
        ++c_.rejected_actions;
        log().warn_throttled(reject_throttle_, "rejected action of size ", values.size(),
                             " (expected ", env_->spec().action_space.dim(), ", finite): holding (",
                             c_.rejected_actions, " rejected)");
        r = env_->hold();
      } else {
        r = env_->step(values);
      }
    }
    ++c_.steps;
    episode_return_ += r.reward;
    const uint32_t step = step_;
    obs_ = r.observation;
    publish_transition(obs_before, r, step);
    publish_robot_state();
    const bool done = r.terminated || r.truncated;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++step_;
      if (lockstep_) pending_.reset();  // lockstep: each action answers exactly one step
    }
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
    start_episode();
    return true;
  }

  void publish_observation() {
    qm::msg::Observation o;
    o.stamp(qm::now_stamp());
    o.env_id(env_id_);
    o.episode(episode_);
    o.step(step_);
    o.values(std::vector<float>(obs_.begin(), obs_.end()));
    if (!obs_pub_->publish(o)) log().warn_throttled(obs_throttle_, "observation publish timed out");
  }

  void publish_transition(const std::vector<double>& obs, const qavatar_core::StepResult& r,
                          uint32_t step) {
    qm::msg::Transition t;
    t.stamp(qm::now_stamp());
    t.env_id(env_id_);
    t.episode(episode_);
    t.step(step);
    t.obs(std::vector<float>(obs.begin(), obs.end()));
    const auto& applied = env_->applied_action();
    t.action(std::vector<float>(applied.begin(), applied.end()));
    t.reward(static_cast<float>(r.reward));
    t.next_obs(std::vector<float>(r.observation.begin(), r.observation.end()));
    t.terminated(r.terminated);
    t.truncated(r.truncated);
    // Never dropped: retry while the keep-all history is full (back-pressure from the learner).
    while (!transition_pub_->publish(t)) {
      ++c_.transition_retries;
      log().warn_throttled(transition_throttle_, "transition history full, retrying (",
                           c_.transition_retries, " retries)");
      if (shutdown_.requested()) {
        log().warn("shutdown while a transition was pending: episode ", episode_, " step ", step,
                   " not sent");
        return;
      }
    }
  }

  void publish_robot_state() {
    qs::ArmState s;
    env_->arm().read(&s);
    qm::msg::RobotState m;
    m.stamp(qm::now_stamp());
    m.robot(env_->spec().robot);
    m.joint_names(joint_names_);
    std::vector<double> pos = s.position, vel = s.velocity, eff = s.effort;
    pos.insert(pos.end(), s.gripper_position.begin(), s.gripper_position.end());
    vel.insert(vel.end(), s.gripper_velocity.begin(), s.gripper_velocity.end());
    eff.resize(pos.size(), 0.0);  // gripper efforts are not reported
    m.position(pos);
    m.velocity(vel);
    m.effort(eff);
    m.eef_position({s.eef_position[0], s.eef_position[1], s.eef_position[2]});
    m.eef_orientation(
        {s.eef_orientation[0], s.eef_orientation[1], s.eef_orientation[2], s.eef_orientation[3]});
    m.gripper(s.gripper_position);
    state_pub_->publish(m);
  }

  void publish_episode(const qavatar_core::StepResult& last) {
    qm::msg::EpisodeSummary e;
    e.stamp(qm::now_stamp());
    e.env_id(env_id_);
    e.episode(episode_);
    e.episode_return(episode_return_);
    e.length(step_);
    e.success(env_->success_seen() || last.info.success);
    if (!episode_pub_->publish(e))
      log().warn("episode summary publish timed out (episode ", episode_, ")");
    log().info("episode ", episode_, ": return ", episode_return_, ", length ", step_,
               e.success() ? ", success" : "");
  }

  qm::ShutdownSignal& shutdown_;
  const uint32_t env_id_;
  const bool lockstep_;
  const int64_t episodes_limit_;
  const uint64_t seed_;
  const double resend_s_;
  const size_t wait_for_subscribers_;
  std::unique_ptr<qs::SimEnv> env_;
  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qm::Publisher<qm::msg::RobotState>> state_pub_;
  std::unique_ptr<qm::Publisher<qm::msg::Observation>> obs_pub_;
  std::unique_ptr<qm::Publisher<qm::msg::Transition>> transition_pub_;
  std::unique_ptr<qm::Publisher<qm::msg::EpisodeSummary>> episode_pub_;
  std::unique_ptr<qm::Subscription<qm::msg::Action>> action_sub_;
  std::vector<std::string> joint_names_;

  std::mutex mutex_;  // guards episode_, step_, pending_, received_at_, stale_in_callback_
  std::condition_variable wake_;
  uint32_t episode_ = 0;
  uint32_t step_ = 0;
  std::optional<qm::msg::Action> pending_;
  Clock::time_point received_at_{};
  uint64_t stale_in_callback_ = 0;

  std::vector<double> obs_;  // [obs_dim] the observation last published
  double episode_return_ = 0.0;
  Counters c_;
  qm::Throttle wait_throttle_{2.0}, stale_throttle_{2.0}, watchdog_throttle_{2.0},
      reject_throttle_{2.0}, obs_throttle_{2.0}, transition_throttle_{2.0};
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
              "topic namespace (/<namespace>/observation ...); empty: the robot name");
    p.declare_range("episodes", int64_t{0}, 0, 1e9,
                    "stop after this many episodes (0: run until stopped)");
    p.declare_range("seed", int64_t{0}, 0, 1e15, "episode k is reset with seed + k");
    qs::declare_task_parameters(p, "");  // horizon, horizon_is_terminal, ..., models_dir
    p.declare_range("observation_resend_s", 1.0, 0.01, 60.0,
                    "lockstep: re-send the pending observation after this");
    p.declare_range("wait_for_subscribers", int64_t{0}, 0, 1000,
                    "wait for this many transition subscribers before the first step");
    p.declare("qos_profiles_file", std::string(), "Fast DDS XML profiles file");
    if (p.parse_command_line(argc, argv)) {
      std::cout << p.help();
      return 0;
    }
    SimNode node(shutdown, p);
    return node.run();
  });
}
