#include "qavatar_core/tabular/lspe.hpp"

#include <cmath>
#include <stdexcept>

#include "uniform.hpp"

namespace qavatar_core::tabular {

namespace {
using detail::uniform01;

int draw(const double* weights, int count, std::mt19937_64& rng) {
  double u = uniform01(rng);
  for (int i = 0; i < count - 1; ++i) {
    u -= weights[i];
    if (u < 0.0) return i;
  }
  return count - 1;
}

double standard_normal(std::mt19937_64& rng) {
  // Box-Muller; 1 - u keeps the logarithm finite.
  const double u1 = 1.0 - uniform01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
}  // namespace

std::vector<Sample> sample_on_policy(const FiniteMdp& mdp, const Policy& pi, int count,
                                     double reward_noise, std::mt19937_64& rng) {
  // Row-major copies so a row is contiguous for draw().
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> p = mdp.transition;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> policy = pi;
  std::vector<Sample> samples;
  samples.reserve(count);
  int pair = draw(mdp.initial.data(), mdp.size(), rng);
  while (static_cast<int>(samples.size()) < count) {
    Sample x;
    x.state = pair / mdp.num_actions;
    x.action = pair % mdp.num_actions;
    x.reward = mdp.reward(pair) + (reward_noise > 0.0 ? reward_noise * standard_normal(rng) : 0.0);
    x.next_state = draw(p.row(pair).data(), mdp.num_states, rng);
    samples.push_back(x);
    if (uniform01(rng) < mdp.gamma) {
      pair = mdp.index(x.next_state, draw(policy.row(x.next_state).data(), mdp.num_actions, rng));
    } else {
      pair = draw(mdp.initial.data(), mdp.size(), rng);
    }
  }
  return samples;
}

QTable lspe(int num_states, int num_actions, double gamma, const std::vector<Sample>& samples,
            const Policy& pi) {
  const int n = num_states * num_actions;
  // (I - gamma M) Q = b with M, b the per-pair means of the sampled next-pair weights and
  // rewards; pairs without samples keep the identity row (Q = 0).
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(n);
  for (const auto& x : samples) {
    const int i = x.state * num_actions + x.action;
    count(i) += 1.0;
    b(i) += x.reward;
    m.block(i, x.next_state * num_actions, 1, num_actions) += pi.row(x.next_state);
  }
  for (int i = 0; i < n; ++i) {
    if (count(i) > 0.0) {
      m.row(i) /= count(i);
      b(i) /= count(i);
    }
  }
  return (Eigen::MatrixXd::Identity(n, n) - gamma * m).partialPivLu().solve(b);
}

double empirical_bellman_error(const QTable& nu, int num_states, int num_actions, double gamma,
                               const std::vector<Sample>& samples, const Policy& pi) {
  if (samples.empty()) throw std::invalid_argument("empirical Bellman error: no samples");
  const Eigen::VectorXd v = expected_value(nu, pi);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(num_states * num_actions);
  for (const auto& x : samples) {
    const int i = x.state * num_actions + x.action;
    sum(i) += x.reward + gamma * v(x.next_state) - nu(i);
  }
  // sum_i (n_i / N) |sum_i / n_i| = sum_i |sum_i| / N
  return sum.cwiseAbs().sum() / static_cast<double>(samples.size());
}

double model_bellman_error(const FiniteMdp& mdp, const QTable& nu, const Policy& pi,
                           const Eigen::VectorXd& weights) {
  const Eigen::VectorXd residual =
      nu - mdp.reward - mdp.gamma * (mdp.transition * expected_value(nu, pi));
  return weights.dot(residual.cwiseAbs());
}

}  // namespace qavatar_core::tabular
