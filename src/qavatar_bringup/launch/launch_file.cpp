#include "launch_file.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "qavatar_msgs/errors.hpp"

namespace qavatar_bringup {

namespace fs = std::filesystem;
using qavatar_msgs::ConfigError;

namespace {

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::vector<std::string> split_words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

int line_of(const YAML::Node& node) { return node.Mark().line + 1; }

// Walks one launch file: every error names the file and line.
class Parser {
 public:
  // declarations_only: the arg entries as written (no substitution, nothing required), and no
  // nodes; for --show-args.
  Parser(std::string source, const std::map<std::string, std::string>& arg_values,
         const LaunchEnvironment& env, bool declarations_only = false, int depth = 0)
      : source_(std::move(source)),
        arg_values_(arg_values),
        env_(env),
        declarations_only_(declarations_only),
        depth_(depth) {}

  LaunchDescription parse(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      fail(e.mark.line + 1, "malformed YAML: " + e.msg);
    }
    if (!root.IsMap()) fail(line_of(root), "expected a top-level 'launch:' list");
    check_keys(root, {"launch"}, "the top level");
    const YAML::Node entries = root["launch"];
    if (!entries || !entries.IsSequence()) {
      fail(entries ? line_of(entries) : 1, "'launch' must be a list of arg and node entries");
    }
    LaunchDescription out;
    out.source = source_;
    for (const YAML::Node& entry : entries) {
      if (!entry.IsMap() || entry.size() != 1) {
        fail(line_of(entry), "each launch entry is a map with one key (arg or node)");
      }
      const auto kv = *entry.begin();
      const std::string kind = kv.first.as<std::string>();
      if (kind == "arg") {
        out.arguments.push_back(parse_arg(kv.second, line_of(kv.first)));
      } else if (kind == "node") {
        if (!declarations_only_) out.nodes.push_back(parse_node(kv.second, line_of(kv.first)));
      } else if (kind == "executable") {
        if (!declarations_only_) {
          out.nodes.push_back(parse_executable(kv.second, line_of(kv.first)));
        }
      } else if (kind == "set_env") {
        if (!declarations_only_) parse_set_env(kv.second, line_of(kv.first));
      } else if (kind == "include") {
        if (!declarations_only_) {
          for (auto& n : parse_include(kv.second, line_of(kv.first))) out.nodes.push_back(n);
        }
      } else {
        fail(line_of(kv.first), "unknown launch entry '" + kind +
                                    "' (supported: arg, node, executable, set_env, include)");
      }
    }
    for (const auto& [name, value] : arg_values_) {
      if (args_.count(name) == 0 && !declarations_only_) {
        std::vector<std::string> declared;
        for (const auto& a : out.arguments) declared.push_back(a.name);
        throw ConfigError(source_ + ": launch argument '" + name + ":=" + value +
                          "' given on the command line is not declared (declared: " +
                          (declared.empty() ? "none" : join(declared, ", ")) + ")");
      }
    }
    std::map<std::string, int> names;  // name -> line: a name labels output and reports
    for (const auto& n : out.nodes) {
      auto [it, fresh] = names.emplace(n.name, n.line);
      if (!fresh) {
        fail(n.line, "node name '" + n.name + "' is already used by the node on line " +
                         std::to_string(it->second) + " (give one a distinct name:)");
      }
    }
    return out;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw ConfigError(source_ + ":" + std::to_string(line) + ": " + message);
  }

