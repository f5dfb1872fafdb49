#include "qavatar_core/tabular/policy_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace qavatar_core::tabular {

namespace {
// P Pi: [S*A, S*A], (s,a) -> (s',a') with probability P(s'|s,a) pi(a'|s').
Eigen::MatrixXd pair_transition(const FiniteMdp& mdp, const Policy& pi) {
  const int n = mdp.size();
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i) {
    for (int s2 = 0; s2 < mdp.num_states; ++s2) {
      m.block(i, s2 * mdp.num_actions, 1, mdp.num_actions) = mdp.transition(i, s2) * pi.row(s2);
    }
  }
  return m;
}

Eigen::MatrixXd discounted_system(const FiniteMdp& mdp, const Policy& pi) {
  return Eigen::MatrixXd::Identity(mdp.size(), mdp.size()) - mdp.gamma * pair_transition(mdp, pi);
}
}  // namespace

QTable evaluate_policy(const FiniteMdp& mdp, const Policy& pi) {
  return discounted_system(mdp, pi).partialPivLu().solve(mdp.reward);
}

QTable optimal_q(const FiniteMdp& mdp) {
  Policy pi = uniform_policy(mdp.num_states, mdp.num_actions);
  QTable q = evaluate_policy(mdp, pi);
  // Policy iteration terminates in finitely many steps; the cap only guards round-off cycles.
  for (int iteration = 0; iteration < 1000; ++iteration) {
    Policy next = greedy_policy(q, mdp.num_states, mdp.num_actions);
    if (iteration > 0 && next == pi) break;
    pi = next;
    q = evaluate_policy(mdp, pi);
  }
  return q;
}

Eigen::VectorXd occupancy(const FiniteMdp& mdp, const Policy& pi) {
  // d^T = (1 - gamma) mu^T (I - gamma P Pi)^-1
  return (1.0 - mdp.gamma) *
         discounted_system(mdp, pi).transpose().partialPivLu().solve(mdp.initial);
}

double suboptimality(const FiniteMdp& mdp, const QTable& q_star, const Policy& pi) {
  const Eigen::VectorXd v_star =
      expected_value(q_star, greedy_policy(q_star, mdp.num_states, mdp.num_actions));
  const Eigen::VectorXd v_pi = expected_value(evaluate_policy(mdp, pi), pi);
  return mdp.initial_states().dot(v_star - v_pi);
}

double coverage_constant(const FiniteMdp& mdp, const QTable& q_star) {
  const int n = mdp.size();
  const Eigen::VectorXd d_star =
      occupancy(mdp, greedy_policy(q_star, mdp.num_states, mdp.num_actions));
  // Iterations for gamma^k < 1e-13 relative accuracy of the minimal visit values.
  const int sweeps =
      mdp.gamma > 0.0 ? static_cast<int>(std::ceil(std::log(1e-13) / std::log(mdp.gamma))) + 1 : 1;
  double c = 0.0;
  for (int target = 0; target < n; ++target) {
    if (d_star(target) <= 0.0) continue;
    // W(x) = 1{x = target} + gamma sum_s' P(s'|x) min_a' W(s', a'): the least discounted number
    // of visits to `target` from the pair x over all policies (the first action is mu's).
    Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd w_min(mdp.num_states);
    for (int k = 0; k < sweeps; ++k) {
      for (int s = 0; s < mdp.num_states; ++s) {
        w_min(s) = w.segment(s * mdp.num_actions, mdp.num_actions).minCoeff();
      }
      w = mdp.gamma * (mdp.transition * w_min);
      w(target) += 1.0;
    }
    const double d_min = (1.0 - mdp.gamma) * mdp.initial.dot(w);
    if (d_min <= 0.0) return std::numeric_limits<double>::infinity();
    c = std::max(c, d_star(target) / d_min);
  }
  return c;
}

}  // namespace qavatar_core::tabular
