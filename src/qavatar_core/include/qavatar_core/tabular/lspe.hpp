#pragma once

// Sampled transitions and least-squares policy evaluation (LSPE) from them.
#include <cstdint>
#include <random>
#include <vector>

#include "qavatar_core/tabular/finite_mdp.hpp"

namespace qavatar_core::tabular {

struct Sample {
  int state = 0;
  int action = 0;
  double reward = 0.0;
  int next_state = 0;
};

// Draws `count` on-policy samples with (s, a) ~ d^pi: each path starts at (s_0, a_0) ~ mu and
// continues under pi with probability gamma per step; every visited pair yields one sample
// with s' ~ P(. | s, a) and r = r(s, a) (+ reward_noise * N(0, 1) when reward_noise > 0).
std::vector<Sample> sample_on_policy(const FiniteMdp& mdp, const Policy& pi, int count,
                                     double reward_noise, std::mt19937_64& rng);

// The minimiser of the tabular TD loss, i.e. LSPE's fixed point with one-hot features:
// Q(s,a) = mean over the samples at (s,a) of [r + gamma E_{a'~pi} Q(s', a')], solved as one
// linear system; pairs without a sample get Q = 0.
QTable lspe(int num_states, int num_actions, double gamma, const std::vector<Sample>& samples,
            const Policy& pi);

// Empirical ||eps||_D of a critic nu against the data: residuals
// r + gamma E_{a'~pi} nu(s', a') - nu(s, a) averaged per (s, a), then |.| weighted by the
// pair's share of the samples (a consistent estimate of E_{d^pi} |eps(s, a)|).
double empirical_bellman_error(const QTable& nu, int num_states, int num_actions, double gamma,
                               const std::vector<Sample>& samples, const Policy& pi);

// Exact E_{d}|nu - r - gamma P^pi nu| on the model (the proposition's ||eps||_{d^pi}).
double model_bellman_error(const FiniteMdp& mdp, const QTable& nu, const Policy& pi,
                           const Eigen::VectorXd& weights);

}  // namespace qavatar_core::tabular
