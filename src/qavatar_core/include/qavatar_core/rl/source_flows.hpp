#pragma once

// Fitting a source directory's normalizing flows (`qavatar fit-flow`): (s, a) pairs from
// stochastic rollouts of the source actor in its own task, states z-scored and actions raw,
// one flow for the states and one for the actions (arm tasks) or one joint (s, a) flow; the flow
// files, their fit curves and validation figures go into the source directory and its
// manifest.yaml gets a `flows: <profile>:` block that QAvatar reads. No LibTorch here.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "qavatar_core/env.hpp"

namespace qavatar_core {

// A named set of flow widths and fit settings. Built in: "paper" (6 couplings of 256-wide
// nets, as the authors) and "cpu" (6 couplings of 64-wide nets: about 14x fewer FLOPs per
// evaluation, for QAvatar steps on a CPU).
struct FlowProfile {
  std::string name = "paper";
  int64_t couplings = 6;
  int64_t hidden = 256;
  bool joint = false;       // one (s, a) flow instead of separate state and action flows
  int64_t samples = 60000;  // (s, a) pairs collected
  double learning_rate = 1e-4;
  int64_t batch_size = 512;
  int64_t max_epochs = 2000;
  int64_t patience = 30;  // epochs without validation improvement before stopping
  bool float64 = false;   // fit in float64 (the authors); the flow is used in float32
  uint64_t seed = 0;
};
// ConfigError for an unknown name.
FlowProfile builtin_flow_profile(const std::string& name);

struct FittedFlowSummary {
  std::string part;  // "state", "action" or "joint"
  std::string file;  // relative to the source directory
  int64_t dim = 0;
  int64_t epochs = 0;
  int64_t best_epoch = 0;
  double val_nll = 0.0;
  double recall = 0.0;
  double accuracy = 0.0;
  double seconds = 0.0;
  int64_t skipped_steps = 0;
};

struct SourceFlowReport {
  std::vector<FittedFlowSummary> flows;
  int64_t samples = 0;
  int64_t episodes = 0;
  double rollout_mean_return = 0.0;
};

// Collects the samples with `source_env` (the source's own task), fits, writes
//   <dir>/flow_<profile>_<part>.ckpt, <dir>/flow_<profile>_<part>_fit.csv (epoch curve)
// and rewrites manifest.yaml's flows.<profile> block (the rest of the file kept as it was).
// `log` receives progress lines. ConfigError when the source does not fit the env.
SourceFlowReport fit_source_flows(const std::string& dir, Env& source_env,
                                  const FlowProfile& profile,
                                  const std::function<void(const std::string&)>& log = {});

}  // namespace qavatar_core
