#pragma once

// A 1-D point mass for learning tests: x' = clip(x + 0.2 a, -2, 2), reward -|x'|, start
// x0 ~ U(-1, 1), 20 steps then truncation. Optimal return is about -0.5 on average (reach 0
// at full speed, then hold); standing still earns about -10, a random policy about -13.
#include <algorithm>
#include <cmath>
#include <random>

#include "qavatar_core/env.hpp"

namespace qavatar_core::test {

class PointMassEnv : public Env {
 public:
  PointMassEnv() {
    spec_.task = "point_mass";
    spec_.robot = "none";
    spec_.observation_space = Box{{-2.0}, {2.0}, {"x"}};
    spec_.action_space = Box{{-1.0}, {1.0}, {"velocity"}};
    spec_.horizon = 20;
    spec_.gamma = 0.9;
  }
  const EnvSpec& spec() const override { return spec_; }
  std::vector<double> reset(uint64_t seed) override {
    std::mt19937_64 rng(seed);
    x_ = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    t_ = 0;
    return {x_};
  }
  StepResult step(const std::vector<double>& action) override {
    x_ = std::clamp(x_ + 0.2 * std::clamp(action.at(0), -1.0, 1.0), -2.0, 2.0);
    ++t_;
    StepResult r;
    r.observation = {x_};
    r.reward = -std::abs(x_);
    r.truncated = t_ >= spec_.horizon;
    r.info.success = std::abs(x_) < 0.05;
    return r;
  }

 private:
  EnvSpec spec_;
  double x_ = 0.0;
  int t_ = 0;
};

}  // namespace qavatar_core::test
