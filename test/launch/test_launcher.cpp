// `qavatar launch` running real processes: the installed command line (dispatcher and verb),
// a test-only node (launch_test_node.cpp, found through a throw-away install prefix as
// lib/qavatar_launch_test/test_node) and the real sim_node. Asserts on the launcher's output
// and, after it exits, that no process it started is left.
#include <signal.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "qavatar_msgs/testing/child_process.hpp"

namespace fs = std::filesystem;
using qavatar_msgs::testing::Child;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// A hung launcher must fail the test, not hang it: SIGALRM sends it SIGTERM (it then stops its
// nodes, its output ends and the test's reads return).
volatile pid_t g_launcher = 0;
void on_alarm(int) {
  if (g_launcher > 0) ::kill(g_launcher, SIGTERM);
}

bool gone(pid_t pid) { return ::kill(pid, 0) == -1 && errno == ESRCH; }

int domain() {
  const char* d = std::getenv("ROS_DOMAIN_ID");  // by hand: the domain given; else a private one
  return d != nullptr && *d != '\0' ? std::atoi(d) : qavatar_msgs::testing::private_domain();
}

class Launcher : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("test_launcher_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "prefix" / "lib" / "qavatar_launch_test");
    fs::create_symlink(LAUNCH_TEST_NODE,
                       dir_ / "prefix" / "lib" / "qavatar_launch_test" / "test_node");
    const char* old = std::getenv("AMENT_PREFIX_PATH");
    ::setenv("AMENT_PREFIX_PATH",
             ((dir_ / "prefix").string() + (old != nullptr ? std::string(":") + old : "")).c_str(),
             1);
    ::signal(SIGALRM, on_alarm);
    ::alarm(25);
  }
  void TearDown() override {
    ::alarm(0);
    g_launcher = 0;
    fs::remove_all(dir_);
  }

  // Writes the launch file and starts `qavatar launch FILE --grace 0.5 extra...`.
  std::unique_ptr<Child> launch(const std::string& yaml, std::vector<std::string> extra = {}) {
    const fs::path file = dir_ / "test.launch.yaml";
    std::ofstream(file) << yaml;
    std::vector<std::string> args = {"launch", file.string(), "--grace", "0.5"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto child = std::make_unique<Child>(QAVATAR_CLI, args, domain(), /*merge_stderr=*/true);
    g_launcher = child->pid();
    return child;
  }
  // Reads until a line contains `text` (true) or the output ends (false). Lines go to log_.
  // read_line's "" is the end: every line here has a "[name] " prefix, so none is empty.
  bool read_until(Child& c, const std::string& text) {
    for (std::string line; !(line = c.read_line()).empty();) {
      log_.push_back(line);
      if (line.find(text) != std::string::npos) return true;
    }
    return false;
  }
  void read_all(Child& c) {
    for (std::string line; !(line = c.read_line()).empty();) log_.push_back(line);
  }

  size_t count(const std::string& text) const {
    size_t n = 0;
    for (const auto& l : log_) n += l.find(text) != std::string::npos;
    return n;
  }
  size_t index_of(const std::string& text) const {
    for (size_t i = 0; i < log_.size(); ++i) {
      if (log_[i].find(text) != std::string::npos) return i;
    }
    return log_.size();
  }
  // The pids the nodes printed ("[name] ready pid=N").
  std::vector<pid_t> node_pids() const {
    std::vector<pid_t> pids;
    const std::regex ready(R"(^\[[^\]]+\] ready pid=(\d+)$)");
    std::smatch m;
    for (const auto& l : log_) {
      if (std::regex_match(l, m, ready)) pids.push_back(std::stoi(m[1]));
    }
    return pids;
  }
  std::string log() const {
    std::string out;
    for (const auto& l : log_) out += l + "\n";
    return out;
  }

  fs::path dir_;
  std::vector<std::string> log_;
};

std::string node(const std::string& name, const std::string& args, const std::string& extra = "") {
  return "- node: {pkg: qavatar_launch_test, exec: test_node, name: " + name + ", args: \"" + args +
         "\"" + extra + "}\n";
}

}  // namespace

