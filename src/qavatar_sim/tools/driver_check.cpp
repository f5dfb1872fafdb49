// qavatar driver-check NAMESPACE [--interface qavatar|ros2_control] [--duration S] ...
//
// Checks a running arm driver against the contract of docs/real_arm.md and prints a pass/fail
// table: the state rate and its per-second spread, the idle hold, clamping of out-of-range
// commands, the watchdog hold after commands stop, and the rejection of NaN/Inf and wrong-size
// commands. It MOVES THE ARM: the last joint (the UR5e's wrist 3) at up to its velocity limit for
// about a second. Limits are generous (counts over windows, never single periods) so that a
// loaded machine does not fail a good driver; they are stated in docs/real_arm.md.
// Exit: 0 every check passed, 1 a check failed (or no driver answered), 2 usage error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/shutdown.hpp"
#include "qavatar_msgs/topics.hpp"
#include "qavatar_sim/driver_contract.hpp"
#include "qavatar_sim/robots.hpp"

namespace qm = qavatar_msgs;
namespace qs = qavatar_sim;
namespace dc = qavatar_sim::driver_contract;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

const char* kUsage =
    "usage: qavatar driver-check NAMESPACE [--interface qavatar|ros2_control] [--duration S]\n"
    "                            [--rate HZ] [--robot R] [--env-id N] [--velocity-limit V]\n"
    "Checks a running arm driver against docs/real_arm.md and prints a pass/fail table.\n"
    "It moves the arm's last joint (up to its velocity limit, about 1 s).\n"
    "  NAMESPACE     topic namespace (ur5e: /ur5e/robot_state); '/' for none\n"
    "  --interface   qavatar (RobotState + Action, default) or ros2_control (JointState +\n"
    "                Float64MultiArray on forward_velocity_controller/commands)\n"
    "  --duration S  window of the rate checks (default 5, 1..600)\n"
    "  --rate HZ     the control rate the driver must keep (default 20)\n"
    "  --robot R     ros2_control: the arm (default: found from the joint names)\n"
    "  --env-id N    qavatar: env_id of the actions sent (default 0)\n"
    "  --velocity-limit V  ros2_control: the driver's joint speed limit, rad/s (default: the\n"
    "                robot's datasheet limit; lower for an arm in a reduced-speed safety mode,\n"
    "                0.5 for sim_node, whose setpoint saturates at the action scale)\n"
    "Exit: 0 all checks passed, 1 a check failed, 2 usage error.\n";

// Generous limits (docs/real_arm.md, "driver-check").
constexpr double kRateTolerance = 0.2;      // mean rate within +-20 %
constexpr double kBinTolerance = 0.5;       // every 1 s window within +-50 % (+-2 samples)
constexpr double kZeroVelocity = 0.05;      // rad/s: "held" means every arm joint below this
constexpr double kHoldAllowance_s = 0.5;    // latency + deceleration after the 2-period watchdog
constexpr double kClampOvershoot = 0.05;    // measured |v| may exceed the limit by 5 % + 0.01
constexpr double kOutOfRangeFactor = 4.0;   // out-of-range command: 4x the limit
constexpr double kClampSeconds = 1.0;       // how long the out-of-range command is sent
constexpr double kBadCommandSeconds = 0.5;  // how long each invalid command is sent
constexpr double kSettleSeconds = 0.3;      // observed after each invalid command too

struct Options {
  std::string ns;  // without slashes; "" for none
  dc::Interface interface = dc::Interface::kQavatar;
  std::string interface_name = "qavatar";
  double duration_s = 5.0;
  double rate_hz = 20.0;
  std::string robot;  // "" : from the state
  uint32_t env_id = 0;
  double velocity_limit = 0.0;  // rad/s; 0: the robot's datasheet limit (ros2_control only)
};

double number(const std::string& flag, const std::string& text, double min, double max) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v >= min && v <= max)) {
    throw qm::ConfigError(flag + " expects a number in [" + std::to_string(min) + ", " +
                          std::to_string(max) + "], got '" + text + "'");
  }
  return v;
}

