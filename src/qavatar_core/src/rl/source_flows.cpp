#include "qavatar_core/rl/source_flows.hpp"

#include <yaml-cpp/yaml.h>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "qavatar_core/io/atomic_file.hpp"
#include "qavatar_core/nn/flow.hpp"
#include "qavatar_core/rl/evaluation.hpp"
#include "qavatar_core/rl/qavatar.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_core/rl/sac_config.hpp"
#include "qavatar_msgs/errors.hpp"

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

namespace {

constexpr uint64_t kRolloutStream = 7000;  // episode seeds of the flow data, apart from eval's

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The manifest without its flows block (kept last in the file), and the block's profiles.
std::pair<std::string, YAML::Node> split_manifest(const std::string& path) {
  const std::string text = read_text(path);
  std::string head;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("flows:", 0) == 0) break;
    head += line + "\n";
  }
  YAML::Node flows = YAML::Load(text)["flows"];
  return {head, flows ? flows : YAML::Node(YAML::NodeType::Map)};
}

void emit_summary(YAML::Emitter& y, const FittedFlowSummary& f) {
  y << YAML::Key << f.part << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "file" << YAML::Value << f.file;
  y << YAML::Key << "dim" << YAML::Value << f.dim;
  y << YAML::Key << "epochs" << YAML::Value << f.epochs;
  y << YAML::Key << "best_epoch" << YAML::Value << f.best_epoch;
  y << YAML::Key << "val_nll" << YAML::Value << f.val_nll;
  y << YAML::Key << "recall" << YAML::Value << f.recall;
  y << YAML::Key << "accuracy" << YAML::Value << f.accuracy;
  y << YAML::Key << "fit_seconds" << YAML::Value << f.seconds;
  y << YAML::Key << "skipped_steps" << YAML::Value << f.skipped_steps;
  y << YAML::EndMap;
}

}  // namespace

