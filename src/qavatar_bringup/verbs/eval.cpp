// qavatar eval: mean, std and success rate of a trained policy over N episodes.
#include <sys/stat.h>

#include <cstdio>
#include <iostream>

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
    {"--task", "task", true, "task name"},
    {"--robot", "robot", true, "robot name"},
    {"--episodes", "episodes", true, "episodes to run"},
    {"--seed", "seed", true, "seed of the episodes"},
    {"--stochastic", "stochastic", false, "sample actions instead of tanh(mean)"},
    {"--json", "json", false, "print one JSON object"},
};

// The evaluation stream: distinct from the training (0) and in-training eval (1000+) streams.
constexpr uint64_t kEvalVerbStream = 7;

bool is_directory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

int main(int argc, char** argv) {
  return qm::guarded_main("qavatar eval", [&] {
    qm::Parameters params("eval");
    params.declare("policy", std::string(), "checkpoint file, or a directory holding sac.ckpt");
    params.declare("task", std::string("door"), "task: door | wipe");
    params.declare("robot", std::string("panda"), "robot: panda | ur5e");
    params.declare_range("episodes", int64_t{20}, 1, 100000, "episodes to run");
    params.declare_range("seed", int64_t{0}, 0, 1e15, "seed of the episodes");
    params.declare("stochastic", false, "sample actions instead of the deterministic tanh(mean)");
    params.declare("json", false, "print one JSON object instead of a sentence");
    params.declare_range("threads", int64_t{1}, 1, 64, "LibTorch and BLAS threads");
    qavatar_bringup::declare_env_parameters(params);
    if (qavatar_bringup::parse_verb_args(params, kFlags, argc, argv)) {
      std::cout << "usage: qavatar eval --policy DIR --task T --robot R [--episodes N] [--seed S]"
                   " [--stochastic] [--json]\n\n"
                << qavatar_bringup::flags_help(kFlags) << "\n"
                << params.help();
      return 0;
    }
    std::string policy = params.get<std::string>("policy");
    if (policy.empty()) throw qm::ConfigError("--policy is required");
    if (is_directory(policy)) policy += "/sac.ckpt";
    const auto task = params.get<std::string>("task");
    const auto robot = params.get<std::string>("robot");
    auto env = qavatar_sim::make_env(task, robot, qavatar_bringup::env_config_from_parameters(params));
    qc::set_compute_threads(static_cast<int>(params.get<int64_t>("threads")));

    auto sac = qc::load_sac(policy);
    const auto& spec = env->spec();
    if (sac->dims().obs_dim != static_cast<int64_t>(spec.observation_space.dim()) ||
        sac->dims().act_dim != static_cast<int64_t>(spec.action_space.dim())) {
      throw qm::ConfigError(policy + ": policy has obs " + std::to_string(sac->dims().obs_dim) +
                            " / act " + std::to_string(sac->dims().act_dim) + ", " + task + "/" +
                            robot + " has obs " + std::to_string(spec.observation_space.dim()) +
                            " / act " + std::to_string(spec.action_space.dim()));
    }
    const bool deterministic = !params.get<bool>("stochastic");
    const int episodes = static_cast<int>(params.get<int64_t>("episodes"));
    const auto seed = static_cast<uint64_t>(params.get<int64_t>("seed"));
    const auto result = qc::evaluate_policy(
        *env, [&](const std::vector<double>& obs) { return sac->act(obs, deterministic); },
        episodes, seed, kEvalVerbStream);
    if (params.get<bool>("json")) {
      std::printf(
          "{\"policy\":\"%s\",\"task\":\"%s\",\"robot\":\"%s\",\"episodes\":%d,\"seed\":%llu,"
          "\"deterministic\":%s,\"mean_return\":%.4f,\"std_return\":%.4f,\"success_rate\":%.4f}\n",
          policy.c_str(), task.c_str(), robot.c_str(), episodes,
          static_cast<unsigned long long>(seed), deterministic ? "true" : "false",
          result.mean_return(), result.std_return(), result.success_rate());
    } else {
      std::printf("%s/%s: return %.2f ± %.2f over %d episodes, success rate %.2f (%s, seed %llu)\n",
                  task.c_str(), robot.c_str(), result.mean_return(), result.std_return(), episodes,
                  result.success_rate(), deterministic ? "deterministic" : "stochastic",
                  static_cast<unsigned long long>(seed));
    }
    return 0;
  });
}
