// policy_node: answers every observation of one sim with an action (docs/node_graph.md).
//
// Weights come from the learner on /qavatar/policy (latched: a policy node that starts or
// restarts late gets the newest without a republish) and run in an allocation-free Eigen actor.
//   training  a sample of the stochastic actor (seeded), uniform in [-1, 1] before any weights
//             (SAC's warm-up); new weights take effect at once.
//   deploy    the deterministic action tanh(mean); no answer before weights arrive (the sim's
//             watchdog holds the arm); new weights take effect at the next episode start, so
//             an episode runs on one policy.
// Evaluation observations get the deterministic action in either mode, and only from weights
// at least as new as they ask for (the answer waits for those weights).
// interface:=ros2_control commands the arm the way a ROS 2 stack does, instead of Action on
// /<ns>/action: std_msgs/Float64MultiArray on [/<ns>]/forward_velocity_controller/commands (the
// UR driver's forward velocity controller; prefixed only when `namespace` is set explicitly),
// the first command_joints values of each action x 0.5 rad/s (the sim's action scale) as the
// controller's setpoint. The gripper component of a Door action is not sent (the controller has
// only the arm joints). The observation side is unchanged; the sim (or the real driver) must
// run at the control rate (sim_node mode:=realtime), since such commands carry no step ids.
// Bad input never stops the node: an observation of the wrong size or with NaN/Inf, and
// weights that do not fit (architecture, a layer size of 0 or above 65536, a value count that
// overflows or does not match, NaN/Inf values, observation size: from_message) are rejected,
// counted and logged (throttled). Prints "policy_node ready" and, at the end, one
// "policy_node stats ..." line.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>

#include "policy_weights.hpp"
#include "qavatar_core/inference/eigen_actor.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/node_main.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_msgs/topics.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using namespace std::chrono_literals;

namespace {

using qm::topics::kActionVelocityScale;  // rad/s at a normalised action of 1 (the wire contract)
using qm::topics::Topic;

class PolicyNode {
 public:
  PolicyNode(const qm::Parameters& p)
      : deploy_(p.get<std::string>("mode") == "deploy"),
        command_joints_(static_cast<size_t>(p.get<int64_t>("command_joints"))),
        rng_(static_cast<uint64_t>(p.get<int64_t>("seed"))) {
    const std::string ns = p.get<std::string>("namespace"), prefix = "/" + ns;
    node_ = std::make_unique<qm::Node>(
        "policy_node", qm::NodeOptions{-1, p.get<std::string>("qos_profiles_file")});
    std::string commands_on = qm::topics::name(Topic::kAction, ns);
    if (p.get<std::string>("interface") == "ros2_control") {
      // The UR driver's topic has no namespace unless one was asked for (docs/real_arm.md).
      commands_on =
          qm::topics::ros2_velocity_commands(p.source("namespace") == "default" ? "" : ns);
      qm::dds_topic_name(commands_on);
      // Reliable: a reliable writer matches a best-effort reader and a reliable one.
      command_pub_ = node_->create_publisher<std_msgs::msg::Float64MultiArray>(commands_on,
                                                                               qm::Qos::reliable());
    } else {
      action_pub_ = node_->create_publisher<qm::msg::Action>(qm::topics::name(Topic::kAction, ns),
                                                             qm::topics::qos(Topic::kAction));
    }
    spec_sub_ = node_->create_subscription<qm::msg::EnvSpec>(
        qm::topics::name(Topic::kEnvSpec, ns), qm::topics::qos(Topic::kEnvSpec),
        [this](const qm::msg::EnvSpec& s) {
          // Sizes are taken per sim session: a spec another participant publishes on this
          // namespace (an earlier sim, a forger) sizes nothing unless observations of its
          // session arrive.
          // Sizes no actor can have (a broken or forged spec) would make the random actions
          // allocate what the peer chose: ignored, as the learner refuses them.
          if (s.obs_dim() == 0 || s.obs_dim() > qc::kMaxLayerWidth || s.act_dim() == 0 ||
              s.act_dim() > qc::kMaxLayerWidth / 2)
            return;
          std::lock_guard<std::mutex> lock(mutex_);
          specs_.erase(std::remove_if(specs_.begin(), specs_.end(),
                                      [&](const SpecDims& d) { return d.session == s.session(); }),
                       specs_.end());
          specs_.push_back({s.session(), s.obs_dim(), s.act_dim()});
          if (specs_.size() > kMaxSpecs) specs_.erase(specs_.begin());
        });
    weights_sub_ = node_->create_subscription<qm::msg::PolicyWeights>(
        qm::topics::name(Topic::kPolicyWeights), qm::topics::qos(Topic::kPolicyWeights),
        [this](const qm::msg::PolicyWeights& w) { on_weights(w); });
    obs_sub_ = node_->create_subscription<qm::msg::Observation>(
        qm::topics::name(Topic::kObservation, ns), qm::topics::qos(Topic::kObservation),
        [this](const qm::msg::Observation& o) { on_observation(o); });
    node_->logger().info(
        deploy_ ? "deploy" : "training", " mode, observations on ", prefix,
        "/observation, commands on ", commands_on,
        command_pub_ ? " (rad/s, " + std::to_string(command_joints_) + " joints)" : std::string(),
        ", domain ", node_->domain_id());
  }