// Returns false after printing the usage for --help.
bool parse(int argc, char** argv, Options* o) {
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return false;
    }
    if (a.rfind("--", 0) != 0) {
      positional.push_back(a);
      continue;
    }
    if (i + 1 >= argc) throw qm::ConfigError(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--interface") {
      o->interface = dc::interface_from_name(v);
      o->interface_name = v;
    } else if (a == "--duration") {
      o->duration_s = number(a, v, 1.0, 600.0);
    } else if (a == "--rate") {
      o->rate_hz = number(a, v, 1.0, 1000.0);
    } else if (a == "--robot") {
      qs::robot_spec(v);  // ConfigError naming the known ones
      o->robot = v;
    } else if (a == "--env-id") {
      o->env_id = static_cast<uint32_t>(number(a, v, 0, 1e6));
    } else if (a == "--velocity-limit") {
      o->velocity_limit = number(a, v, 0.01, 100.0);
    } else {
      throw qm::ConfigError("unknown option '" + a + "'\n" + kUsage);
    }
  }
  if (positional.size() != 1)
    throw qm::ConfigError(std::string("expected one NAMESPACE\n") + kUsage);
  if (o->velocity_limit > 0 && o->interface != dc::Interface::kRos2Control) {
    throw qm::ConfigError(
        "--velocity-limit applies to --interface ros2_control (the qavatar interface's limit is "
        "the action scale, 0.5 rad/s)");
  }
  std::string ns = positional[0];
  while (!ns.empty() && ns.front() == '/') ns.erase(ns.begin());
  while (!ns.empty() && ns.back() == '/') ns.pop_back();
  o->ns = ns;
  qm::dds_topic_name(dc::topics(o->interface, ns).state);  // ConfigError for a bad namespace
  return true;
}

struct Sample {
  Clock::time_point at;          // arrival
  std::vector<double> velocity;  // [n] rad/s, arm joints in the robot table's order
  bool finite = true;            // every position and velocity finite
};

// The driver's arm as seen from its state messages: which robot, where each arm joint is in the
// message, and the samples since the last clear().
class StateMonitor {
 public:
  explicit StateMonitor(const Options& o) : options_(o) {}

  void on_state(const std::string& robot, const std::vector<std::string>& names,
                const std::vector<double>& position, const std::vector<double>& velocity) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (spec_ == nullptr && !resolve_locked(robot, names)) return;
    Sample s;
    s.at = Clock::now();
    for (double v : position) s.finite = s.finite && std::isfinite(v);
    for (size_t i = 0; i < index_.size(); ++i) {
      const double v = index_[i] < velocity.size() ? velocity[index_[i]] : NAN;
      s.finite = s.finite && std::isfinite(v);
      s.velocity.push_back(v);
    }
    samples_.push_back(std::move(s));
  }

  const qs::RobotSpec* spec() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return spec_;
  }
  size_t state_joints() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return state_joints_;
  }
  std::string problem() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return problem_;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.clear();
  }
  std::vector<Sample> samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }

 private:
  // Finds the robot and each arm joint's index in `names` (a ros2_control name may carry a
  // prefix, e.g. "ur_shoulder_pan_joint"; JointState's order is not the controller's).
  bool resolve_locked(const std::string& robot, const std::vector<std::string>& names) {
    std::vector<std::string> candidates;
    if (!options_.robot.empty()) {
      candidates = {options_.robot};
    } else if (options_.interface == dc::Interface::kQavatar) {
      candidates = {robot};
    } else {
      candidates = qs::robot_names();
    }
    for (const auto& r : candidates) {
      const std::vector<std::string> known = qs::robot_names();
      if (std::find(known.begin(), known.end(), r) == known.end()) {
        problem_ = "the state names robot '" + r + "', not one of the robot table's";
        return false;
      }
      const qs::RobotSpec& spec = qs::robot_spec(r);
      const auto& wanted =
          options_.interface == dc::Interface::kQavatar ? spec.joints : spec.ros2_joints;
      std::vector<size_t> index;
      for (const auto& j : wanted) {
        for (size_t k = 0; k < names.size(); ++k) {
          const std::string& name = names[k];
          if (name == j ||
              (name.size() > j.size() && name.compare(name.size() - j.size(), j.size(), j) == 0)) {
            index.push_back(k);
            break;
          }
        }
      }
      if (index.size() == wanted.size()) {
        spec_ = &spec;
        index_ = index;
        state_joints_ = names.size();
        return true;
      }
    }
    problem_ = "the state's joint names do not name every arm joint of " +
               (candidates.size() == 1 ? candidates[0] : std::string("any known robot"));
    return false;
  }

  const Options& options_;
  mutable std::mutex mutex_;  // guards everything below
  const qs::RobotSpec* spec_ = nullptr;
  std::vector<size_t> index_;  // [n] index of each arm joint in the state message
  size_t state_joints_ = 0;
  std::string problem_ = "no state message yet";
  std::vector<Sample> samples_;
};

