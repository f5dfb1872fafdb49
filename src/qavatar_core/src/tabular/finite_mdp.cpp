#include "qavatar_core/tabular/finite_mdp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace qavatar_core::tabular {

namespace {
constexpr double kSumTolerance = 1e-9;

std::string shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}
}  // namespace

void FiniteMdp::validate() const {
  if (num_states <= 0 || num_actions <= 0) {
    throw std::invalid_argument("finite MDP: needs at least one state and one action, got " +
                                std::to_string(num_states) + " states, " +
                                std::to_string(num_actions) + " actions");
  }
  if (!(gamma >= 0.0 && gamma < 1.0)) {
    throw std::invalid_argument("finite MDP: gamma must be in [0, 1), got " +
                                std::to_string(gamma));
  }
  const int n = size();
  if (transition.rows() != n || transition.cols() != num_states) {
    throw std::invalid_argument("finite MDP: transition must be " + std::to_string(n) + "x" +
                                std::to_string(num_states) + ", got " + shape(transition));
  }
  if (reward.size() != n || initial.size() != n) {
    throw std::invalid_argument(
        "finite MDP: reward and initial must have S*A = " + std::to_string(n) + " entries, got " +
        std::to_string(reward.size()) + " and " + std::to_string(initial.size()));
  }
  for (int i = 0; i < n; ++i) {
    if (transition.row(i).minCoeff() < 0.0 ||
        std::abs(transition.row(i).sum() - 1.0) > kSumTolerance) {
      throw std::invalid_argument(
          "finite MDP: transition row of (s=" + std::to_string(i / num_actions) +
          ", a=" + std::to_string(i % num_actions) + ") is not a distribution");
    }
    if (!std::isfinite(reward(i))) throw std::invalid_argument("finite MDP: non-finite reward");
  }
  if (initial.minCoeff() < 0.0 || std::abs(initial.sum() - 1.0) > kSumTolerance) {
    throw std::invalid_argument("finite MDP: initial is not a distribution over S x A");
  }
}

Eigen::VectorXd FiniteMdp::initial_states() const {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(num_states);
  for (int s = 0; s < num_states; ++s) m(s) = initial.segment(s * num_actions, num_actions).sum();
  return m;
}

Policy uniform_policy(int num_states, int num_actions) {
  return Policy::Constant(num_states, num_actions, 1.0 / num_actions);
}

Policy greedy_policy(const QTable& q, int num_states, int num_actions) {
  Policy pi = Policy::Zero(num_states, num_actions);
  for (int s = 0; s < num_states; ++s) {
    int best = 0;
    q.segment(s * num_actions, num_actions).maxCoeff(&best);
    pi(s, best) = 1.0;
  }
  return pi;
}

Eigen::VectorXd expected_value(const QTable& q, const Policy& pi) {
  const int num_states = static_cast<int>(pi.rows());
  const int num_actions = static_cast<int>(pi.cols());
  Eigen::VectorXd v(num_states);
  for (int s = 0; s < num_states; ++s) {
    v(s) = pi.row(s).dot(q.segment(s * num_actions, num_actions));
  }
  return v;
}

}  // namespace qavatar_core::tabular
