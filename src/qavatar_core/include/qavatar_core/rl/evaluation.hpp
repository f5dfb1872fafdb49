#pragma once

// Policy evaluation: full episodes of a policy on an Env, returns and success. No LibTorch.
#include <cstdint>
#include <functional>
#include <vector>

#include "qavatar_core/env.hpp"

namespace qavatar_core {

// observation [obs_dim] -> action [act_dim]
using PolicyFn = std::function<std::vector<double>(const std::vector<double>&)>;

struct EvaluationResult {
  std::vector<double> returns;  // [episodes] undiscounted
  std::vector<int> lengths;     // [episodes] control steps
  std::vector<bool> successes;  // [episodes] success reached at any step
  double mean_return() const;
  double std_return() const;  // population std (numpy's default, as SB3 reports)
  double success_rate() const;
};

// Seed of episode `index` of a stream `stream` under `seed`: a SplitMix64 mix, so that nearby
// seeds and indices give unrelated episodes.
uint64_t episode_seed(uint64_t seed, uint64_t stream, uint64_t index);

// Runs `episodes` episodes to termination or truncation; episode i resets with
// episode_seed(seed, stream, i).
EvaluationResult evaluate_policy(Env& env, const PolicyFn& policy, int episodes, uint64_t seed,
                                 uint64_t stream = 1);

}  // namespace qavatar_core
