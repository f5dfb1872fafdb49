// qavatar eval: mean, std and success rate of a trained policy over N episodes.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/rl/evaluation.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/registry.hpp"
#include "verb_support.hpp"

namespace qm = qavatar_msgs;
namespace qc = qavatar_core;
using qavatar_bringup::Flag;

namespace {

const std::vector<Flag> kFlags = {
    {"--policy", "policy", true, "checkpoint file, or a directory holding sac.ckpt"},
    {"--baseline", "baseline", true, "score a reference policy instead: motionless | random"},
    {"--task", "task", true, "task name"},
    {"--robot", "robot", true, "robot name"},
    {"--episodes", "episodes", true, "episodes to run"},
    {"--seed", "seed", true, "seed of the episodes"},
    {"--stochastic", "stochastic", false, "sample actions instead of tanh(mean)"},
    {"--json", "json", false, "print one JSON object"},
};

// The evaluation stream: distinct from the training (0) and in-training eval (1000+) streams.
constexpr uint64_t kEvalVerbStream = 7;

void declare_eval_parameters(qm::Parameters& params) {
  params.declare("policy", std::string(), "checkpoint file, or a directory holding sac.ckpt");
  params.declare_choice("baseline", std::string(), {"", "motionless", "random"},
                        "reference policy instead of --policy: motionless (zero action) or "
                        "random (uniform in [-1, 1], seeded)");
  params.declare("task", std::string("door"), "task: door | wipe");
  params.declare("robot", std::string("panda"), "robot: panda | ur5e");
  params.declare_range("episodes", int64_t{20}, 1, 100000, "episodes to run");
  params.declare_range("seed", int64_t{0}, 0, 1e15, "seed of the episodes");
  params.declare("stochastic", false, "sample actions instead of the deterministic tanh(mean)");
  params.declare("json", false, "print one JSON object instead of a sentence");
  params.declare_range("threads", int64_t{1}, 1, 64, "LibTorch and BLAS threads");
  qavatar_sim::declare_task_parameters(params, "env.");
}

// The policy evaluated: a baseline (motionless: zero action; random: uniform in [-1, 1] from
// `seed`) or a trained SAC checkpoint, which must fit the env. `name` becomes what it is called.
struct Evaluated {
  qc::PolicyFn act;
  std::unique_ptr<qc::Sac> sac;
  std::shared_ptr<std::mt19937_64> rng;
};
Evaluated evaluated_policy(const std::string& baseline, std::string* name, const qc::EnvSpec& spec,
                           bool deterministic, uint64_t seed) {
  Evaluated e;
  const size_t act_dim = spec.action_space.dim();
  if (baseline == "motionless") {
    *name = "baseline:motionless";
    e.act = [act_dim](const std::vector<double>&) { return std::vector<double>(act_dim, 0.0); };
  } else if (baseline == "random") {
    *name = "baseline:random";
    e.rng = std::make_shared<std::mt19937_64>(seed);
    e.act = [act_dim, rng = e.rng](const std::vector<double>&) {
      std::uniform_real_distribution<double> uniform(-1.0, 1.0);
      std::vector<double> a(act_dim);
      for (auto& x : a) x = uniform(*rng);
      return a;
    };
  } else {
    e.sac = qc::load_sac(*name);  // (load_sac reads the checkpoint's dims and task version)
    qc::require_compatible(e.sac->dims(), spec, *name);
    qc::Sac* sac = e.sac.get();
    e.act = [sac, deterministic](const std::vector<double>& obs) {
      return sac->act(obs, deterministic);
    };
  }
  return e;
}

void print_result(const qc::EvaluationResult& result, bool json, const std::string& policy,
                  const std::string& task, const std::string& robot, int task_version, int episodes,
                  uint64_t seed, bool deterministic) {
  if (json) {
    // Four decimals, as the baselines files have always held them.
    auto d4 = [](double v) { return std::round(v * 1e4) / 1e4; };
    const nlohmann::ordered_json line = {{"policy", policy},
                                         {"task", task},
                                         {"robot", robot},
                                         {"task_version", task_version},
                                         {"episodes", episodes},
                                         {"seed", seed},
                                         {"deterministic", deterministic},
                                         {"mean_return", d4(result.mean_return())},
                                         {"std_return", d4(result.std_return())},
                                         {"success_rate", d4(result.success_rate())}};
    std::printf("%s\n", line.dump().c_str());
    return;
  }
  std::printf("%s/%s: return %.2f ± %.2f over %d episodes, success rate %.2f (%s, seed %llu)\n",
              task.c_str(), robot.c_str(), result.mean_return(), result.std_return(), episodes,
              result.success_rate(), deterministic ? "deterministic" : "stochastic",
              static_cast<unsigned long long>(seed));
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar eval", [&] {
    qm::Parameters params("eval");
    declare_eval_parameters(params);
    if (qavatar_bringup::parse_verb_args(params, kFlags, argc, argv)) {
      std::cout << "usage: qavatar eval (--policy DIR | --baseline motionless|random) --task T "
                   "--robot R [--episodes N] [--seed S]"
                   " [--stochastic] [--json]\n\n"
                << qavatar_bringup::flags_help(kFlags) << "\n"
                << params.help();
      return 0;
    }
    std::string policy = params.get<std::string>("policy");
    const auto baseline = params.get<std::string>("baseline");
    if (policy.empty() == baseline.empty()) {
      throw qm::ConfigError("give exactly one of --policy and --baseline");
    }
    if (std::filesystem::is_directory(policy)) policy += "/sac.ckpt";
    const auto task = params.get<std::string>("task");
    const auto robot = params.get<std::string>("robot");
    auto env = qavatar_sim::make_env(task, robot,
                                     qavatar_sim::task_config_from_parameters(params, "env."));
    qc::set_compute_threads(static_cast<int>(params.get<int64_t>("threads")));
    const bool deterministic = !params.get<bool>("stochastic");
    const int episodes = static_cast<int>(params.get<int64_t>("episodes"));
    const auto seed = static_cast<uint64_t>(params.get<int64_t>("seed"));
    const Evaluated e = evaluated_policy(baseline, &policy, env->spec(), deterministic, seed);
    const auto result = qc::evaluate_policy(*env, e.act, episodes, seed, kEvalVerbStream);
    print_result(result, params.get<bool>("json"), policy, task, robot, env->spec().task_version,
                 episodes, seed, deterministic);
    return 0;
  });
}