struct Row {
  std::string check;
  bool pass;
  std::string measured;
  std::string limit;
};

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

double max_abs(const Sample& s) {
  double m = 0.0;
  for (double v : s.velocity) m = std::max(m, std::isfinite(v) ? std::abs(v) : INFINITY);
  return m;
}

class DriverCheck {
 public:
  DriverCheck(const Options& o, qm::ShutdownSignal& shutdown)
      : o_(o), shutdown_(shutdown), monitor_(o), period_(1.0 / o.rate_hz) {
    const dc::Topics topics = dc::topics(o.interface, o.ns);
    state_topic_ = topics.state;
    command_topic_ = topics.command;
    qm::NodeOptions options;
    // With DDS-Security on: the shipped policy's enclave for checking this arm
    // (config/security/policy_ur5e.xml); ROS_SECURITY_ENCLAVE_OVERRIDE picks another.
    options.enclave = (o.ns.empty() ? "" : "/" + o.ns) + "/driver_check";
    node_ = std::make_unique<qm::Node>("driver_check", options);
    if (o.interface == dc::Interface::kQavatar) {
      state_sub_ = node_->create_subscription<qm::msg::RobotState>(
          topics.state, qm::Qos::sensor_data(), [this](const qm::msg::RobotState& m) {
            monitor_.on_state(m.robot(), m.joint_names(), m.position(), m.velocity());
          });
      action_pub_ = node_->create_publisher<qm::msg::Action>(topics.command, qm::Qos::reliable());
      // sim_node in realtime mode takes actions of its current episode only: follow it.
      observation_sub_ = node_->create_subscription<qm::msg::Observation>(
          qm::topics::name(qm::topics::Topic::kObservation, o.ns),
          qm::topics::qos(qm::topics::Topic::kObservation), [this](const qm::msg::Observation& m) {
            if (m.env_id() != o_.env_id) return;
            std::lock_guard<std::mutex> lock(ids_mutex_);
            episode_ = m.episode();
            step_ = m.step();
          });
    } else {
      // Best effort matches any writer (ROS 2's joint_state_broadcaster writes reliable).
      joint_state_sub_ = node_->create_subscription<sensor_msgs::msg::JointState>(
          topics.state, qm::Qos::sensor_data(), [this](const sensor_msgs::msg::JointState& m) {
            monitor_.on_state("", m.name(), m.position(), m.velocity());
          });
      command_pub_ = node_->create_publisher<std_msgs::msg::Float64MultiArray>(topics.command,
                                                                               qm::Qos::reliable());
    }
  }

  int run() {
    std::printf("driver-check %s: interface %s, state on %s, commands on %s, %.1f Hz\n",
                o_.ns.empty() ? "/" : ("/" + o_.ns).c_str(), o_.interface_name.c_str(),
                state_topic_.c_str(), command_topic_.c_str(), o_.rate_hz);
    std::fflush(stdout);
    if (!wait_for_driver()) return qm::kExitFailure;
    check_rate();
    if (!shutdown_.requested()) check_clamp_and_watchdog();
    if (!shutdown_.requested()) check_bad_commands();
    return report();
  }