TEST_F(Launcher, EachNodesLinesArePrefixedAndWholeAndTheLaunchEndsWithTheNodes) {
  auto c = launch("launch:\n" + node("a", "--partial --stderr 'to stderr' --exit-after 0.3") +
                  node("b", "--lines 2000 --exit-after 0.1"));
  read_all(*c);
  EXPECT_EQ(c->wait(10s), 0) << log();
  EXPECT_EQ(count("[a] hello world"), 1u) << log();  // three writes, one line
  EXPECT_EQ(count("[a] to stderr"), 1u) << log();
  EXPECT_EQ(count("[launch] started a (pid "), 1u) << log();
  EXPECT_EQ(count("/lib/qavatar_launch_test/test_node --partial --stderr 'to stderr'"), 1u)
      << log();
  EXPECT_EQ(count("[launch] a exited with code 0"), 1u) << log();
  EXPECT_EQ(count("[launch] b exited with code 0"), 1u) << log();
  // Every line is one node's or the launcher's, whole: b's lines all there, in order.
  const std::regex whole(R"(^\[(a|b|launch)\] .*)");
  int next_b = 0;
  for (const auto& l : log_) {
    EXPECT_TRUE(std::regex_match(l, whole)) << "line: '" << l << "'";
    if (l.rfind("[b] line ", 0) == 0) {
      EXPECT_EQ(l, "[b] line " + std::to_string(next_b++));
    }
  }
  EXPECT_EQ(next_b, 2000);
}

// An executable entry (any program; the graph's discovery server is one) gets what set_env
// entries before it set, and the ones after it do not leak back.
TEST_F(Launcher, AnExecutableSeesTheVariablesSetBeforeIt) {
  auto c = launch(
      "launch:\n"
      "- executable: {cmd: \"sh -c 'echo before=$QA_LAUNCH_VAR'\", name: first}\n"
      "- set_env: {name: QA_LAUNCH_VAR, value: hello}\n"
      "- executable: {cmd: \"sh -c 'echo after=$QA_LAUNCH_VAR'\", name: second}\n");
  read_all(*c);
  EXPECT_EQ(c->wait(10s), 0) << log();
  EXPECT_EQ(count("[first] before="), 1u) << log();
  EXPECT_EQ(count("[first] before=hello"), 0u) << log();
  EXPECT_EQ(count("[second] after=hello"), 1u) << log();
}

TEST_F(Launcher, CtrlCEscalatesToSigtermThenSigkillAndLeavesNoProcess) {
  auto c = launch("launch:\n" + node("polite", "") + node("deaf_int", "--ignore int") +
                  node("deaf_all", "--ignore int --ignore term"));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(read_until(*c, "ready pid=")) << log();
  const auto pids = node_pids();
  ASSERT_EQ(pids.size(), 3u) << log();
  const auto t0 = Clock::now();
  c->signal(SIGINT);
  read_all(*c);
  EXPECT_EQ(c->wait(10s), 1) << log();  // deaf_all had to be killed
  const double took_s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(took_s, 0.9) << "two grace periods of 0.5 s";
  EXPECT_LT(took_s, 5.0);
  for (pid_t pid : pids) EXPECT_TRUE(gone(pid)) << "pid " << pid << " is still there\n" << log();
  EXPECT_EQ(count("[launch] SIGINT received: shutting down"), 1u) << log();
  EXPECT_EQ(count("[launch] sending SIGINT to polite, deaf_int, deaf_all"), 1u) << log();
  EXPECT_EQ(count("[polite] stopping"), 1u) << log();
  EXPECT_EQ(count("[launch] polite exited with code 0"), 1u) << log();
  EXPECT_EQ(count("[launch] sending SIGTERM to deaf_int, deaf_all"), 1u) << log();
  EXPECT_EQ(count("[deaf_int] stopping"), 1u) << log();  // it handles SIGTERM
  EXPECT_EQ(count("[launch] deaf_int exited with code 0"), 1u) << log();
  EXPECT_EQ(count("[launch] sending SIGKILL to deaf_all"), 1u) << log();
  EXPECT_EQ(count("[launch] deaf_all killed by signal 9"), 1u) << log();
  EXPECT_EQ(count("[launch] done; did not end cleanly: deaf_all"), 1u) << log();
  EXPECT_LT(index_of("polite exited"), index_of("sending SIGTERM"));
}

