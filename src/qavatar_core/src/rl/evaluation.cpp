#include "qavatar_core/rl/evaluation.hpp"

#include <cmath>

namespace qavatar_core {

double EvaluationResult::mean_return() const {
  if (returns.empty()) return 0.0;
  double sum = 0.0;
  for (double r : returns) sum += r;
  return sum / static_cast<double>(returns.size());
}

double EvaluationResult::std_return() const {
  if (returns.empty()) return 0.0;
  const double mean = mean_return();
  double sq = 0.0;
  for (double r : returns) sq += (r - mean) * (r - mean);
  return std::sqrt(sq / static_cast<double>(returns.size()));
}

double EvaluationResult::success_rate() const {
  if (successes.empty()) return 0.0;
  double n = 0.0;
  for (bool s : successes) n += s ? 1.0 : 0.0;
  return n / static_cast<double>(successes.size());
}

uint64_t episode_seed(uint64_t seed, uint64_t stream, uint64_t index) {
  auto mix = [](uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  return mix(mix(mix(seed) ^ stream) ^ index);
}

EvaluationResult evaluate_policy(Env& env, const PolicyFn& policy, int episodes, uint64_t seed,
                                 uint64_t stream) {
  EvaluationResult result;
  for (int i = 0; i < episodes; ++i) {
    std::vector<double> obs = env.reset(episode_seed(seed, stream, static_cast<uint64_t>(i)));
    double ret = 0.0;
    int length = 0;
    bool success = false;
    while (true) {
      StepResult step = env.step(policy(obs));
      ret += step.reward;
      ++length;
      success = success || step.info.success;
      if (step.terminated || step.truncated) break;
      obs = std::move(step.observation);
    }
    result.returns.push_back(ret);
    result.lengths.push_back(length);
    result.successes.push_back(success);
  }
  return result;
}

}  // namespace qavatar_core
