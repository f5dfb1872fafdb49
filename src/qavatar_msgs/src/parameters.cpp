#include "qavatar_msgs/parameters.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/security/process_enclave.hpp"

namespace qavatar_msgs {

namespace {

template <typename T>
std::string list_to_string(const std::vector<T>& values) {
  std::ostringstream out;
  out << "[";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) out << ", ";
    if constexpr (std::is_same_v<T, bool>) {
      out << (values[i] ? "true" : "false");
    } else if constexpr (std::is_same_v<T, std::string>) {
      out << '"' << values[i] << '"';
    } else {
      out << values[i];
    }
  }
  out << "]";
  return out.str();
}

std::optional<int64_t> parse_int(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE) return std::nullopt;
  return static_cast<int64_t>(v);
}

std::optional<double> parse_double(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

// A YAML scalar with ROS 2's typing: quoted -> string; true/false -> bool; integer; double.
ParameterValue scalar_value(const YAML::Node& node) {
  const std::string text = node.Scalar();
  if (node.Tag() == "!") return text;  // quoted
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  if (auto i = parse_int(text)) return *i;
  if (auto d = parse_double(text)) return *d;
  return text;
}

ParameterValue yaml_value(const YAML::Node& node, const std::string& key,
                          const std::string& where) {
  if (node.IsScalar()) return scalar_value(node);
  if (node.IsSequence()) {
    std::vector<ParameterValue> items;
    for (const auto& item : node) {
      if (!item.IsScalar()) {
        throw ConfigError(where + ": parameter '" + key + "': list items must be scalars");
      }
      items.push_back(scalar_value(item));
    }
    if (items.empty()) return std::vector<double>{};  // matches any list type, see check()
    auto all = [&](auto pred) {
      for (const auto& v : items)
        if (!pred(v)) return false;
      return true;
    };
    auto is = [](auto tag) {
      return [](const ParameterValue& v) { return std::holds_alternative<decltype(tag)>(v); };
    };
    if (all(is(bool{}))) {
      std::vector<bool> out;
      for (const auto& v : items) out.push_back(std::get<bool>(v));
      return out;
    }
    if (all(is(int64_t{}))) {
      std::vector<int64_t> out;
      for (const auto& v : items) out.push_back(std::get<int64_t>(v));
      return out;
    }
    if (all([](const ParameterValue& v) {
          return std::holds_alternative<int64_t>(v) || std::holds_alternative<double>(v);
        })) {
      std::vector<double> out;
      for (const auto& v : items) {
        out.push_back(std::holds_alternative<double>(v)
                          ? std::get<double>(v)
                          : static_cast<double>(std::get<int64_t>(v)));
      }
      return out;
    }
    if (all(is(std::string{}))) {
      std::vector<std::string> out;
      for (const auto& v : items) out.push_back(std::get<std::string>(v));
      return out;
    }
    throw ConfigError(where + ": parameter '" + key + "': list mixes types");
  }
  throw ConfigError(where + ": parameter '" + key + "' has no value");
}

// A map key as text; a key that is itself a map or a list (YAML's "? ..." form) is an error
// naming the file, not a yaml-cpp conversion exception (found by fuzz_parameters).
std::string key_text(const YAML::Node& key, const std::string& where) {
  if (!key.IsScalar()) throw ConfigError(where + ": a key must be a plain name, not a map or list");
  return key.Scalar();
}

void flatten(const YAML::Node& map, const std::string& prefix, const std::string& where,
             std::vector<std::pair<std::string, ParameterValue>>* out) {
  for (const auto& kv : map) {
    const std::string key = prefix + key_text(kv.first, where);
    if (kv.second.IsMap()) {
      flatten(kv.second, key + ".", where, out);
    } else {
      out->emplace_back(key, yaml_value(kv.second, key, where));
    }
  }
}

bool is_list(const ParameterValue& v) { return v.index() >= 4; }

bool list_empty(const ParameterValue& v) {
  return std::visit(
      [](const auto& x) {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, bool> ||
                      std::is_same_v<std::decay_t<decltype(x)>, int64_t> ||
                      std::is_same_v<std::decay_t<decltype(x)>, double> ||
                      std::is_same_v<std::decay_t<decltype(x)>, std::string>) {
          return false;
        } else {
          return x.empty();
        }
      },
      v);
}

}  // namespace

std::string type_name(const ParameterValue& value) {
  static const char* const kNames[] = {"bool",   "integer",   "double",   "string",
                                       "bool[]", "integer[]", "double[]", "string[]"};
  return kNames[value.index()];
}

std::string to_string(const ParameterValue& value) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) {
          return x ? "true" : "false";
        } else if constexpr (std::is_same_v<T, int64_t>) {
          return std::to_string(x);
        } else if constexpr (std::is_same_v<T, double>) {
          std::ostringstream out;
          out.precision(17);
          out << x;
          std::string s = out.str();
          if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stay a double in YAML
          return s;
        } else if constexpr (std::is_same_v<T, std::string>) {
          return '"' + x + '"';
        } else {
          return list_to_string(x);
        }
      },
      value);
}