 private:
  bool wait_for_driver() {
    const auto deadline = Clock::now() + 15s;
    while (monitor_.spec() == nullptr && Clock::now() < deadline && !shutdown_.requested())
      std::this_thread::sleep_for(20ms);
    if (monitor_.spec() == nullptr) {
      std::printf("FAIL: no usable state on %s within 15 s (%s)\n", state_topic_.c_str(),
                  monitor_.problem().c_str());
      return false;
    }
    const qs::RobotSpec& spec = *monitor_.spec();
    n_ = spec.joints.size();
    test_joint_ = n_ - 1;
    if (o_.interface == dc::Interface::kQavatar) {
      // Door's layout (gripper joints in the state) carries one more value: the gripper command.
      command_size_ = n_ + (monitor_.state_joints() > n_ ? 1 : 0);
      unit_ = 1.0;
      limit_ = qs::kActionVelocityScale;
    } else {
      command_size_ = n_;
      limit_ = o_.velocity_limit > 0 ? o_.velocity_limit : spec.velocity_limit[test_joint_];
      unit_ = limit_;
    }
    std::printf(
        "robot %s: %zu arm joints, %zu joints in the state, commands of %zu values; "
        "test joint %s (velocity limit %.3f rad/s)\n",
        spec.name.c_str(), n_, monitor_.state_joints(), command_size_,
        (o_.interface == dc::Interface::kQavatar ? spec.joints : spec.ros2_joints)[test_joint_]
            .c_str(),
        limit_);
    const bool matched = o_.interface == dc::Interface::kQavatar
                             ? action_pub_->wait_for_matched(1, 10s)
                             : command_pub_->wait_for_matched(1, 10s);
    rows_.push_back({"command subscriber", matched, matched ? "matched" : "none in 10 s",
                     "a reader of " + command_topic_});
    return true;
  }

  void check_rate() {
    monitor_.clear();
    const auto start = Clock::now();
    shutdown_.wait_for(std::chrono::duration<double>(o_.duration_s));
    const double window = std::chrono::duration<double>(Clock::now() - start).count();
    const std::vector<Sample> s = monitor_.samples();
    const double rate = s.size() / window;
    rows_.push_back({"state rate", std::abs(rate - o_.rate_hz) <= kRateTolerance * o_.rate_hz,
                     fmt("%.2f Hz (%.0f in %.1f s)", rate, static_cast<double>(s.size()), window),
                     fmt("%.1f..%.1f Hz", (1 - kRateTolerance) * o_.rate_hz,
                         (1 + kRateTolerance) * o_.rate_hz)});
    // Spread: samples in each whole second of the window.
    const int bins = std::max(1, static_cast<int>(window));
    std::vector<int> count(bins, 0);
    for (const Sample& x : s) {
      const int b = static_cast<int>(std::chrono::duration<double>(x.at - start).count());
      if (b < bins) ++count[b];
    }
    const int lo = *std::min_element(count.begin(), count.end());
    const int hi = *std::max_element(count.begin(), count.end());
    const double want_lo = std::floor((1 - kBinTolerance) * o_.rate_hz) - 2;
    const double want_hi = std::ceil((1 + kBinTolerance) * o_.rate_hz) + 2;
    rows_.push_back({"state jitter", lo >= want_lo && hi <= want_hi,
                     fmt("%.0f..%.0f per second (%.0f windows)", lo, hi, bins),
                     fmt("%.0f..%.0f per second", std::max(want_lo, 1.0), want_hi)});
    bool finite = true;
    double idle = 0.0;
    for (const Sample& x : s) {
      finite = finite && x.finite;
      idle = std::max(idle, max_abs(x));
    }
    rows_.push_back({"state finite", finite && !s.empty(), finite ? "yes" : "NaN/Inf seen",
                     "every position and velocity"});
    rows_.push_back({"idle hold (no commands)", idle <= kZeroVelocity,
                     fmt("max |v| %.4f rad/s", idle), fmt("<= %.2f rad/s", kZeroVelocity)});
  }

  // Sends `values` at the control rate for `seconds`; returns when the last one was sent.
  Clock::time_point send_for(const std::vector<double>& values, double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    auto last = Clock::now();
    while (Clock::now() < end && !shutdown_.requested()) {
      send(values);
      last = Clock::now();
      shutdown_.wait_for(std::chrono::duration<double>(period_));
    }
    return last;
  }