  int run(qm::ShutdownSignal& shutdown) {
    std::cout << "policy_node ready" << std::endl;
    while (!shutdown.requested()) shutdown.wait_for(200ms);
    std::lock_guard<std::mutex> lock(mutex_);
    const qm::ReaderStats o = obs_sub_->stats(), w = weights_sub_->stats();
    std::cout << "policy_node stats answered=" << answered_ << " random=" << random_
              << " held=" << held_ << " rejected_observations=" << rejected_obs_
              << " rejected_weights=" << rejected_weights_ << " weights_received=" << weights_in_
              << " policy_version=" << version_
              << " decode_failures=" << o.decode_failures + w.decode_failures
              << " type_mismatches=" << o.type_mismatches + w.type_mismatches << std::endl;
    return qm::kExitSuccess;
  }

 private:
  const qm::Logger& log() const { return node_->logger(); }

  // DDS listener thread.
  void on_weights(const qm::msg::PolicyWeights& m) {
    std::optional<qc::EigenActor> actor;
    std::string problem;
    try {
      actor.emplace(qc::from_message(m));
    } catch (const std::invalid_argument& e) {
      problem = e.what();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const SpecDims env = dims_locked();
    if (actor && env.obs != 0 && (actor->obs_dim() != env.obs || actor->act_dim() != env.act)) {
      problem = "actor for obs " + std::to_string(actor->obs_dim()) + " act " +
                std::to_string(actor->act_dim()) + ", the env has obs " + std::to_string(env.obs) +
                " act " + std::to_string(env.act);
    }
    if (!problem.empty()) {
      ++rejected_weights_;
      log().warn_throttled(weights_throttle_, "rejected policy weights version ", m.version(), ": ",
                           problem, " (", rejected_weights_, " rejected)");
      return;
    }
    ++weights_in_;
    // Deploy mode changes the policy only between episodes: now if none ran yet or an
    // episode start waits for these weights.
    if (!deploy_ || !actor_ || (waiting_ && waiting_->step() == 0)) {
      staged_.reset();
      actor_.emplace(std::move(*actor));
      version_ = m.version();
      answer_waiting_locked();
    } else {
      staged_.emplace(std::move(*actor));  // deploy: from the next episode on
      staged_version_ = m.version();
    }
  }

  // DDS listener thread.
  void on_observation(const qm::msg::Observation& o) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (deploy_ && o.step() == 0 && staged_) {
      actor_.emplace(std::move(*staged_));
      staged_.reset();
      version_ = staged_version_;
    }
    session_ = o.session();
    const uint32_t expected = actor_ ? static_cast<uint32_t>(actor_->obs_dim()) : dims_locked().obs;
    std::string problem;
    if (expected != 0 && o.values().size() != expected) {
      problem =
          "size " + std::to_string(o.values().size()) + ", expected " + std::to_string(expected);
    }
    for (size_t i = 0; problem.empty() && i < o.values().size(); ++i) {
      if (!std::isfinite(o.values()[i])) problem = "non-finite value at index " + std::to_string(i);
    }
    if (!problem.empty()) {
      ++rejected_obs_;
      log().warn_throttled(obs_throttle_, "rejected observation of env ", o.env_id(), " (", problem,
                           "; ", rejected_obs_, " rejected)");
      return;
    }
    const bool needs_actor = deploy_ || o.evaluation() || o.min_policy_version() > 0;
    if ((needs_actor && !actor_) || (actor_ && version_ < o.min_policy_version()) ||
        (!actor_ && o.min_policy_version() > 0)) {
      ++held_;  // answered when fitting weights arrive
      waiting_ = o;
      return;
    }
    answer_locked(o);
  }

  void answer_waiting_locked() {
    if (waiting_ && version_ >= waiting_->min_policy_version()) {
      const qm::msg::Observation o = std::move(*waiting_);
      waiting_.reset();
      answer_locked(o);
    }
  }

