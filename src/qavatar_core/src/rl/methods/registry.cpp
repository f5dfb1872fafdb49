#include <algorithm>

#include "qavatar_core/rl/method.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/methods/methods.hpp"

namespace qavatar_core {

const std::vector<MethodInfo>& registered_methods() {
  static const std::vector<MethodInfo> methods = [] {
    std::vector<MethodInfo> m = {sac_method()};
    for (MethodInfo& h : hybrid_critic_methods()) m.push_back(std::move(h));
    m.push_back(ft_method());
    return m;
  }();
  return methods;
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const MethodInfo& m : registered_methods()) names.push_back(m.name);
  return names;
}

const MethodInfo& find_method(const std::string& name) {
  const auto& methods = registered_methods();
  auto it = std::find_if(methods.begin(), methods.end(),
                         [&](const MethodInfo& m) { return m.name == name; });
  if (it != methods.end()) return *it;
  std::string listed;
  for (const MethodInfo& m : methods) listed += (listed.empty() ? "" : ", ") + m.name;
  throw qavatar_msgs::ConfigError("method '" + name + "' is not one of " + listed);
}

std::unique_ptr<TrainingMethod> attach_method(const QAvatarConfig& config, Sac& target,
                                              const std::vector<std::string>& source_dirs) {
  const MethodInfo& method = find_method(config.method);
  if (method.uses_source && source_dirs.empty())
    throw qavatar_msgs::ConfigError("method '" + config.method + "' needs a source directory");
  return method.attach(config, target, source_dirs);
}

}  // namespace qavatar_core