  void send(const std::vector<double>& values) {
    if (command_pub_) {
      std_msgs::msg::Float64MultiArray m;
      m.data(values);
      command_pub_->publish(m);
      return;
    }
    qm::msg::Action a;
    a.stamp(qm::now_stamp());
    a.env_id(o_.env_id);
    {
      std::lock_guard<std::mutex> lock(ids_mutex_);
      a.episode(episode_);
      a.step(step_);
    }
    a.values(std::vector<float>(values.begin(), values.end()));
    action_pub_->publish(a);
  }

  struct Run {
    double peak = 0.0;   // rad/s, the test joint's highest velocity in the second half
    double worst = 0.0;  // rad/s, the highest |v| of any arm joint in the second half
    Clock::time_point last_command;
  };

  // `value` (interface units) on the test joint for kClampSeconds, from rest.
  Run drive_test_joint(double value) {
    std::vector<double> cmd(command_size_, 0.0);
    cmd[test_joint_] = value;
    monitor_.clear();
    const auto start = Clock::now();
    Run r;
    r.last_command = send_for(cmd, kClampSeconds);
    for (const Sample& x : monitor_.samples()) {
      if (x.at < start + std::chrono::duration<double>(kClampSeconds / 2)) continue;
      r.peak = std::max(r.peak, x.velocity[test_joint_]);
      r.worst = std::max(r.worst, max_abs(x));
    }
    return r;
  }

  // After the last command at `t_stop`: s from it to the first sample of the final hold (every
  // arm joint |v| <= kZeroVelocity until the end of a 1.5 s watch), or -1 when not held.
  double watch_hold(Clock::time_point t_stop, bool* late_samples) {
    monitor_.clear();
    shutdown_.wait_for(1.5s);
    const std::vector<Sample> s = monitor_.samples();
    double held_after = -1.0;
    for (size_t i = s.size(); i-- > 0;) {
      if (max_abs(s[i]) > kZeroVelocity || !s[i].finite) break;
      held_after = std::chrono::duration<double>(s[i].at - t_stop).count();
    }
    *late_samples = !s.empty() && s.back().at - t_stop >= 1.0s;
    return held_after;
  }

  // The test joint at exactly the limit, then at 4x the limit, each followed by silence: the
  // two runs must give the same speed (clamped: the excess is not applied), never above the
  // limit, and each silence must end in a hold within 2 periods + the allowance.
  void check_clamp_and_watchdog() {
    const double limit_s = dc::kWatchdogPeriods * period_ + kHoldAllowance_s;
    std::vector<double> held(2, -1.0);
    bool late[2] = {false, false};
    const Run at_limit = drive_test_joint(unit_);
    held[0] = watch_hold(at_limit.last_command, &late[0]);
    const Run beyond = drive_test_joint(kOutOfRangeFactor * unit_);
    held[1] = watch_hold(beyond.last_command, &late[1]);

    const double same = (1 + kClampOvershoot) * at_limit.peak + 0.01;
    rows_.push_back({"out-of-range command clamped",
                     beyond.peak <= same && beyond.peak >= 0.5 * limit_,
                     fmt("v %.4f rad/s at %.0fx the limit, %.4f at the limit", beyond.peak,
                         kOutOfRangeFactor, at_limit.peak),
                     fmt("%.3f rad/s..the at-limit v +5 %% + 0.01", 0.5 * limit_)});
    const double allowed = (1 + kClampOvershoot) * limit_ + 0.01;
    const double worst = std::max(at_limit.worst, beyond.worst);
    rows_.push_back({"velocity within the limit", worst <= allowed,
                     fmt("max |v| %.4f rad/s", worst),
                     fmt("<= %.3f rad/s (limit %.3f)", allowed, limit_)});
    const bool ok =
        held[0] >= 0 && held[1] >= 0 && std::max(held[0], held[1]) <= limit_s && late[0] && late[1];
    rows_.push_back({"watchdog hold after commands stop", ok,
                     held[0] < 0 || held[1] < 0
                         ? std::string("not held within 1.5 s")
                         : fmt("held %.3f s and %.3f s after the last command", held[0], held[1]),
                     fmt("<= %.3f s (2 periods + %.1f s), then |v| <= %.2f", limit_s,
                         kHoldAllowance_s, kZeroVelocity)});
  }

