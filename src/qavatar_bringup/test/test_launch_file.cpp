// The launch file parser: substitutions, argument overrides, params, flags, and errors that name
// the line. (Running the processes is tested in test/launch/test_launcher.cpp.)
#include "launch/launch_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "qavatar_msgs/errors.hpp"

namespace qb = qavatar_bringup;
namespace fs = std::filesystem;
using qavatar_msgs::ConfigError;

namespace {

qb::LaunchEnvironment fake_env(std::vector<std::string> prefixes = {}) {
  qb::LaunchEnvironment env;
  env.getenv = [](const std::string& name) -> std::optional<std::string> {
    if (name == "QA_HOME") return std::string("/home/qa");
    return std::nullopt;
  };
  env.prefixes = std::move(prefixes);
  return env;
}

qb::LaunchDescription parse(const std::string& text,
                            const std::map<std::string, std::string>& args = {},
                            const qb::LaunchEnvironment& env = fake_env()) {
  return qb::parse_launch(text, "/cfg/demo.launch.yaml", args, env);
}

// The ConfigError message of parsing `text` ("" when it parses).
std::string error_of(const std::string& text, const std::map<std::string, std::string>& args = {}) {
  try {
    parse(text, args);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> command(const qb::NodeEntry& n) { return qb::node_command(n, "/x/exe"); }

class TempPrefix : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("launch_test_" + std::to_string(::getpid()));
    fs::create_directories(root_ / "a" / "share" / "pkg_a");
    fs::create_directories(root_ / "b" / "lib" / "pkg_b");
    exe_ = root_ / "b" / "lib" / "pkg_b" / "tool";
    std::ofstream(exe_) << "#!/bin/sh\n";
    ::chmod(exe_.c_str(), 0755);
    std::ofstream(root_ / "b" / "lib" / "pkg_b" / "not_exec") << "data\n";
  }
  void TearDown() override { fs::remove_all(root_); }
  std::vector<std::string> prefixes() const { return {(root_ / "a"), (root_ / "b")}; }
  fs::path root_, exe_;
};

}  // namespace

TEST(LaunchFile, NodeWithParamsFromFileAndInlineInOrder) {
  const auto d = parse(R"yaml(
launch:
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: sim
    param:
    - from: /cfg/sim.yaml
    - {name: task, value: door}
    - {name: gains, value: [1, 2.5]}
)yaml");
  ASSERT_EQ(d.nodes.size(), 1u);
  const auto& n = d.nodes[0];
  EXPECT_EQ(n.pkg, "qavatar_sim");
  EXPECT_EQ(n.exec, "sim_node");
  EXPECT_EQ(n.name, "sim");
  EXPECT_EQ(n.line, 3);
  EXPECT_EQ(command(n), (std::vector<std::string>{"/x/exe", "--params-file", "/cfg/sim.yaml", "-p",
                                                  "task:=door", "-p", "gains:=[1, 2.5]"}));
}

TEST(LaunchFile, DefaultsForNameAndFlags) {
  const auto d = parse("launch:\n- node: {pkg: p, exec: e}\n");
  const auto& n = d.nodes.at(0);
  EXPECT_EQ(n.name, "e");
  EXPECT_FALSE(n.respawn);
  EXPECT_DOUBLE_EQ(n.respawn_delay_s, 1.0);
  EXPECT_FALSE(n.required);
  EXPECT_FALSE(n.ns.has_value());
  EXPECT_EQ(command(n), std::vector<std::string>{"/x/exe"});
}

TEST(LaunchFile, RespawnRequiredAndDelay) {
  const auto d = parse(R"yaml(
launch:
- arg: {name: again, default: "true"}
- node: {pkg: p, exec: a, respawn: $(var again), respawn_delay: 0.25}
- node: {pkg: p, exec: b, required: True}
- node: {pkg: p, exec: c, respawn: false}
)yaml");
  ASSERT_EQ(d.nodes.size(), 3u);
  EXPECT_TRUE(d.nodes[0].respawn);
  EXPECT_DOUBLE_EQ(d.nodes[0].respawn_delay_s, 0.25);
  EXPECT_FALSE(d.nodes[0].required);
  EXPECT_TRUE(d.nodes[1].required);
  EXPECT_FALSE(d.nodes[1].respawn);
  EXPECT_FALSE(d.nodes[2].respawn);
}