Parameters::Parameters(std::string node_name) : node_name_(std::move(node_name)) {
  // Every node's, as in ROS 2 (--enclave, -p enclave:=): which keystore enclave its
  // participant uses when ROS_SECURITY_ENABLE=true (docs/security.md).
  declare("enclave", std::string(),
          "DDS-Security enclave, e.g. /ur5e/sim (empty: /; ROS_SECURITY_ENCLAVE_OVERRIDE wins)");
}

void Parameters::declare(const std::string& name, ParameterValue default_value,
                         std::string description) {
  Entry e;
  e.value = std::move(default_value);
  e.description = std::move(description);
  entries_[name] = std::move(e);
}

void Parameters::declare_range(const std::string& name, ParameterValue default_value, double min,
                               double max, std::string description) {
  declare(name, std::move(default_value), std::move(description));
  entries_[name].range = std::make_pair(min, max);
  check(name, entries_[name], entries_[name].value, "default");
}

void Parameters::declare_choice(const std::string& name, std::string default_value,
                                std::vector<std::string> choices, std::string description) {
  declare(name, std::move(default_value), std::move(description));
  entries_[name].choices = std::move(choices);
  check(name, entries_[name], entries_[name].value, "default");
}

const Parameters::Entry& Parameters::entry(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    throw ConfigError("node '" + node_name_ + "' has no parameter '" + name + "'");
  }
  return it->second;
}

const std::string& Parameters::source(const std::string& name) const { return entry(name).source; }

void Parameters::check(const std::string& name, const Entry& e, const ParameterValue& value,
                       const std::string& source) const {
  auto fail = [&](const std::string& why) {
    return ConfigError(source + ": parameter '" + name + "' " + why);
  };
  if (e.range) {
    double v = 0;
    if (std::holds_alternative<int64_t>(value)) v = static_cast<double>(std::get<int64_t>(value));
    if (std::holds_alternative<double>(value)) v = std::get<double>(value);
    if (v < e.range->first || v > e.range->second) {
      std::ostringstream out;
      out << "= " << to_string(value) << " is out of range [" << e.range->first << ", "
          << e.range->second << "]";
      throw fail(out.str());
    }
  }
  if (!e.choices.empty()) {
    const auto& s = std::get<std::string>(value);
    bool ok = false;
    std::string known;
    for (const auto& c : e.choices) {
      ok = ok || c == s;
      known += (known.empty() ? "" : ", ") + c;
    }
    if (!ok) throw fail("= \"" + s + "\" is not one of: " + known);
  }
}

void Parameters::set(const std::string& name, const ParameterValue& value,
                     const std::string& source) {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& kv : entries_) known += (known.empty() ? "" : ", ") + kv.first;
    throw ConfigError(source + ": unknown parameter '" + name + "' for node '" + node_name_ +
                      "' (known: " + known + ")");
  }
  Entry& e = it->second;
  ParameterValue converted = value;
  const bool same = value.index() == e.value.index();
  if (!same) {
    if (std::holds_alternative<double>(e.value) && std::holds_alternative<int64_t>(value)) {
      converted = static_cast<double>(std::get<int64_t>(value));
    } else if (std::holds_alternative<std::vector<double>>(e.value) &&
               std::holds_alternative<std::vector<int64_t>>(value)) {
      const auto& ints = std::get<std::vector<int64_t>>(value);
      converted = std::vector<double>(ints.begin(), ints.end());
    } else if (is_list(e.value) && is_list(value) && list_empty(value)) {
      converted = e.value;
      std::visit(
          [](auto& x) {
            if constexpr (!std::is_same_v<std::decay_t<decltype(x)>, bool> &&
                          !std::is_same_v<std::decay_t<decltype(x)>, int64_t> &&
                          !std::is_same_v<std::decay_t<decltype(x)>, double> &&
                          !std::is_same_v<std::decay_t<decltype(x)>, std::string>) {
              x.clear();
            }
          },
          converted);
    } else {
      throw ConfigError(source + ": parameter '" + name + "' expects " + type_name(e.value) +
                        ", found " + type_name(value) + " (" + to_string(value) + ")");
    }
  }
  check(name, e, converted, source);
  e.value = std::move(converted);
  e.source = source;
}

void Parameters::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot open params file '" + path + "'");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) {
    throw ConfigError(path + ": expected a map of node names to 'ros__parameters'");
  }
  // ROS 2 order: the wildcard section first, the node's own section after it (it wins).
  const std::vector<std::string> sections = {"/**", node_name_, "/" + node_name_};
  bool found = false;
  for (const auto& section : sections) {
    const YAML::Node node = root[section];
    if (!node) continue;
    found = true;
    const std::string where = path + " [" + section + "]";
    if (!node.IsMap()) throw ConfigError(where + ": expected a map with 'ros__parameters'");
    for (const auto& kv : node) {
      const auto key = key_text(kv.first, where);
      if (key != "ros__parameters") {
        throw ConfigError(where + ": unexpected key '" + key + "' (expected 'ros__parameters')");
      }
    }
    const YAML::Node params = node["ros__parameters"];
    if (params.IsNull()) continue;
    if (!params.IsMap()) throw ConfigError(where + ": 'ros__parameters' must be a map");
    std::vector<std::pair<std::string, ParameterValue>> flat;
    flatten(params, "", path, &flat);
    for (const auto& [key, value] : flat) set(key, value, path);
  }
  if (!found) {
    // A file that does not mention this node is almost always a typo in the node name.
    std::string names;
    for (const auto& kv : root) names += (names.empty() ? "" : ", ") + key_text(kv.first, path);
    throw ConfigError(path + ": no section for node '" + node_name_ +
                      "' or '/**' (found: " + names + ")");
  }
}

