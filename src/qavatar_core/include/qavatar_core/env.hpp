#pragma once

// The environment interface every learner and node uses: header-only, no LibTorch, no MuJoCo,
// no DDS. qavatar_sim implements it for the MuJoCo tasks; tests implement it for toy problems.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace qavatar_core {

// A continuous box with one name per element (e.g. "joint_pos_cos_0", "eef_pos_x").
struct Box {
  std::vector<double> low;         // [dim]
  std::vector<double> high;        // [dim]
  std::vector<std::string> names;  // [dim]

  size_t dim() const { return names.size(); }
  bool contains(const std::vector<double>& x) const {
    if (x.size() != dim()) return false;
    for (size_t i = 0; i < x.size(); ++i) {
      if (!(x[i] >= low[i] && x[i] <= high[i])) return false;  // also rejects NaN
    }
    return true;
  }
};

struct EnvSpec {
  std::string task;   // "door", "wipe", or a test env's name
  std::string robot;  // "panda", "ur5e", ...
  Box observation_space;
  Box action_space;                // normalised actions, [-1, 1] for the arm tasks
  int horizon = 1000;              // control steps before truncation
  double control_period_s = 0.05;  // 20 Hz
  double gamma = 0.9;              // discount the task is meant to be learned with
  // Bumped whenever the task's scene, dynamics, observation or reward change, so a model
  // trained on another version is refused by name. 0: unversioned (test environments).
  int task_version = 0;
};

struct StepInfo {
  bool success = false;                   // task success at this step
  std::map<std::string, double> metrics;  // task-specific extras (e.g. "wiped", "force_n")
};

struct StepResult {
  std::vector<double> observation;  // [obs_dim] after the step
  double reward = 0.0;
  bool terminated = false;  // terminal state: do not bootstrap from it
  bool truncated = false;   // horizon reached: bootstrap from `observation`
  StepInfo info;
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;
  // Starts an episode; the same seed gives the same initial state and randomisation.
  virtual std::vector<double> reset(uint64_t seed) = 0;
  // Applies a normalised action of size action_space.dim() for one control period.
  virtual StepResult step(const std::vector<double>& action) = 0;
};

}  // namespace qavatar_core
