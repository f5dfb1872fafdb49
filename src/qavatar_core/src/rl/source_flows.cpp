#include "qavatar_core/rl/source_flows.hpp"

#include <yaml-cpp/yaml.h>

#include <ATen/CPUGeneratorImpl.h>
#include "qavatar_core/nn/torch_api.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "qavatar_core/io/atomic_file.hpp"
#include "qavatar_core/nn/flow.hpp"
#include "qavatar_core/rl/evaluation.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_core/rl/sac_config.hpp"
#include "qavatar_core/rl/source_manifest.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/source_manifest_yaml.hpp"

namespace qavatar_core {

FlowProfile builtin_flow_profile(const std::string& name) {
  FlowProfile p;
  p.name = name;
  if (name == "paper") return p;
  if (name == "cpu") {
    p.hidden = 64;
    return p;
  }
  throw qavatar_msgs::ConfigError("flow profile '" + name + "' is not one of paper, cpu");
}

void apply_flow_schedule(FlowProfile& p, const std::string& schedule) {
  if (schedule == "early_stop") {
    p.schedule = schedule;
    return;
  }
  if (schedule == "authors") {
    p.schedule = schedule;
    p.learning_rate = 1e-5;
    p.max_epochs = 5000;
    return;
  }
  throw qavatar_msgs::ConfigError("flow schedule '" + schedule +
                                  "' is not one of early_stop, authors");
}

std::string flow_set_name(const FlowProfile& p) {
  return p.schedule == "early_stop" ? p.name : p.name + "_" + p.schedule;
}

namespace {

constexpr uint64_t kRolloutStream = 7000;  // episode seeds of the flow data, apart from eval's

void emit_summary(YAML::Emitter& y, const FittedFlowSummary& f) {
  y << YAML::Key << f.part << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "file" << YAML::Value << f.file;
  y << YAML::Key << "dim" << YAML::Value << f.dim;
  y << YAML::Key << "epochs" << YAML::Value << f.epochs;
  y << YAML::Key << "epochs_planned" << YAML::Value << f.epochs_planned;
  y << YAML::Key << "finished" << YAML::Value << f.finished;
  y << YAML::Key << "best_epoch" << YAML::Value << f.best_epoch;
  y << YAML::Key << "val_nll" << YAML::Value << f.val_nll;
  y << YAML::Key << "recall" << YAML::Value << f.recall;
  y << YAML::Key << "accuracy" << YAML::Value << f.accuracy;
  y << YAML::Key << "fit_seconds" << YAML::Value << f.seconds;
  y << YAML::Key << "skipped_steps" << YAML::Value << f.skipped_steps;
  y << YAML::EndMap;
}

struct Samples {
  torch::Tensor states, actions;  // raw, float64
  int64_t episodes = 0;
  double mean_return = 0.0;
};

// Stochastic rollouts of the source actor.
Samples collect_samples(Env& env, Sac& sac, const FlowProfile& profile, int64_t ds, int64_t da) {
  Samples out;
  out.states = torch::empty({profile.samples, ds}, torch::kFloat64);
  out.actions = torch::empty({profile.samples, da}, torch::kFloat64);
  double return_sum = 0.0;
  int64_t n = 0;
  while (n < profile.samples) {
    std::vector<double> obs =
        env.reset(episode_seed(profile.seed, kRolloutStream, static_cast<uint64_t>(out.episodes)));
    ++out.episodes;
    double ret = 0.0;
    for (bool done = false; !done && n < profile.samples; ++n) {
      const std::vector<double> a = sac.act(obs, false);
      for (int64_t j = 0; j < ds; ++j) out.states[n][j] = obs[static_cast<size_t>(j)];
      for (int64_t j = 0; j < da; ++j) out.actions[n][j] = a[static_cast<size_t>(j)];
      StepResult r = env.step(a);
      ret += r.reward;
      done = r.terminated || r.truncated;
      obs = std::move(r.observation);
    }
    return_sum += ret;
  }
  out.mean_return = return_sum / static_cast<double>(out.episodes);
  return out;
}

struct Part {
  std::string name;
  torch::Tensor data;  // normalised
  FlowNormalisation norm;
  uint64_t index = 0;  // its place among the profile's parts: seeds its initialisation and split
};

std::vector<Part> split_parts(const Samples& s, bool joint) {
  const FlowNormalisation state_norm = FlowNormalisation::of_data(s.states);
  const int64_t da = s.actions.size(1);
  if (joint) {
    FlowNormalisation norm = state_norm;
    const FlowNormalisation raw = FlowNormalisation::identity(da);
    norm.mean.insert(norm.mean.end(), raw.mean.begin(), raw.mean.end());
    norm.std.insert(norm.std.end(), raw.std.begin(), raw.std.end());
    return {{"joint", torch::cat({state_norm.normalise(s.states), s.actions}, 1), norm, 0}};
  }
  return {{"state", state_norm.normalise(s.states), state_norm, 0},
          {"action", s.actions, FlowNormalisation::identity(da), 1}};
}

std::string epoch_row(const FlowEpoch& e) {
  char line[160];
  std::snprintf(line, sizeof line, "%lld,%.6f,%.6f,%.2f", static_cast<long long>(e.epoch),
                e.train_nll, e.val_nll, e.seconds);
  return line;
}

std::string curve_csv(const std::vector<FlowEpoch>& curve) {
  std::string rows = "epoch,train_nll,val_nll,seconds\n";
  for (const FlowEpoch& e : curve) rows += epoch_row(e) + "\n";
  return rows;
}

FittedFlowSummary fit_part(const std::string& dir, const Part& part, const FlowProfile& profile,
                           const FlowFitRun& run,
                           const std::function<void(const std::string&)>& say) {
  const torch::Dtype dtype = profile.float64 ? torch::kFloat64 : torch::kFloat32;
  torch::Generator init = at::detail::createCPUGenerator(profile.seed + 17 * (part.index + 1));
  RealNvp flow({part.data.size(1), profile.couplings, profile.hidden}, init, dtype);
  FlowFitConfig fit;
  fit.learning_rate = profile.learning_rate;
  fit.batch_size = profile.batch_size;
  fit.max_epochs = profile.max_epochs;
  fit.keep_best = profile.schedule == "early_stop";
  fit.patience = profile.patience;
  fit.seed = profile.seed + part.index;
  const std::string stem = "flow_" + flow_set_name(profile) + "_" + part.name;
  const std::string state_path =
      (run.state_dir.empty() ? dir : run.state_dir) + "/" + stem + ".fitstate";
  const std::string digest = tensor_digest(part.data);
  FlowFitState resumed;
  FlowFitHooks hooks;
  if (run.resume) {
    if (!std::filesystem::exists(state_path))
      throw qavatar_msgs::ConfigError("--resume: " + part.name + " flow has no fit state " +
                                      state_path + " (start it without --resume)");
    resumed = load_flow_fit_state(state_path, flow, digest);
    hooks.resume = &resumed;
    say(part.name + " flow: resuming after epoch " + std::to_string(resumed.epochs_done) +
        " from " + state_path);
  }
  hooks.on_epoch = [&](const FlowEpoch& e) {
    if (e.epoch % 10 == 0 || e.epoch == 1) say(part.name + " flow: epoch " + epoch_row(e));
  };
  hooks.checkpoint_every = run.checkpoint_every;
  hooks.on_checkpoint = [&](const FlowFitState& st) {
    save_flow_fit_state(state_path, st, flow, digest);
  };
  hooks.stop_requested = run.stop_requested;
  const FlowFitResult r = fit_flow(flow, part.data, fit, hooks);
  write_file_atomically(dir + "/" + stem + "_fit.csv", curve_csv(r.curve));
  save_flow(dir + "/" + stem + ".ckpt", flow, part.norm);
  FittedFlowSummary s;
  s.part = part.name;
  s.file = stem + ".ckpt";
  s.dim = part.data.size(1);
  s.epochs = static_cast<int64_t>(r.curve.size());
  s.epochs_planned = profile.max_epochs;
  s.finished = !r.stopped;
  s.best_epoch = r.best_epoch;
  s.val_nll = r.validity.val_nll;
  s.recall = r.validity.recall;
  s.accuracy = r.validity.accuracy;
  s.seconds = r.curve.empty() ? 0.0 : r.curve.back().seconds;
  s.skipped_steps = r.skipped_steps;
  say(part.name + " flow: " + (s.finished ? "finished" : "stopped") + " after epoch " +
      std::to_string(s.epochs) + " (best " + std::to_string(s.best_epoch) + "), val NLL " +
      std::to_string(s.val_nll) + ", recall " + std::to_string(s.recall) + ", accuracy " +
      std::to_string(s.accuracy));
  return s;
}

// Holds an exclusive lock on a directory while one process rewrites a file in it.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::string& dir) : fd_(::open(dir.c_str(), O_RDONLY)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0)
      throw std::runtime_error("cannot lock directory " + dir + ": " + std::strerror(errno));
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
};

// Everything before the flows block as it was, then all flow sets, this one's block rewritten:
// its parts from `report`, and when only some parts were fitted, the others as they were.
void write_flows_block(const SourceManifest& m, const FlowProfile& profile,
                       const SourceFlowReport& report) {
  rewrite_flow_set(m, flow_set_name(profile), [&](YAML::Emitter& y, const YAML::Node& old) {
    y << YAML::BeginMap;
    y << YAML::Key << "kind" << YAML::Value << (profile.joint ? "joint" : "separate");
    y << YAML::Key << "couplings" << YAML::Value << profile.couplings;
    y << YAML::Key << "hidden" << YAML::Value << profile.hidden;
    y << YAML::Key << "fit_dtype" << YAML::Value << (profile.float64 ? "float64" : "float32");
    y << YAML::Key << "samples" << YAML::Value << report.samples;
    y << YAML::Key << "rollout_episodes" << YAML::Value << report.episodes;
    y << YAML::Key << "rollout_mean_return" << YAML::Value << report.rollout_mean_return;
    y << YAML::Key << "schedule" << YAML::Value << profile.schedule;
    y << YAML::Key << "learning_rate" << YAML::Value << profile.learning_rate;
    y << YAML::Key << "batch_size" << YAML::Value << profile.batch_size;
    if (profile.schedule == "early_stop")
      y << YAML::Key << "patience" << YAML::Value << profile.patience;
    y << YAML::Key << "seed" << YAML::Value << profile.seed;
    for (const char* part : {"state", "action", "joint"}) {
      auto fitted = std::find_if(report.flows.begin(), report.flows.end(),
                                 [&](const FittedFlowSummary& f) { return f.part == part; });
      if (fitted != report.flows.end())
        emit_summary(y, *fitted);
      else if (old && old[part])
        y << YAML::Key << part << YAML::Value << old[part];
    }
    y << YAML::EndMap;
  });
}

}  // namespace