TEST(LaunchFile, FlagErrorsNameKeyAndLine) {
  EXPECT_EQ(error_of("launch:\n- node: {pkg: p, exec: e, respawn: yes}\n"),
            "/cfg/demo.launch.yaml:2: 'respawn' must be true or false, found 'yes'");
  EXPECT_EQ(error_of("launch:\n- node:\n    pkg: p\n    exec: e\n    respawn_delay: -1\n"),
            "/cfg/demo.launch.yaml:5: respawn_delay must be seconds >= 0, found '-1'");
  EXPECT_EQ(error_of("launch:\n- node: {pkg: p, exec: e, respawn: true, required: true}\n"), "")
      << "respawn with required: restarted on failure, the launch ends on a clean exit";
}

TEST(LaunchFile, VarSubstitutionUsesDefaultOrCommandLine) {
  const std::string text = R"yaml(
launch:
- arg: {name: robot, default: ur5e, description: arm}
- arg: {name: ns, default: "env_$(var robot)"}
- node:
    pkg: qavatar_sim
    exec: sim_node
    name: sim_$(var robot)
    namespace: /$(var ns)
    param:
    - {name: robot, value: $(var robot)}
    args: "--tag '$(var robot) arm'"
)yaml";
  const auto d = parse(text);
  ASSERT_EQ(d.arguments.size(), 2u);
  EXPECT_EQ(d.arguments[0].value, "ur5e");
  EXPECT_EQ(d.arguments[0].description, "arm");
  EXPECT_EQ(d.arguments[1].value, "env_ur5e");  // a default may use an earlier arg
  EXPECT_EQ(d.nodes[0].name, "sim_ur5e");
  EXPECT_EQ(d.nodes[0].ns, "env_ur5e");  // the ROS 2 leading '/' is dropped
  EXPECT_EQ(command(d.nodes[0]),
            (std::vector<std::string>{"/x/exe", "-p", "robot:=ur5e", "-p", "namespace:=env_ur5e",
                                      "--tag", "ur5e arm"}));

  const auto o = parse(text, {{"robot", "panda"}});
  EXPECT_EQ(o.arguments[0].value, "panda");
  EXPECT_EQ(o.arguments[1].value, "env_panda");
  EXPECT_EQ(command(o.nodes[0])[2], "robot:=panda");
  // The command line wins over a default, also for an arg whose default uses another.
  EXPECT_EQ(parse(text, {{"ns", "x"}}).nodes[0].ns, "x");
}

TEST(LaunchFile, AnEnclaveIsPassedToTheNodeAsRos2Does) {
  const auto d = parse(
      "launch:\n- node: {pkg: qavatar_sim, exec: sim_node, namespace: ur5e, enclave: /ur5e/sim}\n");
  EXPECT_EQ(d.nodes[0].enclave, "/ur5e/sim");
  EXPECT_EQ(command(d.nodes[0]), (std::vector<std::string>{"/x/exe", "-p", "namespace:=ur5e",
                                                           "--enclave", "/ur5e/sim"}));
  EXPECT_TRUE(parse("launch:\n- node: {pkg: a, exec: b}\n").nodes[0].enclave.empty());
  const std::string e =
      error_of("launch:\n- node:\n    pkg: a\n    exec: b\n    enclave: ur5e/sim\n");
  EXPECT_NE(e.find(":5:"), std::string::npos) << e;
  EXPECT_NE(e.find("must start with /"), std::string::npos) << e;
}

