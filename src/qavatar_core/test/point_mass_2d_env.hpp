#pragma once

// A 2-D point mass for QAvatar tests: s' = clip(s + 0.2 a, -2, 2) per axis, reward -(|x| + |y|)
// (or its negation: a source whose critic is adversarial), start ~ U(-1, 1)^2, 20 steps then
// truncation. TransformedEnv presents it in another "domain": observation dims permuted and
// scaled, action dims permuted.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "qavatar_core/env.hpp"

namespace qavatar_core::test {

class PointMass2dEnv : public Env {
 public:
  explicit PointMass2dEnv(bool negate_reward = false) : sign_(negate_reward ? -1.0 : 1.0) {
    spec_.task = negate_reward ? "point_mass_2d_negated" : "point_mass_2d";
    spec_.robot = "none";
    spec_.observation_space = Box{{-2.0, -2.0}, {2.0, 2.0}, {"x", "y"}};
    spec_.action_space = Box{{-1.0, -1.0}, {1.0, 1.0}, {"vx", "vy"}};
    spec_.horizon = 20;
    spec_.gamma = 0.9;
  }
  const EnvSpec& spec() const override { return spec_; }
  std::vector<double> reset(uint64_t seed) override {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    s_ = {u(rng), u(rng)};
    t_ = 0;
    return s_;
  }
  StepResult step(const std::vector<double>& a) override {
    for (size_t i = 0; i < 2; ++i) {
      s_[i] = std::clamp(s_[i] + 0.2 * std::clamp(a.at(i), -1.0, 1.0), -2.0, 2.0);
    }
    ++t_;
    StepResult r;
    r.observation = s_;
    r.reward = -sign_ * (std::abs(s_[0]) + std::abs(s_[1]));
    r.truncated = t_ >= spec_.horizon;
    r.info.success = std::abs(s_[0]) + std::abs(s_[1]) < 0.1;
    return r;
  }

 private:
  EnvSpec spec_;
  double sign_;
  std::vector<double> s_{0.0, 0.0};
  int t_ = 0;
};

// obs_out[i] = scale[i] * obs_in[obs_perm[i]]; action_in[act_perm[i]] = action_out[i].
class TransformedEnv : public Env {
 public:
  TransformedEnv(Env& inner, std::vector<size_t> obs_perm, std::vector<double> scale,
                 std::vector<size_t> act_perm, std::string task)
      : inner_(inner),
        obs_perm_(std::move(obs_perm)),
        scale_(std::move(scale)),
        act_perm_(std::move(act_perm)),
        spec_(inner.spec()) {
    spec_.task = std::move(task);
    for (size_t i = 0; i < obs_perm_.size(); ++i) {
      const double lo = scale_[i] * inner.spec().observation_space.low[obs_perm_[i]];
      const double hi = scale_[i] * inner.spec().observation_space.high[obs_perm_[i]];
      spec_.observation_space.low[i] = std::min(lo, hi);
      spec_.observation_space.high[i] = std::max(lo, hi);
    }
  }
  const EnvSpec& spec() const override { return spec_; }
  std::vector<double> reset(uint64_t seed) override { return map(inner_.reset(seed)); }
  StepResult step(const std::vector<double>& a) override {
    std::vector<double> inner_action(a.size());
    for (size_t i = 0; i < a.size(); ++i) inner_action[act_perm_[i]] = a[i];
    StepResult r = inner_.step(inner_action);
    r.observation = map(r.observation);
    return r;
  }

 private:
  std::vector<double> map(const std::vector<double>& obs) const {
    std::vector<double> out(obs_perm_.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = scale_[i] * obs[obs_perm_[i]];
    return out;
  }
  Env& inner_;
  std::vector<size_t> obs_perm_;
  std::vector<double> scale_;
  std::vector<size_t> act_perm_;
  EnvSpec spec_;
};

}  // namespace qavatar_core::test
