#pragma once

// Launch files in ROS 2's YAML launch format (a subset), parsed and substituted:
//
//   launch:
//   - arg: {name: robot, default: ur5e, description: "arm"}
//   - node:
//       pkg: qavatar_sim
//       exec: sim_node
//       name: sim                 # label of its output lines and reports (default: exec)
//       namespace: ur5e           # passed as -p namespace:=ur5e (our nodes take it as a parameter)
//       enclave: /ur5e/sim        # passed as --enclave /ur5e/sim (DDS-Security; docs/security.md)
//       param:
//       - from: $(find-pkg-share qavatar_sim)/config/sim.yaml    # --params-file F
//       - {name: robot, value: $(var robot)}                      # -p robot:=ur5e
//       args: "--extra words"     # split like a shell would, appended
//       respawn: false            # restart it when it exits (after respawn_delay s, default 1)
//       required: false           # when it exits, the launch shuts every node down
//                                 # (both: restarted when it fails, the launch ends when it
//                                 # exits 0: a learner that resumes after a crash)
//       output: screen            # the only output supported
//   - executable:                 # ROS 2's executable action: any program on PATH
//       cmd: fastdds discovery -i 0 -p 11811
//       name: discovery_server    # default: the program's file name
//       respawn: true             # args, respawn, respawn_delay, required, output as a node's
//   - set_env: {name: ROS_DISCOVERY_SERVER, value: "10.0.0.2:11811"}   # for every entry after it
//   - include: {file: "$(dirname)/half.launch.yaml", arg: [{name: server, value: "$(var server)"}]}
//
// Substitutions: $(var NAME), $(env NAME), $(env NAME default text), $(find-pkg-share PKG),
// $(dirname) (the launch file's directory); they nest. Every error is a ConfigError naming the
// file and line.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace qavatar_bringup {

struct LaunchArgument {
  std::string name;
  std::optional<std::string> default_value;
  std::string description;
  std::string value;  // resolved: the command line's, else the default
  int line = 0;
};

struct NodeParameter {
  std::string file;   // `from:` (non-empty: a params file)
  std::string name;   // `name:` / `value:` otherwise
  std::string value;  // YAML text, parsed by the node (as ROS 2 does after substituting)
  int line = 0;
};

struct NodeEntry {
  std::vector<std::string> cmd;  // an `executable` entry's command line (pkg, exec unused)
  std::map<std::string, std::string> env;  // set_env entries before it (added to the launcher's)
  std::string pkg;
  std::string exec;
  std::string name;
  std::optional<std::string> ns;  // leading '/' removed
  std::string enclave;            // DDS-Security enclave; empty: none given
  std::vector<NodeParameter> params;
  std::vector<std::string> args;
  bool respawn = false;
  double respawn_delay_s = 1.0;
  bool required = false;
  int line = 0;
};

struct LaunchDescription {
  std::string source;
  std::vector<LaunchArgument> arguments;
  std::vector<NodeEntry> nodes;
};

// What substitutions and lookups see of the outside world (injectable for tests).
struct LaunchEnvironment {
  std::function<std::optional<std::string>(const std::string&)> getenv;
  std::vector<std::string> prefixes;  // install prefixes, searched in order

  // The process environment; prefixes from AMENT_PREFIX_PATH, CMAKE_PREFIX_PATH, then
  // `self_prefix` (the launcher's own install prefix), duplicates removed.
  static LaunchEnvironment from_process(const std::string& self_prefix);
};

// Parses `text`; `source` is the file's path (named in errors, and $(dirname)).
// `arg_values`: NAME:=value from the command line; each must be declared in the file.
LaunchDescription parse_launch(const std::string& text, const std::string& source,
                               const std::map<std::string, std::string>& arg_values,
                               const LaunchEnvironment& env);
// The arg entries as written (defaults not substituted, none required): for --show-args.
std::vector<LaunchArgument> declared_arguments(const std::string& text, const std::string& source);
// The text of a launch file (ConfigError when it cannot be read).
std::string read_launch_file(const std::string& path);
// Reads and parses a file.
LaunchDescription load_launch_file(const std::string& path,
                                   const std::map<std::string, std::string>& arg_values,
                                   const LaunchEnvironment& env);

// "<prefix>/lib/<pkg>/<exec>" of the first prefix that has it as an executable file;
// ConfigError naming pkg, exec and every place it looked otherwise.
std::string find_executable(const std::string& pkg, const std::string& exec,
                            const std::vector<std::string>& prefixes);

// The path of a program as a shell finds it (with a '/': as given; else along PATH);
// ConfigError naming it otherwise.
std::string find_program(const std::string& program);

// The node's argv: executable, then --params-file/-p for each param in order, -p namespace:=NS,
// --enclave E, then args. An executable entry: its cmd (the program replaced by `executable`),
// then args.
std::vector<std::string> node_command(const NodeEntry& node, const std::string& executable);

// `words` joined for a shell, each quoted when it needs to be.
std::string shell_join(const std::vector<std::string>& words);
// Splits like a POSIX shell would (whitespace, '...' and "..." quotes, backslash escapes);
// std::nullopt on an unterminated quote.
std::optional<std::vector<std::string>> shell_split(const std::string& text);

}  // namespace qavatar_bringup