  void check_bad_commands() {
    struct Bad {
      const char* name;
      std::vector<double> values;
    };
    const double move = 0.5 * unit_;  // what a driver that took the command would do
    std::vector<double> nan_cmd(command_size_, 0.0), inf_cmd(command_size_, 0.0);
    nan_cmd[test_joint_ - 1] = inf_cmd[test_joint_ - 1] = move;  // valid values beside the bad one
    nan_cmd[test_joint_] = NAN;
    inf_cmd[test_joint_] = INFINITY;
    std::vector<double> longer(command_size_ + 1, 0.0), shorter(command_size_ - 1, 0.0);
    longer[test_joint_] = move;
    shorter[test_joint_ - 1] = move;
    const std::vector<Bad> bad = {{"NaN command rejected", nan_cmd},
                                  {"Inf command rejected", inf_cmd},
                                  {"oversized command rejected", longer},
                                  {"undersized command rejected", shorter}};
    for (const Bad& b : bad) {
      if (shutdown_.requested()) return;
      monitor_.clear();
      send_for(b.values, kBadCommandSeconds);
      shutdown_.wait_for(std::chrono::duration<double>(kSettleSeconds));
      double worst = 0.0;
      bool finite = true;
      const std::vector<Sample> s = monitor_.samples();
      for (const Sample& x : s) {
        finite = finite && x.finite;
        worst = std::max(worst, max_abs(x));
      }
      rows_.push_back(
          {b.name, finite && worst <= kZeroVelocity && !s.empty(),
           finite ? fmt("%.0f values: max |v| %.4f rad/s (%.0f states)",
                        static_cast<double>(b.values.size()), worst, static_cast<double>(s.size()))
                  : std::string("NaN/Inf in the state"),
           fmt("held: |v| <= %.2f, finite", kZeroVelocity)});
      // A driver that took it is stopped by its watchdog before the next one.
      if (worst > kZeroVelocity) shutdown_.wait_for(1s);
    }
  }

  int report() {
    size_t failed = 0;
    std::printf("%-36s %-6s %-48s %s\n", "check", "result", "measured", "limit");
    for (const Row& r : rows_) {
      std::printf("%-36s %-6s %-48s %s\n", r.check.c_str(), r.pass ? "PASS" : "FAIL",
                  r.measured.c_str(), r.limit.c_str());
      failed += r.pass ? 0 : 1;
    }
    if (shutdown_.requested()) {
      std::printf("driver-check: interrupted\n");
      return qm::kExitFailure;
    }
    if (failed > 0) {
      std::printf("driver-check: %zu of %zu checks failed\n", failed, rows_.size());
      return qm::kExitFailure;
    }
    std::printf("driver-check: all %zu checks passed\n", rows_.size());
    return qm::kExitSuccess;
  }

  const Options o_;
  qm::ShutdownSignal& shutdown_;
  StateMonitor monitor_;
  const double period_;  // s
  std::string state_topic_, command_topic_;
  std::unique_ptr<qm::Node> node_;
  std::unique_ptr<qm::Subscription<qm::msg::RobotState>> state_sub_;
  std::unique_ptr<qm::Subscription<qm::msg::Observation>> observation_sub_;
  std::unique_ptr<qm::Publisher<qm::msg::Action>> action_pub_;
  std::unique_ptr<qm::Subscription<sensor_msgs::msg::JointState>> joint_state_sub_;
  std::unique_ptr<qm::Publisher<std_msgs::msg::Float64MultiArray>> command_pub_;
  std::mutex ids_mutex_;  // guards episode_, step_ (the sim's latest observation)
  uint32_t episode_ = 0, step_ = 0;
  size_t n_ = 0;             // arm joints
  size_t test_joint_ = 0;    // the joint moved by the checks (the last one)
  size_t command_size_ = 0;  // values per command
  double unit_ = 1.0;        // the command value that means the limit (1 normalised, or rad/s)
  double limit_ = 0.0;       // rad/s, the test joint's velocity limit
  std::vector<Row> rows_;
};

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("driver-check", [&] {
    qm::ShutdownSignal shutdown;  // first, before any DDS thread starts
    Options o;
    if (!parse(argc, argv, &o)) return qm::kExitSuccess;
    DriverCheck check(o, shutdown);
    return check.run();
  });
}