  // Unknown and repeated keys are errors: a typo must not silently drop a setting.
  void check_keys(const YAML::Node& map, const std::vector<std::string>& known,
                  const std::string& where) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        fail(line_of(kv.first),
             "unknown key '" + key + "' in " + where + " (known: " + join(known, ", ") + ")");
      }
      if (!seen.insert(key).second) fail(line_of(kv.first), "duplicate key '" + key + "'");
    }
  }

  // The substituted text of a scalar value.
  std::string scalar(const YAML::Node& map, const std::string& key) const {
    const YAML::Node v = map[key];
    if (!v.IsScalar()) {
      fail(line_of(v), "'" + key + "' must be a single value, found " +
                           (v.IsSequence() ? "a list"
                            : v.IsMap()    ? "a map"
                                           : "nothing"));
    }
    return substitute(v.Scalar(), line_of(v));
  }

  bool boolean(const YAML::Node& map, const std::string& key) const {
    const std::string text = scalar(map, key);
    if (text == "true" || text == "True") return true;
    if (text == "false" || text == "False") return false;
    fail(line_of(map[key]), "'" + key + "' must be true or false, found '" + text + "'");
  }

  LaunchArgument parse_arg(const YAML::Node& map, int line) {
    if (!map.IsMap()) fail(line, "'arg' must be a map {name: ..., default: ..., description: ...}");
    check_keys(map, {"name", "default", "description"}, "arg");
    LaunchArgument a;
    a.line = line;
    if (!map["name"]) fail(line, "arg without 'name'");
    a.name = scalar(map, "name");
    if (a.name.empty() || a.name.find_first_of(" \t:=$()") != std::string::npos) {
      fail(line, "invalid arg name '" + a.name + "'");
    }
    if (args_.count(a.name) != 0) fail(line, "arg '" + a.name + "' is declared twice");
    if (declarations_only_) {
      if (map["description"]) a.description = map["description"].as<std::string>("");
      if (map["default"]) a.default_value = map["default"].as<std::string>("");
      args_[a.name] = "";
      return a;
    }
    if (map["description"]) a.description = scalar(map, "description");
    if (map["default"]) a.default_value = scalar(map, "default");
    const auto given = arg_values_.find(a.name);
    if (given != arg_values_.end()) {
      a.value = given->second;
    } else if (a.default_value) {
      a.value = *a.default_value;
    } else {
      fail(line, "launch argument '" + a.name + "' has no default and was not given (add " +
                     a.name + ":=VALUE to the command line" +
                     (a.description.empty() ? "" : "; " + a.description) + ")");
    }
    args_[a.name] = a.value;
    return a;
  }

  // ROS 2's IncludeLaunchDescription: {file: F, arg: [{name: N, value: V}, ...]}; the included
  // file's nodes and executables, with the variables set so far in this file added to theirs.
  std::vector<NodeEntry> parse_include(const YAML::Node& map, int line) {
    if (!map.IsMap()) fail(line, "'include' must be a map {file: F, arg: [...]}");
    check_keys(map, {"file", "arg"}, "include");
    if (!map["file"]) fail(line, "include without 'file'");
    const std::string file = scalar(map, "file");
    std::map<std::string, std::string> args;
    if (map["arg"]) {
      if (!map["arg"].IsSequence()) fail(line_of(map["arg"]), "'arg' must be a list");
      for (const YAML::Node& a : map["arg"]) {
        if (!a.IsMap() || !a["name"] || !a["value"]) {
          fail(line_of(a), "an include arg is {name: N, value: V}");
        }
        args[scalar(a, "name")] = scalar(a, "value");
      }
    }
    if (++depth_ > 8) fail(line, "includes nested more than 8 deep (a cycle?)");
    std::vector<NodeEntry> nodes =
        Parser(file, args, env_, false, depth_).parse(read_launch_file(file)).nodes;
    --depth_;
    for (auto& n : nodes)
      for (const auto& [k, v] : set_env_) n.env.emplace(k, v);  // the included file's own win
    return nodes;
  }

  // ROS 2's SetEnvironmentVariable: {name: N, value: V} for every node and executable after it.
  void parse_set_env(const YAML::Node& map, int line) {
    if (!map.IsMap()) fail(line, "'set_env' must be a map {name: N, value: V}");
    check_keys(map, {"name", "value"}, "set_env");
    if (!map["name"] || !map["value"]) fail(line, "set_env needs name and value");
    const std::string name = scalar(map, "name");
    if (name.empty() || name.find_first_of("= \t") != std::string::npos) {
      fail(line_of(map["name"]), "invalid environment variable name '" + name + "'");
    }
    set_env_[name] = scalar(map, "value");
  }

  // ROS 2's `executable` action: any program, e.g. {cmd: "fastdds discovery -i 0", name: ds}.
  NodeEntry parse_executable(const YAML::Node& map, int line) const {
    if (!map.IsMap()) fail(line, "'executable' must be a map {cmd: ..., name: ..., ...}");
    check_keys(map, {"cmd", "name", "args", "respawn", "respawn_delay", "required", "output"},
               "executable");
    if (!map["cmd"]) fail(line, "executable without 'cmd'");
    const auto words = shell_split(scalar(map, "cmd"));
    if (!words) fail(line_of(map["cmd"]), "cmd: unterminated quote");
    if (words->empty()) fail(line_of(map["cmd"]), "cmd is empty");
    NodeEntry n;
    n.line = line;
    n.cmd = *words;
    n.name = map["name"] ? scalar(map, "name") : fs::path(n.cmd.front()).filename().string();
    parse_process_keys(map, n);
    return n;
  }

  NodeEntry parse_node(const YAML::Node& map, int line) const {
    if (!map.IsMap()) fail(line, "'node' must be a map {pkg: ..., exec: ..., ...}");
    check_keys(map,
               {"pkg", "exec", "name", "namespace", "enclave", "param", "args", "respawn",
                "respawn_delay", "required", "output"},
               "node");
    NodeEntry n;
    n.line = line;
    for (const char* key : {"pkg", "exec"}) {
      if (!map[key]) fail(line, std::string("node without '") + key + "'");
    }
    n.pkg = scalar(map, "pkg");
    n.exec = scalar(map, "exec");
    if (n.pkg.empty() || n.exec.empty() || n.pkg.find('/') != std::string::npos ||
        n.exec.find('/') != std::string::npos) {
      fail(line, "pkg and exec must be non-empty names without '/' (found pkg '" + n.pkg +
                     "', exec '" + n.exec + "')");
    }
    n.name = map["name"] ? scalar(map, "name") : n.exec;
    if (map["namespace"]) {
      std::string ns = scalar(map, "namespace");
      if (!ns.empty() && ns.front() == '/') ns.erase(0, 1);  // ROS 2 spelling; ours is relative
      if (ns.empty()) fail(line_of(map["namespace"]), "empty namespace");
      n.ns = ns;
    }
    if (map["enclave"]) {
      n.enclave = scalar(map, "enclave");
      if (n.enclave.empty() || n.enclave.front() != '/') {
        fail(line_of(map["enclave"]),
             "enclave '" + n.enclave + "' must start with / (e.g. /ur5e/sim)");
      }
    }
    if (map["param"]) n.params = parse_params(map["param"]);
    parse_process_keys(map, n);
    return n;
  }

  // What nodes and executables share: name, args, respawn, respawn_delay, required, output.
  void parse_process_keys(const YAML::Node& map, NodeEntry& n) const {
    n.env = set_env_;
    if (n.name.empty() || n.name.find_first_of(" \t[]") != std::string::npos) {
      fail(n.line, "invalid node name '" + n.name + "' (no spaces or brackets)");
    }
    if (map["args"]) {
      auto words = shell_split(scalar(map, "args"));
      if (!words) fail(line_of(map["args"]), "args: unterminated quote");
      n.args = *words;
    }
    if (map["respawn"]) n.respawn = boolean(map, "respawn");
    if (map["respawn_delay"]) {
      const std::string text = scalar(map, "respawn_delay");
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0) {
        fail(line_of(map["respawn_delay"]),
             "respawn_delay must be seconds >= 0, found '" + text + "'");
      }
      n.respawn_delay_s = v;
    }
    if (map["required"]) n.required = boolean(map, "required");
    if (map["output"]) {
      const std::string output = scalar(map, "output");
      if (output != "screen") {
        fail(line_of(map["output"]), "output '" + output + "' is not supported (only screen)");
      }
    }
  }

  std::vector<NodeParameter> parse_params(const YAML::Node& list) const {
    if (!list.IsSequence()) {
      fail(line_of(list), "'param' must be a list of {from: FILE} or {name: N, value: V}");
    }
    std::vector<NodeParameter> out;
    for (const YAML::Node& item : list) {
      if (!item.IsMap()) fail(line_of(item), "a param is {from: FILE} or {name: N, value: V}");
      NodeParameter p;
      p.line = line_of(item);
      if (item["from"]) {
        check_keys(item, {"from"}, "param {from: ...}");
        p.file = scalar(item, "from");
        if (p.file.empty()) fail(p.line, "param from: empty path");
      } else {
        check_keys(item, {"name", "value"}, "param");
        if (!item["name"] || !item["value"]) {
          fail(p.line, "a param is {from: FILE} or {name: N, value: V}");
        }
        p.name = scalar(item, "name");
        if (p.name.empty()) fail(p.line, "param with an empty name");
        p.value = param_value(item["value"]);
      }
      out.push_back(p);
    }
    return out;
  }

  // A scalar as its text; a list of scalars as a YAML flow list "[a, b]".
  std::string param_value(const YAML::Node& v) const {
    if (v.IsScalar()) return substitute(v.Scalar(), line_of(v));
    if (v.IsSequence()) {
      std::vector<std::string> items;
      for (const YAML::Node& item : v) {
        if (!item.IsScalar()) fail(line_of(item), "a param list holds single values only");
        items.push_back(substitute(item.Scalar(), line_of(item)));
      }
      return "[" + join(items, ", ") + "]";
    }
    fail(line_of(v), "a param value is a single value or a list (maps: use a params file)");
  }

  // Index of the ')' closing the "$(" at `open`; nested "$(" count.
  size_t closing(const std::string& text, size_t open, int line) const {
    int depth = 0;
    for (size_t i = open; i < text.size(); ++i) {
      if (text.compare(i, 2, "$(") == 0) {
        ++depth;
        ++i;
      } else if (text[i] == ')' && --depth == 0) {
        return i;
      }
    }
    fail(line, "unterminated substitution in '" + text + "'");
  }

  std::string substitute(const std::string& text, int line) const {
    std::string out;
    for (size_t i = 0; i < text.size();) {
      if (text.compare(i, 2, "$(") != 0) {
        out += text[i++];
        continue;
      }
      const size_t end = closing(text, i, line);
      const std::string whole = text.substr(i, end - i + 1);
      const auto words = split_words(substitute(text.substr(i + 2, end - i - 2), line));
      out += evaluate(words, whole, line);
      i = end + 1;
    }
    return out;
  }

  std::string evaluate(const std::vector<std::string>& words, const std::string& whole,
                       int line) const {
    const std::string kind = words.empty() ? "" : words[0];
    if (kind == "var" && words.size() == 2) {
      const auto it = args_.find(words[1]);
      if (it == args_.end()) {
        std::vector<std::string> declared;
        for (const auto& kv : args_) declared.push_back(kv.first);
        fail(line, whole + ": no launch argument '" + words[1] + "' declared before this line" +
                       " (declared: " + (declared.empty() ? "none" : join(declared, ", ")) + ")");
      }
      return it->second;
    }
    if (kind == "env" && words.size() >= 2) {
      if (const auto v = env_.getenv(words[1])) return *v;
      if (words.size() > 2) return join({words.begin() + 2, words.end()}, " ");
      fail(line, whole + ": environment variable '" + words[1] +
                     "' is not set (give a default: $(env NAME default))");
    }
    if (kind == "find-pkg-share" && words.size() == 2) {
      for (const auto& p : env_.prefixes) {
        const fs::path share = fs::path(p) / "share" / words[1];
        if (fs::is_directory(share)) return share.string();
      }
      fail(line, whole + ": package '" + words[1] + "' not found (looked for share/" + words[1] +
                     " in: " + join(env_.prefixes, ", ") + ")");
    }
    if (kind == "dirname" && words.size() == 1) {
      return fs::absolute(fs::path(source_)).parent_path().string();
    }
    fail(line, "unknown substitution " + whole +
                   " (supported: $(var NAME), $(env NAME [default]), $(find-pkg-share PKG), "
                   "$(dirname))");
  }

  std::string source_;
  const std::map<std::string, std::string>& arg_values_;
  const LaunchEnvironment& env_;
  bool declarations_only_;
  std::map<std::string, std::string> args_;     // declared so far -> resolved value
  std::map<std::string, std::string> set_env_;  // set_env entries so far
  int depth_;                                   // of includes
};

}  // namespace