TEST(LaunchFile, MissingRequiredArgIsAnErrorNamingIt) {
  const std::string text =
      "launch:\n- arg: {name: source, description: source model directory}\n"
      "- node: {pkg: p, exec: e, args: $(var source)}\n";
  EXPECT_EQ(error_of(text),
            "/cfg/demo.launch.yaml:2: launch argument 'source' has no default and was not given "
            "(add source:=VALUE to the command line; source model directory)");
  EXPECT_EQ(command(parse(text, {{"source", "/m"}}).nodes[0]),
            (std::vector<std::string>{"/x/exe", "/m"}));
}

TEST(LaunchFile, UndeclaredArgsAreErrors) {
  EXPECT_EQ(
      error_of("launch:\n- arg: {name: a, default: 1}\n- node: {pkg: p, exec: e}\n", {{"b", "2"}}),
      "/cfg/demo.launch.yaml: launch argument 'b:=2' given on the command line is not "
      "declared (declared: a)");
  EXPECT_EQ(error_of("launch:\n- node: {pkg: p, exec: $(var who)}\n"),
            "/cfg/demo.launch.yaml:2: $(var who): no launch argument 'who' declared before this "
            "line (declared: none)");
}

TEST(LaunchFile, EnvAndDirnameAndNesting) {
  const auto d = parse(R"yaml(
launch:
- arg: {name: fallback, default: /tmp}
- node:
    pkg: p
    exec: e
    param:
    - {name: home, value: $(env QA_HOME)}
    - {name: other, value: $(env QA_UNSET $(var fallback)/x)}
    - {name: two_words, value: "$(env QA_UNSET a b)"}
    - from: $(dirname)/p.yaml
)yaml");
  EXPECT_EQ(command(d.nodes[0]),
            (std::vector<std::string>{"/x/exe", "-p", "home:=/home/qa", "-p", "other:=/tmp/x", "-p",
                                      "two_words:=a b", "--params-file", "/cfg/p.yaml"}));
  EXPECT_EQ(error_of("launch:\n- node: {pkg: p, exec: $(env QA_UNSET)}\n"),
            "/cfg/demo.launch.yaml:2: $(env QA_UNSET): environment variable 'QA_UNSET' is not "
            "set (give a default: $(env NAME default))");
  EXPECT_NE(error_of("launch:\n- node: {pkg: p, exec: $(eval 1+1)}\n")
                .find(":2: unknown substitution $(eval 1+1)"),
            std::string::npos);
  EXPECT_NE(error_of("launch:\n- node: {pkg: p, exec: \"$(var x\"}\n")
                .find(":2: unterminated substitution"),
            std::string::npos);
}

TEST(LaunchFile, UnknownKeysAreErrorsNamingKeyAndLine) {
  EXPECT_EQ(error_of("launch:\n- node:\n    pkg: p\n    exec: e\n    parm: []\n"),
            "/cfg/demo.launch.yaml:5: unknown key 'parm' in node (known: pkg, exec, name, "
            "namespace, enclave, param, args, respawn, respawn_delay, required, output)");
  EXPECT_EQ(error_of("launch:\n- arg: {name: a, defualt: 1}\n"),
            "/cfg/demo.launch.yaml:2: unknown key 'defualt' in arg (known: name, default, "
            "description)");
  EXPECT_EQ(error_of("launch:\n- node:\n    pkg: p\n    exec: e\n    param:\n"
                     "    - {name: a, value: 1, type: int}\n"),
            "/cfg/demo.launch.yaml:6: unknown key 'type' in param (known: name, value)");
  EXPECT_EQ(error_of("launch:\n- node:\n    pkg: p\n    exec: e\n    param:\n"
                     "    - {from: f.yaml, name: a}\n"),
            "/cfg/demo.launch.yaml:6: unknown key 'name' in param {from: ...} (known: from)");
  EXPECT_EQ(
      error_of("launch:\n- group: {}\n"),
      "/cfg/demo.launch.yaml:2: unknown launch entry 'group' (supported: arg, node, executable, "
      "set_env, include)");
  EXPECT_EQ(error_of("lunch:\n- node: {pkg: p, exec: e}\n"),
            "/cfg/demo.launch.yaml:1: unknown key 'lunch' in the top level (known: launch)");
  EXPECT_EQ(error_of("launch:\n- node:\n    pkg: p\n    exec: e\n    exec: f\n"),
            "/cfg/demo.launch.yaml:5: duplicate key 'exec'");
}

