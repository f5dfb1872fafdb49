#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace qavatar_msgs {

using ParameterValue =
    std::variant<bool, int64_t, double, std::string, std::vector<bool>, std::vector<int64_t>,
                 std::vector<double>, std::vector<std::string>>;

// "bool", "integer", "double", "string", "bool[]", ...
std::string type_name(const ParameterValue& value);
std::string to_string(const ParameterValue& value);

// A node's declared parameters, filled from ROS 2 style sources in this order (later wins):
//   1. declared defaults
//   2. params files given with --params-file (several allowed, in order); in each, the
//      `/**` section, then the section named after the node, both `ros__parameters`
//   3. `-p name:=value` overrides (value parsed as YAML: 3, 0.5, true, "text", [1, 2])
// Nested maps flatten with dots (`sac: {lr: 3e-4}` -> `sac.lr`). Every error (missing file,
// malformed YAML, unknown key, wrong type, value out of range) throws ConfigError naming the
// key and where it came from. An integer is accepted where a double is declared.
class Parameters {
 public:
  explicit Parameters(std::string node_name);

  // Declares a parameter with its default and a one-line description for --help.
  void declare(const std::string& name, ParameterValue default_value, std::string description);
  // As declare, with an inclusive numeric range checked on every assignment.
  void declare_range(const std::string& name, ParameterValue default_value, double min, double max,
                     std::string description);
  // As declare, with the allowed values of a string parameter.
  void declare_choice(const std::string& name, std::string default_value,
                      std::vector<std::string> choices, std::string description);

  // Applies --params-file F and -p name:=value from argv. Returns true when --help was asked
  // (the caller prints help() and exits 0). Any other argument is a ConfigError.
  bool parse_command_line(int argc, const char* const* argv);
  void load_file(const std::string& path);
  void set_override(const std::string& assignment);  // "name:=value"
  void set(const std::string& name, const ParameterValue& value, const std::string& source);

  template <typename T>
  T get(const std::string& name) const;
  bool has(const std::string& name) const { return entries_.count(name) > 0; }
  // Where the current value came from ("default", "file.yaml", "-p").
  const std::string& source(const std::string& name) const;

  std::string help() const;
  // The resolved parameters as a ROS 2 params file (for run directories).
  std::string to_yaml() const;

 private:
  struct Entry {
    ParameterValue value;
    std::string description;
    std::string source = "default";
    std::optional<std::pair<double, double>> range;
    std::vector<std::string> choices;
  };
  const Entry& entry(const std::string& name) const;
  void check(const std::string& name, const Entry& e, const ParameterValue& value,
             const std::string& source) const;

  std::string node_name_;
  std::map<std::string, Entry> entries_;
};

}  // namespace qavatar_msgs