TEST_F(Launcher, SigtermToTheLauncherStopsEveryNodeCleanly) {
  auto c = launch("launch:\n" + node("one", "") + node("two", ""));
  for (int i = 0; i < 2; ++i) ASSERT_TRUE(read_until(*c, "ready pid=")) << log();
  const auto pids = node_pids();
  c->signal(SIGTERM);
  read_all(*c);
  EXPECT_EQ(c->wait(10s), 0) << log();
  for (pid_t pid : pids) EXPECT_TRUE(gone(pid)) << "pid " << pid << "\n" << log();
  EXPECT_EQ(count("[launch] SIGTERM received: shutting down"), 1u) << log();
  EXPECT_EQ(count("[one] stopping"), 1u) << log();
  EXPECT_EQ(count("[two] stopping"), 1u) << log();
  EXPECT_EQ(count("[launch] all nodes exited cleanly"), 1u) << log();
}

TEST_F(Launcher, ANodeThatEndsIsReportedAndTheOthersKeepRunning) {
  auto c =
      launch("launch:\n" + node("fails", "--exit-after 0.1 --code 3") +
             node("crashes", "--exit-after 0.1 --raise 9") + node("lasts", "--exit-after 0.8"));
  read_all(*c);
  EXPECT_EQ(c->wait(10s), 1) << log();
  EXPECT_EQ(count("[launch] fails exited with code 3"), 1u) << log();
  EXPECT_EQ(count("[launch] crashes killed by signal 9 (SIGKILL)"), 1u) << log();
  EXPECT_EQ(count("[launch] lasts exited with code 0"), 1u) << log();
  EXPECT_LT(index_of("fails exited"), index_of("lasts exited"));
  EXPECT_LT(index_of("crashes killed"), index_of("lasts exited"));
  EXPECT_EQ(count("respawning"), 0u) << log();
}

TEST_F(Launcher, ARespawningNodeIsRestartedAfterItsDelay) {
  auto c =
      launch("launch:\n" +
             node("flaky", "--exit-after 0.05 --code 3", ", respawn: true, respawn_delay: 0.2") +
             node("steady", ""));
  const auto t0 = Clock::now();
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(read_until(*c, "[launch] started flaky")) << log();
  const double took_s = std::chrono::duration<double>(Clock::now() - t0).count();
  c->signal(SIGINT);
  read_all(*c);
  c->wait(10s);  // 0 or 1: flaky may be running or waiting to respawn when SIGINT comes
  EXPECT_GE(took_s, 3 * 0.2) << "three restarts, each after the 0.2 s delay";
  EXPECT_GE(count("[launch] flaky exited with code 3; respawning in 0.2 s"), 3u) << log();
  EXPECT_EQ(count("[launch] started steady"), 1u) << log();
  EXPECT_EQ(count("[steady] stopping"), 1u) << log();
  // No restart once the shutdown began.
  const size_t stop = index_of("[launch] SIGINT received");
  ASSERT_LT(stop, log_.size()) << log();
  for (size_t i = stop; i < log_.size(); ++i)
    EXPECT_EQ(log_[i].find("started flaky"), std::string::npos);
  for (pid_t pid : node_pids()) EXPECT_TRUE(gone(pid)) << "pid " << pid;
}

TEST_F(Launcher, ARequiredNodeThatEndsShutsTheLaunchDown) {
  auto c = launch("launch:\n" + node("learner", "--exit-after 0.3", ", required: true") +
                  node("sim", ""));
  read_all(*c);
  EXPECT_EQ(c->wait(10s), 0) << log();
  EXPECT_EQ(count("[launch] learner exited with code 0; it is required: shutting down"), 1u)
      << log();
  EXPECT_EQ(count("[launch] sending SIGINT to sim"), 1u) << log();
  EXPECT_EQ(count("[launch] sim exited with code 0"), 1u) << log();
  for (pid_t pid : node_pids()) EXPECT_TRUE(gone(pid)) << "pid " << pid;
}