TEST(LaunchFile, MalformedStructureIsAnErrorNamingTheLine) {
  EXPECT_NE(error_of("launch:\n- node: {pkg: p, exec: [e\n").find("demo.launch.yaml:"),
            std::string::npos);
  EXPECT_EQ(error_of("launch:\n- node: {pkg: p}\n"),
            "/cfg/demo.launch.yaml:2: node without 'exec'");
  EXPECT_EQ(error_of("launch:\n- node:\n    pkg: p\n    exec: e\n    param: {name: a}\n"),
            "/cfg/demo.launch.yaml:5: 'param' must be a list of {from: FILE} or "
            "{name: N, value: V}");
  EXPECT_EQ(error_of("launch:\n- node:\n    pkg: p\n    exec: e\n    param:\n    - {name: a}\n"),
            "/cfg/demo.launch.yaml:6: a param is {from: FILE} or {name: N, value: V}");
  EXPECT_EQ(error_of("launch:\n- node: {pkg: p, exec: e, output: log}\n"),
            "/cfg/demo.launch.yaml:2: output 'log' is not supported (only screen)");
  EXPECT_EQ(error_of("launch:\n- node: {pkg: p, exec: e}\n- node: {pkg: q, exec: e}\n"),
            "/cfg/demo.launch.yaml:3: node name 'e' is already used by the node on line 2 "
            "(give one a distinct name:)");
  EXPECT_EQ(error_of("launch:\n- node: {pkg: p, exec: e, args: \"'open\"}\n"),
            "/cfg/demo.launch.yaml:2: args: unterminated quote");
  EXPECT_EQ(error_of("launch: 3\n"),
            "/cfg/demo.launch.yaml:1: 'launch' must be a list of arg and node entries");
}

TEST_F(TempPrefix, FindPkgShareAndExecutablesAlongThePrefixes) {
  const auto env = fake_env(prefixes());
  const auto d = qb::parse_launch(
      "launch:\n- node: {pkg: p, exec: e, args: $(find-pkg-share pkg_a)}\n", "x.yaml", {}, env);
  EXPECT_EQ(d.nodes[0].args.at(0), (root_ / "a" / "share" / "pkg_a").string());
  EXPECT_EQ(qb::find_executable("pkg_b", "tool", prefixes()), exe_.string());
  try {
    qb::parse_launch("launch:\n- node: {pkg: p, exec: $(find-pkg-share nope)}\n", "x.yaml", {},
                     env);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(
        std::string(e.what()).find("x.yaml:2: $(find-pkg-share nope): package 'nope' not found"),
        std::string::npos)
        << e.what();
  }
  for (const char* exec : {"missing", "not_exec"}) {
    try {
      qb::find_executable("pkg_b", exec, prefixes());
      FAIL() << "expected a ConfigError for " << exec;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("no executable '") + exec + "' in package 'pkg_b'"),
                std::string::npos)
          << what;
      EXPECT_NE(what.find((root_ / "a" / "lib" / "pkg_b" / exec).string()), std::string::npos);
      EXPECT_NE(what.find((root_ / "b" / "lib" / "pkg_b" / exec).string()), std::string::npos);
    }
  }
}

TEST(LaunchFile, ShellSplitAndJoinRoundTrip) {
  EXPECT_EQ(*qb::shell_split(R"(a  'b c' "d \"e\"" f\ g)"),
            (std::vector<std::string>{"a", "b c", "d \"e\"", "f g"}));
  EXPECT_FALSE(qb::shell_split("\"open").has_value());
  const std::vector<std::string> words = {"plain", "with space", "it's", "", "-p", "k:=[1, 2]"};
  EXPECT_EQ(*qb::shell_split(qb::shell_join(words)), words);
}

