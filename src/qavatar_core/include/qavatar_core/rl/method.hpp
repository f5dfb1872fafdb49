#pragma once

// How the target learns from its sources: the methods of `qavatar transfer --method` and of the
// learner node's qavatar.method, in one registry. Each method is a folder of src/rl/methods/
// (as MuJoCo MPC keeps a folder per planner); a new one is a folder and a line of the registry.
// The settings of every method are one config, QAvatarConfig (the `qavatar.` section).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "qavatar_core/rl/qavatar_config.hpp"
#include "qavatar_core/rl/trainer.hpp"

namespace qavatar_core {

class Sac;

// A method attached to a target SAC for the training's lifetime (what it changes in the SAC's
// updates it does through SAC's hooks, and its state goes into the SAC's checkpoints).
class TrainingMethod {
 public:
  virtual ~TrainingMethod() = default;
  // Keys the method adds to the update metrics (progress.csv's train/<key> columns).
  virtual std::vector<std::string> metric_keys() const { return {}; }
  // What the progress line shows of those metrics ("" for nothing).
  virtual std::string progress_text(const std::map<std::string, double>& metrics) const {
    (void)metrics;
    return "";
  }
  // A log of the method's own events beside progress.csv (none by default).
  virtual EventLogSpec event_log() const { return {}; }
};

struct MethodInfo {
  std::string name;
  std::string summary;       // one line, for --help and errors
  bool uses_source = false;  // needs at least one source directory
  bool uses_flows = false;   // loads the sources' fitted flows (qavatar.flow_profile)
  bool uses_hybrid_critic = false;
  // Sets `target` up for this method with the source directories (given when uses_source).
  std::unique_ptr<TrainingMethod> (*attach)(const QAvatarConfig& config, Sac& target,
                                            const std::vector<std::string>& source_dirs) = nullptr;
};

// In the order --help lists them.
const std::vector<MethodInfo>& registered_methods();
std::vector<std::string> method_names();
// ConfigError naming `name` and the registered methods.
const MethodInfo& find_method(const std::string& name);

// Sets `target` up for `config.method` with the given source directories, the same way for
// `qavatar transfer` and the learner node. Never null (plain SAC: a method that adds nothing).
// ConfigError when the method needs sources it was not given.
std::unique_ptr<TrainingMethod> attach_method(const QAvatarConfig& config, Sac& target,
                                              const std::vector<std::string>& source_dirs);

}  // namespace qavatar_core
