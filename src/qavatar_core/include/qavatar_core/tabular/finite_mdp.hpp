#pragma once

// A finite MDP M = (S, A, P, r, gamma, mu) as the paper's tabular analysis uses it: the
// initial distribution is over state-action pairs (exploratory: mu(s, a) > 0 for the bound).
// Tables are flattened with index s * A + a. Eigen only.
#include <Eigen/Dense>

namespace qavatar_core::tabular {

using QTable = Eigen::VectorXd;  // [S * A], index s * A + a
using Policy = Eigen::MatrixXd;  // [S, A], rows are distributions pi(. | s)

struct FiniteMdp {
  int num_states = 0;
  int num_actions = 0;
  Eigen::MatrixXd transition;  // [S * A, S] P(s' | s, a), rows sum to 1
  Eigen::VectorXd reward;      // [S * A] r(s, a), expected reward of taking a in s
  double gamma = 0.9;
  Eigen::VectorXd initial;  // [S * A] mu(s, a), sums to 1

  int index(int s, int a) const { return s * num_actions + a; }
  int size() const { return num_states * num_actions; }
  // Throws std::invalid_argument naming the first inconsistency (shape, sign, row sum, gamma).
  void validate() const;
  // mu's state marginal: [S].
  Eigen::VectorXd initial_states() const;
};

Policy uniform_policy(int num_states, int num_actions);
// A deterministic policy picking argmax_a q(s, a) (first maximiser on ties).
Policy greedy_policy(const QTable& q, int num_states, int num_actions);
// E_{a ~ pi(.|s)} q(s, a): [S].
Eigen::VectorXd expected_value(const QTable& q, const Policy& pi);

}  // namespace qavatar_core::tabular