LaunchEnvironment LaunchEnvironment::from_process(const std::string& self_prefix) {
  LaunchEnvironment env;
  env.getenv = [](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (v == nullptr) return std::nullopt;
    return std::string(v);
  };
  std::vector<std::string> candidates;
  for (const char* var : {"AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH"}) {
    const char* v = std::getenv(var);
    std::string item;
    std::istringstream in(v == nullptr ? "" : v);
    while (std::getline(in, item, ':')) {
      if (!item.empty()) candidates.push_back(item);
    }
  }
  if (!self_prefix.empty()) candidates.push_back(self_prefix);
  for (const auto& c : candidates) {
    if (std::find(env.prefixes.begin(), env.prefixes.end(), c) == env.prefixes.end()) {
      env.prefixes.push_back(c);
    }
  }
  return env;
}

LaunchDescription parse_launch(const std::string& text, const std::string& source,
                               const std::map<std::string, std::string>& arg_values,
                               const LaunchEnvironment& env) {
  return Parser(source, arg_values, env).parse(text);
}

std::vector<LaunchArgument> declared_arguments(const std::string& text, const std::string& source) {
  const std::map<std::string, std::string> none;
  const LaunchEnvironment env;
  return Parser(source, none, env, /*declarations_only=*/true).parse(text).arguments;
}

