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
  // "early_stop": stop on validation patience, keep the best epoch. "authors": the authors'
  // schedule, Adam 1e-5 for 5000 epochs, no early stop, the final weights kept.
  std::string schedule = "early_stop";
};
// ConfigError for an unknown name.
FlowProfile builtin_flow_profile(const std::string& name);
// Sets the schedule and its settings (learning rate, epochs) on `profile`; ConfigError for an
// unknown schedule.
void apply_flow_schedule(FlowProfile& profile, const std::string& schedule);
// The key of the profile's flows in manifest.yaml and its files' stem: the profile name, with
// "_<schedule>" for any schedule but early_stop ("paper_authors"). QAvatar's flow_profile names it.
std::string flow_set_name(const FlowProfile& profile);

// How one `qavatar fit-flow` process runs: which part (empty: all), how often the resumable
// state is written (<state_dir>/flow_<set>_<part>.fitstate), whether to continue from it, and
// a stop request (a signal) after which the part checkpoints and the manifest records it as
// unfinished.
struct FlowFitRun {
  std::string part;
  std::string state_dir;  // empty: the source directory
  int64_t checkpoint_every = 10;
  bool resume = false;
  std::function<bool()> stop_requested;
};

struct FittedFlowSummary {
  std::string part;  // "state", "action" or "joint"
  std::string file;  // relative to the source directory
  int64_t dim = 0;
  int64_t epochs = 0;          // completed, resumed processes included
  int64_t epochs_planned = 0;  // the schedule's max_epochs
  bool finished = false;       // false: stopped before its schedule ended (resume to continue)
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
//   <dir>/flow_<set>_<part>.ckpt, <dir>/flow_<set>_<part>_fit.csv (epoch curve)
// and rewrites manifest.yaml's flows.<set> block (the rest of the file kept as it was; other
// parts' entries kept when one part is fitted; the update holds a lock on the directory, so
// one process per part can run at once).
// `log` receives progress lines. ConfigError when the source does not fit the env.
SourceFlowReport fit_source_flows(const std::string& dir, Env& source_env,
                                  const FlowProfile& profile,
                                  const std::function<void(const std::string&)>& log = {},
                                  const FlowFitRun& run = {});

}  // namespace qavatar_core