SourceFlowReport fit_source_flows(const std::string& dir, Env& env, const FlowProfile& profile,
                                  const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& s) {
    if (log) log(s);
  };
  const SourceManifest m = read_source_manifest(dir);
  require_compatible(SacDims{m.obs_dim, m.act_dim, 0.9, m.task, m.robot, m.task_version},
                     env.spec(), m.manifest_path);
  std::unique_ptr<Sac> sac = load_sac(m.checkpoint);

  // Stochastic rollouts of the source actor.
  SourceFlowReport report;
  const int64_t ds = m.obs_dim, da = m.act_dim;
  torch::Tensor states = torch::empty({profile.samples, ds}, torch::kFloat64);
  torch::Tensor actions = torch::empty({profile.samples, da}, torch::kFloat64);
  double return_sum = 0.0;
  int64_t n = 0;
  while (n < profile.samples) {
    std::vector<double> obs = env.reset(
        episode_seed(profile.seed, kRolloutStream, static_cast<uint64_t>(report.episodes)));
    ++report.episodes;
    double ret = 0.0;
    for (bool done = false; !done && n < profile.samples; ++n) {
      const std::vector<double> a = sac->act(obs, false);
      for (int64_t j = 0; j < ds; ++j) states[n][j] = obs[static_cast<size_t>(j)];
      for (int64_t j = 0; j < da; ++j) actions[n][j] = a[static_cast<size_t>(j)];
      StepResult r = env.step(a);
      ret += r.reward;
      done = r.terminated || r.truncated;
      obs = std::move(r.observation);
    }
    return_sum += ret;
  }
  report.samples = n;
  report.rollout_mean_return = return_sum / static_cast<double>(report.episodes);
  say("collected " + std::to_string(n) + " (s, a) pairs in " + std::to_string(report.episodes) +
      " episodes (mean return " + std::to_string(report.rollout_mean_return) + ")");

  const FlowNormalisation state_norm = FlowNormalisation::of_data(states);
  struct Part {
    std::string name;
    torch::Tensor data;  // normalised
    FlowNormalisation norm;
  };
  std::vector<Part> parts;
  if (profile.joint) {
    FlowNormalisation joint = state_norm;
    const FlowNormalisation raw = FlowNormalisation::identity(da);
    joint.mean.insert(joint.mean.end(), raw.mean.begin(), raw.mean.end());
    joint.std.insert(joint.std.end(), raw.std.begin(), raw.std.end());
    parts.push_back({"joint", torch::cat({state_norm.normalise(states), actions}, 1), joint});
  } else {
    parts.push_back({"state", state_norm.normalise(states), state_norm});
    parts.push_back({"action", actions, FlowNormalisation::identity(da)});
  }

  const torch::Dtype dtype = profile.float64 ? torch::kFloat64 : torch::kFloat32;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Part& part = parts[i];
    torch::Generator init = at::detail::createCPUGenerator(profile.seed + 17 * (i + 1));
    RealNvp flow({part.data.size(1), profile.couplings, profile.hidden}, init, dtype);
    FlowFitConfig fit;
    fit.learning_rate = profile.learning_rate;
    fit.batch_size = profile.batch_size;
    fit.max_epochs = profile.max_epochs;
    fit.patience = profile.patience;
    fit.seed = profile.seed + i;
    const std::string stem = "flow_" + profile.name + "_" + part.name;
    std::string rows = "epoch,train_nll,val_nll,seconds\n";
    const FlowFitResult r = fit_flow(flow, part.data, fit, [&](const FlowEpoch& e) {
      char line[160];
      std::snprintf(line, sizeof line, "%lld,%.6f,%.6f,%.2f\n", static_cast<long long>(e.epoch),
                    e.train_nll, e.val_nll, e.seconds);
      rows += line;
      if (e.epoch % 10 == 0 || e.epoch == 1) say(part.name + " flow: epoch " + line);
    });
    write_file_atomically(dir + "/" + stem + "_fit.csv", rows);
    save_flow(dir + "/" + stem + ".ckpt", flow, part.norm);
    FittedFlowSummary s;
    s.part = part.name;
    s.file = stem + ".ckpt";
    s.dim = part.data.size(1);
    s.epochs = static_cast<int64_t>(r.curve.size());
    s.best_epoch = r.best_epoch;
    s.val_nll = r.validity.val_nll;
    s.recall = r.validity.recall;
    s.accuracy = r.validity.accuracy;
    s.seconds = r.curve.empty() ? 0.0 : r.curve.back().seconds;
    s.skipped_steps = r.skipped_steps;
    say(part.name + " flow: best epoch " + std::to_string(s.best_epoch) + " of " +
        std::to_string(s.epochs) + ", val NLL " + std::to_string(s.val_nll) + ", recall " +
        std::to_string(s.recall) + ", accuracy " + std::to_string(s.accuracy));
    report.flows.push_back(s);
  }

  // manifest.yaml: everything before the flows block as it was, then all profiles' flows.
  auto [head, flows] = split_manifest(m.manifest_path);
  YAML::Emitter y;
  y.SetDoublePrecision(6);
  y << YAML::BeginMap << YAML::Key << "flows" << YAML::Value << YAML::BeginMap;
  for (auto it = flows.begin(); it != flows.end(); ++it) {
    const std::string name = it->first.as<std::string>();
    if (name == profile.name) continue;
    y << YAML::Key << name << YAML::Value << it->second;
  }
  y << YAML::Key << profile.name << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "kind" << YAML::Value << (profile.joint ? "joint" : "separate");
  y << YAML::Key << "couplings" << YAML::Value << profile.couplings;
  y << YAML::Key << "hidden" << YAML::Value << profile.hidden;
  y << YAML::Key << "fit_dtype" << YAML::Value << (profile.float64 ? "float64" : "float32");
  y << YAML::Key << "samples" << YAML::Value << report.samples;
  y << YAML::Key << "rollout_episodes" << YAML::Value << report.episodes;
  y << YAML::Key << "rollout_mean_return" << YAML::Value << report.rollout_mean_return;
  y << YAML::Key << "learning_rate" << YAML::Value << profile.learning_rate;
  y << YAML::Key << "batch_size" << YAML::Value << profile.batch_size;
  y << YAML::Key << "patience" << YAML::Value << profile.patience;
  y << YAML::Key << "seed" << YAML::Value << profile.seed;
  for (const FittedFlowSummary& s : report.flows) emit_summary(y, s);
  y << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  write_file_atomically(m.manifest_path, head + y.c_str() + "\n");
  return report;
}

}  // namespace qavatar_core