std::string read_launch_file(const std::string& path) {
  std::ifstream in(path);
  if (!in || fs::is_directory(path)) throw ConfigError("cannot read launch file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

LaunchDescription load_launch_file(const std::string& path,
                                   const std::map<std::string, std::string>& arg_values,
                                   const LaunchEnvironment& env) {
  return parse_launch(read_launch_file(path), path, arg_values, env);
}

std::string find_executable(const std::string& pkg, const std::string& exec,
                            const std::vector<std::string>& prefixes) {
  std::vector<std::string> looked;
  for (const auto& p : prefixes) {
    const fs::path candidate = fs::path(p) / "lib" / pkg / exec;
    if (fs::is_regular_file(candidate) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate.string();
    }
    looked.push_back(candidate.string());
  }
  if (looked.empty()) {
    throw ConfigError("no executable '" + exec + "' in package '" + pkg +
                      "': no install prefix is known (AMENT_PREFIX_PATH and CMAKE_PREFIX_PATH "
                      "are empty; source install/setup.bash)");
  }
  throw ConfigError("no executable '" + exec + "' in package '" + pkg + "' (looked for " +
                    join(looked, ", ") + ")");
}

std::string find_program(const std::string& program) {
  if (program.find('/') != std::string::npos) {
    if (::access(program.c_str(), X_OK) == 0) return program;
    throw ConfigError("executable '" + program + "' does not exist or cannot be run");
  }
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
    if (fs::is_regular_file(candidate) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate.string();
    }
  }
  throw ConfigError("executable '" + program + "' is not on PATH");
}

std::vector<std::string> node_command(const NodeEntry& node, const std::string& executable) {
  if (!node.cmd.empty()) {  // an executable entry: its own command line, then args
    std::vector<std::string> argv = node.cmd;
    argv.front() = executable;
    argv.insert(argv.end(), node.args.begin(), node.args.end());
    return argv;
  }
  std::vector<std::string> argv = {executable};
  for (const auto& p : node.params) {
    if (!p.file.empty()) {
      argv.insert(argv.end(), {"--params-file", p.file});
    } else {
      argv.insert(argv.end(), {"-p", p.name + ":=" + p.value});
    }
  }
  if (node.ns) argv.insert(argv.end(), {"-p", "namespace:=" + *node.ns});
  if (!node.enclave.empty()) argv.insert(argv.end(), {"--enclave", node.enclave});
  argv.insert(argv.end(), node.args.begin(), node.args.end());
  return argv;
}

std::string shell_join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ' ';
    const bool plain = !w.empty() && w.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_-+=:,./@%") == std::string::npos;
    if (plain) {
      out += w;
      continue;
    }
    out += '\'';
    for (char c : w) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

std::optional<std::vector<std::string>> shell_split(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote == '\'') {
      if (c == '\'') {
        quote = 0;
      } else {
        word += c;
      }
    } else if (quote == '"') {
      if (c == '"') {
        quote = 0;
      } else if (c == '\\' && i + 1 < text.size() &&
                 std::string("\"\\$`").find(text[i + 1]) != std::string::npos) {
        word += text[++i];
      } else {
        word += c;
      }
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == '\\' && i + 1 < text.size()) {
      word += text[++i];
      in_word = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (quote != 0) return std::nullopt;
  if (in_word) words.push_back(word);
  return words;
}

}  // namespace qavatar_bringup