  void answer_locked(const qm::msg::Observation& o) {
    qm::msg::Action a;
    a.stamp(qm::now_stamp());
    a.env_id(o.env_id());
    a.episode(o.episode());
    a.step(o.step());
    if (!actor_) {
      const uint32_t act_dim = dims_locked().act;
      if (act_dim == 0) {  // nothing says the action size yet (no env_spec, no weights)
        ++held_;
        return;
      }
      std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
      action_.resize(act_dim);
      for (float& v : action_) v = uniform(rng_);
      ++random_;
      a.policy_version(0);
    } else {
      action_.resize(static_cast<size_t>(actor_->act_dim()));
      if (deploy_ || o.evaluation()) {
        actor_->deterministic(o.values().data(), action_.data());
      } else {
        noise_.resize(action_.size());
        for (float& n : noise_) n = normal_(rng_);
        actor_->sample(o.values().data(), noise_.data(), action_.data());
      }
      a.policy_version(version_);
    }
    if (command_pub_) {
      publish_command();
      return;
    }
    a.values(action_);
    ++answered_;
    if (!action_pub_->publish(a))
      log().warn_throttled(action_throttle_, "action publish timed out");
  }

  // ros2_control: the arm part of action_ as the forward velocity controller's setpoint, rad/s.
  void publish_command() {
    if (action_.size() < command_joints_) {
      ++held_;
      log().warn_throttled(action_throttle_, "action of ", action_.size(), " values, fewer than ",
                           command_joints_, " command joints: not sent");
      return;
    }
    command_.resize(command_joints_);
    for (size_t i = 0; i < command_joints_; ++i) command_[i] = kActionVelocityScale * action_[i];
    std_msgs::msg::Float64MultiArray m;
    m.data(command_);
    ++answered_;
    if (!command_pub_->publish(m))
      log().warn_throttled(action_throttle_, "command publish timed out");
  }

  const bool deploy_;
  const size_t command_joints_;  // ros2_control: values per command (the arm's joints)
  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qm::Publisher<qm::msg::Action>> action_pub_;                    // or
  std::unique_ptr<qm::Publisher<std_msgs::msg::Float64MultiArray>> command_pub_;  // ros2_control
  std::unique_ptr<qm::Subscription<qm::msg::EnvSpec>> spec_sub_;
  std::unique_ptr<qm::Subscription<qm::msg::PolicyWeights>> weights_sub_;
  std::unique_ptr<qm::Subscription<qm::msg::Observation>> obs_sub_;

  std::mutex mutex_;  // guards everything below (callbacks come from several DDS threads)
  std::mt19937_64 rng_;
  std::normal_distribution<float> normal_;
  std::optional<qc::EigenActor> actor_, staged_;
  uint64_t version_ = 0, staged_version_ = 0;
  // The env specs seen on the namespace, newest last, and the session of the observations:
  // the sizes are those of the spec of that session (0: none seen yet).
  struct SpecDims {
    uint64_t session;
    uint32_t obs, act;
  };
  static constexpr size_t kMaxSpecs = 8;
  std::vector<SpecDims> specs_;
  uint64_t session_ = 0;
  SpecDims dims_locked() const {
    for (const SpecDims& d : specs_)
      if (d.session == session_) return d;
    return {0, 0, 0};
  }
  std::optional<qm::msg::Observation> waiting_;
  std::vector<float> action_, noise_;
  std::vector<double> command_;  // ros2_control: rad/s
  uint64_t answered_ = 0, random_ = 0, held_ = 0, rejected_obs_ = 0, rejected_weights_ = 0,
           weights_in_ = 0;
  qm::Throttle weights_throttle_{2.0}, obs_throttle_{2.0}, action_throttle_{2.0};
};

}  // namespace

int main(int argc, char** argv) {
  return qm::node_main(
      "policy_node", argc, argv,
      [](qm::Parameters& p) {
        p.declare(
            "namespace", std::string("ur5e"),
            "topic namespace of the sim it serves (ros2_control: the command topic carries it "
            "only when it is set explicitly)");
        p.declare_choice(
            "interface", "qavatar", {"qavatar", "ros2_control"},
            "qavatar: Action on /<ns>/action; ros2_control: the arm part of each action x "
            "0.5 rad/s as Float64MultiArray on /forward_velocity_controller/commands (no "
            "gripper), for sim_node mode:=realtime interface:=ros2_control or a UR driver");
        p.declare_range("command_joints", int64_t{6}, 1, 64,
                        "ros2_control: values per command, the first ones of the action (the UR "
                        "forward velocity controller's 6 joints; the Panda's 7)");
        p.declare_choice(
            "mode", "training", {"training", "deploy"},
            "training: stochastic actor (uniform before weights); deploy: deterministic, "
            "hold until weights arrive, new weights from the next episode");
        p.declare_range("seed", int64_t{0}, 0, 1e15, "seed of the action noise");
        p.declare("qos_profiles_file", std::string(), "Fast DDS XML profiles file");
      },
      [&](qm::ShutdownSignal& shutdown, const qm::Parameters& p) {
        qm::dds_topic_name(
            qm::topics::name(qm::topics::Topic::kObservation, p.get<std::string>("namespace")));
        PolicyNode node(p);
        return node.run(shutdown);
      });
}