void Parameters::set_override(const std::string& assignment) {
  const auto pos = assignment.find(":=");
  if (pos == std::string::npos || pos == 0) {
    throw ConfigError("-p expects name:=value, found '" + assignment + "'");
  }
  const std::string name = assignment.substr(0, pos);
  const std::string text = assignment.substr(pos + 2);
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("-p " + assignment + ": malformed value: " + e.what());
  }
  if (node.IsNull() && text.empty()) throw ConfigError("-p " + assignment + ": empty value");
  set(name, yaml_value(node, name, "-p " + name), "-p");
}

bool Parameters::parse_command_line(int argc, const char* const* argv) {
  std::vector<std::string> files, overrides;
  bool help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&](const std::string& flag) {
      if (i + 1 >= argc) throw ConfigError(flag + " needs a value");
      return std::string(argv[++i]);
    };
    if (arg == "--help" || arg == "-h") {
      help = true;
    } else if (arg == "--ros-args") {
      // accepted for ROS 2 familiarity; our arguments are all ROS arguments
    } else if (arg == "--params-file") {
      files.push_back(next(arg));
    } else if (arg.rfind("--params-file=", 0) == 0) {
      files.push_back(arg.substr(14));
    } else if (arg == "-p" || arg == "--param") {
      overrides.push_back(next(arg));
    } else if (arg == "--enclave" || arg == "-e") {
      overrides.push_back("enclave:=" + next(arg));
    } else {
      throw ConfigError("unknown argument '" + arg + "' (usage: " + node_name_ +
                        " [--params-file F]... [-p name:=value]... [--enclave E] [--help])");
    }
  }
  if (help) return true;
  for (const auto& f : files) load_file(f);
  for (const auto& o : overrides) set_override(o);
  security::set_process_enclave(get<std::string>("enclave"));
  return false;
}

std::string Parameters::help() const {
  std::ostringstream out;
  out << "usage: " << node_name_
      << " [--params-file F]... [-p name:=value]... [--enclave E] [--help]\n\n"
      << "parameters (ROS 2 YAML: " << node_name_ << ": ros__parameters: {...}):\n";
  for (const auto& [name, e] : entries_) {
    out << "  " << name << " (" << type_name(e.value) << ", default " << to_string(e.value);
    if (e.range) out << ", range [" << e.range->first << ", " << e.range->second << "]";
    if (!e.choices.empty()) {
      out << ", one of";
      for (const auto& c : e.choices) out << " " << c;
    }
    out << ")\n      " << e.description << "\n";
  }
  return out.str();
}

std::string Parameters::to_yaml() const {
  // The emitter quotes and escapes strings as YAML needs (they are free text: paths, names).
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap << YAML::Key << node_name_ << YAML::Value << YAML::BeginMap << YAML::Key
      << "ros__parameters" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, e] : entries_) {
    out << YAML::Key << name << YAML::Value;
    std::visit(
        [&out](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, std::vector<bool>>) {
            out << YAML::Flow << YAML::BeginSeq;
            for (bool b : v) out << b;
            out << YAML::EndSeq;
          } else if constexpr (std::is_same_v<V, std::vector<int64_t>> ||
                               std::is_same_v<V, std::vector<double>> ||
                               std::is_same_v<V, std::vector<std::string>>) {
            out << YAML::Flow << v;
          } else if constexpr (std::is_same_v<V, std::string>) {
            out << YAML::DoubleQuoted << v;
          } else {
            out << v;
          }
        },
        e.value);
    out << YAML::Comment(e.source);
  }
  out << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

template <typename T>
T Parameters::get(const std::string& name) const {
  const Entry& e = entry(name);
  if (!std::holds_alternative<T>(e.value)) {
    throw ConfigError("parameter '" + name + "' is " + type_name(e.value) +
                      ", read as another type");
  }
  return std::get<T>(e.value);
}

template bool Parameters::get<bool>(const std::string&) const;
template int64_t Parameters::get<int64_t>(const std::string&) const;
template double Parameters::get<double>(const std::string&) const;
template std::string Parameters::get<std::string>(const std::string&) const;
template std::vector<bool> Parameters::get<std::vector<bool>>(const std::string&) const;
template std::vector<int64_t> Parameters::get<std::vector<int64_t>>(const std::string&) const;
template std::vector<double> Parameters::get<std::vector<double>>(const std::string&) const;
template std::vector<std::string> Parameters::get<std::vector<std::string>>(
    const std::string&) const;

}  // namespace qavatar_msgs
