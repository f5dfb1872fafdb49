#pragma once

// A SAC small enough for a unit test: `width`-wide networks, minibatches of that size, updates
// from `learning_starts` on, a replay buffer of `buffer` transitions; and a trainer for a short
// run (2 evaluation episodes, a progress.csv row every 100 steps, seed 5).
#include <cstdint>

#include "qavatar_core/rl/sac_config.hpp"
#include "qavatar_core/rl/trainer.hpp"

namespace qavatar_core::test {

inline SacConfig small_sac(uint64_t seed, int64_t width = 32, int64_t learning_starts = 10,
                           int64_t buffer = 1000) {
  SacConfig c;
  c.hidden_sizes = {width, width};
  c.batch_size = width;
  c.learning_starts = learning_starts;
  c.buffer_size = buffer;
  c.seed = seed;
  return c;
}

inline TrainerConfig small_trainer(int64_t steps, int64_t eval_interval,
                                   int64_t checkpoint_interval) {
  TrainerConfig t;
  t.total_steps = steps;
  t.eval_interval = eval_interval;
  t.eval_episodes = 2;
  t.log_interval = 100;
  t.checkpoint_interval = checkpoint_interval;
  t.seed = 5;
  return t;
}

}  // namespace qavatar_core::test
