// qavatar launch FILE [NAME:=value ...]: runs the nodes of a ROS 2 YAML launch file (the subset
// in launch/launch_file.hpp), each as its own process, until they have all exited.
// Links only yaml-cpp and qavatar_msgs::base: no LibTorch, no DDS.
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>

#include "launch/launch_file.hpp"
#include "launch/process_group.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/shutdown.hpp"

namespace qb = qavatar_bringup;
namespace qm = qavatar_msgs;

namespace {

constexpr const char* kUsage =
    R"(usage: qavatar launch FILE [NAME:=value ...] [--grace S] [--print] [--show-args]

Runs each node of a launch file (ROS 2 YAML launch format, a subset) as its own process. Each
node's output lines are prefixed with "[name] "; the launcher's own with "[launch] ".

  NAME:=value  sets the launch argument NAME (declared in the file with `- arg: {name: NAME}`)
  --grace S    on Ctrl-C / SIGTERM: SIGINT to every node, SIGTERM after S seconds, SIGKILL after
               S more (default 5)
  --print      print each node's resolved command line and exit, starting nothing
  --show-args  list the launch arguments the file declares and exit
  --help       this text

File format:
  launch:
  - arg: {name: robot, default: ur5e, description: "arm to simulate"}
  - node:
      pkg: qavatar_sim           # runs <prefix>/lib/<pkg>/<exec>, prefixes from
      exec: sim_node             #   AMENT_PREFIX_PATH, CMAKE_PREFIX_PATH, this install
      name: sim                  # output label (default: exec); names are unique
      namespace: ur5e            # passed as -p namespace:=ur5e (our nodes' parameter)
      param:
      - from: $(find-pkg-share qavatar_sim)/config/sim.yaml   # --params-file F
      - {name: robot, value: $(var robot)}                     # -p robot:=ur5e
      args: "more args"          # appended, split like a shell would
      respawn: false             # restart whenever it exits, after respawn_delay s (1)
      required: false            # when it exits, stop every node
      output: screen
Substitutions: $(var NAME), $(env NAME), $(env NAME default), $(find-pkg-share PKG), $(dirname).

The launcher ends when every node has exited: exit 0 when all ended with code 0 (or by the
SIGINT of a shutdown), 1 otherwise, 2 for a bad command line or launch file.
)";

struct Options {
  std::string file;
  std::map<std::string, std::string> args;
  double grace_s = 5.0;
  bool print = false;
  bool show_args = false;
  bool help = false;
};

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--print") {
      o.print = true;
    } else if (a == "--show-args") {
      o.show_args = true;
    } else if (a == "--grace" || a.rfind("--grace=", 0) == 0) {
      std::string v;
      if (a == "--grace") {
        if (i + 1 >= argc) throw qm::ConfigError("--grace needs a value (seconds)");
        v = argv[++i];
      } else {
        v = a.substr(8);
      }
      char* end = nullptr;
      o.grace_s = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(o.grace_s) || o.grace_s <= 0) {
        throw qm::ConfigError("--grace expects seconds > 0, found '" + v + "'");
      }
    } else if (a.size() > 1 && a[0] == '-') {
      throw qm::ConfigError("unknown option '" + a + "' (see qavatar launch --help)");
    } else if (const auto pos = a.find(":="); pos != std::string::npos) {
      if (pos == 0) throw qm::ConfigError("launch argument without a name: '" + a + "'");
      o.args[a.substr(0, pos)] = a.substr(pos + 2);
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      throw qm::ConfigError("unexpected argument '" + a + "' (a launch file '" + o.file +
                            "' was already given; launch arguments are NAME:=value)");
    }
  }
  return o;
}

// <prefix>/lib/qavatar/verbs/launch -> <prefix>
std::string self_prefix() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return exe.parent_path().parent_path().parent_path().parent_path().string();
}

// SIGHUP (the terminal went away) must stop the nodes too, not orphan them: it becomes the
// SIGTERM that ShutdownSignal handles (kill() is async-signal-safe).
void on_hangup(int) { ::kill(::getpid(), SIGTERM); }

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar launch", [&] {
    qm::ShutdownSignal shutdown;
    ::signal(SIGHUP, on_hangup);
    const Options o = parse_options(argc, argv);
    if (o.help) {
      std::cout << kUsage;
      return qm::kExitSuccess;
    }
    if (o.file.empty()) throw qm::ConfigError("no launch file given (usage: qavatar launch FILE)");
    if (o.show_args) {
      const auto args = qb::declared_arguments(qb::read_launch_file(o.file), o.file);
      if (args.empty()) std::cout << "(no launch arguments)\n";
      for (const auto& a : args) {
        std::cout << a.name
                  << ":=" << (a.default_value ? *a.default_value : std::string("(required)"));
        if (!a.description.empty()) std::cout << "  # " << a.description;
        std::cout << "\n";
      }
      return qm::kExitSuccess;
    }
    const auto env = qb::LaunchEnvironment::from_process(self_prefix());
    const qb::LaunchDescription launch = qb::load_launch_file(o.file, o.args, env);
    if (launch.nodes.empty()) throw qm::ConfigError(o.file + ": no node to launch");
    std::vector<qb::ProcessSpec> specs;
    for (const auto& n : launch.nodes) {
      const std::string exe = n.cmd.empty() ? qb::find_executable(n.pkg, n.exec, env.prefixes)
                                            : qb::find_program(n.cmd.front());
      for (const auto& p : n.params) {
        if (!p.file.empty() && !std::filesystem::is_regular_file(p.file)) {
          throw qm::ConfigError(o.file + ":" + std::to_string(p.line) + ": params file '" + p.file +
                                "' of node '" + n.name + "' does not exist");
        }
      }
      specs.push_back(
          {n.name, qb::node_command(n, exe), n.respawn, n.respawn_delay_s, n.required, n.env});
    }
    if (o.print) {
      for (const auto& s : specs) {
        std::cout << s.name << ": ";
        for (const auto& [k, v] : s.env) std::cout << qb::shell_join({k + "=" + v}) << " ";
        std::cout << qb::shell_join(s.argv);
        if (s.respawn) std::cout << "  # respawn after " << s.respawn_delay_s << " s";
        if (s.required) std::cout << "  # required";
        std::cout << "\n";
      }
      return qm::kExitSuccess;
    }
    qb::ProcessGroup group(std::move(specs), o.grace_s);
    return group.run(shutdown) == 0 ? qm::kExitSuccess : qm::kExitFailure;
  });
}
