#pragma once

// Inter-domain mappings phi: S_tar -> S_src and psi: S_tar x A_tar -> A_src (psi may depend on
// the state; a state-independent psi is the special case of equal rows), the source critic
// seen through them, and the two losses that can select a mapping: the cross-domain Bellman
// loss (uses target rewards) and a dynamics-cycle-consistency loss (uses dynamics only).
#include <vector>

#include "qavatar_core/tabular/finite_mdp.hpp"
#include "qavatar_core/tabular/lspe.hpp"

namespace qavatar_core::tabular {

struct DomainMapping {
  std::vector<int> state;   // [S_tar] -> source state
  std::vector<int> action;  // [S_tar * A_tar] -> source action

  static DomainMapping identity(int num_states, int num_actions);
  // Throws std::invalid_argument when a size or an entry does not fit the two domains.
  void validate(int target_states, int target_actions, int source_states, int source_actions) const;
};

// nu(s, a) = Q_src(phi(s), psi(s, a)) on the target's pairs: [S_tar * A_tar].
// q_src: [S_src * A_src].
QTable compose(const QTable& q_src, int source_actions, const DomainMapping& m, int target_states,
               int target_actions);

// Per-sample residuals r + gamma E_{a'~pi} nu(s', a') - nu(s, a) of nu = Q_src o (phi, psi).
std::vector<double> cross_domain_residuals(const QTable& q_src, int source_actions,
                                           const DomainMapping& m, const Policy& pi, double gamma,
                                           const std::vector<Sample>& samples);
// L_CD: the mean of the squared residuals (the paper's cross-domain Bellman loss).
double cross_domain_bellman_loss(const QTable& q_src, int source_actions, const DomainMapping& m,
                                 const Policy& pi, double gamma,
                                 const std::vector<Sample>& samples);

// Dynamics cycle consistency of a mapping on target transitions: per target pair (s, a), the
// total-variation distance between the empirical next-state distribution pushed through phi
// and P_src(. | phi(s), psi(s, a)), weighted by the pair's share of the samples. Zero when the
// mapped target transitions are distributed as source transitions (on deterministic dynamics:
// when every mapped transition is a source transition); it never looks at a reward.
double dynamics_cycle_loss(const FiniteMdp& source, const DomainMapping& m,
                           const std::vector<Sample>& samples);

// argmin L_CD over `candidates`, then (sweeps > 0) coordinate descent from the best one: each
// phi(s) and each psi(s, a) in turn is set to its best value with the rest held, until a sweep
// changes nothing or `sweeps` sweeps ran. Requires at least one candidate.
DomainMapping fit_mapping(const QTable& q_src, int source_states, int source_actions,
                          const Policy& pi, double gamma, const std::vector<Sample>& samples,
                          const std::vector<DomainMapping>& candidates, int sweeps);

}  // namespace qavatar_core::tabular
