#pragma once

// Exact policy evaluation on a known model, optimal values, discounted occupancy, and the
// coverage constant C_{pi*} of the paper's bound.
#include "qavatar_core/tabular/finite_mdp.hpp"

namespace qavatar_core::tabular {

// Q^pi = (I - gamma P Pi)^-1 r, solved exactly: [S * A].
QTable evaluate_policy(const FiniteMdp& mdp, const Policy& pi);
// Q* by policy iteration (exact evaluations; stops when the greedy policy is stable).
QTable optimal_q(const FiniteMdp& mdp);
// d^pi(s, a) = (1 - gamma) sum_t gamma^t Pr(s_t = s, a_t = a), (s_0, a_0) ~ mu: [S * A].
Eigen::VectorXd occupancy(const FiniteMdp& mdp, const Policy& pi);
// E_{s ~ mu}[V*(s) - V^pi(s)], mu's state marginal.
double suboptimality(const FiniteMdp& mdp, const QTable& q_star, const Policy& pi);
// C_{pi*} = sup_pi max_{s,a} d^{pi*}(s,a) / d^pi(s,a), exact: for each (s, a) the policy that
// least visits it is found by value iteration on the visit indicator (a minimisation), so the
// sup over all policies is attained pair by pair. pi* = greedy(q_star).
double coverage_constant(const FiniteMdp& mdp, const QTable& q_star);

}  // namespace qavatar_core::tabular