TEST(LaunchFile, DeclaredArgumentsAreListedAsWrittenWithoutNeedingValues) {
  const auto args = qb::declared_arguments(R"yaml(
launch:
- arg: {name: source, description: source model directory}
- arg: {name: out, default: "$(env HOME)/runs", description: run directory}
- node: {pkg: p, exec: $(var source)}
)yaml",
                                           "x.yaml");
  ASSERT_EQ(args.size(), 2u);
  EXPECT_EQ(args[0].name, "source");
  EXPECT_FALSE(args[0].default_value.has_value());
  EXPECT_EQ(args[0].description, "source model directory");
  EXPECT_EQ(args[1].default_value, "$(env HOME)/runs");
  EXPECT_EQ(args[1].line, 4);
}

namespace {

// ROS 2's executable action runs any program (the discovery server), and set_env sets a
// variable for every entry after it.
TEST(LaunchFile, ExecutablesAndSetEnvAsRos2HasThem) {
  const auto d = parse(
      "launch:\n"
      "- arg: {name: server, default: \"10.0.0.2:11811\"}\n"
      "- executable: {cmd: \"fastdds discovery -i 0 -p 11811\", name: ds, respawn: true}\n"
      "- set_env: {name: ROS_DISCOVERY_SERVER, value: $(var server)}\n"
      "- node: {pkg: qavatar_sim, exec: sim_node}\n");
  ASSERT_EQ(d.nodes.size(), 2u);
  EXPECT_EQ(d.nodes[0].name, "ds");
  EXPECT_TRUE(d.nodes[0].respawn);
  EXPECT_TRUE(d.nodes[0].env.empty());  // set_env acts on what follows it only
  EXPECT_EQ(qb::node_command(d.nodes[0], "/usr/bin/fastdds"),
            (std::vector<std::string>{"/usr/bin/fastdds", "discovery", "-i", "0", "-p", "11811"}));
  EXPECT_EQ(d.nodes[1].env.at("ROS_DISCOVERY_SERVER"), "10.0.0.2:11811");
  EXPECT_EQ(parse("launch:\n- executable: {cmd: /bin/true}\n").nodes[0].name, "true");
  EXPECT_NE(error_of("launch:\n- executable: {name: x}\n").find(":2: executable without 'cmd'"),
            std::string::npos);
  EXPECT_NE(error_of("launch:\n- set_env: {name: \"A B\", value: 1}\n").find("invalid environment"),
            std::string::npos);
  EXPECT_EQ(qb::find_program("sh").rfind("/", 0), 0u);
  try {
    qb::find_program("no_such_program_here");
    ADD_FAILURE() << "a missing program was found";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'no_such_program_here' is not on PATH"),
              std::string::npos);
  }
}

}  // namespace

namespace {

// ROS 2's include: the included file's entries with the args given, the includer's set_env
// added to theirs (theirs win); a missing file names the line.
TEST_F(TempPrefix, AnIncludedFileGetsItsArgsAndTheVariablesSetBeforeIt) {
  const std::string half = (root_ / "half.launch.yaml").string();
  std::ofstream(half) << "launch:\n- arg: {name: who}\n"
                         "- set_env: {name: OWN, value: mine}\n"
                         "- node: {pkg: qavatar_sim, exec: sim_node, name: sim_$(var who)}\n";
  const auto d = parse(
      "launch:\n- set_env: {name: OWN, value: theirs}\n"
      "- set_env: {name: ROS_DISCOVERY_SERVER, value: \"h:1\"}\n"
      "- include: {file: " +
      half + ", arg: [{name: who, value: a}]}\n");
  ASSERT_EQ(d.nodes.size(), 1u);
  EXPECT_EQ(d.nodes[0].name, "sim_a");
  EXPECT_EQ(d.nodes[0].env.at("ROS_DISCOVERY_SERVER"), "h:1");
  EXPECT_EQ(d.nodes[0].env.at("OWN"), "mine");
  EXPECT_NE(error_of("launch:\n- include: {file: /nonexistent.launch.yaml}\n").find("nonexistent"),
            std::string::npos);
  EXPECT_NE(error_of("launch:\n- include: {file: " + half + "}\n").find("'who' has no default"),
            std::string::npos);
}

}  // namespace