// Both flags: a failure restarts it (the learner after a crash), a clean exit ends the launch.
TEST_F(Launcher, ARespawningRequiredNodeIsRestartedOnFailureAndEndsTheLaunchWhenItSucceeds) {
  auto failing = launch("launch:\n" +
                        node("learner", "--exit-after 0.05 --code 3",
                             ", respawn: true, respawn_delay: 0.2, required: true") +
                        node("sim", ""));
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(read_until(*failing, "[launch] started learner")) << log();
  failing->signal(SIGINT);
  read_all(*failing);
  failing->wait(10s);
  EXPECT_GE(count("[launch] learner exited with code 3; respawning in 0.2 s"), 2u) << log();
  EXPECT_EQ(count("it is required: shutting down"), 0u) << log();
  log_.clear();
  auto succeeding = launch(
      "launch:\n" +
      node("learner", "--exit-after 0.3", ", respawn: true, respawn_delay: 0.2, required: true") +
      node("sim", ""));
  read_all(*succeeding);
  EXPECT_EQ(succeeding->wait(10s), 0) << log();
  EXPECT_EQ(count("[launch] learner exited with code 0; it is required: shutting down"), 1u)
      << log();
  EXPECT_EQ(count("[launch] started learner"), 1u) << log();
  for (pid_t pid : node_pids()) EXPECT_TRUE(gone(pid)) << "pid " << pid;
}

TEST_F(Launcher, RunsTheRealSimNodeWithParamsFromFileInlineAndNamespace) {
  std::ofstream(dir_ / "sim.yaml") << "sim_node:\n  ros__parameters:\n    mode: realtime\n";
  const std::string ns = "launch_test_" + std::to_string(::getpid());
  auto c = launch(
      "launch:\n"
      "- arg: {name: robot, default: panda}\n"
      "- node:\n"
      "    pkg: qavatar_sim\n"
      "    exec: sim_node\n"
      "    name: sim\n"
      "    namespace: /" +
          ns +
          "\n"
          "    param:\n"
          "    - from: $(dirname)/sim.yaml\n"
          "    - {name: robot, value: $(var robot)}\n" +
          node("helper", ""),
      {"robot:=ur5e"});
  ASSERT_TRUE(read_until(*c, "[sim] sim_node ready")) << log();
  EXPECT_EQ(count("/lib/qavatar_sim/sim_node --params-file " + (dir_ / "sim.yaml").string() +
                  " -p robot:=ur5e -p namespace:=" + ns),
            1u)
      << log();
  c->signal(SIGINT);
  read_all(*c);
  EXPECT_EQ(c->wait(15s), 0) << log();
  EXPECT_EQ(count("[sim] sim_node stats steps="), 1u) << log();
  EXPECT_EQ(count("[launch] sim exited with code 0"), 1u) << log();
  EXPECT_EQ(count("[helper] stopping"), 1u) << log();
}

TEST_F(Launcher, PrintShowsCommandsAndBadInputExitsTwoNamingTheProblem) {
  auto printed = launch("launch:\n" + node("a", "--lines 1", ", respawn: true"), {"--print"});
  read_all(*printed);
  EXPECT_EQ(printed->wait(10s), 0) << log();
  ASSERT_EQ(log_.size(), 1u) << log();
  EXPECT_EQ(log_[0], "a: " + (dir_ / "prefix/lib/qavatar_launch_test/test_node").string() +
                         " --lines 1  # respawn after 1 s");
  log_.clear();

  // A node not built yet (or a typo): named, with where the launcher looked.
  auto missing = launch("launch:\n- node: {pkg: qavatar_core, exec: no_such_node}\n");
  read_all(*missing);
  EXPECT_EQ(missing->wait(10s), 2) << log();
  EXPECT_EQ(count("qavatar launch: error: no executable 'no_such_node' in package 'qavatar_core' "
                  "(looked for " +
                  (dir_ / "prefix/lib/qavatar_core/no_such_node").string()),
            1u)
      << log();
  log_.clear();

  auto unknown = launch("launch:\n- node: {pkg: qavatar_sim, exec: sim_node, nmae: x}\n");
  read_all(*unknown);
  EXPECT_EQ(unknown->wait(10s), 2) << log();
  EXPECT_EQ(count(":2: unknown key 'nmae' in node"), 1u) << log();
  log_.clear();

  auto bad_arg = launch("launch:\n- node: {pkg: qavatar_sim, exec: sim_node}\n", {"robot:=ur5e"});
  read_all(*bad_arg);
  EXPECT_EQ(bad_arg->wait(10s), 2) << log();
  EXPECT_EQ(count("launch argument 'robot:=ur5e' given on the command line is not declared"), 1u)
      << log();
}