SourceFlowReport fit_source_flows(const std::string& dir, Env& env, const FlowProfile& profile,
                                  const std::function<void(const std::string&)>& log,
                                  const FlowFitRun& run) {
  auto say = [&](const std::string& s) {
    if (log) log(s);
  };
  const SourceManifest m = read_source_manifest(dir);
  require_source_fits(m, env.spec());
  std::vector<Part> parts;
  SourceFlowReport report;
  {
    std::unique_ptr<Sac> sac = load_sac(m.checkpoint);
    const Samples samples = collect_samples(env, *sac, profile, m.obs_dim, m.act_dim);
    report.samples = samples.states.size(0);
    report.episodes = samples.episodes;
    report.rollout_mean_return = samples.mean_return;
    parts = split_parts(samples, profile.joint);
  }
  say("collected " + std::to_string(report.samples) + " (s, a) pairs in " +
      std::to_string(report.episodes) + " episodes (mean return " +
      std::to_string(report.rollout_mean_return) + ")");
  const bool known = run.part.empty() || std::any_of(parts.begin(), parts.end(),
                                                     [&](auto& p) { return p.name == run.part; });
  if (!known)
    throw qavatar_msgs::ConfigError("flow part '" + run.part + "' is not one of " +
                                    (profile.joint ? "joint" : "state, action"));
  for (const Part& part : parts)
    if (run.part.empty() || part.name == run.part)
      report.flows.push_back(fit_part(dir, part, profile, run, say));
  DirectoryLock lock(dir);
  write_flows_block(m, profile, report);
  return report;
}

}  // namespace qavatar_core
